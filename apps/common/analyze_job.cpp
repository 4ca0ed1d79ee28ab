#include "analyze_job.hpp"

#include "creepkit/analysis/affine_fit.hpp"
#include "creepkit/analysis/correlation_direct.hpp"
#include "creepkit/analysis/correlation_field.hpp"
#include "creepkit/analysis/correlation_fft.hpp"
#include "creepkit/analysis/correlation_length.hpp"
#include "creepkit/analysis/cumulative_nonaffine.hpp"
#include "creepkit/analysis/gaussian_fit.hpp"
#include "creepkit/analysis/interval_analysis.hpp"
#include "creepkit/analysis/macro_strain.hpp"
#include "creepkit/analysis/neighbor_list.hpp"
#include "creepkit/analysis/paired_frames.hpp"
#include "creepkit/analysis/radial_bins.hpp"
#include "creepkit/io/csv_writer.hpp"
#include "creepkit/io/result_file.hpp"
#include "creepkit/version.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

namespace creepkit::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Per-pair scalars kept in memory ([P] series are small) and written at the end.
struct PairRow {
  std::int64_t frame_a = 0, frame_b = 0, step_a = 0, step_b = 0;
  double t_a = 0, t_b = 0, t_mid = kNaN;
  std::int64_t n_invalid = 0, n_pairs = 0;
  double alpha = kNaN, mean_D2 = kNaN, mean_eps_xx = kNaN, std_eps_xx = kNaN, mean_gamma = kNaN;
  double gauss_mu = kNaN, gauss_w = kNaN;
  double rate_gamma = kNaN, rate_D = kNaN, rate_R = kNaN, rate_mis = kNaN;
  std::vector<double> pdf_edges, pdf;
  std::vector<double> C;  // correlation, on the common bins (truncated at the end)
  double r_limit = 0.0;   // w_min/2 of this pair's cell at t_a
};

std::string pair_name(std::int64_t a, std::int64_t b) {
  return "frames " + std::to_string(a) + " -> " + std::to_string(b);
}

// Streams the per-grain [P][N] datasets.
struct GrainWriters {
  std::size_t D2, n_nb, gamma, eps_xx, valid, D, F = 0, strain = 0;
  bool tensors = false;
};

class Progress {
 public:
  Progress(bool enabled, std::int64_t total) : enabled_(enabled && ::isatty(2)), total_(total) {}
  void update(std::int64_t done) {
    if (!enabled_) return;
    std::fprintf(stderr, "\rcreepkit-analyze: pair %lld/%lld", static_cast<long long>(done),
                 static_cast<long long>(total_));
    std::fflush(stderr);
  }
  ~Progress() {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  std::int64_t total_;
};

}  // namespace

