#include "creepkit/io/analysis_result_writer.hpp"

#include "creepkit/analysis/gaussian_fit.hpp"
#include "creepkit/io/csv_writer.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace creepkit::io {
namespace {

using analysis::kNoValue;
using analysis::PairRow;
using analysis::TrajectoryAnalysisResult;

// A [P] column of the rows.
template <typename T, typename Get>
std::vector<T> column(const std::vector<PairRow>& rows, Get get) {
  std::vector<T> v;
  v.reserve(rows.size());
  for (const PairRow& r : rows) v.push_back(static_cast<T>(get(r)));
  return v;
}

// Row-major [count][3][3] of 3×3 matrices.
std::vector<double> row_major_3x3(const std::vector<Eigen::Matrix3d>& m) {
  std::vector<double> buf(9 * m.size());
  for (std::size_t i = 0; i < m.size(); ++i)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) buf[9 * i + static_cast<std::size_t>(3 * r + c)] = m[i](r, c);
  return buf;
}

bool has_correlation(const TrajectoryAnalysisResult& r) {
  return r.correlation != analysis::CorrelationEstimator::kNone;
}

void write_pairs_csv(const std::filesystem::path& dir, const TrajectoryAnalysisResult& res) {
  CsvWriter c(dir / "pairs.csv", {"frame_a", "frame_b", "t_a", "t_b", "t_mid", "n_invalid", "mean_D2", "S", "alpha_eps_xx",
                                  "mean_eps_xx", "std_eps_xx", "gauss_mu", "gauss_w", "mean_gamma", "rate_gamma", "rate_D",
                                  "rate_R", "rate_misorientation", "xi", "xi_flag", "w_min_half"});
  for (std::size_t k = 0; k < res.rows.size(); ++k) {
    const PairRow& r = res.rows[k];
    c.row({static_cast<double>(r.frame_a), static_cast<double>(r.frame_b), r.t_a, r.t_b, r.t_mid,
           static_cast<double>(r.n_invalid), r.mean_D2, res.S.empty() ? kNoValue : res.S[k], r.alpha, r.mean_eps_xx,
           r.std_eps_xx, r.gauss_mu, r.gauss_w, r.mean_gamma, r.rate_gamma, r.rate_D, r.rate_R, r.rate_misorientation,
           res.xi[k], static_cast<double>(res.xi_flag[k]), r.r_limit});
  }
  c.close();
}

void write_macro_csv(const std::filesystem::path& dir, const TrajectoryAnalysisResult& res) {
  const analysis::MacroStrainSeries& m = *res.macro;
  CsvWriter c(dir / "macro.csv", {"frame", "step", "time", "E_xx", "E_yy", "E_zz", "E_yz", "E_xz", "E_xy", "eps_v", "gamma",
                                  "eps_xx", "eps_transverse", "volume_ratio"});
  for (std::size_t f = 0; f < m.size(); ++f) {
    const Eigen::Matrix3d& E = m.E[f];
    c.row({static_cast<double>(f), static_cast<double>(res.macro_step[f]), m.time[f], E(0, 0), E(1, 1), E(2, 2), E(1, 2),
           E(0, 2), E(0, 1), m.eps_v[f], m.gamma[f], m.eps_xx[f], m.eps_transverse[f], m.volume_ratio[f]});
  }
  c.close();
}

void write_correlation_csv(const std::filesystem::path& dir, const TrajectoryAnalysisResult& res) {
  std::vector<std::string> cols{"r"};
  for (std::size_t k = 0; k < res.rows.size(); ++k) cols.push_back("C_pair" + std::to_string(k));
  for (std::size_t k = 0; k < res.rows.size(); ++k) cols.push_back("pair_count_pair" + std::to_string(k));
  CsvWriter c(dir / "correlation.csv", cols);
  const std::size_t P = res.rows.size(), B = static_cast<std::size_t>(res.common_bins);
  for (std::size_t b = 0; b < B; ++b) {
    std::vector<double> v{res.bin_width * (static_cast<double>(b) + 0.5)};
    for (std::size_t k = 0; k < P; ++k) v.push_back(res.C[k * B + b]);
    for (std::size_t k = 0; k < P; ++k) v.push_back(res.C_pair_count[k * B + b]);
    c.row(v);
  }
  c.close();
}

