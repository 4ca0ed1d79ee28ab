// creepkit.Box: core::Cell (columns of h = lattice vectors, docs/model.md §1.4) with numpy in and out.
#include "arrays.hpp"
#include "bindings.hpp"

#include "creepkit/core/cell.hpp"
#include "creepkit/core/foreign_box.hpp"

#include <pybind11/stl.h>

namespace creepkit::python {
namespace {

using core::Cell;

// (N, 3) or (3,) in, the same shape out: f applied to every row, without the GIL.
template <typename F>
py::array_t<double> per_row(Doubles x, const char* name, F f) {
  const bool single = x.ndim() == 1;
  const Doubles rows = single ? Doubles::ensure(x.reshape({py::ssize_t{1}, x.shape(0)})) : x;
  if (single && x.shape(0) != 3) bad_value(std::string(name) + ": expected 3 values or an (N, 3) array");
  const std::span<const Eigen::Vector3d> in = rows3(rows, name);
  std::vector<Eigen::Vector3d> out(in.size());
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < in.size(); ++i) out[i] = f(in[i]);
  }
  py::array_t<double> a = to_numpy(std::move(out));
  return single ? py::array_t<double>(a.reshape({py::ssize_t{3}})) : a;
}

Cell from_dimensions(const Doubles& d) {
  const std::span<const double> v = vector_of(d, "dimensions", 6, false);
  Eigen::Matrix<double, 6, 1> m;
  for (int k = 0; k < 6; ++k) m(k) = v[static_cast<std::size_t>(k)];
  return core::cell_from_dimensions(m);
}

Cell from_lammps(const Doubles& bounds, const Doubles& tilts) {
  if (bounds.ndim() != 2 || bounds.shape(0) != 3 || bounds.shape(1) != 2)
    bad_value("bounds: expected a (3, 2) array [[xlo, xhi], [ylo, yhi], [zlo, zhi]]");
  const std::span<const double> t = vector_of(tilts, "tilts", 3, false);
  Eigen::Matrix<double, 3, 2> b;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 2; ++c) b(r, c) = bounds.at(r, c);
  return core::lammps_box_from_bounds(b, Eigen::Vector3d(t[0], t[1], t[2])).cell;
}

}  // namespace

void init_box(py::module_& m) {
  py::class_<Cell>(m, "Box", R"(A periodic cell. h = [a1 a2 a3]: the COLUMNS of h are the lattice vectors [d_p];
Cartesian r = h s, lattice s = h^-1 r. Build it with one of the from_* constructors.)")
      .def_static("from_matrix", [](const Doubles& h) { return Cell::from_h(matrix3(h, "h")); }, py::arg("h"),
                  "Box from h, whose COLUMNS are the lattice vectors (kept as given).")
      .def_static("from_edges", [](const Doubles& e) { return Cell::from_edge_rows(matrix3(e, "edges")); },
                  py::arg("edges"), "Box from H5MD box/edges: the ROWS are the box vectors.")
      .def_static("from_dimensions", &from_dimensions, py::arg("dimensions"),
                  "Box from MDAnalysis's [lx, ly, lz, alpha, beta, gamma] (degrees), as triclinic_vectors builds it.")
      .def_static("from_lammps", &from_lammps, py::arg("bounds"), py::arg("tilts") = std::vector<double>{0.0, 0.0, 0.0},
                  "Box from a LAMMPS dump's ITEM: BOX BOUNDS: bounds [[xlo, xhi], [ylo, yhi], [zlo, zhi]] (the "
                  "bounding box when tilted) and tilts (xy, xz, yz).")
      .def_property_readonly("matrix", [](const Cell& c) { return matrix_to_numpy(c.h()); },
                             "h (3, 3), columns = lattice vectors [d_p]")
      .def_property_readonly("edges", [](const Cell& c) { return matrix_to_numpy(c.edge_rows()); },
                             "h^T (3, 3), rows = box vectors (H5MD layout) [d_p]")
      .def_property_readonly("inverse", [](const Cell& c) { return matrix_to_numpy(c.h_inv()); }, "h^-1 (3, 3)")
      .def_property_readonly("volume", &Cell::volume, "det h [d_p^3]")
      .def_property_readonly("widths", [](const Cell& c) {
            const Eigen::Vector3d w = c.widths();
            return to_numpy(std::vector<double>{w(0), w(1), w(2)});
          }, "perpendicular widths w_k = volume / |a_l x a_m| [d_p]")
      .def_property_readonly("min_width", &Cell::min_width, "smallest width [d_p]; every cutoff must stay below half of it")
      .def("to_lattice", [](const Cell& c, const Doubles& x) {
            return per_row(x, "x", [&c](const Eigen::Vector3d& r) { return c.to_lattice(r); });
          }, py::arg("x"), "lattice coordinates s = h^-1 x of Cartesian x, (N, 3) or (3,)")
      .def("to_cartesian", [](const Cell& c, const Doubles& s) {
            return per_row(s, "s", [&c](const Eigen::Vector3d& v) { return c.to_cartesian(v); });
          }, py::arg("s"), "Cartesian x = h s of lattice s, (N, 3) or (3,)")
      .def("wrap", [](const Cell& c, const Doubles& x) {
            return per_row(x, "x", [&c](const Eigen::Vector3d& r) { return c.to_cartesian(Cell::wrap(c.to_lattice(r))); });
          }, py::arg("x"), "Cartesian x wrapped into the cell: h (s - floor(s)), s = h^-1 x")
      .def("minimum_image", [](const Cell& c, const Doubles& d) {
            return per_row(d, "d", [&c](const Eigen::Vector3d& v) { return c.min_image(c.to_lattice(v)); });
          }, py::arg("d"), "minimum image h (ds - round(ds)), ds = h^-1 d, of Cartesian separations d; the "
                           "true shortest image wherever the result is shorter than min_width / 2")
      .def("__eq__", [](const Cell& a, const Cell& b) { return a == b; })
      .def("__repr__", [](const Cell& c) { return "creepkit.Box(" + c.describe() + ")"; });
}

}  // namespace creepkit::python
