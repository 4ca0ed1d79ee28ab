#include "creepkit/analysis/trajectory_analysis.hpp"

#include "creepkit/analysis/correlation_direct.hpp"
#include "creepkit/analysis/correlation_field.hpp"
#include "creepkit/analysis/correlation_length.hpp"
#include "creepkit/analysis/cumulative_nonaffine.hpp"
#include "creepkit/analysis/radial_bins.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>

namespace creepkit::analysis {
namespace {

void check_options(const TrajectoryAnalysisOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("TrajectoryAnalysisOptions: " + what); };
  if (o.neighbors == NeighborSource::kCutoff && !(o.cutoff > 0.0)) bad("cutoff must be > 0 [d_p] for cutoff neighbours");
  if (!(o.bin_width > 0.0)) bad("bin_width must be > 0 [d_p]");
  if (!(o.grid_spacing > 0.0)) bad("grid_spacing must be > 0 [d_p]");
  if (o.r_direct < 0.0) bad("r_direct must be >= 0 [d_p]");
  if (o.r_max < 0.0) bad("r_max must be >= 0 [d_p] (0 = automatic)");
  if (o.pdf_bins < 3) bad("pdf_bins must be >= 3");
}

void check_pairs(const std::vector<FramePair>& pairs) {
  if (pairs.empty()) throw std::invalid_argument("TrajectoryAnalysis: no frame pairs");
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (pairs[k].a < 0 || pairs[k].a >= pairs[k].b)
      throw std::invalid_argument("TrajectoryAnalysis: " + pair_name(pairs[k]) + ": needs 0 <= a < b");
    if (k > 0 && pairs[k].b < pairs[k - 1].b)
      throw std::invalid_argument("TrajectoryAnalysis: pairs must be sorted by b (" + pair_name(pairs[k]) + ")");
  }
}

IntervalOptions interval_options(const TrajectoryAnalysisOptions& o) {
  IntervalOptions io;
  io.neighbors = o.neighbors;
  io.cutoff = o.cutoff;
  io.fit.store_tensors = o.tensors;
  io.pdf_bins = o.pdf_bins;
  return io;
}

// The statistics of one pair into its row, or the note why there are none.
void store_statistics(const std::optional<IntervalStatistics>& st, PairRow& row, const std::string& name,
                      std::vector<std::string>& warnings) {
  if (!st) {
    warnings.push_back(name + ": fewer than 2 valid affine fits (statistics NaN)");
    return;
  }
  row.mean_D2 = st->mean_D2;
  row.mean_gamma = st->mean_gamma;
  row.mean_eps_xx = st->mean_eps_xx;
  row.std_eps_xx = st->std_eps_xx;
  row.t_mid = st->rates.t_mid;
  row.rate_gamma = st->rates.rate_gamma;
  row.rate_D = st->rates.rate_D;
  row.rate_R = st->rates.rate_R;
  row.rate_misorientation = st->rates.rate_misorientation;
  if (!st->pdf_ok) {
    warnings.push_back(name + ": eps_xx has zero spread (no PDF, alpha)");
    return;
  }
  row.alpha = st->alpha_eps_xx;
  row.pdf_edges = st->pdf.edges;
  row.pdf = st->pdf.density;
  row.gauss_mu = st->gauss.mu;
  row.gauss_w = st->gauss.w;
  if (!st->gauss.converged) warnings.push_back(name + ": Gaussian fit did not converge");
}

}  // namespace

const char* to_string(CorrelationEstimator estimator) {
  switch (estimator) {
    case CorrelationEstimator::kFft: return "fft";
    case CorrelationEstimator::kDirect: return "direct";
    case CorrelationEstimator::kNone: return "none";
  }
  return "none";
}

std::optional<CorrelationEstimator> correlation_estimator_from(std::string_view name) {
  for (const CorrelationEstimator e : {CorrelationEstimator::kFft, CorrelationEstimator::kDirect, CorrelationEstimator::kNone})
    if (name == to_string(e)) return e;
  return std::nullopt;
}

std::string pair_name(const FramePair& pair) {
  return "frames " + std::to_string(pair.a) + " -> " + std::to_string(pair.b);
}