void write_pdf_csv(const std::filesystem::path& dir, const TrajectoryAnalysisResult& res) {
  CsvWriter c(dir / "pdf.csv", {"pair", "bin_lo", "bin_hi", "density", "gauss_fit"});
  for (std::size_t k = 0; k < res.rows.size(); ++k) {
    const PairRow& r = res.rows[k];
    for (std::size_t b = 0; b < r.pdf.size(); ++b) {
      const double lo = r.pdf_edges[b], hi = r.pdf_edges[b + 1];
      c.row({static_cast<double>(k), lo, hi, r.pdf[b], analysis::gaussian_density(0.5 * (lo + hi), r.gauss_mu, r.gauss_w)});
    }
  }
  c.close();
}

}  // namespace

AnalysisResultWriter::AnalysisResultWriter(const std::filesystem::path& target, std::int64_t n_grains, bool tensors,
                                           std::string s_note)
    : out_(target), n_(n_grains), tensors_(tensors), s_note_(std::move(s_note)) {
  D2_ = out_.create_rows("/grains/D2", ResultType::kFloat64, {n_}, "d_p^2");
  D_ = out_.create_rows("/grains/D", ResultType::kFloat64, {n_}, "d_p");
  n_nb_ = out_.create_rows("/grains/n_neighbors", ResultType::kInt64, {n_});
  gamma_ = out_.create_rows("/grains/gamma", ResultType::kFloat64, {n_});
  eps_xx_ = out_.create_rows("/grains/eps_xx", ResultType::kFloat64, {n_});
  valid_ = out_.create_rows("/grains/valid", ResultType::kUInt8, {n_});
  if (tensors_) {
    F_ = out_.create_rows("/grains/F", ResultType::kFloat64, {n_, 3, 3});
    strain_ = out_.create_rows("/grains/strain", ResultType::kFloat64, {n_, 3, 3});
  }
}

void AnalysisResultWriter::append_grains(const analysis::AffineFitResult& fit) {
  if (static_cast<std::int64_t>(fit.size()) != n_)
    throw std::invalid_argument("AnalysisResultWriter: a fit of " + std::to_string(fit.size()) + " grains for a file of " +
                                std::to_string(n_));
  out_.append_rows(D2_, std::span<const double>(fit.D2));
  out_.append_rows(D_, std::span<const double>(fit.D));
  const std::vector<std::int64_t> nn(fit.n_neighbors.begin(), fit.n_neighbors.end());
  out_.append_rows(n_nb_, std::span<const std::int64_t>(nn));
  out_.append_rows(gamma_, std::span<const double>(fit.gamma));
  out_.append_rows(eps_xx_, std::span<const double>(fit.eps_xx));
  out_.append_rows(valid_, std::span<const std::uint8_t>(fit.valid));
  if (!tensors_) return;
  if (fit.affine_map.size() != fit.size() || fit.strain.size() != fit.size())
    throw std::invalid_argument("AnalysisResultWriter: the fit has no per-grain tensors (store_tensors)");
  out_.append_rows(F_, std::span<const double>(row_major_3x3(fit.affine_map)));
  out_.append_rows(strain_, std::span<const double>(row_major_3x3(fit.strain)));
}

void AnalysisResultWriter::finish(const TrajectoryAnalysisResult& result, std::span<const std::uint8_t> kinds,
                                  const nlohmann::json& analysis_parameters,
                                  const std::optional<nlohmann::json>& trajectory_parameters) {
  write_pairs(result);
  write_pdfs(result);
  write_s(result);
  write_correlation(result);
  write_macro(result, kinds);
  out_.write_json("/parameters/analysis", analysis_parameters);
  if (trajectory_parameters) out_.write_json("/parameters/trajectory", *trajectory_parameters);
  out_.set_attribute("/", "creepkit_analysis_format_version", static_cast<std::int64_t>(1));
  out_.close();
}

