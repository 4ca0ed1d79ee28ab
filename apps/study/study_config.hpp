#pragma once
// creepkit-study: the study description (one INI file, docs/study.md), parsed with Boost.PropertyTree's
// ini_parser, validated in one place, and the conversion of times given in units of τ_1 into t_0.
//
// Units: pressures and stresses in Y; `pilot_duration`, `tau1`, `dt` in t_0; every other time of a group
// (`duration`, `frames_at`, `frames_from`, `uniform_every`, `uniform_until`, `observables_every`, `analysis_t_a`,
// `analysis_t_b`, `dt_check_duration`, `sensitivity_duration`) in τ_1 of the group's pilot (docs/model.md §7.8).
// σ_ext > 0 compresses along x (docs/model.md §3.3).
// Errors: std::invalid_argument "<file>: [section] key = value: <problem> (<allowed> [unit])", one line:
// what the file says (section, key, value) is quoted with core::excerpt (cut, non-printables escaped).
// Header-only so the unit tests (tests/apps) can use it without a library of their own.
#include "creepkit/core/excerpt.hpp"
#include "creepkit/core/format.hpp"

#include <boost/property_tree/ini_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace creepkit::study {

/// How far a group goes: jam only; jam + pilot + τ_1 (a pressure series); the full pipeline.
enum class GroupStage { kJam, kPilot, kCreep };

/// An extra run to 'sensitivity_duration' τ_1 that must reproduce the same qualitative results
/// (docs/model.md §5.4, §8): D_c scaled by a factor, or the paper-literal Mode A.
struct Sensitivity {
  enum class Kind { kNone, kDcFactor, kModeA };
  Kind kind = Kind::kNone;
  double dc_factor = 1.0;  ///< D_c multiplier (kind kDcFactor), in (0, 1]
  double duration = 30.0;  ///< [τ_1]
  double sigma_ext = 0.0;  ///< [Y]; 0 in the file = the largest sigma_ext of the group
};

struct GroupConfig {
  std::string name;  ///< the INI section
  GroupStage stage = GroupStage::kCreep;
  std::string shape = "octahedron";
  std::int64_t n = 0;
  double pressure = 0.0;                        ///< P [Y]
  std::vector<std::filesystem::path> packings;  ///< existing packings (absolute paths), first
  std::vector<std::uint64_t> seeds;             ///< and/or: jam one packing per seed (after the files)
  std::vector<double> sigma_ext;                ///< [Y], ascending
  bool control = false;                         ///< also a σ_ext = 0 run on the first packing
  double pilot_sigma_ext = 0.0;                 ///< [Y]; 0 = the smallest sigma_ext
  double pilot_duration = 0.0;                  ///< [t_0]
  std::optional<double> tau1;                   ///< [t_0]: given → no pilot run
  double duration = 10.0;                       ///< [τ_1]
  std::vector<double> frames_at;                ///< [τ_1]
  double frames_from = 1e-3;                    ///< first log-spaced frame [τ_1]
  int frames_per_decade = 20;
  double uniform_every = 0.1;      ///< Δt_S [τ_1] (rounded to 2 significant digits in t_0)
  double uniform_until = 0.0;      ///< no uniform frame after this [τ_1]; 0 = to the end of each run
  double observables_every = 0.0;  ///< dense macroscopic series [τ_1]; 0 = only at frames
  double max_steps_per_tau1 = 20000.0;  ///< above this τ_1/Δt, D_c is lowered in proportion (§5.4)
  double D_c = 1.0;                     ///< cell dissipation of the pilot (and of the runs unless lowered)
  std::string mode = "B";               ///< creepkit-creep --mode
  double dt = 0.0;                      ///< [t_0]; 0 = creepkit-creep's default
  std::string integrator;               ///< creepkit-creep --integrator NAME (empty = not passed)
  std::string backend = "builtin";      ///< creepkit-creep --backend (builtin | lammps)
  int ranks = 1;                        ///< creepkit-creep --ranks (MPI ranks of the LAMMPS backend)
  double analysis_t_a = 2.0;            ///< [τ_1]
  std::vector<double> analysis_t_b;     ///< [τ_1]; empty = the frames_at after analysis_t_a
  bool dt_check = false;                ///< a run at dt/2 (docs/model.md §5.3)
  double dt_check_duration = 5.0;       ///< [τ_1]
  double dt_check_sigma_ext = 0.0;      ///< [Y]; 0 = the largest sigma_ext
  Sensitivity sensitivity;
  std::vector<std::string> jam_args, creep_args, analyze_log_args, analyze_uniform_args, analyze_intervals_args,
      fit_args;  ///< extra arguments, whitespace-separated in the file
};

