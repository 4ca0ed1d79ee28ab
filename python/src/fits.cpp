// Statistics and fits of per-grain and per-pair series (docs/model.md §7.3–§7.8): creepkit.non_gaussian,
// creepkit.density_histogram, creepkit.gaussian_fit, creepkit.creep_law_fit, creepkit.cumulative_nonaffine.
#include "arrays.hpp"
#include "bindings.hpp"

#include "creepkit/analysis/creep_fit.hpp"
#include "creepkit/analysis/cumulative_nonaffine.hpp"
#include "creepkit/analysis/density_histogram.hpp"
#include "creepkit/analysis/gaussian_fit.hpp"
#include "creepkit/analysis/statistics.hpp"

namespace creepkit::python {
namespace {

using analysis::DensityHistogram;

py::dict params_dict(const analysis::CreepLawParams& p) {
  py::dict d;
  d["gamma0"] = p.gamma0;
  d["tau1"] = p.tau1;
  d["gamma1"] = p.gamma1;
  d["tau2"] = p.tau2;
  return d;
}

py::dict creep_law_fit(const Doubles& t, const Doubles& gamma) {
  const std::span<const double> tv = vector_of(t, "t", -1, false);
  const std::span<const double> gv = vector_of(gamma, "gamma", -1, false);
  analysis::CreepLawResult r;
  {
    py::gil_scoped_release release;
    r = analysis::fit_creep_law_with_r2(tv, gv);
  }
  py::dict d;
  d["params"] = params_dict(r.fit.params);
  d["std_error"] = params_dict(r.fit.std_error);
  d["initial"] = params_dict(r.fit.initial);
  d["rms"] = r.fit.rms;
  d["r2"] = r.r2;
  d["converged"] = r.fit.converged;
  d["resolved"] = r.fit.resolved;
  d["iterations"] = r.fit.iterations;
  d["n"] = r.n;
  d["t_min"] = r.t_min;
  d["t_max"] = r.t_max;
  return d;
}

}  // namespace

void init_fits(py::module_& m) {
  m.def("non_gaussian", [](const Doubles& x, const py::object& valid) {
        const std::span<const double> v = vector_of(x, "x", -1, false);
        const std::vector<std::uint8_t> mask = mask_of(valid, v.size(), "valid");
        return analysis::non_gaussian_alpha(v, mask);
      }, py::arg("x"), py::arg("valid") = py::none(),
      "Non-Gaussian parameter <y^4>/(3<y^2>^2) - 1, y = x - <x>, over the valid entries (NaN allowed where not valid).");

  py::class_<DensityHistogram>(m, "DensityHistogram", "A histogram as a probability density (docs/model.md §7.4).")
      .def_property_readonly("edges", [](const DensityHistogram& h) { return to_numpy(std::vector<double>(h.edges)); })
      .def_property_readonly("density", [](const DensityHistogram& h) { return to_numpy(std::vector<double>(h.density)); })
      .def_property_readonly("count", [](const DensityHistogram& h) { return to_numpy(std::vector<std::int64_t>(h.count)); })
      .def_property_readonly("centres", [](const DensityHistogram& h) {
        std::vector<double> c(h.bins());
        for (std::size_t b = 0; b < c.size(); ++b) c[b] = h.centre(b);
        return to_numpy(std::move(c));
      })
      .def_readonly("mean", &DensityHistogram::mean)
      .def_readonly("std", &DensityHistogram::std)
      .def_readonly("n", &DensityHistogram::n)
      .def_readonly("n_outside", &DensityHistogram::n_outside);
  m.def("density_histogram", [](const Doubles& x, int bins, const py::object& valid, double half_width) {
        const std::span<const double> v = vector_of(x, "x", -1, false);
        const std::vector<std::uint8_t> mask = mask_of(valid, v.size(), "valid");
        return analysis::density_histogram(v, mask, bins, half_width);
      }, py::arg("x"), py::arg("bins") = 60, py::kw_only(), py::arg("valid") = py::none(), py::arg("half_width") = 5.0,
      "Density histogram of x over [m - k s, m + k s] (k = half_width), normalised by all valid entries.");

  py::class_<analysis::GaussianFit>(m, "GaussianFit", "p(x) = exp(-(x-mu)^2/(2w^2))/(sqrt(2 pi) w)")
      .def_readonly("mu", &analysis::GaussianFit::mu)
      .def_readonly("w", &analysis::GaussianFit::w)
      .def_readonly("converged", &analysis::GaussianFit::converged)
      .def_readonly("iterations", &analysis::GaussianFit::iterations)
      .def_readonly("rms", &analysis::GaussianFit::rms)
      .def("density", [](const analysis::GaussianFit& g, const Doubles& x) {
        const std::span<const double> v = vector_of(x, "x");
        std::vector<double> p(v.size());
        for (std::size_t k = 0; k < v.size(); ++k) p[k] = analysis::gaussian_density(v[k], g.mu, g.w);
        return to_numpy(std::move(p));
      }, py::arg("x"), "the fitted density at x");
  m.def("gaussian_fit", &analysis::fit_gaussian, py::arg("histogram"),
        "Levenberg-Marquardt fit of a Gaussian to a DensityHistogram (weights 1/max(count, 1)).");

  m.def("creep_law_fit", &creep_law_fit, py::arg("t"), py::arg("gamma"),
        R"(Fit of gamma(t) = gamma0 (1 - exp(-t/tau1)) + gamma1 ln(t/tau2 + 1) (the paper's Eq. 3).
Returns a dict: params and std_error (dicts gamma0, tau1, gamma1, tau2), initial, rms, r2, converged,
resolved, iterations, n, t_min, t_max.)");
  m.def("cumulative_nonaffine", [](const Doubles& t, const Doubles& mean_d2, double rel_tol) {
        return to_numpy(analysis::cumulative_nonaffine(vector_of(t, "t", -1, false), vector_of(mean_d2, "mean_d2", -1, false),
                                                       rel_tol));
      }, py::arg("t"), py::arg("mean_d2"), py::arg("rel_tol") = 1e-6,
      "S(t_k) = S(t_k-1) + <D2>(t_k-1, t_k), S(t_0) = 0, on uniformly spaced times t (K+1) and interval means (K).");
}

}  // namespace creepkit::python
