// Neighbours and the per-grain affine fit (docs/model.md §7.1–§7.2) on numpy arrays: creepkit.Neighbors,
// creepkit.neighbors_within, creepkit.neighbors_from_pairs, creepkit.affine_fit.
#include "arrays.hpp"
#include "bindings.hpp"

#include "creepkit/analysis/affine_fit.hpp"
#include "creepkit/analysis/neighborhoods.hpp"
#include "creepkit/core/cell.hpp"

#include <array>

namespace creepkit::python {
namespace {

using analysis::Neighborhoods;

struct AffineFit {
  py::object F, strain, D2, D, gamma, eps_xx, n_neighbors, valid;
  std::int64_t n_invalid = 0;
};

// s^u = h^-1 r + image, as core::Frame::unwrapped_lattice() forms it.
std::vector<Eigen::Vector3d> lattice_of(const core::Cell& cell, std::span<const Eigen::Vector3d> r,
                                        const std::vector<Eigen::Vector3i>& image) {
  std::vector<Eigen::Vector3d> s(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) {
    s[i] = cell.to_lattice(r[i]);
    if (!image.empty()) s[i] += image[i].cast<double>();
  }
  return s;
}

Neighborhoods from_pairs(std::size_t n, const py::object& obj) {
  const auto a = py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() != 2 || a.shape(1) != 2) bad_value("neighbors: expected an (M, 2) integer array of index pairs");
  const std::span<const std::array<std::int32_t, 2>> pairs(reinterpret_cast<const std::array<std::int32_t, 2>*>(a.data()),
                                                           static_cast<std::size_t>(a.shape(0)));
  py::gil_scoped_release release;
  return analysis::neighborhoods_from_pairs(n, pairs);
}

py::array_t<std::int32_t> pairs_of(const Neighborhoods& nl) {
  std::vector<std::int32_t> p;
  p.reserve(nl.index.size());
  for (std::size_t i = 0; i < nl.size(); ++i)
    for (std::int32_t j : nl.row(i))
      if (static_cast<std::size_t>(j) > i) {
        p.push_back(static_cast<std::int32_t>(i));
        p.push_back(j);
      }
  const auto m = static_cast<py::ssize_t>(p.size() / 2);
  return to_numpy(std::move(p), {m, 2});
}

AffineFit affine_fit(const core::Cell& box_a, const Doubles& positions_a, const core::Cell& box_b,
                     const Doubles& positions_b, const py::object& cutoff, const py::object& neighbors,
                     const py::object& images_a, const py::object& images_b, bool tensors) {
  const std::span<const Eigen::Vector3d> ra = rows3(positions_a, "positions_a");
  const std::span<const Eigen::Vector3d> rb = rows3(positions_b, "positions_b");
  if (ra.size() != rb.size())
    bad_value("positions_a and positions_b: " + std::to_string(ra.size()) + " and " + std::to_string(rb.size()) +
              " grains, must be the same grains in the same order");
  const std::vector<Eigen::Vector3i> ia = images_of(images_a, ra.size(), "images_a");
  const std::vector<Eigen::Vector3i> ib = images_of(images_b, rb.size(), "images_b");
  if (cutoff.is_none() == neighbors.is_none()) bad_value("affine_fit: give exactly one of cutoff= and neighbors=");
  Neighborhoods own;
  const Neighborhoods* nl = nullptr;
  if (!neighbors.is_none()) {
    if (py::isinstance<Neighborhoods>(neighbors)) {
      nl = &neighbors.cast<const Neighborhoods&>();
    } else {
      own = from_pairs(ra.size(), neighbors);
      nl = &own;
    }
    if (nl->size() != ra.size())
      bad_value("neighbors: a list of " + std::to_string(nl->size()) + " grains for " + std::to_string(ra.size()));
  }
  const double rc = cutoff.is_none() ? 0.0 : cutoff.cast<double>();
  analysis::AffineFitResult fit;
  {
    py::gil_scoped_release release;
    const std::vector<Eigen::Vector3d> sa = lattice_of(box_a, ra, ia), sb = lattice_of(box_b, rb, ib);
    if (!nl) {
      own = analysis::neighbors_within(box_a, sa, rc);
      nl = &own;
    }
    analysis::AffineFitOptions options;
    options.store_tensors = tensors;
    fit = analysis::fit_affine(*nl, box_a, sa, box_b, sb, options);
  }
  AffineFit out;
  const auto n = static_cast<py::ssize_t>(fit.size());
  out.F = tensors ? py::object(to_numpy(std::move(fit.affine_map))) : py::object(py::none());
  out.strain = tensors ? py::object(to_numpy(std::move(fit.strain))) : py::object(py::none());
  out.D2 = to_numpy(std::move(fit.D2), {n});
  out.D = to_numpy(std::move(fit.D), {n});
  out.gamma = to_numpy(std::move(fit.gamma), {n});
  out.eps_xx = to_numpy(std::move(fit.eps_xx), {n});
  out.n_neighbors = to_numpy(std::move(fit.n_neighbors), {n});
  out.valid = to_numpy(std::move(fit.valid), {n});
  out.n_invalid = fit.n_invalid;
  return out;
}

}  // namespace

