#include "creepkit/analysis/affine_fit.hpp"
#include "creepkit/analysis/cumulative_nonaffine.hpp"
#include "creepkit/analysis/local_rates.hpp"
#include "creepkit/analysis/macro_strain.hpp"
#include "creepkit/analysis/neighborhoods.hpp"
#include "creepkit/analysis/paired_frames.hpp"
#include "creepkit/analysis/rotation_measure.hpp"
#include "creepkit/analysis/statistics.hpp"

#include "analysis_test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace creepkit::analysis {
namespace {

using ::testing::HasSubstr;

TEST(CumulativeNonaffine, SumsIntervalMeansOnAUniformGrid) {
  const std::vector<double> t = {0.0, 0.5, 1.0, 1.5, 2.0};
  const std::vector<double> d2 = {1e-6, 3e-6, 2e-6, 4e-6};
  const std::vector<double> S = cumulative_nonaffine(t, d2);
  ASSERT_EQ(S.size(), 5u);
  EXPECT_EQ(S[0], 0.0);
  EXPECT_DOUBLE_EQ(S[1], 1e-6);
  EXPECT_DOUBLE_EQ(S[2], 4e-6);
  EXPECT_DOUBLE_EQ(S[3], 6e-6);
  EXPECT_DOUBLE_EQ(S[4], 10e-6);
}

TEST(CumulativeNonaffine, RefusesNonUniformSpacing) {
  const std::vector<double> t = {0.0, 0.5, 1.2, 1.5};
  const std::vector<double> d2 = {1, 1, 1};
  try {
    cumulative_nonaffine(t, d2);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("uniform"));
  }
}

TEST(CumulativeNonaffine, FromFittedFramesWithKnownNonAffineMotion) {
  // A 4-frame sequence: between consecutive frames, one grain of an isolated 7-grain star (centre +
  // 6 neighbours at ±e_k) moves by δ along x. The star's centre fit absorbs part of it; its D² is the
  // residual of the best affine map, known in closed form: with the +x neighbour at (1 + p) e_x at t_a
  // and moved by δ, G_xx = δ(1+p)/((1+p)² + 1) and D² = δ²/(1 + (1+p)²) (δ²/2 for p = 0).
  const core::Cell cell = core::Cell::from_h(30.0 * Eigen::Matrix3d::Identity());
  std::vector<Eigen::Vector3d> r = {{15, 15, 15}, {16, 15, 15}, {14, 15, 15}, {15, 16, 15},
                                    {15, 14, 15}, {15, 15, 16}, {15, 15, 14}};
  const std::vector<std::int64_t> ids = {1, 2, 3, 4, 5, 6, 7};
  std::vector<double> times = {0.0, 1.0, 2.0, 3.0}, mean_d2;
  const double delta[3] = {0.01, 0.02, -0.01};
  double p_acc = 0.0, expect = 0.0;
  for (int k = 0; k < 3; ++k) {
    std::vector<Eigen::Vector3d> sa, sb;
    for (const auto& x : r) sa.push_back(cell.to_lattice(x));
    r[1](0) += delta[k];
    for (const auto& x : r) sb.push_back(cell.to_lattice(x));
    const core::Frame fa = test::make_frame(cell, sa, ids, times[k], k);
    const core::Frame fb = test::make_frame(cell, sb, ids, times[k + 1], k + 1);
    const PairedFrames p = pair_frames(fa, fb);
    std::vector<std::array<std::int32_t, 2>> star;
    for (std::int32_t j = 1; j < 7; ++j) star.push_back({0, j});
    const Neighborhoods nl = neighborhoods_from_pairs(7, star);
    const AffineFitResult fit = fit_affine(nl, p);
    ASSERT_EQ(fit.n_invalid, 6);  // leaves have one neighbour
    const double d2 = delta[k] * delta[k] / (1.0 + (1.0 + p_acc) * (1.0 + p_acc));
    EXPECT_NEAR(fit.D2[0], d2, 1e-15);
    expect += d2;
    p_acc += delta[k];
    mean_d2.push_back(masked_mean(fit.D2, fit.valid));
  }
  const std::vector<double> S = cumulative_nonaffine(times, mean_d2);
  EXPECT_NEAR(S.back(), expect, 1e-15);
}

