#include "creepkit/core/verlet_list.hpp"
#include "creepkit/core/format.hpp"

#include "creepkit/core/pair_search.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace creepkit::core {
namespace {

constexpr std::int64_t kBlock = 256;  // grains per parallel block (fixed: layout independent of threads)
constexpr std::int64_t kParallelMin = 2048;  // below this many grains, loops run serially (no fork cost)


// Smallest singular value of F = h h0⁻¹ (the smallest stretch of the affine map since the build).
double smallest_stretch(const Cell& now, const Cell& build) {
  const Eigen::Matrix3d F = now.h() * build.h_inv();
  const Eigen::Matrix3d C = F.transpose() * F;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C, Eigen::EigenvaluesOnly);
  const double lam = es.eigenvalues()(0);
  return lam > 0.0 ? std::sqrt(lam) : 0.0;
}

}  // namespace

double fitted_skin(double requested, double interaction_range, const Cell& cell) {
  const double half = 0.5 * cell.min_width();
  if (interaction_range + requested < half) return requested;
  return 0.5 * (half - interaction_range);
}

VerletList::VerletList(double interaction_range, double skin, SkinFit fit)
    : r_c_(interaction_range), requested_skin_(skin), skin_(skin), fit_(fit) {
  if (!std::isfinite(interaction_range) || !(interaction_range > 0.0))
    throw std::invalid_argument("VerletList: interaction range = " + format_number(interaction_range) +
                                " must be finite and > 0 [d_p]");
  if (!std::isfinite(skin) || !(skin >= 0.0))
    throw std::invalid_argument("VerletList: skin = " + format_number(skin) + " must be finite and >= 0 [d_p]");
}

ListSkin VerletList::skin_for(const Cell& cell) const {
  const double skin = fit_ == SkinFit::kShrinkToFit ? fitted_skin(requested_skin_, r_c_, cell) : requested_skin_;
  return {skin, 0.5 * cell.min_width()};
}

