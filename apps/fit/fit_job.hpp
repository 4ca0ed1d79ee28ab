#pragma once
// The creepkit-fit job: creepkit-analyze result files → the creep law (the paper's Eq. 3, docs/model.md §7.8) on the
// log-spaced frames of /macro/gamma and S = a γ + b (§7.9) on the uniform pairs of /stats/S over
// t ≥ s_from_tau1 · τ_1, per run and per group of runs with the same (P, σ_ext) (seed-mean curves, with the
// seed-to-seed spread). τ_1 of that window is the given time unit (FitOptions::tau1, a study's τ_1) or, without
// one, the fitted τ_1 of the same run or group. Layout of the output: docs/fit-and-export.md.
//
// Units: times [t_0] (the analysis file's /macro/time), τ_1 and τ_2 in t_0; γ dimensionless; S [d_p²];
// a [d_p²] (S per unit γ), b [d_p²]; P and σ_ext [Y], compressive-positive.
#include "creepkit/analysis/creep_fit.hpp"
#include "creepkit/analysis/linear_fit.hpp"
#include "creepkit/analysis/seed_mean.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace creepkit::app::fit {

/// What one analysis file provides.
struct RunData {
  std::filesystem::path input;
  double pressure = 0.0;   ///< P [Y] (trajectory /parameters creep.pressure, else pressure)
  double sigma_ext = 0.0;  ///< σ_ext [Y] (trajectory /parameters creep.sigma_ext)
  std::vector<double> t_log, gamma_log;        ///< log-spaced frames with t > 0 (kind bit 2) [t_0], γ
  bool has_s = false;                          ///< /stats/S present (uniform consecutive pairs)
  std::vector<double> t_s, s, gamma_s;         ///< t_b [t_0], S(t_b) [d_p²], γ(t_b) of the cell
};

/// Reads one creepkit-analyze output. Throws std::runtime_error "<file>: <dataset>: problem" for a
/// missing file or dataset, inconsistent sizes, no (P, σ_ext) in the provenance, fewer than 6 log frames.
RunData read_run(const std::filesystem::path& file);

using analysis::CreepLawResult;
using analysis::SvsGammaResult;

struct RunResult {
  RunData data;
  CreepLawResult creep;
  std::optional<SvsGammaResult> s_vs_gamma;  ///< absent without /stats/S
};

struct GroupResult {
  double pressure = 0.0, sigma_ext = 0.0;
  std::vector<std::size_t> runs;             ///< indices into the run list
  CreepLawResult creep;                      ///< fit of the seed-mean γ(t)
  std::optional<SvsGammaResult> s_vs_gamma;  ///< fit of the seed-mean S(γ), if every run has S
  /// Sample standard deviation (n − 1) over the runs of each per-run parameter; NaN for one run.
  double spread_gamma0 = 0.0, spread_tau1 = 0.0, spread_gamma1 = 0.0, spread_tau2 = 0.0;
  double spread_a = 0.0, spread_b = 0.0;
};

struct FitOptions {
  std::vector<std::filesystem::path> inputs;
  double s_from_tau1 = 2.0;  ///< S fit over t ≥ this × τ_1
  /// τ_1 [t_0] of the S window for every run and group (a study's time unit); absent: each run's and group's
  /// own fitted τ_1. Where the creep-law fit degenerates (τ_1 → 0 or τ_1 far from the study's unit), the
  /// fitted τ_1 moves the window, so a study passes its own.
  std::optional<double> tau1;
  std::string label;
};

struct FitOutput {
  std::vector<RunResult> runs;
  std::vector<GroupResult> groups;
  std::vector<std::string> warnings;
  bool all_converged = true;
};

/// Reads every input, fits every run and group. Throws with a one-line message naming the file.
FitOutput run_fit(const FitOptions& options);

/// The JSON document (keys: docs/fit-and-export.md).
nlohmann::json to_json(const FitOutput& out, const FitOptions& options, const std::string& command_line);

/// Writes the CSV table (one row per run, then one per group) atomically.
void write_csv(const std::filesystem::path& path, const FitOutput& out);

}  // namespace creepkit::app::fit