void AnalysisResultWriter::write_pairs(const TrajectoryAnalysisResult& res) {
  const auto& rows = res.rows;
  out_.write_vector("/pairs/frame_a", column<std::int64_t>(rows, [](const PairRow& r) { return r.frame_a; }));
  out_.write_vector("/pairs/frame_b", column<std::int64_t>(rows, [](const PairRow& r) { return r.frame_b; }));
  out_.write_vector("/pairs/step_a", column<std::int64_t>(rows, [](const PairRow& r) { return r.step_a; }));
  out_.write_vector("/pairs/step_b", column<std::int64_t>(rows, [](const PairRow& r) { return r.step_b; }));
  out_.write_vector("/pairs/t_a", column<double>(rows, [](const PairRow& r) { return r.t_a; }), "t_0");
  out_.write_vector("/pairs/t_b", column<double>(rows, [](const PairRow& r) { return r.t_b; }), "t_0");
  out_.write_vector("/pairs/t_mid", column<double>(rows, [](const PairRow& r) { return r.t_mid; }), "t_0");
  out_.write_vector("/pairs/n_neighbor_pairs", column<std::int64_t>(rows, [](const PairRow& r) { return r.n_neighbor_pairs; }));
  out_.write_vector("/pairs/w_min_half", column<double>(rows, [](const PairRow& r) { return r.r_limit; }), "d_p");
  out_.write_vector("/grains/id", res.ids);
  out_.write_vector("/stats/alpha_eps_xx", column<double>(rows, [](const PairRow& r) { return r.alpha; }));
  out_.write_vector("/stats/mean_D2", column<double>(rows, [](const PairRow& r) { return r.mean_D2; }), "d_p^2");
  out_.write_vector("/stats/mean_eps_xx", column<double>(rows, [](const PairRow& r) { return r.mean_eps_xx; }));
  out_.write_vector("/stats/std_eps_xx", column<double>(rows, [](const PairRow& r) { return r.std_eps_xx; }));
  out_.write_vector("/stats/mean_gamma", column<double>(rows, [](const PairRow& r) { return r.mean_gamma; }));
  out_.write_vector("/stats/gauss_mu", column<double>(rows, [](const PairRow& r) { return r.gauss_mu; }));
  out_.write_vector("/stats/gauss_w", column<double>(rows, [](const PairRow& r) { return r.gauss_w; }));
  out_.write_vector("/stats/rate_gamma", column<double>(rows, [](const PairRow& r) { return r.rate_gamma; }), "1/t_0");
  out_.write_vector("/stats/rate_D", column<double>(rows, [](const PairRow& r) { return r.rate_D; }), "d_p/t_0");
  out_.write_vector("/stats/rate_R", column<double>(rows, [](const PairRow& r) { return r.rate_R; }), "rad/t_0");
  out_.write_vector("/stats/rate_misorientation",
                    column<double>(rows, [](const PairRow& r) { return r.rate_misorientation; }), "rad/t_0");
  out_.write_vector("/stats/n_invalid", column<std::int64_t>(rows, [](const PairRow& r) { return r.n_invalid; }));
}

// PDFs: [P][bins] with per-pair edges [P][bins+1]; NaN rows where no histogram could be made.
void AnalysisResultWriter::write_pdfs(const TrajectoryAnalysisResult& res) {
  const auto P = static_cast<std::int64_t>(res.rows.size());
  const auto nb = static_cast<std::size_t>(res.pdf_bins);
  std::vector<double> edges(res.rows.size() * (nb + 1), kNoValue), pdf(res.rows.size() * nb, kNoValue);
  for (std::size_t k = 0; k < res.rows.size(); ++k)
    if (res.rows[k].pdf.size() == nb) {
      std::copy(res.rows[k].pdf_edges.begin(), res.rows[k].pdf_edges.end(), edges.begin() + static_cast<long>(k * (nb + 1)));
      std::copy(res.rows[k].pdf.begin(), res.rows[k].pdf.end(), pdf.begin() + static_cast<long>(k * nb));
    }
  out_.write("/stats/pdf_edges", std::span<const double>(edges), {P, static_cast<std::int64_t>(nb + 1)});
  out_.write("/stats/pdf", std::span<const double>(pdf), {P, static_cast<std::int64_t>(nb)});
}

