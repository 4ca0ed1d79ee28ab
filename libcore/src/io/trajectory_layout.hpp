#pragma once
// Private: dataset paths of the creepkit trajectory layout (docs/file-format.md), shared by the H5MD
// writer and reader, and the long-double frame rotation both use.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace creepkit::io::detail {

inline constexpr const char* kGrains = "/particles/grains";
inline constexpr const char* kPosition = "/particles/grains/position";
inline constexpr const char* kOrientation = "/particles/grains/orientation";
inline constexpr const char* kImage = "/particles/grains/image";
inline constexpr const char* kId = "/particles/grains/id";
inline constexpr const char* kBox = "/particles/grains/box";
inline constexpr const char* kEdges = "/particles/grains/box/edges";
inline constexpr const char* kCreepkit = "/creepkit";
inline constexpr const char* kFrames = "/creepkit/frames";
inline constexpr const char* kContacts = "/creepkit/contacts";
inline constexpr const char* kMacro = "/creepkit/macro";
inline constexpr const char* kSeries = "/creepkit/series";
inline constexpr const char* kObservables = "/observables";
inline constexpr const char* kParameters = "/parameters";

using Matrix3l = Eigen::Matrix<long double, 3, 3>;
using Vector3l = Eigen::Matrix<long double, 3, 1>;

/// y = M x (or Mᵀ x) evaluated in long double and rounded once to double.
inline Eigen::Vector3d rotate(const Eigen::Matrix3d& m, const Eigen::Vector3d& x, bool transpose) {
  const Matrix3l ml = m.cast<long double>();
  const Vector3l xl = x.cast<long double>();
  const Vector3l yl = transpose ? Vector3l(ml.transpose() * xl) : Vector3l(ml * xl);
  return yl.cast<double>();
}

/// q' = q(M) ⊗ q (or q(M)⁻¹ ⊗ q) in long double, M a proper rotation matrix.
inline Eigen::Quaterniond rotate(const Eigen::Matrix3d& m, const Eigen::Quaterniond& q, bool transpose) {
  Eigen::Quaternion<long double> qm(Matrix3l(m.cast<long double>()));
  qm.normalize();
  if (transpose) qm = qm.conjugate();
  const Eigen::Quaternion<long double> r = qm * q.cast<long double>();
  return r.cast<double>();
}

/// The per-frame part of rotate(m, q, transpose) for quaternions, hoisted out of the per-grain loop:
/// rotate_with(rotation_quaternion(m, t), q) == rotate(m, q, t) bit for bit.
inline Eigen::Quaternion<long double> rotation_quaternion(const Eigen::Matrix3d& m, bool transpose) {
  Eigen::Quaternion<long double> qm(Matrix3l(m.cast<long double>()));
  qm.normalize();
  return transpose ? qm.conjugate() : qm;
}
inline Eigen::Quaterniond rotate_with(const Eigen::Quaternion<long double>& qm, const Eigen::Quaterniond& q) {
  const Eigen::Quaternion<long double> r = qm * q.cast<long double>();
  return r.cast<double>();
}

}  // namespace creepkit::io::detail