struct StudyConfig {
  std::filesystem::path file;     ///< the INI file
  std::filesystem::path output;   ///< OUTDIR (absolute; empty if the file has none)
  int jobs = 1;
  int threads = 1;
  std::filesystem::path bin_dir;  ///< empty = beside the creepkit-study binary
  std::string description;
  std::vector<GroupConfig> groups;
};

namespace detail {

inline std::string where(const std::filesystem::path& file, const std::string& section, const std::string& key,
                         const std::string& value) {
  return file.string() + ": [" + core::excerpt(section) + "] " + core::excerpt(key) + " = " + core::excerpt(value) + ": ";
}

/// Drops an inline comment: whitespace followed by ';' or '#' (ini_parser only knows whole-line comments).
inline std::string strip_comment(const std::string& v) {
  std::size_t cut = std::string::npos;
  for (std::size_t k = 1; k < v.size(); ++k)
    if ((v[k] == ';' || v[k] == '#') && (v[k - 1] == ' ' || v[k - 1] == '\t')) {
      cut = k;
      break;
    }
  std::string s = v.substr(0, cut);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.pop_back();
  return s;
}

inline std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string tok;
  std::istringstream in(text);
  while (std::getline(in, tok, sep)) {
    const std::size_t b = tok.find_first_not_of(" \t");
    const std::size_t e = tok.find_last_not_of(" \t");
    out.push_back(b == std::string::npos ? std::string() : tok.substr(b, e - b + 1));
  }
  return out;
}

