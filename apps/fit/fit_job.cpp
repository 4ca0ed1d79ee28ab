#include "fit_job.hpp"

#include "creepkit/core/format.hpp"
#include "creepkit/core/frame.hpp"
#include "creepkit/io/atomic_file.hpp"
#include "creepkit/io/creep_parameters.hpp"
#include "creepkit/io/result_file.hpp"
#include "creepkit/version.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace creepkit::app::fit {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double x) { return core::format_number(x, 6); }

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw std::runtime_error(file.string() + ": " + what);
}

bool same_value(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b)); }

nlohmann::json creep_json(const CreepLawResult& r) {
  const analysis::CreepLawParams& p = r.fit.params;
  const analysis::CreepLawParams& e = r.fit.std_error;
  return {{"gamma_0", p.gamma0},
          {"tau_1", p.tau1},
          {"gamma_1", p.gamma1},
          {"tau_2", p.tau2},
          {"stderr", {{"gamma_0", e.gamma0}, {"tau_1", e.tau1}, {"gamma_1", e.gamma1}, {"tau_2", e.tau2}}},
          {"rms", r.fit.rms},
          {"r2", r.r2},
          {"n", r.n},
          {"t_min", r.t_min},
          {"t_max", r.t_max},
          {"iterations", r.fit.iterations},
          {"converged", r.fit.converged}};
}

nlohmann::json s_json(const std::optional<SvsGammaResult>& r) {
  if (!r) return nullptr;
  return {{"a", r->fit.a},
          {"b", r->fit.b},
          {"stderr", {{"a", r->fit.se_a}, {"b", r->fit.se_b}}},
          {"r2", r->fit.r2},
          {"n", r->fit.n},
          {"t_min", r->t_min},
          {"t_max", r->t_max}};
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

}  // namespace

RunData read_run(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) fail(file, "no such file");
  RunData r;
  r.input = file;
  const std::vector<double> t = io::read_double_dataset(file, "/macro/time").data;
  const std::vector<double> gamma = io::read_double_dataset(file, "/macro/gamma").data;
  const std::vector<std::int64_t> kind = io::read_int_dataset(file, "/macro/kind").data;
  if (gamma.size() != t.size() || kind.size() != t.size())
    fail(file, "/macro: time, gamma and kind have " + std::to_string(t.size()) + ", " + std::to_string(gamma.size()) +
                   " and " + std::to_string(kind.size()) + " entries (must be equal)");
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!(kind[k] & core::kFrameLog) || !(t[k] > 0.0)) continue;
    if (!std::isfinite(gamma[k]) || !std::isfinite(t[k]))
      fail(file, "/macro/gamma: frame " + std::to_string(k) + " is not finite");
    if (!r.t_log.empty() && !(t[k] > r.t_log.back()))
      fail(file, "/macro/time: log-spaced frame " + std::to_string(k) + " at t = " + num(t[k]) +
                     " does not come after the previous one (" + num(r.t_log.back()) + ")");
    r.t_log.push_back(t[k]);
    r.gamma_log.push_back(gamma[k]);
  }
  if (r.t_log.size() < 6)
    fail(file, "/macro/kind: " + std::to_string(r.t_log.size()) +
                   " log-spaced frames with t > 0, the creep law needs >= 6 (trajectory written without log-spaced "
                   "frames?)");

  if (io::has_object(file, "/stats/S")) {
    r.has_s = true;
    r.s = io::read_double_dataset(file, "/stats/S").data;
    r.t_s = io::read_double_dataset(file, "/pairs/t_b").data;
    const std::vector<std::int64_t> fb = io::read_int_dataset(file, "/pairs/frame_b").data;
    if (r.t_s.size() != r.s.size() || fb.size() != r.s.size())
      fail(file, "/stats/S has " + std::to_string(r.s.size()) + " entries but /pairs/t_b " +
                     std::to_string(r.t_s.size()) + " and /pairs/frame_b " + std::to_string(fb.size()));
    for (std::size_t k = 0; k < fb.size(); ++k) {
      if (fb[k] < 0 || fb[k] >= static_cast<std::int64_t>(t.size()))
        fail(file, "/pairs/frame_b[" + std::to_string(k) + "] = " + std::to_string(fb[k]) + " is outside [0, " +
                       std::to_string(t.size()) + ")");
      if (k > 0 && !(r.t_s[k] > r.t_s[k - 1]))
        fail(file, "/pairs/t_b: times must increase (entry " + std::to_string(k) + ")");
      r.gamma_s.push_back(gamma[static_cast<std::size_t>(fb[k])]);
    }
  }

  if (!io::has_object(file, "/parameters/trajectory"))
    fail(file, "/parameters/trajectory: missing (P and sigma_ext unknown; not the analysis of a creepkit-creep run?)");
  nlohmann::json p;
  try {
    p = nlohmann::json::parse(io::read_string_dataset(file, "/parameters/trajectory"));
  } catch (const nlohmann::json::exception& e) {
    fail(file, std::string("/parameters/trajectory: not JSON (") + e.what() + ")");
  }
  io::CreepParameters creep;
  try {
    creep = io::creep_parameters_from_json(p);
  } catch (const std::runtime_error& e) {
    fail(file, std::string("/parameters/trajectory: ") + e.what() + " (not the analysis of a creepkit-creep run?)");
  }
  r.sigma_ext = creep.protocol.sigma_ext;
  r.pressure = creep.protocol.pressure;
  return r;
}

