#include "creepkit/analysis/interval_analysis.hpp"

#include "creepkit/analysis/statistics.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace creepkit::analysis {

const char* to_string(NeighborSource source) {
  return source == NeighborSource::kContacts ? "contacts" : "cutoff";
}

std::optional<NeighborSource> neighbor_source_from(std::string_view name) {
  for (const NeighborSource n : {NeighborSource::kContacts, NeighborSource::kCutoff})
    if (name == to_string(n)) return n;
  return std::nullopt;
}

IntervalStatistics interval_statistics(const PairedFrames& frames, const AffineFitResult& fit,
                                       const IntervalOptions& options) {
  IntervalStatistics st;
  st.n_grains = static_cast<std::int64_t>(fit.size());
  st.n_invalid = fit.n_invalid;
  if (st.n_grains - st.n_invalid < 2)
    throw std::invalid_argument("interval_statistics: frame pair (step " + std::to_string(frames.step_a) + ", step " +
                                std::to_string(frames.step_b) + ") has " + std::to_string(st.n_invalid) + " of " +
                                std::to_string(st.n_grains) +
                                " grains with an invalid affine fit (fewer than 3 non-coplanar neighbours)");
  st.mean_D2 = masked_mean(fit.D2, fit.valid);
  st.mean_gamma = masked_mean(fit.gamma, fit.valid);
  const MeanStd ms = masked_mean_std(fit.eps_xx, fit.valid);
  st.mean_eps_xx = ms.mean;
  st.std_eps_xx = ms.std;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (ms.std > 0.0) {
    st.alpha_eps_xx = non_gaussian_alpha(fit.eps_xx, fit.valid);
    st.pdf = density_histogram(fit.eps_xx, fit.valid, options.pdf_bins, options.pdf_half_width);
    st.gauss = fit_gaussian(st.pdf);
    st.pdf_ok = true;
  } else {
    st.alpha_eps_xx = nan;
    st.gauss.mu = st.gauss.w = st.gauss.rms = nan;
  }
  st.rates = mean_rates(frames, fit);
  return st;
}

const IntervalAnalyzer::Result& IntervalAnalyzer::analyze(const core::Frame& a, const core::Frame& b) {
  Result& r = result_;
  r.stats.reset();
  r.fit = nullptr;
  r.frames = pair_frames(a, b);
  r.neighbors = options_.neighbors == NeighborSource::kContacts ? neighbors_from_contacts(a, r.frames)
                                                                : neighbors_within(r.frames, options_.cutoff);
  r.fit = &fitter_.fit(r.neighbors, r.frames);
  if (r.fit->size() - static_cast<std::size_t>(r.fit->n_invalid) >= 2)
    r.stats = interval_statistics(r.frames, *r.fit, options_);
  return r;
}

IntervalAnalysis analyze_interval(const core::Frame& a, const core::Frame& b, const IntervalOptions& options) {
  IntervalAnalyzer analyzer(options);
  const IntervalAnalyzer::Result& step = analyzer.analyze(a, b);
  IntervalAnalysis r;
  r.fit = *step.fit;
  // fewer than 2 valid grains: interval_statistics throws, naming the pair and the invalid count
  r.stats = step.stats ? *step.stats : interval_statistics(step.frames, r.fit, options);
  r.frames = step.frames;
  r.neighbors = step.neighbors;
  return r;
}

}  // namespace creepkit::analysis
