// creepkit._analyze: the whole creepkit-analyze pipeline (analysis::TrajectoryAnalysis, pairs planned by
// analysis::plan_pairs) on an opened file or on frames handed in from Python (an MDAnalysis Universe,
// creepkit/__init__.py), returning the result groups of docs/analysis-output.md as dicts of arrays and,
// with output=, writing the same HDF5 file (io::AnalysisResultWriter).
#include "arrays.hpp"
#include "frames.hpp"

#include "creepkit/analysis/pair_plan.hpp"
#include "creepkit/analysis/trajectory_analysis.hpp"
#include "creepkit/core/unwrap.hpp"
#include "creepkit/io/analysis_result_writer.hpp"
#include "creepkit/version.hpp"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <nlohmann/json.hpp>

#include <optional>

namespace creepkit::python {
namespace {

using analysis::PairRow;
using analysis::TrajectoryAnalysisResult;

// Where the frames come from: a file reader, or a Python sequence of creepkit.Frame with times and kinds.
class FrameSource {
 public:
  explicit FrameSource(const py::object& source) : obj_(source) {
    if (py::isinstance<Trajectory>(source)) {
      reader_ = source.cast<Trajectory&>().reader.get();
      times_ = reader_->times();
      kinds_ = reader_->kinds();
      warnings_ = reader_->warnings();
      return;
    }
    const py::ssize_t n = py::len(source);
    times_ = source.attr("times").cast<std::vector<double>>();
    kinds_.assign(static_cast<std::size_t>(n), 0);
    if (static_cast<py::ssize_t>(times_.size()) != n) bad_value("frame source: times and frames differ in number");
  }
  std::int64_t n_frames() const { return static_cast<std::int64_t>(times_.size()); }
  bool has_contacts() const { return reader_ ? reader_->has_contacts() : obj_.attr("has_contacts").cast<bool>(); }
  bool unwrapped_by_minimum_image() const { return reader_ ? reader_->unwrapped_by_minimum_image() : unwrapped_; }
  const std::vector<double>& times() const { return times_; }
  const std::vector<std::uint8_t>& kinds() const { return kinds_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  std::optional<nlohmann::json> parameters() const { return reader_ ? reader_->parameters() : std::nullopt; }

  /// Frame k (in order 0, 1, …); called with the GIL held.
  core::Frame read(std::int64_t k) {
    if (reader_) {
      py::gil_scoped_release release;
      return file_call([&] { return reader_->read_frame(k); });
    }
    core::Frame f = obj_[py::int_(k)].cast<core::Frame>();
    if (!f.has_image()) unwrap(k, f);
    return f;
  }

 private:
  // Image counters of frames stored without them, by the minimum image between consecutive frames.
  void unwrap(std::int64_t k, core::Frame& f) {
    std::vector<Eigen::Vector3d> s(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) s[i] = f.cell.to_lattice(f.position[i]);
    if (k == 0 || prev_s_.size() != s.size()) {
      f.image.assign(f.size(), Eigen::Vector3i::Zero());
    } else {
      core::UnwrapResult u = core::unwrap_images(prev_s_, prev_image_, s, f.cell);
      if (u.failure)
        bad_value("frame " + std::to_string(k) + ": grain id " + std::to_string(f.id[u.failure->grain]) + " " +
                  u.failure->problem);
      f.image = std::move(u.image);
      unwrapped_ = true;
    }
    prev_s_ = std::move(s);
    prev_image_ = f.image;
  }

  py::object obj_;
  io::TrajectoryReader* reader_ = nullptr;
  std::vector<double> times_;
  std::vector<std::uint8_t> kinds_;
  std::vector<std::string> warnings_;
  std::vector<Eigen::Vector3d> prev_s_;
  std::vector<Eigen::Vector3i> prev_image_;
  bool unwrapped_ = false;
};

struct Request {
  std::string neighbors, correlation;
  double cutoff = 0.0, grid_spacing = 0.125, bin_width = 0.25, r_direct = 4.0, r_max = 0.0;
  int pdf_bins = 60;
  bool tensors = true;
  analysis::PairPlanRequest plan;
};

analysis::TrajectoryAnalysisOptions options_of(const Request& r) {
  const std::optional<analysis::NeighborSource> neighbors = analysis::neighbor_source_from(r.neighbors);
  if (!neighbors) bad_value("neighbors " + r.neighbors + ": must be contacts or cutoff");
  const std::optional<analysis::CorrelationEstimator> correlation = analysis::correlation_estimator_from(r.correlation);
  if (!correlation) bad_value("correlation " + r.correlation + ": must be fft, direct or none");
  analysis::TrajectoryAnalysisOptions a;
  a.neighbors = *neighbors;
  a.cutoff = r.cutoff;
  a.correlation = *correlation;
  a.grid_spacing = r.grid_spacing;
  a.bin_width = r.bin_width;
  a.r_direct = r.r_direct;
  a.r_max = r.r_max;
  a.pdf_bins = r.pdf_bins;
  a.tensors = r.tensors;
  return a;
}

// The per-grain [P][N] datasets, filled pair by pair (the fit's buffers are reused by the analysis).
struct GrainTable {
  std::size_t n = 0, p = 0;
  bool tensors = true;
  std::vector<double> D2, D, gamma, eps_xx, F, strain;
  std::vector<std::int64_t> n_neighbors;
  std::vector<std::uint8_t> valid;