inline std::vector<std::string> split_words(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

/// The value of the long option `name` ("--tau1") in an argument list, given as "--name X" or "--name=X" (the
/// two forms the apps' Boost.Program_options parsers accept for a full name); "" when it ends the list without
/// a value; nullopt when absent.
inline std::optional<std::string> option_value(const std::vector<std::string>& args, const std::string& name) {
  for (std::size_t k = 0; k < args.size(); ++k) {
    if (args[k] == name) return k + 1 < args.size() ? args[k + 1] : std::string();
    if (args[k].size() > name.size() && args[k].compare(0, name.size(), name) == 0 && args[k][name.size()] == '=')
      return args[k].substr(name.size() + 1);
  }
  return std::nullopt;
}

/// One section's keys, each read at most once; unknown keys are errors (typos must not pass silently).
class Section {
 public:
  Section(const std::filesystem::path& file, std::string name, const boost::property_tree::ptree& tree)
      : file_(file), name_(std::move(name)), tree_(tree) {}

  bool has(const std::string& key) const { return tree_.find(key) != tree_.not_found(); }
  std::string raw(const std::string& key) {
    used_.insert(key);
    return strip_comment(tree_.find(key)->second.data());
  }
  [[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& problem) const {
    throw std::invalid_argument(where(file_, name_, key, value) + problem);
  }

  double number(const std::string& key, double fallback, double lo, double hi, const std::string& unit,
                bool lo_open = false) {
    if (!has(key)) return fallback;
    const std::string v = raw(key);
    return check_number(key, v, to_double(key, v, v), lo, hi, unit, lo_open);
  }
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) {
    if (!has(key)) return fallback;
    const std::string v = raw(key);
    char* end = nullptr;
    errno = 0;
    const long long x = std::strtoll(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || errno != 0) fail(key, v, "not an integer");
    if (x < lo || x > hi)
      fail(key, v, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return x;
  }
  std::vector<double> numbers(const std::string& key, double lo, double hi, const std::string& unit, bool lo_open) {
    if (!has(key)) return {};
    const std::string v = raw(key);
    std::vector<double> out;
    for (const std::string& tok : split(v, ',')) out.push_back(check_number(key, v, to_double(key, v, tok), lo, hi, unit, lo_open));
    return out;
  }
  bool boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    const std::string v = raw(key);
    if (v == "yes" || v == "true" || v == "on" || v == "1") return true;
    if (v == "no" || v == "false" || v == "off" || v == "0") return false;
    fail(key, v, "expected yes | no");
  }
  std::string text(const std::string& key, const std::string& fallback) { return has(key) ? raw(key) : fallback; }

  /// Throws naming the first key that no reader asked for, and the allowed keys.
  void reject_unknown(const std::vector<std::string>& allowed) const {
    for (const auto& kv : tree_) {
      if (used_.count(kv.first)) continue;
      if (!kv.second.empty())
        throw std::invalid_argument(file_.string() + ": [" + core::excerpt(name_) + "] " + core::excerpt(kv.first) +
                                    ": nested keys are not allowed");
      std::string list;
      for (const auto& a : allowed) {
        if (!list.empty()) list += ", ";
        list += a;
      }
      throw std::invalid_argument(where(file_, name_, kv.first, kv.second.data()) + "unknown key (allowed: " + list + ")");
    }
  }
  const std::string& name() const { return name_; }

 private:
  double to_double(const std::string& key, const std::string& value, const std::string& tok) const {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (tok.empty() || *end != '\0' || !std::isfinite(x)) fail(key, value, "'" + core::excerpt(tok) + "' is not a finite number");
    return x;
  }
  double check_number(const std::string& key, const std::string& value, double x, double lo, double hi,
                      const std::string& unit, bool lo_open) const {
    if (x < lo || x > hi || (lo_open && x == lo)) {
      std::ostringstream os;
      os.precision(17);
      os << "must be in " << (lo_open ? "(" : "[") << lo << ", " << hi << "]" ;
      if (!unit.empty()) os << " [" << unit << "]";
      fail(key, value, os.str());
    }
    return x;
  }

  std::filesystem::path file_;
  std::string name_;
  const boost::property_tree::ptree& tree_;
  std::set<std::string> used_;
};

inline std::filesystem::path resolve(const std::filesystem::path& base, const std::string& p) {
  const std::filesystem::path q(p);
  return (q.is_absolute() ? q : base / q).lexically_normal();
}

}  // namespace detail

