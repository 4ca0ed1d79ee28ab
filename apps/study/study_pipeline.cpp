#include "study_pipeline.hpp"

#include "study_files.hpp"

#include "creepkit/core/format.hpp"
#include "creepkit/io/creep_parameters.hpp"
#include "creepkit/io/trajectory_reader.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace creepkit::study {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Default Δt of creepkit-creep in Mode B with Y = 1 (docs/model.md §5.3): 0.25 D_g/k_ref, k_ref = 0.48714 Y d_p.
constexpr double kModeBDefaultDt = 0.25 / 0.48714;

// The value of a packing index without a jam step.
constexpr std::size_t kNoStep = static_cast<std::size_t>(-1);

std::string join_numbers(const std::vector<double>& v) {
  std::string s;
  for (double x : v) {
    if (!s.empty()) s += ',';
    s += core::format_shortest(x);
  }
  return s;
}

// The command as recorded in stamps: the program by name, not by path (a rebuild elsewhere or another
// --bin-dir does not make finished steps stale).
std::string stamp_line(std::vector<std::string> argv) {
  if (!argv.empty()) argv[0] = fs::path(argv[0]).filename().string();
  return shell_line(argv);
}

std::string sigma_label(double s) {
  std::ostringstream os;
  os << std::setprecision(6) << s;
  return "sigma" + os.str();
}

}  // namespace

const char* to_string(RunKind kind) {
  switch (kind) {
    case RunKind::kPilot: return "pilot";
    case RunKind::kMain: return "main";
    case RunKind::kControl: return "control";
    case RunKind::kDtCheck: return "dt-check";
    case RunKind::kSensitivity: return "sensitivity";
  }
  return "main";
}

const char* to_string(AnalysisKind kind) {
  switch (kind) {
    case AnalysisKind::kUniform: return "uniform";
    case AnalysisKind::kLog: return "log";
    case AnalysisKind::kIntervals: return "intervals";
  }
  return "uniform";
}

Study::Study(StudyConfig cfg, StudyOptions opt) : cfg_(std::move(cfg)), opt_(std::move(opt)) {
  for (const std::string& name : opt_.only) {
    bool found = false;
    for (const auto& g : cfg_.groups) found = found || g.name == name;
    if (!found) throw std::invalid_argument("--only " + name + ": no such group in " + cfg_.file.string());
  }
  for (const auto& entry : opt_.only_runs)
    if (std::find(opt_.only.begin(), opt_.only.end(), entry.first) == opt_.only.end())
      throw std::logic_error("StudyOptions: only_runs names group " + entry.first + ", which only does not list");
  plan();
}

std::string Study::bin(const std::string& app) const { return (opt_.bin_dir / app).string(); }

std::size_t Study::add(Step s) {
  steps_.push_back(std::move(s));
  return steps_.size() - 1;
}

RunPlan& Study::run_plan(std::size_t group, std::size_t run) {
  GroupPlan& g = groups_[group];
  return run == kPilot ? g.pilot : g.runs[run];
}

// Every group's files and runs first, then the steps; steps name their group and run by index.
void Study::plan() {
  for (const auto& gc : cfg_.groups) {
    if (!opt_.only.empty() && std::find(opt_.only.begin(), opt_.only.end(), gc.name) == opt_.only.end()) continue;
    groups_.push_back(plan_group(gc));
    select_runs(groups_.back());
  }
  for (std::size_t g = 0; g < groups_.size(); ++g) add_group_steps(g);
  commands_.assign(steps_.size(), std::nullopt);
}

// --only GROUP/RUN: every run of the group not named is left out; a name the group does not have is an error.
void Study::select_runs(GroupPlan& g) const {
  const auto it = opt_.only_runs.find(g.cfg.name);
  if (it == opt_.only_runs.end()) return;
  for (const std::string& name : it->second) {
    bool found = false;
    for (const RunPlan& r : g.runs) found = found || r.name == name;
    if (!found) {
      std::string names;
      for (const RunPlan& r : g.runs) names += (names.empty() ? "" : ", ") + r.name;
      throw std::invalid_argument("--only " + g.cfg.name + "/" + name + ": no such run in group " + g.cfg.name + " of " +
                                  cfg_.file.string() + " (its runs: " + names + ")");
    }
  }
  for (RunPlan& r : g.runs) r.selected = it->second.count(r.name) > 0;
}

bool Study::partial(const GroupPlan& g) const { return opt_.only_runs.count(g.cfg.name) > 0; }