void VerletList::build(const Cell& cell, std::span<const Eigen::Vector3d> s) {
  const double half = 0.5 * cell.min_width();
  if (!(r_c_ < half))
    throw std::invalid_argument("VerletList: the cell's w_min/2 = " + format_number(half, 6) +
                                " [d_p] is not above the contact range r_c = " + format_number(r_c_, 6) + " [d_p]: N = " +
                                std::to_string(s.size()) + " grains are too few for this cell (use more grains)");
  skin_ = skin_for(cell).skin;
  const double r_list = list_radius();
  if (!(r_list < half))
    throw std::invalid_argument("VerletList: list radius r_c + skin = " + format_number(r_c_) + " + " + format_number(skin_) +
                                " = " + format_number(r_list) + " [d_p] must be < w_min/2 = " + format_number(half) +
                                " [d_p] of the current cell (cell too small or too sheared: use more grains "
                                "or a smaller skin)");
  if (s.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::invalid_argument("VerletList: N = " + std::to_string(s.size()) + " grains exceeds 2^31 - 1");

  const CellGrid grid(cell, s, r_list);
  const std::int64_t n = grid.size();
  const std::int64_t nblocks = (n + kBlock - 1) / kBlock;

  // Full rows per block, then concatenated in block order.
  std::vector<std::vector<std::int32_t>> part(static_cast<std::size_t>(nblocks));
  std::vector<std::int64_t> count(static_cast<std::size_t>(n), 0);
#pragma omp parallel if (n >= kParallelMin)
  {
    std::vector<PairSeparation> tmp;
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t b = 0; b < nblocks; ++b) {
      std::vector<std::int32_t>& dst = part[static_cast<std::size_t>(b)];
      const std::int64_t end = std::min(n, (b + 1) * kBlock);
      for (std::int64_t i = b * kBlock; i < end; ++i) {
        tmp.clear();
        grid.neighbors_of(i, tmp);
        count[static_cast<std::size_t>(i)] = static_cast<std::int64_t>(tmp.size());
        for (const PairSeparation& p : tmp) dst.push_back(static_cast<std::int32_t>(p.j));
      }
    }
  }

  full_offset_.assign(static_cast<std::size_t>(n) + 1, 0);
  for (std::int64_t i = 0; i < n; ++i)
    full_offset_[static_cast<std::size_t>(i) + 1] = full_offset_[static_cast<std::size_t>(i)] + count[static_cast<std::size_t>(i)];
  full_index_.clear();
  full_index_.reserve(static_cast<std::size_t>(full_offset_.back()));
  for (const auto& p : part) full_index_.insert(full_index_.end(), p.begin(), p.end());

  // Half rows: the upper (j > i) part of each full row.
  std::vector<std::int64_t> upper_start(static_cast<std::size_t>(n), 0);
  half_offset_.assign(static_cast<std::size_t>(n) + 1, 0);
  for (std::int64_t i = 0; i < n; ++i) {
    const auto first = full_index_.begin() + full_offset_[static_cast<std::size_t>(i)];
    const auto last = full_index_.begin() + full_offset_[static_cast<std::size_t>(i) + 1];
    const auto up = std::upper_bound(first, last, static_cast<std::int32_t>(i));
    upper_start[static_cast<std::size_t>(i)] = up - full_index_.begin();
    half_offset_[static_cast<std::size_t>(i) + 1] = half_offset_[static_cast<std::size_t>(i)] + (last - up);
  }
  const std::int64_t npairs = half_offset_.back();
  half_i_.resize(static_cast<std::size_t>(npairs));
  half_j_.resize(static_cast<std::size_t>(npairs));
  full_to_half_.resize(full_index_.size());
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::int64_t i = 0; i < n; ++i) {
    const std::int64_t a = full_offset_[static_cast<std::size_t>(i)];
    const std::int64_t b = full_offset_[static_cast<std::size_t>(i) + 1];
    const std::int64_t u = upper_start[static_cast<std::size_t>(i)];
    for (std::int64_t e = a; e < b; ++e) {
      const std::int32_t j = full_index_[static_cast<std::size_t>(e)];
      if (e >= u) {
        const std::int64_t p = half_offset_[static_cast<std::size_t>(i)] + (e - u);
        half_i_[static_cast<std::size_t>(p)] = static_cast<std::int32_t>(i);
        half_j_[static_cast<std::size_t>(p)] = j;
        full_to_half_[static_cast<std::size_t>(e)] = p;
      } else {
        // Pair (j, i) with j < i lives in row j: find i among j's upper neighbours.
        const auto first = full_index_.begin() + upper_start[static_cast<std::size_t>(j)];
        const auto last = full_index_.begin() + full_offset_[static_cast<std::size_t>(j) + 1];
        const auto it = std::lower_bound(first, last, static_cast<std::int32_t>(i));
        full_to_half_[static_cast<std::size_t>(e)] = half_offset_[static_cast<std::size_t>(j)] + (it - first);
      }
    }
  }

  cell0_ = cell;
  s0_ = grid.wrapped();
  built_ = true;
  ++n_builds_;
}

double VerletList::allowed_drift(const Cell& cell) const {
  return 0.5 * (smallest_stretch(cell, cell0_) * list_radius() - r_c_);
}

double VerletList::max_displacement(const Cell& cell, std::span<const Eigen::Vector3d> s) const {
  const std::int64_t n = static_cast<std::int64_t>(s.size());
  const Eigen::Matrix3d& h = cell.h();
  double max2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max2) if (n >= kParallelMin)
  for (std::int64_t i = 0; i < n; ++i) {
    Eigen::Vector3d ds = s[static_cast<std::size_t>(i)] - s0_[static_cast<std::size_t>(i)];
    ds(0) -= std::round(ds(0));
    ds(1) -= std::round(ds(1));
    ds(2) -= std::round(ds(2));
    const double u2 = (h * ds).squaredNorm();
    // NaN compares false: a non-finite coordinate gives +inf so that it forces a rebuild (which throws).
    const double v = std::isfinite(u2) ? u2 : std::numeric_limits<double>::infinity();
    if (v > max2) max2 = v;
  }
  return std::sqrt(max2);
}

bool VerletList::needs_rebuild(const Cell& cell, std::span<const Eigen::Vector3d> s) const {
  if (!built_ || static_cast<std::int64_t>(s.size()) != size()) return true;
  if (!(list_radius() < 0.5 * cell.min_width())) return true;
  const double allow = allowed_drift(cell);
  if (!(allow > 0.0)) return true;
  return !(max_displacement(cell, s) < allow);
}

bool VerletList::update(const Cell& cell, std::span<const Eigen::Vector3d> s) {
  if (!needs_rebuild(cell, s)) return false;
  build(cell, s);
  return true;
}

}  // namespace creepkit::core