namespace detail {

inline boost::property_tree::ptree read_ini_tree(const std::filesystem::path& file) {
  namespace pt = boost::property_tree;
  pt::ptree tree;
  try {
    pt::read_ini(file.string(), tree);
  } catch (const pt::ini_parser_error& e) {
    std::string msg = file.string() + ": ";
    if (e.line() > 0) msg += "line " + std::to_string(e.line()) + ": ";
    msg += core::excerpt(e.message(), 200);
    throw std::invalid_argument(msg);
  }
  return tree;
}

/// The [study] section: output directory, process counts, binaries, description.
inline void parse_study_section(Section& s, const std::filesystem::path& base, StudyConfig& cfg) {
  if (s.has("output")) cfg.output = resolve(base, s.raw("output"));
  cfg.jobs = static_cast<int>(s.integer("jobs", 1, 1, 256));
  cfg.threads = static_cast<int>(s.integer("threads", 1, 1, 256));
  if (s.has("bin_dir")) cfg.bin_dir = resolve(base, s.raw("bin_dir"));
  cfg.description = s.text("description", "");
  s.reject_unknown({"output", "jobs", "threads", "bin_dir", "description"});
}

/// stage, shape, n, pressure and where the packings come from (files and/or seeds).
inline void parse_group_packings(Section& s, const std::filesystem::path& base, GroupConfig& g) {
  const std::string stage = s.text("stage", "creep");
  if (stage == "jam") g.stage = GroupStage::kJam;
  else if (stage == "pilot") g.stage = GroupStage::kPilot;
  else if (stage == "creep") g.stage = GroupStage::kCreep;
  else s.fail("stage", stage, "expected jam | pilot | creep");
  g.shape = s.text("shape", "octahedron");
  g.n = s.integer("n", 0, 0, std::int64_t{1} << 40);
  if (!s.has("pressure")) s.fail("pressure", "", "missing (the jamming pressure P [Y])");
  g.pressure = s.number("pressure", 0.0, 0.0, std::numeric_limits<double>::infinity(), "Y", true);
  if (s.has("packings"))
    for (const std::string& p : split(s.raw("packings"), ',')) {
      if (p.empty()) s.fail("packings", "", "empty entry in the list");
      g.packings.push_back(resolve(base, p));
    }
  if (s.has("seeds")) {
    for (double x : s.numbers("seeds", 0.0, 1.8e19, "", false)) {
      if (x != std::floor(x)) s.fail("seeds", std::to_string(x), "seeds must be non-negative integers");
      g.seeds.push_back(static_cast<std::uint64_t>(x));
    }
  }
  if (g.packings.empty() && g.seeds.empty())
    s.fail("packings", "", "give packings = FILE,... and/or seeds = S,... (the seeds are jammed after the files)");
  if (!g.seeds.empty() && g.n <= 0) s.fail("n", std::to_string(g.n), "seeds need n >= 1 grains to jam");
  for (const auto& p : g.packings) {
    std::error_code ec;  // the non-throwing overload: a filesystem_error would carry the raw path
    if (!std::filesystem::exists(p, ec)) s.fail("packings", p.string(), ec ? ec.message() : "no such file");
  }
}

/// The runs: stresses, pilot, durations, frames, dissipation, time step, analysis times and checks.
inline void parse_group_runs(Section& s, GroupConfig& g) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  g.sigma_ext = s.numbers("sigma_ext", 0.0, kInf, "Y", true);
  std::sort(g.sigma_ext.begin(), g.sigma_ext.end());
  g.control = s.boolean("control", false);
  g.pilot_sigma_ext = s.number("pilot_sigma_ext", 0.0, 0.0, kInf, "Y");
  g.pilot_duration = s.number("pilot_duration", 0.0, 0.0, kInf, "t_0");
  if (s.has("tau1")) g.tau1 = s.number("tau1", 0.0, 0.0, kInf, "t_0", true);
  g.duration = s.number("duration", g.duration, 0.0, kInf, "tau_1", true);
  g.frames_at = s.numbers("frames_at", 0.0, kInf, "tau_1", true);
  g.frames_from = s.number("frames_from", g.frames_from, 0.0, kInf, "tau_1", true);
  g.frames_per_decade = static_cast<int>(s.integer("frames_per_decade", 20, 0, 10000));
  g.uniform_every = s.number("uniform_every", g.uniform_every, 0.0, kInf, "tau_1", true);
  g.uniform_until = s.number("uniform_until", 0.0, 0.0, kInf, "tau_1");
  g.observables_every = s.number("observables_every", 0.0, 0.0, kInf, "tau_1");
  g.max_steps_per_tau1 = s.number("max_steps_per_tau1", g.max_steps_per_tau1, 1.0, kInf, "steps");
  g.D_c = s.number("D_c", 1.0, 0.0, kInf, "", true);
  g.mode = s.text("mode", "B");  // passed to creepkit-creep --mode as the letter its files store
  if (g.mode == "lattice-drag") g.mode = "A";
  if (g.mode == "cartesian-drag") g.mode = "B";
  if (g.mode != "A" && g.mode != "B") s.fail("mode", g.mode, "expected A | B | lattice-drag | cartesian-drag");
  g.dt = s.number("dt", 0.0, 0.0, kInf, "t_0");
  g.integrator = s.text("integrator", "");
  g.backend = s.text("backend", "builtin");
  if (g.backend != "builtin" && g.backend != "lammps") s.fail("backend", g.backend, "expected builtin | lammps");
  g.ranks = static_cast<int>(s.integer("ranks", 1, 1, 100000));
  if (g.ranks > 1 && g.backend != "lammps") s.fail("ranks", std::to_string(g.ranks), "needs backend = lammps");
  g.analysis_t_a = s.number("analysis_t_a", g.analysis_t_a, 0.0, kInf, "tau_1");
  g.analysis_t_b = s.numbers("analysis_t_b", 0.0, kInf, "tau_1", true);
  g.dt_check = s.boolean("dt_check", false);
  g.dt_check_duration = s.number("dt_check_duration", g.dt_check_duration, 0.0, kInf, "tau_1", true);
  g.dt_check_sigma_ext = s.number("dt_check_sigma_ext", 0.0, 0.0, kInf, "Y");
}