AnalyzeSummary run_analyze(const AnalyzeOptions& o) {
  if (o.neighbors != "contacts" && o.neighbors != "cutoff")
    throw std::invalid_argument("--neighbors " + o.neighbors + ": must be contacts or cutoff");
  if (o.neighbors == "cutoff" && !(o.cutoff > 0.0))
    throw std::invalid_argument("--neighbors cutoff needs --cutoff R > 0 [d_p]");
  if (o.correlation != "fft" && o.correlation != "direct" && o.correlation != "none")
    throw std::invalid_argument("--correlation " + o.correlation + ": must be fft, direct or none");
  if (!(o.bin_width > 0.0)) throw std::invalid_argument("--bin-width must be > 0 [d_p]");
  if (!(o.grid_spacing > 0.0)) throw std::invalid_argument("--grid-spacing must be > 0 [d_p]");
  if (o.r_direct < 0.0) throw std::invalid_argument("--r-direct must be >= 0 [d_p]");
  if (o.r_max < 0.0) throw std::invalid_argument("--rmax must be >= 0 [d_p] (0 = automatic)");
  if (o.pdf_bins < 3) throw std::invalid_argument("--pdf-bins must be >= 3");

  auto reader = io::open_trajectory(o.input, o.format, o.reader);
  AnalyzeSummary summary;
  summary.warnings = reader->warnings();
  const std::int64_t n_frames = reader->n_frames();
  const std::int64_t n = reader->n_grains();
  summary.n_frames = n_frames;
  summary.n_grains = n;
  const std::vector<double> times = reader->times();
  const std::vector<std::uint8_t> kinds = reader->kinds();
  const std::vector<FramePair> pairs = [&]() {
    try {
      return plan_pairs(o.plan, times, kinds);
    } catch (const std::invalid_argument& e) {  // name the file whose frames the request does not match
      throw std::invalid_argument(o.input.string() + ": " + e.what());
    }
  }();
  const auto P = static_cast<std::int64_t>(pairs.size());
  summary.n_pairs = P;
  const bool consecutive = !o.plan.t_a && o.plan.pairs == "consecutive";
  const bool uniform = consecutive && uniformly_spaced(pairs, times);
  if (o.neighbors == "contacts" && !reader->has_contacts())
    throw std::runtime_error(o.input.string() + ": the trajectory stores no contacts; use --neighbors cutoff --cutoff R");

  // Last pair that uses each frame as its interval start: frames are dropped after it.
  std::map<std::int64_t, std::int64_t> last_use_as_a;
  for (std::int64_t k = 0; k < P; ++k) last_use_as_a[pairs[k].a] = k;
  const std::int64_t last_frame_needed = pairs.back().b;

  io::ResultFile out(o.output);
  GrainWriters gw;
  gw.tensors = o.tensors;
  gw.D2 = out.create_rows("/grains/D2", io::ResultType::kFloat64, {n}, "d_p^2");
  gw.D = out.create_rows("/grains/D", io::ResultType::kFloat64, {n}, "d_p");
  gw.n_nb = out.create_rows("/grains/n_neighbors", io::ResultType::kInt64, {n});
  gw.gamma = out.create_rows("/grains/gamma", io::ResultType::kFloat64, {n});
  gw.eps_xx = out.create_rows("/grains/eps_xx", io::ResultType::kFloat64, {n});
  gw.valid = out.create_rows("/grains/valid", io::ResultType::kUInt8, {n});
  if (o.tensors) {
    gw.F = out.create_rows("/grains/F", io::ResultType::kFloat64, {n, 3, 3});
    gw.strain = out.create_rows("/grains/strain", io::ResultType::kFloat64, {n, 3, 3});
  }

  std::unique_ptr<analysis::MacroStrainSeries> macro;
  std::vector<std::int64_t> macro_step;
  std::vector<std::int64_t> ids;
  std::map<std::int64_t, core::Frame> held;  // interval starts still needed
  std::vector<PairRow> rows;
  rows.reserve(static_cast<std::size_t>(P));
  std::unique_ptr<analysis::CorrelationFft> fft;
  analysis::RadialBins bins;
  int common_bins = std::numeric_limits<int>::max();
  std::int64_t next_pair = 0;
  Progress progress(!o.quiet, P);
  analysis::AffineFitOptions fit_options;
  fit_options.store_tensors = o.tensors;
  analysis::AffineFitter fitter(fit_options);  // buffers reused across frame pairs
  analysis::IntervalOptions interval_options;
  interval_options.pdf_bins = o.pdf_bins;

  for (std::int64_t k = 0; k < n_frames; ++k) {
    core::Frame frame = reader->read_frame(k);
    if (!macro) macro = std::make_unique<analysis::MacroStrainSeries>(frame.cell);
    macro->append(frame.time, frame.cell);
    macro_step.push_back(frame.step);
    if (k > last_frame_needed) continue;
    if (ids.empty()) {
      ids = frame.id;
      std::sort(ids.begin(), ids.end());
    }
    // Every pair ending at this frame (pairs are sorted by b).
    while (next_pair < P && pairs[next_pair].b == k) {
      const FramePair fp = pairs[next_pair];
      const auto it = held.find(fp.a);
      if (it == held.end()) throw std::logic_error("creepkit-analyze: interval start frame not held");
      const core::Frame& fa = it->second;
      PairRow row;
      row.frame_a = fp.a;
      row.frame_b = fp.b;
      try {
        const analysis::PairedFrames pf = analysis::pair_frames(fa, frame);
        row.t_a = pf.t_a;
        row.t_b = pf.t_b;
        row.step_a = pf.step_a;
        row.step_b = pf.step_b;
        const analysis::NeighborList nl = o.neighbors == "contacts" ? analysis::neighbors_from_contacts(fa, pf)
                                                                     : analysis::neighbors_within(pf, o.cutoff);
        row.n_pairs = static_cast<std::int64_t>(nl.pair_count());
        const analysis::AffineFitResult& fit = fitter.fit(nl, pf);
        row.n_invalid = fit.n_invalid;
        out.append_rows(gw.D2, std::span<const double>(fit.D2));
        out.append_rows(gw.D, std::span<const double>(fit.D));
        std::vector<std::int64_t> nn(fit.n_neighbors.begin(), fit.n_neighbors.end());
        out.append_rows(gw.n_nb, std::span<const std::int64_t>(nn));
        out.append_rows(gw.gamma, std::span<const double>(fit.gamma));
        out.append_rows(gw.eps_xx, std::span<const double>(fit.eps_xx));
        out.append_rows(gw.valid, std::span<const std::uint8_t>(fit.valid));
        if (o.tensors) {
          std::vector<double> buf(static_cast<std::size_t>(9 * n));
          for (int which = 0; which < 2; ++which) {
            const auto& src = which == 0 ? fit.affine_map : fit.strain;
            for (std::int64_t i = 0; i < n; ++i)
              for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c) buf[static_cast<std::size_t>(9 * i + 3 * r + c)] = src[i](r, c);
            out.append_rows(which == 0 ? gw.F : gw.strain, std::span<const double>(buf));
          }
        }
        const std::int64_t n_valid = n - fit.n_invalid;
        if (n_valid >= 2) {
          const analysis::IntervalStatistics st = analysis::interval_statistics(pf, fit, interval_options);
          row.mean_D2 = st.mean_D2;
          row.mean_gamma = st.mean_gamma;
          row.mean_eps_xx = st.mean_eps_xx;
          row.std_eps_xx = st.std_eps_xx;
          row.t_mid = st.rates.t_mid;
          row.rate_gamma = st.rates.rate_gamma;
          row.rate_D = st.rates.rate_D;
          row.rate_R = st.rates.rate_R;
          row.rate_mis = st.rates.rate_misorientation;
          if (st.pdf_ok) {
            row.alpha = st.alpha_eps_xx;
            row.pdf_edges = st.pdf.edges;
            row.pdf = st.pdf.density;
            row.gauss_mu = st.gauss.mu;
            row.gauss_w = st.gauss.w;
            if (!st.gauss.converged) summary.warnings.push_back(pair_name(fp.a, fp.b) + ": Gaussian fit did not converge");
          } else {
            summary.warnings.push_back(pair_name(fp.a, fp.b) + ": eps_xx has zero spread (no PDF, alpha)");
          }
        } else {
          summary.warnings.push_back(pair_name(fp.a, fp.b) + ": fewer than 2 valid affine fits (statistics NaN)");
        }
        // Spatial autocorrelation of γ_i at r_i(t_a) in h(t_a).
        row.r_limit = analysis::max_correlation_radius(pf.cell_a);
        if (o.correlation != "none") {
          const double rmax = o.r_max > 0.0 ? o.r_max : row.r_limit;
          if (rmax > row.r_limit * (1 + 1e-12))
            throw std::invalid_argument("--rmax " + std::to_string(o.r_max) + " exceeds w_min/2 = " +
                                        std::to_string(row.r_limit) + " [d_p] of the cell at t_a");
          const analysis::RadialBins want = analysis::make_radial_bins(o.bin_width, rmax);
          const int count = std::min(want.count, common_bins);
          common_bins = count;
          // C_γ(r) is undefined for a field without variance above round-off (e.g. identical frames, or an
          // exactly affine deformation, whose γ_i agree to ~1e−15): NaN with a warning, as the statistics do,
          // instead of failing the whole analysis (the criterion: analysis/correlation_field.hpp).
          const analysis::FieldMoments moments = analysis::field_moments(fit.gamma, fit.valid);
          // a non-finite γ_i goes to the estimator too, whose error names the grain
          const bool estimate = moments.varies || !moments.finite;
          if (n_valid >= 2 && !estimate)
            summary.warnings.push_back(pair_name(fp.a, fp.b) +
                                       ": gamma_i has no variance above round-off over the valid grains: C_gamma(r) "
                                       "and xi undefined (NaN)");
          if (n_valid >= 2 && estimate) {
            analysis::CorrelationResult cr;
            if (o.correlation == "direct") {
              bins = want;
              bins.count = count;
              cr = analysis::correlation_direct(pf.cell_a, pf.su_a, fit.gamma, fit.valid, bins);
            } else {
              const int m = analysis::fft_grid_size(pf.cell_a, o.grid_spacing);
              if (!fft || fft->grid_size() != m || fft->bins().count != count) {
                bins = want;
                bins.count = count;
                fft = std::make_unique<analysis::CorrelationFft>(m, bins, o.r_direct);
              }
              cr = fft->compute(pf.cell_a, pf.su_a, fit.gamma, fit.valid);
            }
            row.C = cr.C;
          }
        }
      } catch (const std::exception& e) {
        throw std::runtime_error(o.input.string() + ": " + pair_name(fp.a, fp.b) + ": " + e.what());
      }
      rows.push_back(std::move(row));
      if (last_use_as_a[fp.a] == next_pair) held.erase(fp.a);
      ++next_pair;
      progress.update(next_pair);
    }
    if (last_use_as_a.count(k) && last_use_as_a[k] >= next_pair) held.emplace(k, std::move(frame));
  }

  // ---- per-pair series
  std::vector<double> t_a, t_b, t_mid, alpha, mean_D2, mean_eps, std_eps, mean_gamma, mu, w, rg, rD, rR, rM;
  std::vector<std::int64_t> fa, fb, sa, sb, ninv, npairs;
  double invalid_sum = 0.0;
  for (const auto& r : rows) {
    fa.push_back(r.frame_a);
    fb.push_back(r.frame_b);
    sa.push_back(r.step_a);
    sb.push_back(r.step_b);
    t_a.push_back(r.t_a);
    t_b.push_back(r.t_b);
    t_mid.push_back(r.t_mid);
    alpha.push_back(r.alpha);
    mean_D2.push_back(r.mean_D2);
    mean_eps.push_back(r.mean_eps_xx);
    std_eps.push_back(r.std_eps_xx);
    mean_gamma.push_back(r.mean_gamma);
    mu.push_back(r.gauss_mu);
    w.push_back(r.gauss_w);
    rg.push_back(r.rate_gamma);
    rD.push_back(r.rate_D);
    rR.push_back(r.rate_R);
    rM.push_back(r.rate_mis);
    ninv.push_back(r.n_invalid);
    npairs.push_back(r.n_pairs);
    invalid_sum += static_cast<double>(r.n_invalid);
  }
  summary.mean_invalid = invalid_sum / static_cast<double>(P);
  out.write_vector("/pairs/frame_a", fa);
  out.write_vector("/pairs/frame_b", fb);
  out.write_vector("/pairs/step_a", sa);
  out.write_vector("/pairs/step_b", sb);
  out.write_vector("/pairs/t_a", t_a, "t_0");
  out.write_vector("/pairs/t_b", t_b, "t_0");
  out.write_vector("/pairs/t_mid", t_mid, "t_0");
  out.write_vector("/pairs/n_neighbor_pairs", npairs);
  out.write_vector("/grains/id", ids);
  out.write_vector("/stats/alpha_eps_xx", alpha);
  out.write_vector("/stats/mean_D2", mean_D2, "d_p^2");
  out.write_vector("/stats/mean_eps_xx", mean_eps);
  out.write_vector("/stats/std_eps_xx", std_eps);
  out.write_vector("/stats/mean_gamma", mean_gamma);
  out.write_vector("/stats/gauss_mu", mu);
  out.write_vector("/stats/gauss_w", w);
  out.write_vector("/stats/rate_gamma", rg, "1/t_0");
  out.write_vector("/stats/rate_D", rD, "d_p/t_0");
  out.write_vector("/stats/rate_R", rR, "rad/t_0");
  out.write_vector("/stats/rate_misorientation", rM, "rad/t_0");
  out.write_vector("/stats/n_invalid", ninv);
  // PDFs: [P][bins] with per-pair edges [P][bins+1]; NaN rows where no histogram could be made.
  {
    const auto nb = static_cast<std::size_t>(o.pdf_bins);
    std::vector<double> edges(static_cast<std::size_t>(P) * (nb + 1), kNaN), pdf(static_cast<std::size_t>(P) * nb, kNaN);
    for (std::size_t k = 0; k < rows.size(); ++k)
      if (rows[k].pdf.size() == nb) {
        std::copy(rows[k].pdf_edges.begin(), rows[k].pdf_edges.end(), edges.begin() + static_cast<long>(k * (nb + 1)));
        std::copy(rows[k].pdf.begin(), rows[k].pdf.end(), pdf.begin() + static_cast<long>(k * nb));
      }
    out.write("/stats/pdf_edges", std::span<const double>(edges), {P, static_cast<std::int64_t>(nb + 1)});
    out.write("/stats/pdf", std::span<const double>(pdf), {P, static_cast<std::int64_t>(nb)});
  }
  std::vector<double> S;
  if (uniform) {
    std::vector<double> tt{rows.front().t_a};
    for (const auto& r : rows) tt.push_back(r.t_b);
    bool finite = std::all_of(mean_D2.begin(), mean_D2.end(), [](double x) { return std::isfinite(x); });
    if (finite) {
      const std::vector<double> s_full = analysis::cumulative_nonaffine(tt, mean_D2);
      S.assign(s_full.begin() + 1, s_full.end());
      out.write_vector("/stats/S", S, "d_p^2");
      out.set_attribute("/stats/S", "note", "S(t_b) = sum of mean D2 over the consecutive uniformly spaced "
                                            "intervals up to t_b; S(t_a of the first pair) = 0");
    } else {
      summary.warnings.push_back("S(t) not written: an interval has no valid affine fits");
    }
  } else {
    out.set_attribute("/stats", "S_note",
                      "S(t) not computed: it is only meaningful on uniformly spaced consecutive pairs "
                      "(--pairs consecutive over equally spaced frames, e.g. --frames uniform)");
  }
  out.set_attribute("/stats", "uniform_consecutive", static_cast<std::int64_t>(uniform ? 1 : 0));

  // ---- correlation on the common bins: up to the smallest w_min/2 (or --rmax) over the pairs
  std::vector<double> xi(static_cast<std::size_t>(P), kNaN);
  std::vector<std::uint8_t> xi_flag(static_cast<std::size_t>(P), 0);
  if (o.correlation != "none") {
    const int B = common_bins;
    const double r_limit = B * o.bin_width;
    std::vector<double> r(static_cast<std::size_t>(B)), C(static_cast<std::size_t>(P) * B, kNaN);
    for (int b = 0; b < B; ++b) r[static_cast<std::size_t>(b)] = o.bin_width * (b + 0.5);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      if (rows[k].C.size() < static_cast<std::size_t>(B)) continue;
      std::copy(rows[k].C.begin(), rows[k].C.begin() + B, C.begin() + static_cast<long>(k * B));
      const analysis::CorrelationLength cl = analysis::correlation_length(
          r, std::span<const double>(C.data() + k * B, static_cast<std::size_t>(B)), r_limit);
      xi[k] = cl.xi;
      xi_flag[k] = cl.found ? 0 : 1;
    }
    out.write_vector("/correlation/r", r, "d_p");
    out.write("/correlation/C", std::span<const double>(C), {P, B});
    out.write_vector("/correlation/xi", xi, "d_p");
    out.write("/correlation/xi_flag", std::span<const std::uint8_t>(xi_flag), {P});
    out.set_attribute("/correlation", "estimator", o.correlation);
    out.set_attribute("/correlation", "r_max", r_limit);
    out.set_attribute("/correlation", "bin_width", o.bin_width);
    out.set_attribute("/correlation", "r_direct", o.correlation == "fft" ? o.r_direct : r_limit);
    out.set_attribute("/correlation/xi_flag", "meaning", "1 = no zero crossing below r_max (xi = r_max)");
    double wmin_half = std::numeric_limits<double>::infinity();
    for (const auto& row : rows) wmin_half = std::min(wmin_half, row.r_limit);
    out.set_attribute("/correlation", "w_min_half", wmin_half);
  }

  // ---- macroscopic series over every frame, against frame 0
  {
    const auto F = static_cast<std::int64_t>(macro->size());
    std::vector<double> E(static_cast<std::size_t>(9 * F));
    for (std::int64_t f = 0; f < F; ++f)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) E[static_cast<std::size_t>(9 * f + 3 * r + c)] = macro->E[f](r, c);
    out.write_vector("/macro/time", macro->time, "t_0");
    out.write_vector("/macro/step", macro_step);
    out.write("/macro/strain", std::span<const double>(E), {F, 3, 3});
    out.write_vector("/macro/eps_v", macro->eps_v);
    out.write_vector("/macro/gamma", macro->gamma);
    out.write_vector("/macro/eps_xx", macro->eps_xx);
    out.write_vector("/macro/eps_transverse", macro->eps_transverse);
    out.write_vector("/macro/volume_ratio", macro->volume_ratio);
    out.write_vector("/macro/kind", std::vector<std::int64_t>(kinds.begin(), kinds.end()));
  }

  // ---- provenance
  nlohmann::json prov = {{"creepkit_version", kVersion},
                         {"git_commit", kGitCommit},
                         {"command_line", o.command_line},
                         {"input", o.input.string()},
                         {"neighbors", o.neighbors},
                         {"cutoff", o.cutoff},
                         {"pairs", o.plan.t_a ? "times" : o.plan.pairs},
                         {"frames", o.plan.frames},
                         {"reference", o.plan.reference},
                         {"correlation", o.correlation},
                         {"grid_spacing", o.grid_spacing},
                         {"bin_width", o.bin_width},
                         {"r_direct", o.r_direct},
                         {"r_max", o.r_max},
                         {"pdf_bins", o.pdf_bins},
                         {"length_scale", o.reader.length_scale},
                         {"time_per_step", o.reader.time_per_step},
                         {"unwrapped_by_minimum_image", reader->unwrapped_by_minimum_image()},
                         {"warnings", summary.warnings}};
  out.write_json("/parameters/analysis", prov);
  if (const auto p = reader->parameters()) out.write_json("/parameters/trajectory", *p);
  out.set_attribute("/", "creepkit_analysis_format_version", static_cast<std::int64_t>(1));

  out.close();  // the result file first: the CSV tables are derived from it
  // ---- CSV tables beside it
  if (o.csv_dir) {
    std::filesystem::create_directories(*o.csv_dir);
    {
      io::CsvWriter c(*o.csv_dir / "pairs.csv",
                      {"frame_a", "frame_b", "t_a", "t_b", "t_mid", "n_invalid", "mean_D2", "S", "alpha_eps_xx",
                       "mean_eps_xx", "std_eps_xx", "gauss_mu", "gauss_w", "mean_gamma", "rate_gamma", "rate_D",
                       "rate_R", "rate_misorientation", "xi", "xi_flag"});
      for (std::size_t k = 0; k < rows.size(); ++k) {
        const auto& r = rows[k];
        c.row({static_cast<double>(r.frame_a), static_cast<double>(r.frame_b), r.t_a, r.t_b, r.t_mid,
               static_cast<double>(r.n_invalid), r.mean_D2, S.empty() ? kNaN : S[k], r.alpha, r.mean_eps_xx,
               r.std_eps_xx, r.gauss_mu, r.gauss_w, r.mean_gamma, r.rate_gamma, r.rate_D, r.rate_R, r.rate_mis,
               xi[k], static_cast<double>(xi_flag[k])});
      }
      c.close();
    }
    {
      io::CsvWriter c(*o.csv_dir / "macro.csv", {"frame", "step", "time", "E_xx", "E_yy", "E_zz", "E_yz", "E_xz",
                                                 "E_xy", "eps_v", "gamma", "eps_xx", "eps_transverse", "volume_ratio"});
      for (std::size_t f = 0; f < macro->size(); ++f) {
        const auto& E = macro->E[f];
        c.row({static_cast<double>(f), static_cast<double>(macro_step[f]), macro->time[f], E(0, 0), E(1, 1), E(2, 2),
               E(1, 2), E(0, 2), E(0, 1), macro->eps_v[f], macro->gamma[f], macro->eps_xx[f],
               macro->eps_transverse[f], macro->volume_ratio[f]});
      }
      c.close();
    }
    if (o.correlation != "none") {
      std::vector<std::string> cols{"r"};
      for (std::size_t k = 0; k < rows.size(); ++k) cols.push_back("C_pair" + std::to_string(k));
      io::CsvWriter c(*o.csv_dir / "correlation.csv", cols);
      for (int b = 0; b < common_bins; ++b) {
        std::vector<double> v{o.bin_width * (b + 0.5)};
        for (const auto& r : rows) v.push_back(r.C.size() > static_cast<std::size_t>(b) ? r.C[b] : kNaN);
        c.row(v);
      }
      c.close();
    }
    {
      io::CsvWriter c(*o.csv_dir / "pdf.csv", {"pair", "bin_lo", "bin_hi", "density", "gauss_fit"});
      for (std::size_t k = 0; k < rows.size(); ++k)
        for (std::size_t b = 0; b < rows[k].pdf.size(); ++b) {
          const double lo = rows[k].pdf_edges[b], hi = rows[k].pdf_edges[b + 1];
          c.row({static_cast<double>(k), lo, hi, rows[k].pdf[b],
                 analysis::gaussian_density(0.5 * (lo + hi), rows[k].gauss_mu, rows[k].gauss_w)});
        }
      c.close();
    }
  }
  return summary;
}

}  // namespace creepkit::app