TrajectoryAnalysis::TrajectoryAnalysis(std::vector<FramePair> pairs, const TrajectoryAnalysisOptions& options)
    : pairs_(std::move(pairs)), options_(options), interval_(interval_options(options)) {
  check_options(options_);
  check_pairs(pairs_);
  // Last pair that uses each frame as its interval start: the frame is dropped after it.
  for (std::size_t k = 0; k < pairs_.size(); ++k) last_use_as_a_[pairs_[k].a] = static_cast<std::int64_t>(k);
  result_.rows.reserve(pairs_.size());
  result_.uniform_consecutive = options_.uniform_consecutive;
  result_.correlation = options_.correlation;
  result_.pdf_bins = options_.pdf_bins;
}

void TrajectoryAnalysis::add_frame(core::Frame frame, const GrainSink& sink) {
  const std::int64_t k = next_frame_++;
  if (!result_.macro) result_.macro.emplace(frame.cell);
  result_.macro->append(frame.time, frame.cell);
  result_.macro_step.push_back(frame.step);
  if (k > last_frame_needed()) return;
  if (result_.ids.empty()) {
    result_.ids = frame.id;
    std::sort(result_.ids.begin(), result_.ids.end());
  }
  const auto n_pairs = static_cast<std::int64_t>(pairs_.size());
  while (next_pair_ < n_pairs && pairs_[static_cast<std::size_t>(next_pair_)].b == k) {  // pairs are sorted by b
    const FramePair fp = pairs_[static_cast<std::size_t>(next_pair_)];
    const auto it = held_.find(fp.a);
    if (it == held_.end()) throw std::logic_error("TrajectoryAnalysis: interval start frame not held");
    analyze_pair(fp, it->second, frame, sink);
    if (last_use_as_a_[fp.a] == next_pair_) held_.erase(fp.a);
    ++next_pair_;
  }
  if (last_use_as_a_.count(k) && last_use_as_a_[k] >= next_pair_) held_.emplace(k, std::move(frame));
}

void TrajectoryAnalysis::analyze_pair(const FramePair& fp, const core::Frame& a, const core::Frame& b,
                                      const GrainSink& sink) {
  PairRow row;
  row.frame_a = fp.a;
  row.frame_b = fp.b;
  try {
    const IntervalAnalyzer::Result& step = interval_.analyze(a, b);
    const AffineFitResult& fit = *step.fit;
    row.t_a = step.frames.t_a;
    row.t_b = step.frames.t_b;
    row.step_a = step.frames.step_a;
    row.step_b = step.frames.step_b;
    row.n_neighbor_pairs = static_cast<std::int64_t>(step.neighbors.pair_count());
    row.n_invalid = fit.n_invalid;
    if (sink) sink(row, fit);
    store_statistics(step.stats, row, pair_name(fp), result_.warnings);
    correlate(fp, step, row);
  } catch (const std::exception& e) {
    throw std::runtime_error(pair_name(fp) + ": " + e.what());
  }
  result_.rows.push_back(std::move(row));
}

// Spatial autocorrelation of γ_i at r_i(t_a) in h(t_a), on this pair's bins (at most the common count).
void TrajectoryAnalysis::correlate(const FramePair& fp, const IntervalAnalyzer::Result& step, PairRow& row) {
  const PairedFrames& pf = step.frames;
  const AffineFitResult& fit = *step.fit;
  row.r_limit = max_correlation_radius(pf.cell_a);
  if (options_.correlation == CorrelationEstimator::kNone) return;
  const double rmax = options_.r_max > 0.0 ? options_.r_max : row.r_limit;
  if (rmax > row.r_limit * (1 + 1e-12))
    throw std::invalid_argument("r_max " + std::to_string(options_.r_max) + " exceeds w_min/2 = " +
                                std::to_string(row.r_limit) + " [d_p] of the cell at t_a");
  const RadialBins want = make_radial_bins(options_.bin_width, rmax);
  const int count = std::min(want.count, common_bins_);
  common_bins_ = count;
  // C_γ(r) is undefined for a field without variance above round-off (e.g. identical frames, or an
  // exactly affine deformation, whose γ_i agree to ~1e−15): NaN with a warning, as the statistics do,
  // instead of failing the whole analysis (the criterion: analysis/correlation_field.hpp).
  const bool enough_valid = step.stats.has_value();
  const FieldMoments moments = field_moments(fit.gamma, fit.valid);
  // a non-finite γ_i goes to the estimator too, whose error names the grain
  const bool estimate = moments.varies || !moments.finite;
  if (enough_valid && !estimate)
    result_.warnings.push_back(pair_name(fp) +
                               ": gamma_i has no variance above round-off over the valid grains: C_gamma(r) "
                               "and xi undefined (NaN)");
  if (!enough_valid || !estimate) return;
  CorrelationResult cr;
  if (options_.correlation == CorrelationEstimator::kDirect) {
    bins_ = want;
    bins_.count = count;
    cr = correlation_direct(pf.cell_a, pf.su_a, fit.gamma, fit.valid, bins_);
  } else {
    const int m = fft_grid_size(pf.cell_a, options_.grid_spacing);
    if (!fft_ || fft_->grid_size() != m || fft_->bins().count != count) {
      bins_ = want;
      bins_.count = count;
      fft_ = std::make_unique<CorrelationFft>(m, bins_, options_.r_direct);
    }
    cr = fft_->compute(pf.cell_a, pf.su_a, fit.gamma, fit.valid);
  }
  row.C = cr.C;
  row.C_pair_count = cr.pair_count;
}