/// sensitivity = none | dc:F | mode:A, with its duration and stress.
inline void parse_group_sensitivity(Section& s, GroupConfig& g) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (s.has("sensitivity")) {
    const std::string v = s.raw("sensitivity");
    if (v == "mode:A") {
      g.sensitivity.kind = Sensitivity::Kind::kModeA;
    } else if (v.rfind("dc:", 0) == 0) {
      g.sensitivity.kind = Sensitivity::Kind::kDcFactor;
      char* end = nullptr;
      g.sensitivity.dc_factor = std::strtod(v.c_str() + 3, &end);
      if (*end != '\0' || !(g.sensitivity.dc_factor > 0.0) || g.sensitivity.dc_factor > 1.0)
        s.fail("sensitivity", v, "dc:F needs a factor F in (0, 1] (e.g. dc:0.1)");
    } else if (v != "none") {
      s.fail("sensitivity", v, "expected none | dc:F | mode:A");
    }
  }
  g.sensitivity.duration = s.number("sensitivity_duration", 30.0, 0.0, kInf, "tau_1", true);
  g.sensitivity.sigma_ext = s.number("sensitivity_sigma_ext", 0.0, 0.0, kInf, "Y");
}

/// The rules between keys, and the defaults that depend on other keys.
inline void check_group_rules(Section& s, GroupConfig& g) {
  if (g.stage != GroupStage::kJam) {
    if (g.sigma_ext.empty() && g.pilot_sigma_ext <= 0.0)
      s.fail("sigma_ext", "", "missing (the applied stresses [Y]; or pilot_sigma_ext for stage = pilot)");
    if (!g.tau1 && !(g.pilot_duration > 0.0))
      s.fail("pilot_duration", "", "missing: give pilot_duration [t_0] (> 0) or a known tau1 [t_0]");
  }
  if (g.pilot_sigma_ext <= 0.0 && !g.sigma_ext.empty()) g.pilot_sigma_ext = g.sigma_ext.front();
  if (g.stage == GroupStage::kCreep && g.sigma_ext.empty())
    s.fail("sigma_ext", "", "missing (stage = creep needs the applied stresses [Y])");
  for (double t : g.frames_at)
    if (t > g.duration) s.fail("frames_at", std::to_string(t), "frame time beyond duration = " + std::to_string(g.duration) + " [tau_1]");
  if (g.dt_check_sigma_ext <= 0.0 && !g.sigma_ext.empty()) g.dt_check_sigma_ext = g.sigma_ext.back();
  if (g.sensitivity.sigma_ext <= 0.0 && !g.sigma_ext.empty()) g.sensitivity.sigma_ext = g.sigma_ext.back();
}

/// A number that fit_args give the group fit (option `name`, "--name X" or "--name=X"), checked when the file is
/// read rather than when creepkit-fit runs after every run is done: finite and >= 0 (> 0 when `positive`).
inline std::optional<double> fit_arg_number(Section& s, const GroupConfig& g, const std::string& name, bool positive) {
  const std::optional<std::string> v = option_value(g.fit_args, name);
  if (!v) return std::nullopt;
  char* end = nullptr;
  const double x = std::strtod(v->c_str(), &end);
  if (v->empty() || *end != '\0' || !std::isfinite(x) || x < 0.0 || (positive && x == 0.0)) {
    std::string text;
    for (const std::string& w : g.fit_args) text += (text.empty() ? "" : " ") + w;
    s.fail("fit_args", text, name + " needs a finite number " + (positive ? "> 0 [t_0]" : ">= 0 [tau_1]"));
  }
  return x;
}