namespace {

// S = a γ + b over t ≥ t_from; the option that sets t_from is named where too few pairs qualify.
SvsGammaResult fit_s(const std::vector<double>& t, const std::vector<double>& s, const std::vector<double>& gamma,
                     double t_from) {
  try {
    return analysis::fit_s_vs_gamma_from(t, s, gamma, t_from);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + " (t_0; s-from-tau1 x tau_1: run longer, or lower --s-from-tau1)");
  }
}

// The start of the S window [t_0]: s_from_tau1 × (the given τ_1, else the fitted τ_1 of this run or group).
double s_window_start(const FitOptions& o, double fitted_tau1) { return o.s_from_tau1 * o.tau1.value_or(fitted_tau1); }

}  // namespace

FitOutput run_fit(const FitOptions& o) {
  if (o.inputs.empty()) throw std::invalid_argument("no input analysis file");
  if (!(o.s_from_tau1 >= 0.0) || !std::isfinite(o.s_from_tau1))
    throw std::invalid_argument("--s-from-tau1 = " + num(o.s_from_tau1) + " must be finite and >= 0 [tau_1]");
  if (o.tau1 && !(*o.tau1 > 0.0 && std::isfinite(*o.tau1)))
    throw std::invalid_argument("--tau1 = " + num(*o.tau1) + " must be finite and > 0 [t_0]");
  FitOutput out;
  for (const auto& in : o.inputs) {
    RunResult rr;
    rr.data = read_run(in);
    try {
      rr.creep = analysis::fit_creep_law_with_r2(rr.data.t_log, rr.data.gamma_log);
    } catch (const std::invalid_argument& e) {
      fail(in, std::string("creep-law fit of /macro/gamma: ") + e.what());
    }
    if (rr.data.has_s) {
      try {
        rr.s_vs_gamma = fit_s(rr.data.t_s, rr.data.s, rr.data.gamma_s, s_window_start(o, rr.creep.fit.params.tau1));
      } catch (const std::invalid_argument& e) {
        fail(in, std::string("S = a gamma + b on /stats/S: ") + e.what());
      }
    } else {
      out.warnings.push_back(in.string() + ": no /stats/S (analyse with --frames uniform --pairs consecutive): "
                                           "no S = a gamma + b fit");
    }
    out.all_converged = out.all_converged && rr.creep.fit.converged;
    out.runs.push_back(std::move(rr));
  }
  // Groups of equal (P, σ_ext), in order of first appearance.
  for (std::size_t i = 0; i < out.runs.size(); ++i) {
    const RunData& d = out.runs[i].data;
    auto it = std::find_if(out.groups.begin(), out.groups.end(), [&](const GroupResult& g) {
      return same_value(g.pressure, d.pressure) && same_value(g.sigma_ext, d.sigma_ext);
    });
    if (it == out.groups.end()) {
      GroupResult g;
      g.pressure = d.pressure;
      g.sigma_ext = d.sigma_ext;
      out.groups.push_back(g);
      it = out.groups.end() - 1;
    }
    it->runs.push_back(i);
  }
  for (GroupResult& g : out.groups) {
    std::vector<analysis::CreepCurve> creep_curves;
    std::vector<analysis::SCurve> s_curves;
    bool all_s = true;
    std::vector<double> g0, t1, g1, t2, a, b;
    for (std::size_t i : g.runs) {
      const RunResult& r = out.runs[i];
      creep_curves.push_back({r.data.t_log, r.data.gamma_log});
      s_curves.push_back({r.data.input.string(), r.data.t_s, r.data.s, r.data.gamma_s});
      all_s = all_s && r.s_vs_gamma.has_value();
      g0.push_back(r.creep.fit.params.gamma0);
      t1.push_back(r.creep.fit.params.tau1);
      g1.push_back(r.creep.fit.params.gamma1);
      t2.push_back(r.creep.fit.params.tau2);
      a.push_back(r.s_vs_gamma ? r.s_vs_gamma->fit.a : kNaN);
      b.push_back(r.s_vs_gamma ? r.s_vs_gamma->fit.b : kNaN);
    }
    g.spread_gamma0 = analysis::sample_std(g0);
    g.spread_tau1 = analysis::sample_std(t1);
    g.spread_gamma1 = analysis::sample_std(g1);
    g.spread_tau2 = analysis::sample_std(t2);
    g.spread_a = analysis::sample_std(a);
    g.spread_b = analysis::sample_std(b);
    const std::string what = "group P = " + num(g.pressure) + ", sigma_ext = " + num(g.sigma_ext);
    if (g.runs.size() == 1) {
      g.creep = out.runs[g.runs[0]].creep;
      g.s_vs_gamma = out.runs[g.runs[0]].s_vs_gamma;
      continue;
    }
    try {
      const analysis::MeanCurve mean = analysis::seed_mean_log(creep_curves);
      g.creep = analysis::fit_creep_law_with_r2(mean.t, mean.gamma);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(what + ": creep-law fit of the seed-mean gamma: " + e.what());
    }
    out.all_converged = out.all_converged && g.creep.fit.converged;
    if (all_s) {
      try {
        const analysis::MeanCurve mean = analysis::seed_mean_s(s_curves);
        g.s_vs_gamma = fit_s(mean.t, mean.s, mean.gamma, s_window_start(o, g.creep.fit.params.tau1));
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(what + ": S = a gamma + b on the seed-mean S: " + e.what());
      }
    } else {
      out.warnings.push_back(what + ": not every run has /stats/S: no seed-mean S = a gamma + b fit");
    }
  }
  return out;
}