TEST(RotationMeasure, KnownRotations) {
  const Eigen::Quaterniond id = Eigen::Quaterniond::Identity();
  const double a = 0.7;
  const Eigen::Quaterniond rz(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond rx(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()));
  // About z: vertex 0 (+x) turns by a; the full misorientation is a.
  EXPECT_NEAR(vertex_rotation_angle(id, rz), a, 1e-15);
  EXPECT_NEAR(misorientation_angle(id, rz), a, 1e-15);
  // About x (spin about the vertex axis): the paper's measure is blind to it.
  EXPECT_NEAR(vertex_rotation_angle(id, rx), 0.0, 1e-15);
  EXPECT_NEAR(misorientation_angle(id, rx), a, 1e-15);
  // q and −q are the same rotation; relative rotation from an arbitrary start.
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, -2, 0.5).normalized()));
  const Eigen::Quaterniond q1 = rz * q0;
  const Eigen::Quaterniond q1m(-q1.w(), -q1.x(), -q1.y(), -q1.z());
  EXPECT_NEAR(misorientation_angle(q0, q1), a, 1e-14);
  EXPECT_NEAR(misorientation_angle(q0, q1m), a, 1e-14);
  EXPECT_NEAR(misorientation_angle(q0, q1), 2.0 * std::acos(std::min(1.0, std::abs(q0.dot(q1)))), 1e-12);
  // Beyond π the smaller equivalent angle is returned.
  const Eigen::Quaterniond big(Eigen::AngleAxisd(1.5 * std::numbers::pi, Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(misorientation_angle(id, big), 0.5 * std::numbers::pi, 1e-14);
  // Tiny creep rotations keep full relative precision.
  const Eigen::Quaterniond tiny(Eigen::AngleAxisd(1e-7, Eigen::Vector3d(0, 0.6, 0.8)));
  EXPECT_NEAR(misorientation_angle(q0, tiny * q0) / 1e-7, 1.0, 1e-8);
  const Eigen::Vector3d u0 = q0 * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d axis = u0.unitOrthogonal();
  const Eigen::Quaterniond tilt(Eigen::AngleAxisd(1e-7, axis));
  EXPECT_NEAR(vertex_rotation_angle(q0, tilt * q0) / 1e-7, 1.0, 1e-8);
}

TEST(MeanRates, ConstructedIntervalWithKnownAnswers) {
  // Homogeneous simple shear γ_xy = 2e-4 of a lattice; every grain rotates about z by 3e-5 rad.
  const core::Cell ca = core::Cell::from_h(6.0 * Eigen::Matrix3d::Identity());
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  A(0, 1) = 2e-4;
  const core::Cell cb = core::Cell::from_h(A * ca.h());
  const auto s = test::jittered_lattice(6, 0.05, 3);
  std::vector<std::int64_t> ids(s.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::int64_t>(i);
  core::Frame fa = test::make_frame(ca, s, ids, 4.0, 1);
  core::Frame fb = test::make_frame(cb, s, ids, 9.0, 2);
  const Eigen::Quaterniond rot(Eigen::AngleAxisd(3e-5, Eigen::Vector3d::UnitZ()));
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.1 * static_cast<double>(i), Eigen::Vector3d(1, 1, 0).normalized()));
    fa.orientation.push_back(q);
    fb.orientation.push_back(rot * q);
  }
  const PairedFrames p = pair_frames(fa, fb);
  const AffineFitResult fit = fit_affine(neighbors_within(p, 1.5), p);
  const MeanRates r = mean_rates(p, fit);
  const double gamma = core::strain_invariants(core::green_lagrange(A)).gamma;
  EXPECT_EQ(fit.n_invalid, 0);
  EXPECT_DOUBLE_EQ(r.dt, 5.0);
  EXPECT_DOUBLE_EQ(r.t_mid, std::sqrt(36.0));
  EXPECT_NEAR(r.rate_gamma, gamma / 5.0, 1e-12 * gamma);
  EXPECT_NEAR(r.rate_D, 0.0, 1e-12);
  // Vertex-0 direction of each grain rotates about z by 3e-5 times the sine of its angle to z.
  double mean_theta = 0.0;
  for (const auto& q : fa.orientation) {
    const Eigen::Vector3d u = q * Eigen::Vector3d::UnitX();
    mean_theta += 3e-5 * std::sqrt(1.0 - u.z() * u.z());
  }
  mean_theta /= static_cast<double>(s.size());
  EXPECT_NEAR(r.rate_R, mean_theta / 5.0, 1e-6 * mean_theta);
  EXPECT_NEAR(r.rate_misorientation, 3e-5 / 5.0, 1e-12);
}

TEST(MacroStrain, UniaxialCompressionOfTheCell) {
  const core::Cell ref = test::triclinic_cell(10.0).symmetric_gauge();
  MacroStrainSeries ser(ref);
  ser.append(0.0, ref);
  // Deform the reference by F = diag(1 − a, 1 + b, 1 + b) in its own frame: E = diag(...)/2 exactly.
  const double a = 1e-3, b = 2e-4;
  const Eigen::Matrix3d F = Eigen::Vector3d(1 - a, 1 + b, 1 + b).asDiagonal();
  const core::Cell cur = core::Cell::from_h(F * ref.h());
  ser.append(1.0, cur);
  ASSERT_EQ(ser.size(), 2u);
  EXPECT_NEAR(ser.gamma[0], 0.0, 1e-14);
  const double exx = 0.5 * ((1 - a) * (1 - a) - 1), et = 0.5 * ((1 + b) * (1 + b) - 1);
  // F_cell = h h_0⁻¹ = F, so E = (FᵀF − I)/2 = diag(exx, et, et).
  EXPECT_NEAR(ser.eps_xx[1], exx, 1e-14);
  EXPECT_NEAR(ser.eps_transverse[1], 2 * et, 1e-14);
  EXPECT_NEAR(ser.eps_v[1], (exx + 2 * et) / 3.0, 1e-12);
  EXPECT_NEAR(ser.volume_ratio[1], (1 - a) * (1 + b) * (1 + b), 1e-14);
  // γ = |E_xx − E_t| for an axisymmetric state.
  EXPECT_NEAR(ser.gamma[1], std::abs(exx - et), 1e-12);
}

TEST(MacroStrain, ComponentsInACubicReferenceCell) {
  const core::Cell ref = core::Cell::from_h(8.0 * Eigen::Matrix3d::Identity());
  const Eigen::Matrix3d F = Eigen::Vector3d(0.999, 1.0003, 1.0001).asDiagonal();
  const MacroStrainSeries ser =
      macro_strain_series(ref, std::vector<double>{0.0, 2.0}, std::vector<core::Cell>{ref, core::Cell::from_h(F * ref.h())});
  EXPECT_NEAR(ser.eps_xx[1], 0.5 * (0.999 * 0.999 - 1), 1e-15);
  EXPECT_NEAR(ser.eps_transverse[1], 0.5 * (1.0003 * 1.0003 - 1) + 0.5 * (1.0001 * 1.0001 - 1), 1e-15);
  EXPECT_NEAR(ser.E[1](0, 1), 0.0, 1e-18);
  EXPECT_EQ(ser.time[1], 2.0);
}

}  // namespace
}  // namespace creepkit::analysis
