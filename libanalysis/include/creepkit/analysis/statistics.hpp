#pragma once
// Sample statistics over the valid grains of one frame pair (physics.md §7.3).
#include <cstdint>
#include <span>

namespace creepkit::analysis {

/// Mean of x over entries with valid[i] != 0. Throws std::invalid_argument if no entry is valid or the
/// spans differ in length.
double masked_mean(std::span<const double> x, std::span<const std::uint8_t> valid);

/// Non-Gaussian parameter of a 1D sample, α = ⟨y⁴⟩/(3⟨y²⟩²) − 1 with y = x − ⟨x⟩, over valid entries:
/// 0 for a Gaussian, 1 for a Laplace distribution, > 0 for fat tails. Throws if fewer than 2 valid entries
/// or zero variance.
double non_gaussian_alpha(std::span<const double> x, std::span<const std::uint8_t> valid);

}  // namespace creepkit::analysis
