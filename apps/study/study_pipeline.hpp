#pragma once
// creepkit-study: the steps of a study (jam → pilot creep → analyze → fit → τ_1 → creep runs → analyses →
// fits), their dependencies, the scheduler that runs independent steps in parallel, and the summary table.
// Layout of OUTDIR and the summary columns: docs/study.md.
#include "process_pool.hpp"
#include "skip_rule.hpp"
#include "study_config.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace creepkit::study {

struct StudyOptions {
  std::filesystem::path outdir;
  std::filesystem::path bin_dir;
  int jobs = 1;
  int threads = 1;
  bool dry_run = false;
  bool summary_only = false;  ///< start nothing: write the summary of the outputs that exist
  bool quiet = false;
  std::vector<std::string> only;  ///< group names; empty = all
  /// --only GROUP/RUN: the groups run in part, with their selected runs (a group in `only` but not here runs
  /// whole). Such a group runs the selected runs, the jams of their packings and its τ_1 step, not its fits.
  std::map<std::string, std::set<std::string>> only_runs;
};

/// What a creep run is for.
enum class RunKind {
  kPilot,        ///< the short run whose fit gives τ_1
  kMain,         ///< one σ_ext on one packing
  kControl,      ///< σ_ext = 0
  kDtCheck,      ///< a main run's σ_ext at half the time step
  kSensitivity,  ///< a main run's σ_ext at another D_c or the other dissipation mode
};
/// "pilot", "main", "control", "dt-check", "sensitivity" (the summary's kind column).
const char* to_string(RunKind kind);

/// Which frame pairs an analysis of a run takes.
enum class AnalysisKind {
  kUniform,    ///< consecutive uniform frames (S(t), the fits)
  kLog,        ///< consecutive log-spaced frames
  kIntervals,  ///< from t_a to the times t_b in τ_1 (known once τ_1 is)
};
/// "uniform", "log", "intervals" (file and step names).
const char* to_string(AnalysisKind kind);

/// One creep run of a group and the files it makes.
struct RunPlan {
  std::string name;  ///< "sigma1e-07_seed1", "control_seed1", "pilot", …
  RunKind kind = RunKind::kMain;
  double sigma_ext = 0.0;     ///< [Y]
  std::size_t packing = 0;    ///< index into GroupPlan::packings
  double duration_tau1 = 0.0; ///< [τ_1] (pilot: unused, its duration is pilot_duration [t_0])
  double dt_factor = 1.0;     ///< × the group's Δt (dt-check: 0.5)
  double dc_factor = 1.0;     ///< × the group's D_c (sensitivity dc:F)
  std::string mode;           ///< creepkit-creep --mode
  std::filesystem::path dir, traj, log_analysis, uniform_analysis, intervals_analysis;
  bool analyze_log = true, analyze_intervals = true;
  bool selected = true;            ///< false: left out by --only GROUP/RUN (no steps, no summary row)
  std::vector<std::size_t> steps;  ///< the scheduler's steps of this run
};

struct GroupPlan {
  GroupConfig cfg;
  std::filesystem::path dir;
  std::vector<std::filesystem::path> packings;
  std::vector<std::string> packing_labels;   ///< "seed1" or the file's stem
  std::vector<std::optional<std::uint64_t>> packing_seeds;
  RunPlan pilot;
  std::vector<RunPlan> runs;
  std::filesystem::path tau1_file, pilot_fit, fit, fit_sensitivity;
  std::optional<nlohmann::json> tau1;  ///< the tau1.json record once known
  std::vector<std::size_t> jam_steps;
};

struct Command {
  std::vector<std::string> argv;
  StepFiles files;
  std::filesystem::path log;
  std::filesystem::path traj;        ///< creep steps: the trajectory (removed before a fresh run)
  double estimated_steps = 0.0;      ///< creep steps: duration / Δt (0 = unknown)
};

struct Step {
  std::string id;     ///< file-name safe: GROUP.RUN.WHAT
  std::string label;  ///< GROUP/RUN WHAT
  std::vector<std::size_t> deps;
  /// Builds the command once the dependencies are done; nullopt = not known yet (τ_1 missing, dry run).
  std::function<std::optional<Command>()> prepare;
  /// In-process steps (the τ_1 decision): returns false if the result is not known yet (dry run).
  std::function<bool()> internal;
  enum class State { kPending, kRunning, kDone, kSkipped, kFailed } state = State::kPending;
  double wall = 0.0;
};

class Study {
 public:
  Study(StudyConfig cfg, StudyOptions opt);
  // The steps' commands refer to this object's plan: it stays where it was made.
  Study(const Study&) = delete;
  Study& operator=(const Study&) = delete;
  /// Runs (or, with dry_run, prints) every step; then writes OUTDIR/summary.csv and summary.json.
  /// Throws std::runtime_error naming the failed step and its log if a child failed.
  void run(std::ostream& progress);
  const std::vector<Step>& steps() const { return steps_; }

 private:
  /// The pilot's index in place of a run index.
  static constexpr std::size_t kPilot = static_cast<std::size_t>(-1);
  void plan();
  GroupPlan plan_group(const GroupConfig& gc) const;
  void select_runs(GroupPlan& g) const;
  bool partial(const GroupPlan& g) const;
  void plan_runs(GroupPlan& g) const;
  void add_group_steps(std::size_t group);
  void add_jam_steps(std::size_t group);
  /// The pilot's steps (or none with a given τ_1) and the τ_1 decision; returns the decision's step.
  std::size_t add_tau1_steps(std::size_t group);
  /// The creep and analysis steps of one run; returns the uniform analysis step.
  std::size_t add_run_steps(std::size_t group, std::size_t run, std::vector<std::size_t> deps);
  void add_fit_step(std::size_t group, RunKind kind, std::vector<std::size_t> deps);
  std::vector<std::size_t> packing_deps(const GroupPlan& g, std::size_t packing) const;
  RunPlan& run_plan(std::size_t group, std::size_t run);
  std::size_t add(Step s);
  std::string bin(const std::string& app) const;
  Command jam_command(const GroupPlan& g, std::size_t packing) const;
  std::optional<Command> creep_command(const GroupPlan& g, const RunPlan& r) const;
  std::optional<Command> analyze_command(const GroupPlan& g, const RunPlan& r, AnalysisKind what) const;
  Command pilot_fit_command(const GroupPlan& g) const;
  std::optional<Command> fit_command(const GroupPlan& g, RunKind kind) const;
  bool decide_tau1_step(GroupPlan& g);
  void execute(std::ostream& progress);
  void dry_run(std::ostream& progress);
  void summary_only(std::ostream& progress);
  bool deps_finished(const Step& s) const;  ///< every dependency done or skipped
  void write_summary(std::ostream& progress) const;
  void write_stamp(const Step& s, const Command& c, const ChildExit& e) const;

  StudyConfig cfg_;
  StudyOptions opt_;
  std::vector<GroupPlan> groups_;
  std::vector<Step> steps_;
  std::vector<std::optional<Command>> commands_;
};

}  // namespace creepkit::study
