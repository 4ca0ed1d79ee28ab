#pragma once
// The result file of a trajectory analysis (analysis::TrajectoryAnalysis): its HDF5 layout, format
// version 1, and the CSV tables beside it (docs/analysis-output.md gives every dataset, shape and unit).
//   /grains/*      [P][N] per-grain results, appended pair by pair (ascending-id order, /grains/id)
//   /pairs/*       [P] frame indices, steps, times, neighbour pairs
//   /stats/*       [P] statistics, PDFs [P][bins], S(t) on uniformly spaced consecutive pairs only
//   /correlation/* C_γ and its pair counts on the common bins [P][B], ξ [P] and its flag (absent without an
//                  estimator)
//   /macro/*       [F] macroscopic strain of every frame against frame 0, frame kinds
//   /parameters/analysis, /parameters/trajectory  JSON provenance and the input's own /parameters
// Units as the analysis gives them: lengths d_p, times t_0 (or the input's units), D² and S d_p².
// The file appears only when complete (ResultFile: temporary name, renamed by finish()); each CSV table
// likewise (CsvWriter).
#include "creepkit/analysis/affine_fit.hpp"
#include "creepkit/analysis/trajectory_analysis.hpp"
#include "creepkit/io/result_file.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

namespace creepkit::io {

/// Why a result has no S(t), in the analysis's own terms: the default /stats attribute S_note. A program
/// passes this with how its users ask for such pairs appended (creepkit-analyze names its options).
inline constexpr const char* kSNotComputedNote =
    "S(t) not computed: it is only meaningful on uniformly spaced consecutive pairs";

class AnalysisResultWriter {
 public:
  /// Creates the temporary file and the per-grain row datasets for n_grains grains (/grains/F and
  /// /grains/strain too when `tensors`). `s_note` is the /stats attribute S_note of a result without
  /// S(t). Throws std::runtime_error naming the path on failure.
  AnalysisResultWriter(const std::filesystem::path& target, std::int64_t n_grains, bool tensors,
                       std::string s_note = kSNotComputedNote);

  /// Appends one pair's per-grain results (a TrajectoryAnalysis::GrainSink). Throws std::invalid_argument
  /// if the fit has another number of grains, or lacks the tensors the file was created with.
  void append_grains(const analysis::AffineFitResult& fit);

  /// Writes the per-pair, correlation and macroscopic datasets of `result`, the frame kinds [F] of the
  /// input, the provenance JSON and the input's /parameters (if any), then renames the file onto the target.
  void finish(const analysis::TrajectoryAnalysisResult& result, std::span<const std::uint8_t> kinds,
              const nlohmann::json& analysis_parameters, const std::optional<nlohmann::json>& trajectory_parameters);

 private:
  void write_pairs(const analysis::TrajectoryAnalysisResult& result);
  void write_pdfs(const analysis::TrajectoryAnalysisResult& result);
  void write_s(const analysis::TrajectoryAnalysisResult& result);
  void write_correlation(const analysis::TrajectoryAnalysisResult& result);
  void write_macro(const analysis::TrajectoryAnalysisResult& result, std::span<const std::uint8_t> kinds);

  ResultFile out_;
  std::int64_t n_ = 0;
  bool tensors_ = false;
  std::string s_note_;
  std::size_t D2_ = 0, D_ = 0, n_nb_ = 0, gamma_ = 0, eps_xx_ = 0, valid_ = 0, F_ = 0, strain_ = 0;
};

/// The CSV tables of `result` in `dir` (created if missing): pairs.csv (one row per pair), macro.csv (one
/// per frame), correlation.csv (r, then C of each pair, then the pair count of each bin and pair; not
/// without an estimator) and pdf.csv (one row per pair and bin, with the Gaussian fit's density at the bin
/// centre). Each appears only when complete.
void write_analysis_csv(const std::filesystem::path& dir, const analysis::TrajectoryAnalysisResult& result);

}  // namespace creepkit::io