void AnalysisResultWriter::write_s(const TrajectoryAnalysisResult& res) {
  if (!res.uniform_consecutive) {
    out_.set_attribute("/stats", "S_note", s_note_);
  } else if (!res.S.empty()) {
    out_.write_vector("/stats/S", res.S, "d_p^2");
    out_.set_attribute("/stats/S", "note", "S(t_b) = sum of mean D2 over the consecutive uniformly spaced "
                                           "intervals up to t_b; S(t_a of the first pair) = 0");
  }
  out_.set_attribute("/stats", "uniform_consecutive", static_cast<std::int64_t>(res.uniform_consecutive ? 1 : 0));
}

// Correlation on the common bins: up to the smallest w_min/2 (or r_max) over the pairs.
void AnalysisResultWriter::write_correlation(const TrajectoryAnalysisResult& res) {
  if (!has_correlation(res)) return;
  const auto P = static_cast<std::int64_t>(res.rows.size());
  out_.write_vector("/correlation/r", res.r, "d_p");
  out_.write("/correlation/C", std::span<const double>(res.C), {P, res.common_bins});
  out_.write("/correlation/pair_count", std::span<const double>(res.C_pair_count), {P, res.common_bins});
  out_.set_attribute("/correlation/pair_count", "meaning",
                     "ordered pairs (i, j), i != j, in each bin; beyond r_direct an FFT estimate (not an integer)");
  out_.write_vector("/correlation/xi", res.xi, "d_p");
  out_.write("/correlation/xi_flag", std::span<const std::uint8_t>(res.xi_flag), {P});
  out_.set_attribute("/correlation", "estimator", std::string(analysis::to_string(res.correlation)));
  out_.set_attribute("/correlation", "r_max", res.r_limit);
  out_.set_attribute("/correlation", "bin_width", res.bin_width);
  out_.set_attribute("/correlation", "r_direct", res.r_direct);
  out_.set_attribute("/correlation/xi_flag", "meaning", "1 = no zero crossing below r_max (xi = r_max)");
  out_.set_attribute("/correlation", "w_min_half", res.w_min_half);
}

// Macroscopic series over every frame, against frame 0.
void AnalysisResultWriter::write_macro(const TrajectoryAnalysisResult& res, std::span<const std::uint8_t> kinds) {
  const analysis::MacroStrainSeries& m = *res.macro;
  const auto F = static_cast<std::int64_t>(m.size());
  out_.write_vector("/macro/time", m.time, "t_0");
  out_.write_vector("/macro/step", res.macro_step);
  out_.write("/macro/strain", std::span<const double>(row_major_3x3(m.E)), {F, 3, 3});
  out_.write_vector("/macro/eps_v", m.eps_v);
  out_.write_vector("/macro/gamma", m.gamma);
  out_.write_vector("/macro/eps_xx", m.eps_xx);
  out_.write_vector("/macro/eps_transverse", m.eps_transverse);
  out_.write_vector("/macro/volume_ratio", m.volume_ratio);
  out_.write_vector("/macro/kind", std::vector<std::int64_t>(kinds.begin(), kinds.end()));
}

void write_analysis_csv(const std::filesystem::path& dir, const TrajectoryAnalysisResult& result) {
  std::filesystem::create_directories(dir);
  write_pairs_csv(dir, result);
  write_macro_csv(dir, result);
  if (has_correlation(result)) write_correlation_csv(dir, result);
  write_pdf_csv(dir, result);
}

}  // namespace creepkit::io