void init_affine(py::module_& m) {
  py::class_<Neighborhoods>(m, "Neighbors", R"(A full neighbour list (CSR): every pair {i, j} in row i and row j,
rows sorted. Build it with neighbors_within() or neighbors_from_pairs(); pass it to affine_fit(neighbors=).)")
      .def("__len__", &Neighborhoods::size)
      .def_property_readonly("offset", [](const py::object& self) {
            const auto& nl = self.cast<const Neighborhoods&>();
            return py::array_t<std::int64_t>({static_cast<py::ssize_t>(nl.offset.size())}, nl.offset.data(), self);
          }, "(N + 1,) row offsets into index (a view)")
      .def_property_readonly("index", [](const py::object& self) {
            const auto& nl = self.cast<const Neighborhoods&>();
            return py::array_t<std::int32_t>({static_cast<py::ssize_t>(nl.index.size())}, nl.index.data(), self);
          }, "neighbour indices, row after row (a view)")
      .def_property_readonly("pair_count", &Neighborhoods::pair_count, "unordered pairs")
      .def("count", [](const Neighborhoods& nl) {
            std::vector<std::int64_t> c(nl.size());
            for (std::size_t i = 0; i < nl.size(); ++i) c[i] = nl.count(i);
            return to_numpy(std::move(c));
          }, "neighbours per grain (N,)")
      .def("pairs", &pairs_of, "the unordered pairs as an (M, 2) array, i < j");

  m.def("neighbors_within", [](const core::Cell& box, const Doubles& positions, double cutoff) {
        const std::span<const Eigen::Vector3d> r = rows3(positions, "positions");
        py::gil_scoped_release release;
        return analysis::neighbors_within(box, lattice_of(box, r, {}), cutoff);
      }, py::arg("box"), py::arg("positions"), py::arg("cutoff"),
      "All pairs closer than cutoff [d_p] (minimum image; 0 < cutoff < box.min_width / 2).");
  m.def("neighbors_from_pairs", [](std::size_t n, const py::object& pairs) { return from_pairs(n, pairs); },
        py::arg("n"), py::arg("pairs"), "A neighbour list of n grains from an (M, 2) array of index pairs.");

  py::class_<AffineFit>(m, "AffineFit", "Per-grain affine maps, D2 and strains (ascending input order).")
      .def_readonly("F", &AffineFit::F, "(N, 3, 3) best-fit affine maps F_i (None with tensors=False)")
      .def_readonly("strain", &AffineFit::strain, "(N, 3, 3) Green-Lagrange strains (F^T F - I)/2")
      .def_readonly("D2", &AffineFit::D2, "(N,) non-affine residual D2_i [d_p^2]")
      .def_readonly("D", &AffineFit::D, "(N,) sqrt(D2_i) [d_p]")
      .def_readonly("gamma", &AffineFit::gamma, "(N,) deviatoric strain invariant sqrt(3/2 e:e)")
      .def_readonly("eps_xx", &AffineFit::eps_xx, "(N,) strain xx (negative = shortened along x)")
      .def_readonly("n_neighbors", &AffineFit::n_neighbors, "(N,) neighbours used")
      .def_readonly("valid", &AffineFit::valid, "(N,) 1 = valid fit; invalid grains are NaN")
      .def_readonly("n_invalid", &AffineFit::n_invalid);

  m.def("affine_fit", &affine_fit, py::arg("box_a"), py::arg("positions_a"), py::arg("box_b"), py::arg("positions_b"),
        py::kw_only(), py::arg("cutoff") = py::none(), py::arg("neighbors") = py::none(),
        py::arg("images_a") = py::none(), py::arg("images_b") = py::none(), py::arg("tensors") = true,
        R"(Falk-Langer fit of every grain between t_a and t_b (docs/model.md §7.2).
positions_*: (N, 3) Cartesian [d_p], unwrapped, or wrapped with images_* (N, 3) integer counters; the same
grains in the same order. Neighbours fixed at t_a: all grains within cutoff [d_p], or neighbors= (an
(M, 2) array of index pairs or a Neighbors). Returns an AffineFit.)");
}

}  // namespace creepkit::python