nlohmann::json to_json(const FitOutput& out, const FitOptions& o, const std::string& command_line) {
  nlohmann::json runs = nlohmann::json::array();
  for (const RunResult& r : out.runs)
    runs.push_back({{"input", r.data.input.string()},
                    {"pressure", r.data.pressure},
                    {"sigma_ext", r.data.sigma_ext},
                    {"creep_law", creep_json(r.creep)},
                    {"s_vs_gamma", s_json(r.s_vs_gamma)}});
  nlohmann::json groups = nlohmann::json::array();
  for (const GroupResult& g : out.groups) {
    nlohmann::json inputs = nlohmann::json::array();
    for (std::size_t i : g.runs) inputs.push_back(out.runs[i].data.input.string());
    groups.push_back({{"pressure", g.pressure},
                      {"sigma_ext", g.sigma_ext},
                      {"n_runs", g.runs.size()},
                      {"inputs", inputs},
                      {"creep_law", creep_json(g.creep)},
                      {"s_vs_gamma", s_json(g.s_vs_gamma)},
                      {"spread",
                       {{"gamma_0", g.spread_gamma0},
                        {"tau_1", g.spread_tau1},
                        {"gamma_1", g.spread_gamma1},
                        {"tau_2", g.spread_tau2},
                        {"a", g.spread_a},
                        {"b", g.spread_b}}}});
  }
  return {{"runs", runs},
          {"groups", groups},
          {"label", o.label},
          {"time_unit", "t_0"},
          {"s_from_tau1", o.s_from_tau1},
          {"s_window_tau1", o.tau1 ? nlohmann::json(*o.tau1) : nlohmann::json("fitted")},
          {"all_converged", out.all_converged},
          {"warnings", out.warnings},
          {"creepkit_version", kVersion},
          {"git_commit", kGitCommit},
          {"command_line", command_line}};
}

