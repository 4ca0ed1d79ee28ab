#pragma once
// The analysis of one trajectory (docs/model.md §6–§7): a list of frame pairs [t_a, t_b] in, one result row
// per pair and the trajectory-wide series out. The unit every front end calls (creepkit-analyze, a
// binding, another engine's driver); it reads no file and writes none: frames are handed in, the
// per-grain results of each pair are handed to a sink as they are made, and the rows are returned at
// the end (io::AnalysisResultWriter stores them; docs/analysis-output.md).
//
// Per pair (IntervalAnalyzer, interval_analysis.hpp): grains matched by id, neighbours fixed at t_a
// (stored contacts, or all grains within a cutoff), per-grain affine maps F_i, D²_i, ε_i, γ_i, the
// statistics ⟨D²⟩, ⟨γ⟩, ⟨ε_xx⟩, s(ε_xx), α, the PDF of ε_xx with its Gaussian fit, the mean rates; and
// the spatial autocorrelation C_γ(r) of γ_i at r_i(t_a) in h(t_a) by the chosen estimator (FFT grid with a
// direct near field, correlation_fft.hpp; or the exact pair sum, correlation_direct.hpp). C_γ is NaN, with
// a warning, where γ_i has no variance above round-off (correlation_field.hpp), and the statistics are NaN,
// with a warning, where fewer than 2 grains have a valid fit.
// Over the pairs: C_γ on common bins r_k = w (k + ½), k < B, B the smallest bin count over the pairs
// (bins up to r_max, or up to each pair's w_min(t_a)/2 when r_max = 0); ξ per pair, the first zero
// crossing of C_γ below B·w (correlation_length.hpp; flagged where there is none); and, on uniformly
// spaced consecutive pairs only, S(t_b) = Σ ⟨D²⟩ over the pairs up to t_b (cumulative_nonaffine.hpp).
// Over every frame handed in: the macroscopic strain series against frame 0 (macro_strain.hpp).
//
// Units: lengths [d_p], times in the frames' unit (t_0 for creepkit files), strains dimensionless, rates
// per time unit, D² and S [d_p²].
// Validity: frames are handed in file order (index 0, 1, …); pairs are sorted by b and have a < b (any a
// may start several pairs). At most the current frame and the interval starts still needed are held.
// Determinism: every per-pair quantity is bitwise independent of the OpenMP thread count (the steps are),
// and rows come in the order of the pairs.
#include "creepkit/analysis/affine_fit.hpp"
#include "creepkit/analysis/correlation_fft.hpp"
#include "creepkit/analysis/frame_pair.hpp"
#include "creepkit/analysis/interval_analysis.hpp"
#include "creepkit/analysis/macro_strain.hpp"
#include "creepkit/core/frame.hpp"

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace creepkit::analysis {

enum class CorrelationEstimator {
  kFft,     ///< FFT grid plus a direct near field below r_direct (correlation_fft.hpp)
  kDirect,  ///< exact pair sum, O(N²) (correlation_direct.hpp)
  kNone,    ///< no C_γ(r), no ξ
};

struct TrajectoryAnalysisOptions {
  NeighborSource neighbors = NeighborSource::kContacts;
  double cutoff = 0.0;         ///< [d_p], with NeighborSource::kCutoff; > 0
  CorrelationEstimator correlation = CorrelationEstimator::kFft;
  double grid_spacing = 0.125; ///< FFT grid spacing bound [d_p], > 0
  double bin_width = 0.25;     ///< C(r) bin width [d_p], > 0
  double r_direct = 3.0;       ///< FFT estimator: near field by the direct pair sum below this [d_p], ≥ 0
  double r_max = 0.0;          ///< C(r) range [d_p]; 0 = each pair's w_min(t_a)/2 (the common bins: the smallest)
  int pdf_bins = 60;           ///< histogram bins of ε_xx over [m − 5s, m + 5s], ≥ 3
  bool tensors = true;         ///< keep F_i and ε_i (3×3 per grain) in the per-grain results
  /// The pairs are consecutive over equally spaced frames: S(t) is computed (and only then).
  bool uniform_consecutive = false;
};

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

/// The per-pair scalars of one frame pair (NaN where undefined, see the warnings).
struct PairRow {
  std::int64_t frame_a = 0, frame_b = 0, step_a = 0, step_b = 0;
  double t_a = 0.0, t_b = 0.0, t_mid = kNoValue;  ///< [time unit]
  std::int64_t n_invalid = 0;                     ///< grains without a valid affine fit
  std::int64_t n_neighbor_pairs = 0;              ///< unordered neighbour pairs at t_a
  double alpha = kNoValue;                        ///< non-Gaussian parameter of ε_xx,i
  double mean_D2 = kNoValue;                      ///< ⟨D²_i⟩ [d_p²]
  double mean_eps_xx = kNoValue, std_eps_xx = kNoValue, mean_gamma = kNoValue;
  double gauss_mu = kNoValue, gauss_w = kNoValue; ///< Gaussian fit to the PDF of ε_xx
  double rate_gamma = kNoValue;                   ///< ⟨γ̇⟩ [1/time]
  double rate_D = kNoValue;                       ///< ⟨Ḋ⟩ [d_p/time]
  double rate_R = kNoValue, rate_misorientation = kNoValue;  ///< [rad/time], NaN without orientations
  std::vector<double> pdf_edges, pdf;             ///< density of ε_xx: bins+1 edges, bins values; empty if none
  std::vector<double> C;                          ///< C_γ on this pair's bins (≥ the common bins); empty if none
  std::vector<double> C_pair_count;               ///< ordered pairs behind each bin of C (correlation_result.hpp)
  double r_limit = 0.0;                           ///< w_min(t_a)/2 of this pair's cell [d_p]
};

/// What the whole analysis gives (rows in the order of the pairs).
struct TrajectoryAnalysisResult {
  std::vector<std::int64_t> ids;           ///< grain ids in ascending order (the per-grain column order)
  std::vector<PairRow> rows;
  double mean_invalid = 0.0;               ///< mean of n_invalid over the pairs
  int pdf_bins = 0;                        ///< histogram bins of every row that has a PDF
  bool uniform_consecutive = false;        ///< the option: S(t) was asked for
  std::vector<double> S;                   ///< S(t_b) per pair [d_p²]; empty if not computed or undefined
  // C_γ on the common bins (empty when the estimator is kNone).
  CorrelationEstimator correlation = CorrelationEstimator::kFft;
  int common_bins = 0;                     ///< B
  double bin_width = 0.0;                  ///< [d_p]
  double r_limit = 0.0;                    ///< B · bin width [d_p]
  double r_direct = 0.0;                   ///< the near-field radius used [d_p] (= r_limit for kDirect)
  double w_min_half = 0.0;                 ///< smallest w_min(t_a)/2 over the pairs [d_p]
  std::vector<double> r;                   ///< bin centres [d_p], size B
  std::vector<double> C;                   ///< [P][B], NaN rows where undefined
  std::vector<double> C_pair_count;        ///< [P][B] ordered pairs (i,j), i ≠ j, in each bin (FFT bins: Σ A_n,
                                           ///< not an integer); NaN rows where C is undefined. The statistical
                                           ///< weight of a bin: C of a bin with few pairs is noise.
  std::vector<double> xi;                  ///< [P] [d_p], NaN where C is undefined
  std::vector<std::uint8_t> xi_flag;       ///< [P] 1 = no zero crossing below r_limit (ξ = r_limit)
  // Every frame handed in.
  std::optional<MacroStrainSeries> macro;  ///< against frame 0
  std::vector<std::int64_t> macro_step;    ///< step of each frame
  std::vector<std::string> warnings;       ///< one line per pair note ("frames a -> b: …") and S(t) note
};

class TrajectoryAnalysis {
 public:
  /// Called once per pair, in order, with the row so far and the per-grain fit (ascending-id order;
  /// valid during the call only).
  using GrainSink = std::function<void(const PairRow& row, const AffineFitResult& fit)>;

  /// Throws std::invalid_argument for an empty pair list, a pair with a ≥ b or a < 0, pairs not sorted by
  /// b, or an option outside its range (the message names the option field).
  TrajectoryAnalysis(std::vector<FramePair> pairs, const TrajectoryAnalysisOptions& options);

  /// The last frame index any pair needs; later frames only extend the macroscopic series.
  std::int64_t last_frame_needed() const { return pairs_.back().b; }

  /// Hands in the next frame of the file (index = the number of frames handed in before). Every pair
  /// ending at this frame is analysed and its row stored; the per-grain results go to `sink`. Throws
  /// std::runtime_error "frames a -> b: <problem>" for a pair that cannot be analysed (mismatched ids,
  /// non-finite data, r_max beyond w_min/2, …).
  void add_frame(core::Frame frame, const GrainSink& sink = {});

  /// Pairs analysed so far.
  std::int64_t pairs_done() const { return next_pair_; }

  /// The rows and series. Throws std::logic_error unless every pair has been analysed.
  TrajectoryAnalysisResult finish();

 private:
  void analyze_pair(const FramePair& fp, const core::Frame& a, const core::Frame& b, const GrainSink& sink);
  void correlate(const FramePair& fp, const IntervalAnalyzer::Result& step, PairRow& row);
  void cumulative_nonaffine_series();
  void correlation_on_common_bins();

  std::vector<FramePair> pairs_;
  TrajectoryAnalysisOptions options_;
  IntervalAnalyzer interval_;
  std::map<std::int64_t, std::int64_t> last_use_as_a_;  // frame → last pair starting there
  std::map<std::int64_t, core::Frame> held_;            // interval starts still needed
  std::unique_ptr<CorrelationFft> fft_;                 // FFT plans, reused while grid and bins stay
  RadialBins bins_;
  int common_bins_ = std::numeric_limits<int>::max();
  std::int64_t next_frame_ = 0, next_pair_ = 0;
  TrajectoryAnalysisResult result_;
};

/// "fft", "direct" or "none".
const char* to_string(CorrelationEstimator estimator);

/// The inverse of to_string(CorrelationEstimator); std::nullopt for any other text (case-sensitive).
std::optional<CorrelationEstimator> correlation_estimator_from(std::string_view name);

/// "frames a -> b", the name of a pair in warnings and errors.
std::string pair_name(const FramePair& pair);

}  // namespace creepkit::analysis
