#pragma once
// The creepkit-analyze job: stored trajectory → every per-interval quantity of docs/model.md §6–§7,
// written to one HDF5 result file (layout: docs/file-format.md, "Analysis output") and optional CSV
// tables. The command-line request is checked and turned into frame pairs (analysis/pair_plan.hpp); the reader
// streams the frames into analysis::TrajectoryAnalysis, whose rows io::AnalysisResultWriter stores.
#include "creepkit/analysis/pair_plan.hpp"
#include "creepkit/io/trajectory_reader.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace creepkit::app {

struct AnalyzeOptions {
  std::filesystem::path input;
  std::filesystem::path output;
  std::optional<std::filesystem::path> csv_dir;
  io::TrajectoryFormat format = io::TrajectoryFormat::kAuto;
  io::ReaderOptions reader;
  std::string neighbors = "contacts";  ///< contacts | cutoff
  double cutoff = 0.0;                 ///< [d_p], for neighbors = cutoff
  analysis::PairPlanRequest plan;
  std::string correlation = "fft";     ///< fft | direct | none
  double grid_spacing = 0.125;         ///< FFT grid spacing bound [d_p]
  double bin_width = 0.25;             ///< C(r) bin width [d_p]
  double r_direct = 3.0;               ///< near field by direct pair sum below this [d_p]
  double r_max = 0.0;                  ///< C(r) range [d_p]; 0 = smallest w_min/2 over the analysed pairs
  int pdf_bins = 60;                   ///< histogram bins over [m − 5s, m + 5s]
  bool tensors = true;                 ///< write /grains/F and /grains/strain
  bool quiet = false;
  std::string command_line;
};

struct AnalyzeSummary {
  std::int64_t n_pairs = 0;
  std::int64_t n_grains = 0;
  std::int64_t n_frames = 0;
  double mean_invalid = 0.0;           ///< mean invalid grains per pair
  std::vector<std::string> warnings;   ///< reader caveats and per-pair notes
};

/// Runs the job. Throws std::runtime_error / std::invalid_argument with a one-line message naming the
/// file, frame or option at fault. The output (and every CSV) appears only when complete.
AnalyzeSummary run_analyze(const AnalyzeOptions& options);

}  // namespace creepkit::app
