#pragma once
// Private helpers shared by the C_γ estimators.
#include "creepkit/analysis/correlation_result.hpp"
#include "creepkit/analysis/radial_bins.hpp"
#include "creepkit/core/cell.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

namespace creepkit::analysis::detail {

struct ValidField {
  std::vector<Eigen::Vector3d> s;  ///< lattice coordinates of the valid grains
  std::vector<double> g;           ///< their γ
  double mean = 0.0, mean_square = 0.0;
  double variance = 0.0;  ///< Σ(γ − γ̄)²/n, two passes (field_moments)
};

/// Checks sizes, r_max ≤ w_min/2, ≥ 2 valid grains, a variance above round-off (field_moments().varies);
/// extracts the valid grains.
ValidField extract_valid_field(const char* who, const core::Cell& cell, std::span<const Eigen::Vector3d> s,
                               std::span<const double> gamma, std::span<const std::uint8_t> valid,
                               const RadialBins& bins);

/// C = (sum_gg/count − γ̄²)/variance per bin (NaN where count ≤ 0.5), r = centres, ξ.
CorrelationResult finish_correlation(const RadialBins& bins, const ValidField& f, const std::vector<double>& sum_gg,
                                     const std::vector<double>& count, const std::vector<std::uint8_t>& direct);

}  // namespace creepkit::analysis::detail