/// The group fit measures S = a γ + b over t ≥ s_from_tau1 τ_1 (creepkit-fit --s-from-tau1, 2 by default) in the
/// group's τ_1: the main runs must hold two uniform frames there, or the fit step fails after every run is done.
inline void check_s_window(Section& s, const GroupConfig& g) {
  if (g.stage != GroupStage::kCreep) return;
  const std::optional<double> s_window = fit_arg_number(s, g, "--s-from-tau1", false);
  if (fit_arg_number(s, g, "--tau1", true)) return;  // the fit's own τ_1: the window is not known here
  const double s_from = s_window.value_or(2.0);
  const double last = g.uniform_until > 0.0 ? std::min(g.uniform_until, g.duration) : g.duration;
  if (last < (s_from + g.uniform_every) * (1.0 - 1e-9))
    s.fail(g.uniform_until > 0.0 && g.uniform_until < g.duration ? "uniform_until" : "duration",
           core::format_shortest(last),
           "the S(gamma) fit needs two uniform frames at t >= " + core::format_shortest(s_from) +
               " tau_1 (creepkit-fit --s-from-tau1): the uniform frames must reach " +
               core::format_shortest(s_from + g.uniform_every) +
               " tau_1 (or set fit_args = --s-from-tau1 X with a smaller X)");
}

/// One [NAME] section: a group of runs.
inline GroupConfig parse_group(Section& s, const std::string& name, const std::filesystem::path& base,
                               const std::filesystem::path& file) {
  GroupConfig g;
  g.name = name;
  for (char c : g.name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
      throw std::invalid_argument(file.string() + ": [" + core::excerpt(g.name) +
                                  "]: group names may only use letters, digits, '-', '_', '.'");
  parse_group_packings(s, base, g);
  parse_group_runs(s, g);
  parse_group_sensitivity(s, g);
  g.jam_args = split_words(s.text("jam_args", ""));
  g.creep_args = split_words(s.text("creep_args", ""));
  g.analyze_log_args = split_words(s.text("analyze_log_args", "--no-tensors --correlation none"));
  g.analyze_uniform_args = split_words(s.text("analyze_uniform_args", "--no-tensors --correlation none"));
  g.analyze_intervals_args = split_words(s.text("analyze_intervals_args", ""));
  g.fit_args = split_words(s.text("fit_args", ""));
  s.reject_unknown({"stage", "shape", "n", "pressure", "packings", "seeds", "sigma_ext", "control", "pilot_sigma_ext",
                    "pilot_duration", "tau1", "duration", "frames_at", "frames_from", "frames_per_decade",
                    "uniform_every", "uniform_until", "observables_every", "max_steps_per_tau1", "D_c", "mode", "dt", "integrator", "backend", "ranks",
                    "analysis_t_a", "analysis_t_b", "dt_check", "dt_check_duration", "dt_check_sigma_ext",
                    "sensitivity", "sensitivity_duration", "sensitivity_sigma_ext", "jam_args", "creep_args",
                    "analyze_log_args", "analyze_uniform_args", "analyze_intervals_args", "fit_args"});
  check_group_rules(s, g);
  check_s_window(s, g);
  return g;
}

}  // namespace detail

/// Reads and validates a study file. Relative paths in the file are relative to the file's directory.
inline StudyConfig parse_study_config(const std::filesystem::path& file) {
  const boost::property_tree::ptree tree = detail::read_ini_tree(file);
  StudyConfig cfg;
  cfg.file = file;
  const std::filesystem::path base = std::filesystem::absolute(file).parent_path();
  for (const auto& kv : tree) {
    if (kv.second.empty() && !kv.second.data().empty())
      throw std::invalid_argument(file.string() + ": key " + core::excerpt(kv.first) + " outside a section (put it under [study])");
    detail::Section s(file, kv.first, kv.second);
    if (kv.first == "study") {
      detail::parse_study_section(s, base, cfg);
      continue;
    }
    cfg.groups.push_back(detail::parse_group(s, kv.first, base, file));
  }
  if (cfg.groups.empty()) throw std::invalid_argument(file.string() + ": no group section (one [NAME] section per group of runs)");
  return cfg;
}

/// x rounded to `digits` significant decimal digits (x > 0).
inline double round_significant(double x, int digits) {
  if (!(x > 0.0) || !std::isfinite(x)) return x;
  const int e = digits - 1 - static_cast<int>(std::floor(std::log10(x)));
  // Multiply or divide by an exact power of ten so that the result is the double nearest the rounded value.
  if (e >= 0) {
    const double p = std::pow(10.0, e);
    return std::round(x * p) / p;
  }
  const double p = std::pow(10.0, -e);
  return std::round(x / p) * p;
}