GroupPlan Study::plan_group(const GroupConfig& gc) const {
  GroupPlan g;
  g.cfg = gc;
  g.dir = opt_.outdir / gc.name;
  g.tau1_file = g.dir / "tau1.json";
  g.pilot_fit = g.dir / "pilot" / "fit.json";
  g.fit = g.dir / "fit.json";
  g.fit_sensitivity = g.dir / "fit_sensitivity.json";
  for (const auto& p : gc.packings) {
    g.packings.push_back(p);
    g.packing_labels.push_back(p.stem().string());
    g.packing_seeds.emplace_back();
  }
  for (std::uint64_t seed : gc.seeds) {
    g.packings.push_back(g.dir / "packings" / ("seed" + std::to_string(seed) + ".h5"));
    g.packing_labels.push_back("seed" + std::to_string(seed));
    g.packing_seeds.emplace_back(seed);
  }
  plan_runs(g);
  return g;
}

void Study::plan_runs(GroupPlan& g) const {
  const GroupConfig& gc = g.cfg;
  auto make_run = [&](std::string name, RunKind kind, double sigma, std::size_t packing, double duration) {
    RunPlan r;
    r.name = std::move(name);
    r.kind = kind;
    r.sigma_ext = sigma;
    r.packing = packing;
    r.duration_tau1 = duration;
    r.mode = gc.mode;
    r.dir = g.dir / r.name;
    r.traj = r.dir / "traj.h5";
    r.log_analysis = r.dir / "log.h5";
    r.uniform_analysis = r.dir / "uniform.h5";
    r.intervals_analysis = r.dir / "intervals.h5";
    return r;
  };
  if (gc.stage != GroupStage::kJam) {
    g.pilot = make_run("pilot", RunKind::kPilot, gc.pilot_sigma_ext, 0, 0.0);
    g.pilot.analyze_log = false;
    g.pilot.analyze_intervals = false;
  }
  if (gc.stage != GroupStage::kCreep) return;
  // The first packing complete first — its σ_ext from the smallest up (the smallest σ_ext of each
  // pressure runs first), then its control, dt-check and sensitivity runs — then the other packings, so
  // that a study stopped early has one packing with every check.
  const std::string first = g.packing_labels[0];
  for (double s : gc.sigma_ext) g.runs.push_back(make_run(sigma_label(s) + "_" + first, RunKind::kMain, s, 0, gc.duration));
  if (gc.control) g.runs.push_back(make_run("control_" + first, RunKind::kControl, 0.0, 0, gc.duration));
  if (gc.dt_check) {
    RunPlan r = make_run("dtcheck_" + sigma_label(gc.dt_check_sigma_ext) + "_" + first, RunKind::kDtCheck,
                         gc.dt_check_sigma_ext, 0, gc.dt_check_duration);
    r.dt_factor = 0.5;
    r.analyze_log = false;
    r.analyze_intervals = false;
    g.runs.push_back(r);
  }
  if (gc.sensitivity.kind != Sensitivity::Kind::kNone) {
    const bool dc = gc.sensitivity.kind == Sensitivity::Kind::kDcFactor;
    const std::string tag = dc ? "dc" + core::format_shortest(gc.sensitivity.dc_factor) : "modeA";
    RunPlan r = make_run("sens-" + tag + "_" + sigma_label(gc.sensitivity.sigma_ext) + "_" + first, RunKind::kSensitivity,
                         gc.sensitivity.sigma_ext, 0, gc.sensitivity.duration);
    if (dc) r.dc_factor = gc.sensitivity.dc_factor;
    else r.mode = "A";
    g.runs.push_back(r);
  }
  for (double s : gc.sigma_ext)
    for (std::size_t p = 1; p < g.packings.size(); ++p)
      g.runs.push_back(make_run(sigma_label(s) + "_" + g.packing_labels[p], RunKind::kMain, s, p, gc.duration));
}

void Study::add_group_steps(std::size_t group) {
  add_jam_steps(group);
  if (groups_[group].cfg.stage == GroupStage::kJam) return;
  const std::size_t tau1_step = add_tau1_steps(group);
  if (groups_[group].cfg.stage != GroupStage::kCreep) return;
  std::vector<std::size_t> main_uniform, sens_uniform;
  for (std::size_t r = 0; r < groups_[group].runs.size(); ++r) {
    if (!groups_[group].runs[r].selected) continue;
    std::vector<std::size_t> deps = packing_deps(groups_[group], groups_[group].runs[r].packing);
    deps.push_back(tau1_step);
    const std::size_t u = add_run_steps(group, r, deps);
    const RunKind kind = groups_[group].runs[r].kind;
    if (kind == RunKind::kMain) main_uniform.push_back(u);
    if (kind == RunKind::kSensitivity) sens_uniform.push_back(u);
  }
  if (partial(groups_[group])) return;  // a fit over some of the group's runs is not the group fit
  add_fit_step(group, RunKind::kMain, main_uniform);
  if (!sens_uniform.empty()) add_fit_step(group, RunKind::kSensitivity, sens_uniform);
}