TrajectoryAnalysisResult TrajectoryAnalysis::finish() {
  if (next_pair_ != static_cast<std::int64_t>(pairs_.size()))
    throw std::logic_error("TrajectoryAnalysis::finish: " + std::to_string(next_pair_) + " of " +
                           std::to_string(pairs_.size()) + " pairs analysed (frames missing)");
  double invalid_sum = 0.0;
  for (const PairRow& r : result_.rows) invalid_sum += static_cast<double>(r.n_invalid);
  result_.mean_invalid = invalid_sum / static_cast<double>(result_.rows.size());
  cumulative_nonaffine_series();
  correlation_on_common_bins();
  return std::move(result_);
}

void TrajectoryAnalysis::cumulative_nonaffine_series() {
  if (!options_.uniform_consecutive) return;
  const std::vector<PairRow>& rows = result_.rows;
  std::vector<double> t{rows.front().t_a}, mean_D2;
  for (const PairRow& r : rows) {
    t.push_back(r.t_b);
    mean_D2.push_back(r.mean_D2);
  }
  if (!std::all_of(mean_D2.begin(), mean_D2.end(), [](double x) { return std::isfinite(x); })) {
    result_.warnings.push_back("S(t) not written: an interval has no valid affine fits");
    return;
  }
  const std::vector<double> s_full = cumulative_nonaffine(t, mean_D2);
  result_.S.assign(s_full.begin() + 1, s_full.end());
}

// C_γ on the common bins: up to the smallest w_min/2 (or r_max) over the pairs, and ξ of each pair.
void TrajectoryAnalysis::correlation_on_common_bins() {
  const std::size_t P = result_.rows.size();
  result_.xi.assign(P, kNoValue);
  result_.xi_flag.assign(P, 0);
  if (options_.correlation == CorrelationEstimator::kNone) return;
  const int B = common_bins_;
  const auto nb = static_cast<std::size_t>(B);
  result_.common_bins = B;
  result_.bin_width = options_.bin_width;
  result_.r_limit = B * options_.bin_width;
  result_.r_direct = options_.correlation == CorrelationEstimator::kFft ? options_.r_direct : result_.r_limit;
  result_.r.assign(nb, 0.0);
  result_.C.assign(P * nb, kNoValue);
  result_.C_pair_count.assign(P * nb, kNoValue);
  for (int b = 0; b < B; ++b) result_.r[static_cast<std::size_t>(b)] = options_.bin_width * (b + 0.5);
  for (std::size_t k = 0; k < P; ++k) {
    const PairRow& row = result_.rows[k];
    if (row.C.size() < nb) continue;
    std::copy(row.C.begin(), row.C.begin() + B, result_.C.begin() + static_cast<long>(k * nb));
    std::copy(row.C_pair_count.begin(), row.C_pair_count.begin() + B, result_.C_pair_count.begin() + static_cast<long>(k * nb));
    const CorrelationLength cl =
        correlation_length(result_.r, std::span<const double>(result_.C.data() + k * nb, nb), result_.r_limit);
    result_.xi[k] = cl.xi;
    result_.xi_flag[k] = cl.found ? 0 : 1;
  }
  double wmin_half = std::numeric_limits<double>::infinity();
  for (const PairRow& row : result_.rows) wmin_half = std::min(wmin_half, row.r_limit);
  result_.w_min_half = wmin_half;
}

}  // namespace creepkit::analysis