/// τ_1 and D_c of a group after its pilot (docs/model.md §5.4): if τ_1 > max_steps_per_tau1 · Δt, D_c is
/// lowered in proportion (τ_1 ∝ D_c while τ_1 ≫ τ_rot) and τ_1 scaled with it.
struct Tau1Decision {
  double tau1_fit = 0.0;  ///< fitted on the pilot [t_0]
  double D_c_pilot = 1.0;
  double dt = 0.0;        ///< [t_0]
  bool lowered = false;
  double D_c = 1.0;       ///< for the runs
  double tau1 = 0.0;      ///< used for every time conversion [t_0], 3 significant digits
};

inline Tau1Decision decide_tau1(double tau1_fit, double D_c_pilot, double dt, double max_steps_per_tau1) {
  if (!(tau1_fit > 0.0) || !std::isfinite(tau1_fit))
    throw std::invalid_argument("tau_1 = " + std::to_string(tau1_fit) + " from the pilot: must be finite and > 0 [t_0]");
  if (!(dt > 0.0)) throw std::invalid_argument("dt = " + std::to_string(dt) + ": must be > 0 [t_0]");
  Tau1Decision d;
  d.tau1_fit = tau1_fit;
  d.D_c_pilot = D_c_pilot;
  d.dt = dt;
  d.D_c = D_c_pilot;
  const double limit = max_steps_per_tau1 * dt;
  if (tau1_fit > limit) {
    d.lowered = true;
    d.D_c = round_significant(D_c_pilot * limit / tau1_fit, 3);
  }
  d.tau1 = round_significant(tau1_fit * d.D_c / D_c_pilot, 3);
  return d;
}

/// A run's schedule in t_0.
struct RunTimes {
  double duration = 0.0, frames_from = 0.0, uniform_every = 0.0, observables_every = 0.0;
  double uniform_until = 0.0;     ///< last uniform frame time [t_0]; 0 = to the end
  std::vector<double> frames_at;  ///< requested frames incl. the analysis times, ascending, ≤ duration
  double t_a = 0.0;
  std::vector<double> t_b;        ///< analysis interval ends within the run (empty = no interval analysis)
};

/// Converts a group's τ_1 times into t_0 for a run of `duration_tau1` τ_1. Δt_S is rounded to 2
/// significant digits; the analysis times t_a, t_b are added to the requested frames so they exist.
inline RunTimes run_times(const GroupConfig& g, double tau1, double duration_tau1) {
  if (!(tau1 > 0.0)) throw std::invalid_argument("tau_1 = " + std::to_string(tau1) + ": must be > 0 [t_0]");
  RunTimes r;
  r.duration = duration_tau1 * tau1;
  r.frames_from = g.frames_from * tau1;
  r.uniform_every = round_significant(g.uniform_every * tau1, 2);
  if (g.uniform_until > 0.0 && g.uniform_until < duration_tau1) r.uniform_until = g.uniform_until * tau1;
  r.observables_every = g.observables_every * tau1;
  const double eps = 1e-12 * r.duration;
  std::vector<double> tb = g.analysis_t_b;
  if (tb.empty())
    for (double t : g.frames_at)
      if (t > g.analysis_t_a) tb.push_back(t);
  r.t_a = g.analysis_t_a * tau1;
  for (double t : tb)
    if (t > g.analysis_t_a && t * tau1 <= r.duration + eps) r.t_b.push_back(t * tau1);
  for (double t : g.frames_at)
    if (t * tau1 <= r.duration + eps) r.frames_at.push_back(t * tau1);
  if (!r.t_b.empty()) {
    if (r.t_a > 0.0) r.frames_at.push_back(r.t_a);
    r.frames_at.insert(r.frames_at.end(), r.t_b.begin(), r.t_b.end());
  }
  std::sort(r.frames_at.begin(), r.frames_at.end());
  r.frames_at.erase(std::unique(r.frames_at.begin(), r.frames_at.end(),
                                [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(a, b); }),
                    r.frames_at.end());
  return r;
}

}  // namespace creepkit::study