std::vector<std::size_t> Study::packing_deps(const GroupPlan& g, std::size_t packing) const {
  std::vector<std::size_t> d;
  if (g.jam_steps[packing] != kNoStep) d.push_back(g.jam_steps[packing]);
  return d;
}

void Study::add_jam_steps(std::size_t group) {
  GroupPlan& g = groups_[group];
  for (std::size_t p = 0; p < g.packings.size(); ++p) {
    bool used = !partial(g);  // a group run in part jams the packings of its selected runs only
    for (const RunPlan& r : g.runs) used = used || (r.selected && r.packing == p);
    if (!g.packing_seeds[p] || !used) {
      g.jam_steps.push_back(kNoStep);
      continue;
    }
    Step s;
    s.id = g.cfg.name + ".jam." + g.packing_labels[p];
    s.label = g.cfg.name + "/" + g.packing_labels[p] + " jam";
    s.prepare = [this, group, p]() -> std::optional<Command> { return jam_command(groups_[group], p); };
    const std::size_t k = add(std::move(s));
    groups_[group].jam_steps.push_back(k);
  }
}

Command Study::jam_command(const GroupPlan& g, std::size_t p) const {
  const GroupConfig& gc = g.cfg;
  const fs::path packing = g.packings[p];
  const std::string id = gc.name + ".jam." + g.packing_labels[p];
  Command c;
  fs::path summary = packing;
  summary.replace_extension(".json");
  c.argv = {bin("creepkit-jam"), "--n", std::to_string(gc.n), "--pressure", core::format_shortest(gc.pressure), "--seed",
            std::to_string(*g.packing_seeds[p]), "--shape", gc.shape, "-o", packing.string(), "--summary", summary.string(),
            "--threads", std::to_string(opt_.threads)};
  c.argv.insert(c.argv.end(), gc.jam_args.begin(), gc.jam_args.end());
  c.files.outputs = {packing, summary};
  c.files.trajectories = {packing};
  c.files.checkpoint = fs::path(packing.string() + ".ckpt");  // creepkit-jam's default
  c.files.resumable_without_output = true;
  c.files.stamp = opt_.outdir / "state" / (id + ".json");
  c.files.command = stamp_line(c.argv);
  c.log = opt_.outdir / "logs" / (id + ".log");
  return c;
}

std::size_t Study::add_tau1_steps(std::size_t group) {
  const GroupConfig& gc = groups_[group].cfg;
  Step t;
  t.id = gc.name + ".tau1";
  t.label = gc.name + " tau_1 (given)";
  if (!gc.tau1) {
    const std::size_t u = add_run_steps(group, kPilot, packing_deps(groups_[group], 0));
    Step f;
    f.id = gc.name + ".pilot.fit";
    f.label = gc.name + "/pilot fit";
    f.deps = {u};
    f.prepare = [this, group]() -> std::optional<Command> { return pilot_fit_command(groups_[group]); };
    const std::size_t fit = add(std::move(f));
    groups_[group].pilot.steps.push_back(fit);
    t.label = gc.name + " tau_1";
    t.deps = {fit};
  }
  t.internal = [this, group]() { return decide_tau1_step(groups_[group]); };
  const std::size_t k = add(std::move(t));
  groups_[group].pilot.steps.push_back(k);
  return k;
}