  void append(const analysis::AffineFitResult& fit) {
    D2.insert(D2.end(), fit.D2.begin(), fit.D2.end());
    D.insert(D.end(), fit.D.begin(), fit.D.end());
    gamma.insert(gamma.end(), fit.gamma.begin(), fit.gamma.end());
    eps_xx.insert(eps_xx.end(), fit.eps_xx.begin(), fit.eps_xx.end());
    n_neighbors.insert(n_neighbors.end(), fit.n_neighbors.begin(), fit.n_neighbors.end());
    valid.insert(valid.end(), fit.valid.begin(), fit.valid.end());
    if (tensors) {
      append_row_major(F, fit.affine_map);
      append_row_major(strain, fit.strain);
    }
    ++p;
  }
  static void append_row_major(std::vector<double>& out, const std::vector<Eigen::Matrix3d>& m) {
    for (const auto& x : m)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out.push_back(x(r, c));
  }
};

template <typename T, typename Get>
py::array_t<T> column(const std::vector<PairRow>& rows, Get get) {
  std::vector<T> v;
  for (const PairRow& r : rows) v.push_back(static_cast<T>(get(r)));
  return to_numpy(std::move(v));
}
#define CREEPKIT_COLUMN(T, field) column<T>(res.rows, [](const PairRow& r) { return r.field; })

py::dict grains_group(GrainTable&& g, const TrajectoryAnalysisResult& res) {
  const auto P = static_cast<py::ssize_t>(g.p), N = static_cast<py::ssize_t>(g.n);
  py::dict d;
  d["id"] = to_numpy(std::vector<std::int64_t>(res.ids));
  d["D2"] = to_numpy(std::move(g.D2), {P, N});
  d["D"] = to_numpy(std::move(g.D), {P, N});
  d["n_neighbors"] = to_numpy(std::move(g.n_neighbors), {P, N});
  d["gamma"] = to_numpy(std::move(g.gamma), {P, N});
  d["eps_xx"] = to_numpy(std::move(g.eps_xx), {P, N});
  d["valid"] = to_numpy(std::move(g.valid), {P, N});
  if (g.tensors) {
    d["F"] = to_numpy(std::move(g.F), {P, N, 3, 3});
    d["strain"] = to_numpy(std::move(g.strain), {P, N, 3, 3});
  }
  return d;
}

py::dict pairs_group(const TrajectoryAnalysisResult& res) {
  py::dict d;
  d["frame_a"] = CREEPKIT_COLUMN(std::int64_t, frame_a);
  d["frame_b"] = CREEPKIT_COLUMN(std::int64_t, frame_b);
  d["step_a"] = CREEPKIT_COLUMN(std::int64_t, step_a);
  d["step_b"] = CREEPKIT_COLUMN(std::int64_t, step_b);
  d["t_a"] = CREEPKIT_COLUMN(double, t_a);
  d["t_b"] = CREEPKIT_COLUMN(double, t_b);
  d["t_mid"] = CREEPKIT_COLUMN(double, t_mid);
  d["n_neighbor_pairs"] = CREEPKIT_COLUMN(std::int64_t, n_neighbor_pairs);
  d["w_min_half"] = CREEPKIT_COLUMN(double, r_limit);
  return d;
}

py::dict stats_group(const TrajectoryAnalysisResult& res) {
  py::dict d;
  d["n_invalid"] = CREEPKIT_COLUMN(std::int64_t, n_invalid);
  d["mean_D2"] = CREEPKIT_COLUMN(double, mean_D2);
  d["mean_gamma"] = CREEPKIT_COLUMN(double, mean_gamma);
  d["mean_eps_xx"] = CREEPKIT_COLUMN(double, mean_eps_xx);
  d["std_eps_xx"] = CREEPKIT_COLUMN(double, std_eps_xx);
  d["alpha_eps_xx"] = CREEPKIT_COLUMN(double, alpha);
  d["gauss_mu"] = CREEPKIT_COLUMN(double, gauss_mu);
  d["gauss_w"] = CREEPKIT_COLUMN(double, gauss_w);
  d["rate_gamma"] = CREEPKIT_COLUMN(double, rate_gamma);
  d["rate_D"] = CREEPKIT_COLUMN(double, rate_D);
  d["rate_R"] = CREEPKIT_COLUMN(double, rate_R);
  d["rate_misorientation"] = CREEPKIT_COLUMN(double, rate_misorientation);
  // PDFs [P][bins], edges [P][bins+1]; NaN rows where no histogram could be made (as the result file).
  const auto P = res.rows.size(), nb = static_cast<std::size_t>(res.pdf_bins);
  std::vector<double> edges(P * (nb + 1), analysis::kNoValue), pdf(P * nb, analysis::kNoValue);
  for (std::size_t k = 0; k < P; ++k)
    if (res.rows[k].pdf.size() == nb) {
      std::copy(res.rows[k].pdf_edges.begin(), res.rows[k].pdf_edges.end(), edges.begin() + static_cast<long>(k * (nb + 1)));
      std::copy(res.rows[k].pdf.begin(), res.rows[k].pdf.end(), pdf.begin() + static_cast<long>(k * nb));
    }
  const auto sP = static_cast<py::ssize_t>(P), snb = static_cast<py::ssize_t>(nb);
  d["pdf_edges"] = to_numpy(std::move(edges), {sP, snb + 1});
  d["pdf"] = to_numpy(std::move(pdf), {sP, snb});
  if (res.uniform_consecutive && !res.S.empty()) d["S"] = to_numpy(std::vector<double>(res.S));
  d["uniform_consecutive"] = res.uniform_consecutive;
  return d;
}
#undef CREEPKIT_COLUMN

py::object correlation_group(const TrajectoryAnalysisResult& res) {
  if (res.correlation == analysis::CorrelationEstimator::kNone) return py::none();
  py::dict d;
  d["r"] = to_numpy(std::vector<double>(res.r));
  d["C"] = to_numpy(std::vector<double>(res.C), {static_cast<py::ssize_t>(res.rows.size()), res.common_bins});
  d["pair_count"] = to_numpy(std::vector<double>(res.C_pair_count), {static_cast<py::ssize_t>(res.rows.size()), res.common_bins});
  d["xi"] = to_numpy(std::vector<double>(res.xi));
  d["xi_flag"] = to_numpy(std::vector<std::uint8_t>(res.xi_flag));
  d["estimator"] = analysis::to_string(res.correlation);
  d["r_max"] = res.r_limit;
  d["bin_width"] = res.bin_width;
  d["r_direct"] = res.r_direct;
  d["w_min_half"] = res.w_min_half;
  return d;
}

py::dict macro_group(const TrajectoryAnalysisResult& res, const std::vector<std::uint8_t>& kinds) {
  const analysis::MacroStrainSeries& m = *res.macro;
  std::vector<double> E;
  GrainTable::append_row_major(E, m.E);
  py::dict d;
  d["time"] = to_numpy(std::vector<double>(m.time));
  d["step"] = to_numpy(std::vector<std::int64_t>(res.macro_step));
  d["strain"] = to_numpy(std::move(E), {static_cast<py::ssize_t>(m.size()), 3, 3});
  d["eps_v"] = to_numpy(std::vector<double>(m.eps_v));
  d["gamma"] = to_numpy(std::vector<double>(m.gamma));
  d["eps_xx"] = to_numpy(std::vector<double>(m.eps_xx));
  d["eps_transverse"] = to_numpy(std::vector<double>(m.eps_transverse));
  d["volume_ratio"] = to_numpy(std::vector<double>(m.volume_ratio));
  d["kind"] = to_numpy(std::vector<std::int64_t>(kinds.begin(), kinds.end()));
  return d;
}

nlohmann::json provenance(const Request& r, const std::string& input, const FrameSource& src,
                          const std::vector<std::string>& warnings) {
  return {{"creepkit_version", kVersion},
          {"git_commit", kGitCommit},
          {"command_line", "creepkit.analyze (Python module)"},
          {"input", input},
          {"neighbors", r.neighbors},
          {"cutoff", r.cutoff},
          {"pairs", r.plan.t_a ? "times" : r.plan.pairs},
          {"frames", r.plan.frames},
          {"reference", r.plan.reference},
          {"correlation", r.correlation},
          {"grid_spacing", r.grid_spacing},
          {"bin_width", r.bin_width},
          {"r_direct", r.r_direct},
          {"r_max", r.r_max},
          {"pdf_bins", r.pdf_bins},
          {"unwrapped_by_minimum_image", src.unwrapped_by_minimum_image()},
          {"warnings", warnings}};
}

py::dict analyze(const py::object& source, const Request& rq, const std::string& input,
                 const std::optional<std::filesystem::path>& output) {
  analysis::TrajectoryAnalysisOptions options = options_of(rq);
  FrameSource src(source);
  std::vector<analysis::FramePair> pairs;
  try {
    pairs = analysis::plan_pairs(rq.plan, src.times(), src.kinds());
  } catch (const std::invalid_argument& e) {
    bad_value(input + ": " + e.what());
  }
  options.uniform_consecutive =
      !rq.plan.t_a && rq.plan.pairs == "consecutive" && analysis::uniformly_spaced(pairs, src.times());
  if (rq.neighbors == "contacts" && !src.has_contacts())
    bad_value(input + ": the trajectory stores no contacts; use neighbors=\"cutoff\" with cutoff=R");
  analysis::TrajectoryAnalysis job(pairs, options);
  std::optional<io::AnalysisResultWriter> out;
  GrainTable grains;
  grains.tensors = rq.tensors;
  const auto sink = [&](const PairRow&, const analysis::AffineFitResult& fit) {
    grains.n = fit.size();
    grains.append(fit);
    if (out) file_call([&] { out->append_grains(fit); });
  };
  for (std::int64_t k = 0; k < src.n_frames(); ++k) {
    core::Frame frame = src.read(k);
    if (k == 0 && output)
      file_call([&] { out.emplace(*output, static_cast<std::int64_t>(frame.size()), rq.tensors); });
    py::gil_scoped_release release;
    try {
      job.add_frame(std::move(frame), sink);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(input + ": " + e.what());
    }
  }
  TrajectoryAnalysisResult res = job.finish();
  std::vector<std::string> warnings = src.warnings();
  warnings.insert(warnings.end(), res.warnings.begin(), res.warnings.end());
  if (out) file_call([&] { out->finish(res, src.kinds(), provenance(rq, input, src, warnings), src.parameters()); });
  py::dict d;
  d["grains"] = grains_group(std::move(grains), res);
  d["pairs"] = pairs_group(res);
  d["stats"] = stats_group(res);
  d["correlation"] = correlation_group(res);
  d["macro"] = macro_group(res, src.kinds());
  d["warnings"] = warnings;
  d["mean_invalid"] = res.mean_invalid;
  return d;
}

}  // namespace

void init_analyze(py::module_& m) {
  m.def("_analyze", [](const py::object& source, const std::string& input, const std::string& neighbors, double cutoff,
                       const std::string& pairs, std::int64_t reference, const std::string& frames,
                       std::optional<double> t_a, std::vector<double> t_b, const std::string& correlation,
                       double grid_spacing, double bin_width, double r_direct, double r_max, int pdf_bins, bool tensors,
                       const std::optional<std::filesystem::path>& output) {
        Request rq{neighbors, correlation, cutoff, grid_spacing, bin_width, r_direct, r_max, pdf_bins, tensors,
                   analysis::PairPlanRequest{frames, pairs, reference, t_a, std::move(t_b)}};
        return analyze(source, rq, input, output);
      }, py::arg("source"), py::arg("input"), py::arg("neighbors"), py::arg("cutoff"), py::arg("pairs"),
      py::arg("reference"), py::arg("frames"), py::arg("t_a"), py::arg("t_b"), py::arg("correlation"),
      py::arg("grid_spacing"), py::arg("bin_width"), py::arg("r_direct"), py::arg("r_max"), py::arg("pdf_bins"),
      py::arg("tensors"), py::arg("output"), "creepkit.analyze() without its defaults (creepkit/__init__.py).");
}

}  // namespace creepkit::python