void write_csv(const std::filesystem::path& path, const FitOutput& out) {
  io::AtomicFile file(path);
  std::FILE* fp = std::fopen(file.temp_path().c_str(), "w");
  if (!fp) throw std::runtime_error(path.string() + ": cannot open for writing");
  std::string text =
      "row,label,input,n_runs,pressure,sigma_ext,gamma_0,gamma_0_se,tau_1,tau_1_se,gamma_1,gamma_1_se,tau_2,tau_2_se,"
      "rms,r2,n,t_min,t_max,converged,a,a_se,b,b_se,s_r2,s_n,s_t_min,spread_gamma_0,spread_tau_1,spread_gamma_1,"
      "spread_tau_2,spread_a,spread_b\n";
  auto row = [&](const std::string& kind, const std::string& label, const std::string& inputs, std::size_t n_runs,
                 double P, double sigma, const CreepLawResult& c, const std::optional<SvsGammaResult>& s,
                 const std::vector<double>& spread) {
    const analysis::CreepLawParams& p = c.fit.params;
    const analysis::CreepLawParams& e = c.fit.std_error;
    std::vector<double> v = {static_cast<double>(n_runs), P, sigma, p.gamma0, e.gamma0, p.tau1, e.tau1, p.gamma1,
                             e.gamma1, p.tau2, e.tau2, c.fit.rms, c.r2, static_cast<double>(c.n), c.t_min, c.t_max,
                             c.fit.converged ? 1.0 : 0.0};
    if (s) {
      v.insert(v.end(), {s->fit.a, s->fit.se_a, s->fit.b, s->fit.se_b, s->fit.r2, static_cast<double>(s->fit.n), s->t_min});
    } else {
      v.insert(v.end(), 7, kNaN);
    }
    v.insert(v.end(), spread.begin(), spread.end());
    text += kind;
    text += ',';
    text += csv_text(label);
    text += ',';
    text += csv_text(inputs);
    for (double x : v) {
      text += ',';
      text += core::format_shortest(x);
    }
    text += "\n";
  };
  for (std::size_t i = 0; i < out.runs.size(); ++i) {
    const RunResult& r = out.runs[i];
    row("run", "run" + std::to_string(i), r.data.input.string(), 1, r.data.pressure, r.data.sigma_ext, r.creep,
        r.s_vs_gamma, std::vector<double>(6, kNaN));
  }
  for (std::size_t k = 0; k < out.groups.size(); ++k) {
    const GroupResult& g = out.groups[k];
    std::string inputs;
    for (std::size_t i : g.runs) {
      if (!inputs.empty()) inputs += ';';
      inputs += out.runs[i].data.input.string();
    }
    row("group", "group" + std::to_string(k), inputs, g.runs.size(), g.pressure, g.sigma_ext, g.creep, g.s_vs_gamma,
        {g.spread_gamma0, g.spread_tau1, g.spread_gamma1, g.spread_tau2, g.spread_a, g.spread_b});
  }
  const bool ok = std::fputs(text.c_str(), fp) >= 0;
  if (std::fclose(fp) != 0 || !ok) throw std::runtime_error(path.string() + ": write failed");
  file.commit();
}

}  // namespace creepkit::app::fit