std::size_t Study::add_run_steps(std::size_t group, std::size_t run, std::vector<std::size_t> deps) {
  const std::string gname = groups_[group].cfg.name;
  const std::string rname = run_plan(group, run).name;
  Step c;
  c.id = gname + "." + rname + ".creep";
  c.label = gname + "/" + rname + " creep";
  c.deps = std::move(deps);
  c.prepare = [this, group, run]() { return creep_command(groups_[group], run_plan(group, run)); };
  const std::size_t creep = add(std::move(c));
  run_plan(group, run).steps.push_back(creep);
  std::vector<AnalysisKind> kinds = {AnalysisKind::kUniform};
  if (run_plan(group, run).analyze_log) kinds.push_back(AnalysisKind::kLog);
  if (run_plan(group, run).analyze_intervals) kinds.push_back(AnalysisKind::kIntervals);
  std::size_t uniform = 0;
  for (const AnalysisKind kind : kinds) {
    const std::string what = to_string(kind);
    Step a;
    a.id = gname + "." + rname + ".analyze-" + what;
    a.label = gname + "/" + rname + " analyze " + what;
    a.deps = {creep};
    a.prepare = [this, group, run, kind]() { return analyze_command(groups_[group], run_plan(group, run), kind); };
    const std::size_t k = add(std::move(a));
    run_plan(group, run).steps.push_back(k);
    if (kind == AnalysisKind::kUniform) uniform = k;
  }
  return uniform;
}

void Study::add_fit_step(std::size_t group, RunKind kind, std::vector<std::size_t> deps) {
  const std::string gname = groups_[group].cfg.name;
  const bool main = kind == RunKind::kMain;
  Step f;
  f.id = gname + "." + (main ? "fit" : "fit-sensitivity");
  f.label = gname + (main ? " fit" : " fit (sensitivity)");
  f.deps = std::move(deps);
  f.prepare = [this, group, kind]() -> std::optional<Command> { return fit_command(groups_[group], kind); };
  add(std::move(f));
}

Command Study::pilot_fit_command(const GroupPlan& g) const {
  Command c;
  const fs::path csv = g.pilot_fit.parent_path() / "fit.csv";
  c.argv = {bin("creepkit-fit"), g.pilot.uniform_analysis.string(), "-o", g.pilot_fit.string(), "--csv",
            csv.string(), "--allow-unconverged"};  // the tau_1 step reports a non-converged pilot fit
  c.argv.insert(c.argv.end(), g.cfg.fit_args.begin(), g.cfg.fit_args.end());
  c.files.inputs = {g.pilot.uniform_analysis};
  c.files.outputs = {g.pilot_fit, csv};
  c.files.stamp = opt_.outdir / "state" / (g.cfg.name + ".pilot.fit.json");
  c.files.command = stamp_line(c.argv);
  c.log = opt_.outdir / "logs" / (g.cfg.name + ".pilot.fit.log");
  return c;
}

// The fit of every run of one kind (main or sensitivity) of a group, together. The main runs share the group's
// τ_1, so their S window is measured in it (--tau1): every time of the study in τ_1 is then the same time in t_0.
// Sensitivity runs differ in D_c, hence in τ_1, and keep each run's fitted τ_1.
std::optional<Command> Study::fit_command(const GroupPlan& g, RunKind kind) const {
  const fs::path fit_json = kind == RunKind::kMain ? g.fit : g.fit_sensitivity;
  const std::string id = g.cfg.name + "." + (kind == RunKind::kMain ? "fit" : "fit-sensitivity");
  Command c;
  fs::path csv = fit_json;
  csv.replace_extension(".csv");
  c.argv = {bin("creepkit-fit")};
  for (const RunPlan& r : g.runs)
    if (r.kind == kind) {
      c.argv.push_back(r.uniform_analysis.string());
      c.files.inputs.push_back(r.uniform_analysis);
    }
  // A run whose creep-law fit does not converge is flagged in the summary (fit_converged = 0), not fatal.
  c.argv.insert(c.argv.end(), {"-o", fit_json.string(), "--csv", csv.string(), "--allow-unconverged"});
  const bool own_tau1 = detail::option_value(g.cfg.fit_args, "--tau1").has_value();
  if (kind == RunKind::kMain && !own_tau1) {
    if (!g.tau1) return std::nullopt;
    c.argv.insert(c.argv.end(), {"--tau1", core::format_shortest((*g.tau1)["tau1"].get<double>())});
    c.files.inputs.push_back(g.tau1_file);
  }
  c.argv.insert(c.argv.end(), g.cfg.fit_args.begin(), g.cfg.fit_args.end());
  c.files.outputs = {fit_json, csv};
  c.files.stamp = opt_.outdir / "state" / (id + ".json");
  c.files.command = stamp_line(c.argv);
  c.log = opt_.outdir / "logs" / (id + ".log");
  return c;
}

