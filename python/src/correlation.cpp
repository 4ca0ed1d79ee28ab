// creepkit.correlation: the spatial autocorrelation C(r) of a per-grain field and its correlation length
// (docs/model.md §7.5) by the library's estimators.
#include "arrays.hpp"
#include "bindings.hpp"

#include "creepkit/analysis/correlation_direct.hpp"
#include "creepkit/analysis/correlation_fft.hpp"
#include "creepkit/analysis/radial_bins.hpp"

#include <string>

namespace creepkit::python {
namespace {

using analysis::CorrelationResult;

CorrelationResult correlation(const core::Cell& box, const Doubles& positions, const Doubles& values,
                              const py::object& valid, double bin_width, const py::object& r_max,
                              const std::string& method, double grid_spacing, double r_direct) {
  if (method != "hybrid" && method != "fft" && method != "direct")
    bad_value("method " + method + ": must be hybrid (FFT grid with a direct near field), fft or direct");
  const std::span<const Eigen::Vector3d> r = rows3(positions, "positions");
  const std::span<const double> v = vector_of(values, "values", static_cast<py::ssize_t>(r.size()), false);
  const std::vector<std::uint8_t> mask = mask_of(valid, r.size(), "valid");
  const double rmax = r_max.is_none() ? analysis::max_correlation_radius(box) : r_max.cast<double>();
  py::gil_scoped_release release;
  std::vector<Eigen::Vector3d> s(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) s[i] = box.to_lattice(r[i]);
  const analysis::RadialBins bins = analysis::make_radial_bins(bin_width, rmax);
  if (method == "direct") return analysis::correlation_direct(box, s, v, mask, bins);
  analysis::CorrelationFft fft(analysis::fft_grid_size(box, grid_spacing), bins, method == "fft" ? 0.0 : r_direct);
  return fft.compute(box, s, v, mask);
}

}  // namespace

void init_correlation(py::module_& m) {
  py::class_<CorrelationResult>(m, "Correlation", "C(r) on bins of equal width and its first zero crossing xi.")
      .def_property_readonly("r", [](const CorrelationResult& c) { return to_numpy(std::vector<double>(c.r)); },
                             "bin centres [d_p]")
      .def_property_readonly("C", [](const CorrelationResult& c) { return to_numpy(std::vector<double>(c.C)); },
                             "C per bin; NaN for a bin without pairs")
      .def_property_readonly("pair_count", [](const CorrelationResult& c) { return to_numpy(std::vector<double>(c.pair_count)); })
      .def_property_readonly("direct", [](const CorrelationResult& c) { return to_numpy(std::vector<std::uint8_t>(c.direct)); },
                             "1 where the bin came from the direct pair sum")
      .def_readonly("xi", &CorrelationResult::xi, "first zero crossing [d_p] (= r_max when none)")
      .def_readonly("xi_found", &CorrelationResult::xi_found)
      .def_readonly("r_max", &CorrelationResult::r_max)
      .def_readonly("mean", &CorrelationResult::mean)
      .def_readonly("mean_square", &CorrelationResult::mean_square)
      .def_readonly("n_valid", &CorrelationResult::n_valid);
  m.def("correlation", &correlation, py::arg("box"), py::arg("positions"), py::arg("values"), py::kw_only(),
        py::arg("valid") = py::none(), py::arg("bin_width") = 0.25, py::arg("r_max") = py::none(),
        py::arg("method") = "hybrid", py::arg("grid_spacing") = 0.125, py::arg("r_direct") = 4.0,
        R"(C(r) = (<v_i v_j>_{|d_ij| in bin} - <v>^2) / (<v^2> - <v>^2) over valid grains, minimum image in box
(the paper's Eq. 4). positions (N, 3) Cartesian [d_p], any wrapping; values (N,). r_max: default
box.min_width / 2. method: hybrid (FFT grid of spacing <= grid_spacing, exact pair sum below r_direct),
fft (grid only) or direct (exact pair sum, O(N^2)).)");
}

}  // namespace creepkit::python
