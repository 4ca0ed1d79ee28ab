#pragma once
// numpy arrays in and out of the binding. In: float64 C-contiguous arrays are used in place (a view as
// Eigen vectors); anything else (float32, strided, lists) is converted once by pybind11. Every input is
// checked for its shape and for finite values, and a bad one raises ValueError naming the argument. Out:
// std::vectors are moved into the array they back (a capsule owns them): no copy.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace creepkit::python {

namespace py = pybind11;

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Int64s = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "Eigen::Vector3d must be three packed doubles");
static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(int), "Eigen::Vector3i must be three packed ints");

/// ValueError(message).
[[noreturn]] void bad_value(const std::string& message);

/// An (N, 3) array of finite numbers as N vectors (a view of `a`, which must outlive it).
std::span<const Eigen::Vector3d> rows3(const Doubles& a, const char* name);
/// A 1-D array of finite numbers (a view). `size` ≥ 0: its required length.
std::span<const double> vector_of(const Doubles& a, const char* name, py::ssize_t size = -1, bool finite = true);
/// A (3, 3) array of finite numbers.
Eigen::Matrix3d matrix3(const Doubles& a, const char* name);
/// (N, 3) integer image counters (None: empty).
std::vector<Eigen::Vector3i> images_of(const py::object& a, std::size_t n, const char* name);
/// A 0/1 mask of length n (None: all valid).
std::vector<std::uint8_t> mask_of(const py::object& a, std::size_t n, const char* name);

/// Moves v into a numpy array of the given shape (row-major).
template <typename T>
py::array_t<T> to_numpy(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  if (v.empty()) return py::array_t<T>(shape);
  auto* owner = new std::vector<T>(std::move(v));
  py::capsule base(owner, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, owner->data(), base);
}
template <typename T>
py::array_t<T> to_numpy(std::vector<T>&& v) {
  const auto n = static_cast<py::ssize_t>(v.size());
  return to_numpy(std::move(v), {n});
}
/// N vectors as an (N, 3) array, moved (empty: a fresh (0, 3) array).
py::array_t<double> to_numpy(std::vector<Eigen::Vector3d>&& v);
/// N column-major 3×3 matrices as an (N, 3, 3) array a[i, r, c] = m_i(r, c), moved (strides, no reordering).
py::array_t<double> to_numpy(std::vector<Eigen::Matrix3d>&& v);
/// One 3×3 matrix as a (3, 3) array.
py::array_t<double> matrix_to_numpy(const Eigen::Matrix3d& m);

}  // namespace creepkit::python