std::optional<Command> Study::creep_command(const GroupPlan& g, const RunPlan& r) const {
  const GroupConfig& gc = g.cfg;
  Command c;
  c.argv = {bin("creepkit-creep"), g.packings[r.packing].string(), "-o", r.traj.string(), "--sigma-ext",
            core::format_shortest(r.sigma_ext), "--mode", r.mode};
  double dt = 0.0;
  if (r.kind == RunKind::kPilot) {
    c.argv.insert(c.argv.end(), {"--duration", core::format_shortest(gc.pilot_duration), "--D-c", core::format_shortest(gc.D_c),
                                 "--frames-per-decade", std::to_string(gc.frames_per_decade), "--frames-every",
                                 core::format_shortest(round_significant(gc.pilot_duration / 100.0, 2))});
    if (gc.dt > 0.0) c.argv.insert(c.argv.end(), {"--dt", core::format_shortest(gc.dt)});
    dt = gc.dt > 0.0 ? gc.dt : (gc.mode == "B" ? kModeBDefaultDt : 0.0);
    if (dt > 0.0) c.estimated_steps = gc.pilot_duration / dt;
  } else {
    if (!g.tau1) return std::nullopt;
    const json& t = *g.tau1;
    // A D_c/F sensitivity run: τ_1 ∝ D_c (docs/model.md §5.4), so its times in τ_1 are converted with F τ_1.
    const double tau1 = t["tau1"].get<double>() * r.dc_factor;
    const RunTimes rt = run_times(gc, tau1, r.duration_tau1);
    c.argv.insert(c.argv.end(), {"--duration", core::format_shortest(rt.duration), "--D-c",
                                 core::format_shortest(t["D_c"].get<double>() * r.dc_factor), "--frames-log-from",
                                 core::format_shortest(rt.frames_from), "--frames-per-decade", std::to_string(gc.frames_per_decade),
                                 "--frames-every", core::format_shortest(rt.uniform_every)});
    if (!rt.frames_at.empty()) c.argv.insert(c.argv.end(), {"--frames-at", join_numbers(rt.frames_at)});
    if (rt.uniform_until > 0.0)
      c.argv.insert(c.argv.end(), {"--frames-every-until", core::format_shortest(rt.uniform_until)});
    if (rt.observables_every > 0.0) c.argv.insert(c.argv.end(), {"--observables-every", core::format_shortest(rt.observables_every)});
    if (r.mode == gc.mode) {  // Mode A sensitivity runs take creepkit-creep's Mode A default Δt
      dt = t["dt"].get<double>() * r.dt_factor;
      if (gc.dt > 0.0 || r.dt_factor != 1.0) c.argv.insert(c.argv.end(), {"--dt", core::format_shortest(dt)});
      c.estimated_steps = rt.duration / dt;
    }
  }
  if (!gc.integrator.empty()) c.argv.insert(c.argv.end(), {"--integrator", gc.integrator});
  if (gc.backend != "builtin") c.argv.insert(c.argv.end(), {"--backend", gc.backend, "--ranks", std::to_string(gc.ranks)});
  c.argv.insert(c.argv.end(), {"--threads", std::to_string(opt_.threads)});
  c.argv.insert(c.argv.end(), gc.creep_args.begin(), gc.creep_args.end());
  const std::string id = gc.name + "." + r.name + ".creep";
  c.files.inputs = {g.packings[r.packing]};
  if (r.kind != RunKind::kPilot) c.files.inputs.push_back(g.tau1_file);
  c.files.outputs = {r.traj};
  c.files.trajectories = {r.traj};
  c.files.checkpoint = fs::path(r.traj.string() + ".ckpt");
  c.files.stamp = opt_.outdir / "state" / (id + ".json");
  c.files.command = stamp_line(c.argv);
  c.log = opt_.outdir / "logs" / (id + ".log");
  c.traj = r.traj;
  return c;
}

