#pragma once
// One frame pair [t_a, t_b] from frames to every per-grain and per-pair quantity of docs/model.md §7.1–§7.7
// in one call (the creepkit-analyze workflow). Equivalent to calling, in order: pair_frames,
// neighbors_from_contacts / neighbors_within, AffineFitter::fit, and interval_statistics below. The
// spatial autocorrelation is separate (CorrelationFft::compute(frames.cell_a, frames.su_a, fit.gamma,
// fit.valid)), because its FFT plans are reused across pairs. S(t) is built from the mean_D2 of uniformly
// spaced consecutive pairs (cumulative_nonaffine.hpp).
//
// Units: lengths [d_p], times in the frames' unit, strains dimensionless, rates per time unit.
#include "creepkit/analysis/affine_fit.hpp"
#include "creepkit/analysis/density_histogram.hpp"
#include "creepkit/analysis/gaussian_fit.hpp"
#include "creepkit/analysis/local_rates.hpp"
#include "creepkit/analysis/neighborhoods.hpp"
#include "creepkit/analysis/paired_frames.hpp"
#include "creepkit/core/frame.hpp"

#include <cstdint>
#include <optional>
#include <string_view>

namespace creepkit::analysis {

enum class NeighborSource {
  kContacts,  ///< contacts stored in frame a (the paper's definition)
  kCutoff,    ///< all grains within `cutoff` of each other at t_a
};

/// "contacts" or "cutoff": the names the apps' --neighbors and the Python module's neighbors= take.
const char* to_string(NeighborSource source);

/// The inverse of to_string(NeighborSource); std::nullopt for any other text (case-sensitive).
std::optional<NeighborSource> neighbor_source_from(std::string_view name);

struct IntervalOptions {
  NeighborSource neighbors = NeighborSource::kContacts;
  double cutoff = 0.0;          ///< [d_p], used with kCutoff; must be in (0, w_min(t_a)/2)
  AffineFitOptions fit;         ///< store_tensors = false for scalar-only output
  int pdf_bins = 60;            ///< histogram of ε_xx,i (docs/model.md §7.4)
  double pdf_half_width = 5.0;  ///< in standard deviations
};

/// Scalar summary of one frame pair, over the valid grains.
struct IntervalStatistics {
  std::int64_t n_grains = 0;
  std::int64_t n_invalid = 0;
  double mean_D2 = 0.0;        ///< ⟨D²_i⟩ [d_p²] (the S(t) increment on consecutive uniform pairs)
  double mean_gamma = 0.0;     ///< ⟨γ_i⟩
  double mean_eps_xx = 0.0;    ///< m = ⟨ε_xx,i⟩
  double std_eps_xx = 0.0;     ///< s, sample standard deviation (n − 1)
  double alpha_eps_xx = 0.0;   ///< non-Gaussian parameter of ε_xx,i (NaN if s = 0)
  bool pdf_ok = false;         ///< false if s = 0 (no histogram, NaN Gaussian fit)
  DensityHistogram pdf;        ///< density of ε_xx,i, bins over [m − 5s, m + 5s]
  GaussianFit gauss;           ///< Gaussian fit to pdf (μ, w)
  MeanRates rates;             ///< ⟨γ̇⟩, ⟨Ḋ⟩, ⟨Ṙ⟩ (rotation NaN without orientations)
};

/// Statistics of a fit. Throws std::invalid_argument if fewer than 2 grains are valid (the message gives
/// the steps of the pair and the invalid count; with cutoff neighbours, a larger cutoff gives more
/// neighbours) or t_b ≤ t_a.
IntervalStatistics interval_statistics(const PairedFrames& frames, const AffineFitResult& fit,
                                       const IntervalOptions& options = {});

struct IntervalAnalysis {
  PairedFrames frames;      ///< grains in ascending-id order
  Neighborhoods neighbors;   ///< fixed at t_a
  AffineFitResult fit;      ///< per grain
  IntervalStatistics stats; ///< per pair
};

/// The whole chain for frames a (t_a) and b (t_b). Throws std::invalid_argument as the steps do.
IntervalAnalysis analyze_interval(const core::Frame& a, const core::Frame& b, const IntervalOptions& options = {});

/// The same chain for the many frame pairs of one trajectory, with the affine-fit buffers kept between
/// calls (AffineFitter): analyze_interval() is this object used once. Unlike analyze_interval(), a pair
/// with fewer than 2 valid grains is not an error here: its statistics are absent (a trajectory analysis
/// reports such a pair and goes on). Results are identical to analyze_interval(). Not thread-safe per
/// object (the fit itself is OpenMP-parallel inside).
class IntervalAnalyzer {
 public:
  explicit IntervalAnalyzer(const IntervalOptions& options = {}) : options_(options), fitter_(options.fit) {}

  struct Result {
    PairedFrames frames;                     ///< grains in ascending-id order
    Neighborhoods neighbors;                  ///< fixed at t_a
    const AffineFitResult* fit = nullptr;    ///< per grain, held by the analyzer (valid until the next call)
    std::optional<IntervalStatistics> stats; ///< absent if fewer than 2 grains are valid
  };

  /// Analyses frames a (t_a) and b (t_b). Throws std::invalid_argument as the steps do.
  const Result& analyze(const core::Frame& a, const core::Frame& b);
  const IntervalOptions& options() const { return options_; }

 private:
  IntervalOptions options_;
  AffineFitter fitter_;
  Result result_;
};

}  // namespace creepkit::analysis
