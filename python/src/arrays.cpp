#include "arrays.hpp"

#include <cmath>

namespace creepkit::python {
namespace {

std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k ? ", " : "") + std::to_string(a.shape(k));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

void require_finite(std::span<const double> v, std::size_t row_length, const char* name) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]))
      bad_value(std::string(name) + ": entry " +
                (row_length > 1 ? "[" + std::to_string(k / row_length) + ", " + std::to_string(k % row_length) + "]"
                                : "[" + std::to_string(k) + "]") +
                " is not finite");
}

}  // namespace

void bad_value(const std::string& message) { throw py::value_error(message); }

std::span<const Eigen::Vector3d> rows3(const Doubles& a, const char* name) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    bad_value(std::string(name) + ": expected an (N, 3) array, got shape " + shape_of(a));
  const auto n = static_cast<std::size_t>(a.shape(0));
  require_finite({a.data(), 3 * n}, 3, name);
  return {reinterpret_cast<const Eigen::Vector3d*>(a.data()), n};
}

std::span<const double> vector_of(const Doubles& a, const char* name, py::ssize_t size, bool finite) {
  if (a.ndim() != 1) bad_value(std::string(name) + ": expected a 1-D array, got shape " + shape_of(a));
  if (size >= 0 && a.shape(0) != size)
    bad_value(std::string(name) + ": expected " + std::to_string(size) + " values, got " + std::to_string(a.shape(0)));
  const std::span<const double> v(a.data(), static_cast<std::size_t>(a.shape(0)));
  if (finite) require_finite(v, 1, name);
  return v;
}

Eigen::Matrix3d matrix3(const Doubles& a, const char* name) {
  if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3)
    bad_value(std::string(name) + ": expected a (3, 3) array, got shape " + shape_of(a));
  require_finite({a.data(), 9}, 3, name);
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = a.at(r, c);
  return m;
}

std::vector<Eigen::Vector3i> images_of(const py::object& obj, std::size_t n, const char* name) {
  if (obj.is_none()) return {};
  const auto a = py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a) bad_value(std::string(name) + ": expected an (N, 3) integer array");
  if (a.ndim() != 2 || a.shape(1) != 3 || static_cast<std::size_t>(a.shape(0)) != n)
    bad_value(std::string(name) + ": expected shape (" + std::to_string(n) + ", 3), got " + shape_of(a));
  const auto* p = reinterpret_cast<const Eigen::Vector3i*>(a.data());
  return {p, p + n};
}

std::vector<std::uint8_t> mask_of(const py::object& obj, std::size_t n, const char* name) {
  if (obj.is_none()) return std::vector<std::uint8_t>(n, 1);
  const auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n)
    bad_value(std::string(name) + ": expected " + std::to_string(n) + " values of 0 or 1");
  std::vector<std::uint8_t> m(a.data(), a.data() + n);
  for (auto& x : m) x = x != 0;
  return m;
}

py::array_t<double> to_numpy(std::vector<Eigen::Vector3d>&& v) {
  if (v.empty()) return py::array_t<double>(std::vector<py::ssize_t>{0, 3});
  auto* owner = new std::vector<Eigen::Vector3d>(std::move(v));
  py::capsule base(owner, [](void* p) { delete static_cast<std::vector<Eigen::Vector3d>*>(p); });
  return py::array_t<double>(std::vector<py::ssize_t>{static_cast<py::ssize_t>(owner->size()), 3},
                             reinterpret_cast<const double*>(owner->data()), base);
}

py::array_t<double> to_numpy(std::vector<Eigen::Matrix3d>&& v) {
  if (v.empty()) return py::array_t<double>(std::vector<py::ssize_t>{0, 3, 3});
  auto* owner = new std::vector<Eigen::Matrix3d>(std::move(v));
  py::capsule base(owner, [](void* p) { delete static_cast<std::vector<Eigen::Matrix3d>*>(p); });
  constexpr auto d = static_cast<py::ssize_t>(sizeof(double));
  return py::array_t<double>(std::vector<py::ssize_t>{static_cast<py::ssize_t>(owner->size()), 3, 3},
                             std::vector<py::ssize_t>{9 * d, d, 3 * d}, owner->data()->data(), base);
}

py::array_t<double> matrix_to_numpy(const Eigen::Matrix3d& m) {
  py::array_t<double> a(std::vector<py::ssize_t>{3, 3});
  auto w = a.mutable_unchecked<2>();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) w(r, c) = m(r, c);
  return a;
}

}  // namespace creepkit::python