std::optional<Command> Study::analyze_command(const GroupPlan& g, const RunPlan& r, AnalysisKind kind) const {
  const GroupConfig& gc = g.cfg;
  const std::string what = to_string(kind);
  std::optional<RunTimes> intervals;
  if (kind == AnalysisKind::kIntervals) {
    if (!g.tau1) return std::nullopt;
    intervals = run_times(gc, (*g.tau1)["tau1"].get<double>() * r.dc_factor, r.duration_tau1);
    if (intervals->t_b.empty()) return Command{};  // nothing to analyse: an empty command is skipped
  }
  Command c;
  const fs::path out = kind == AnalysisKind::kLog       ? r.log_analysis
                       : kind == AnalysisKind::kUniform ? r.uniform_analysis
                                                        : r.intervals_analysis;
  const fs::path csv = r.dir / (what + "_csv");
  c.argv = {bin("creepkit-analyze"), r.traj.string(), "-o", out.string(), "--csv", csv.string()};
  const std::vector<std::string>* extra = &gc.analyze_uniform_args;
  if (kind == AnalysisKind::kLog) {
    c.argv.insert(c.argv.end(), {"--frames", "log", "--pairs", "consecutive"});
    extra = &gc.analyze_log_args;
  } else if (kind == AnalysisKind::kUniform) {
    c.argv.insert(c.argv.end(), {"--frames", "uniform", "--pairs", "consecutive"});
  } else {
    c.argv.insert(c.argv.end(), {"--t-a", core::format_shortest(intervals->t_a), "--t-b", join_numbers(intervals->t_b)});
    extra = &gc.analyze_intervals_args;
  }
  c.argv.insert(c.argv.end(), {"--threads", std::to_string(opt_.threads)});
  c.argv.insert(c.argv.end(), extra->begin(), extra->end());
  const std::string id = gc.name + "." + r.name + ".analyze-" + what;
  c.files.inputs = {r.traj};
  c.files.outputs = {out, csv / "pairs.csv", csv / "macro.csv"};
  c.files.stamp = opt_.outdir / "state" / (id + ".json");
  c.files.command = stamp_line(c.argv);
  c.log = opt_.outdir / "logs" / (id + ".log");
  return c;
}

bool Study::decide_tau1_step(GroupPlan& g) {
  const GroupConfig& gc = g.cfg;
  json rec = {{"group", gc.name}, {"pressure", gc.pressure}, {"max_steps_per_tau1", gc.max_steps_per_tau1}};
  double tau1_fit = 0.0, dt = 0.0;
  if (gc.tau1) {
    tau1_fit = *gc.tau1;
    dt = gc.dt > 0.0 ? gc.dt : kModeBDefaultDt;
    if (gc.dt <= 0.0 && gc.mode != "B")
      throw std::invalid_argument(cfg_.file.string() + ": [" + gc.name + "] tau1 given with mode = A: also give dt [t_0]");
    rec["source"] = "config";
  } else {
    if (!fs::exists(g.pilot_fit)) return false;  // dry run before the pilot
    const json fit = read_json_file(g.pilot_fit);
    try {
      const json& law = fit.at("runs").at(0).at("creep_law");
      if (!law.at("converged").get<bool>())
        throw std::runtime_error(g.pilot_fit.string() + ": the creep-law fit of the pilot did not converge; lengthen "
                                 "pilot_duration or give tau1 [t_0] in [" + gc.name + "]");
      tau1_fit = law.at("tau_1").get<double>();
      rec["tau1_fit_stderr"] = law.at("stderr").at("tau_1");
    } catch (const json::exception& e) {
      throw std::runtime_error(g.pilot_fit.string() + ": runs[0].creep_law: " + e.what());
    }
    const auto traj = io::open_trajectory(g.pilot.traj, io::TrajectoryFormat::kH5md);
    const std::optional<json> p = traj->parameters();
    if (!p) throw std::runtime_error(g.pilot.traj.string() + ": /parameters missing");
    try {
      dt = io::creep_parameters_from_json(*p).protocol.dt;
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(g.pilot.traj.string() + ": " + e.what());
    }
    rec["source"] = "pilot";
    rec["pilot"] = {{"sigma_ext", gc.pilot_sigma_ext},
                    {"duration", gc.pilot_duration},
                    {"packing", g.packings[0].string()},
                    {"trajectory", g.pilot.traj.string()},
                    {"fit", g.pilot_fit.string()}};
  }
  const Tau1Decision d = decide_tau1(tau1_fit, gc.D_c, dt, gc.max_steps_per_tau1);
  rec["tau1_fit"] = d.tau1_fit;
  rec["D_c_pilot"] = d.D_c_pilot;
  rec["dt"] = d.dt;
  rec["D_c_lowered"] = d.lowered;
  rec["D_c"] = d.D_c;
  rec["tau1"] = d.tau1;
  rec["steps_per_tau1"] = d.tau1 / d.dt;
  rec["note"] = d.lowered ? "tau1_fit > max_steps_per_tau1 * dt: D_c lowered in proportion, tau1 = tau1_fit * D_c / "
                            "D_c_pilot (docs/model.md §5.4)"
                          : "tau1 = tau1_fit rounded to 3 significant digits";
  if (!opt_.dry_run && !opt_.summary_only) write_if_changed(g.tau1_file, rec.dump(2) + "\n");
  g.tau1 = rec;
  return true;
}

}  // namespace creepkit::study
