#include "creepkit/core/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

namespace creepkit::core {
namespace {

// The 10 low bits of v spread to every third bit (bit k → bit 3k).
std::uint32_t spread_bits(std::uint32_t v) {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x30000ffu;
  v = (v | (v << 8)) & 0x300f00fu;
  v = (v | (v << 4)) & 0x30c30c3u;
  v = (v | (v << 2)) & 0x9249249u;
  return v;
}

std::uint32_t cell_coordinate(double s) {
  const double c = std::floor(s * 1024.0);
  return static_cast<std::uint32_t>(std::clamp(c, 0.0, 1023.0));  // s in [0, 1); NaN → 0
}

}  // namespace

std::vector<std::size_t> spatial_order(const State& x) {
  const std::size_t n = x.s.size();
  std::vector<std::pair<std::uint32_t, std::size_t>> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& s = x.s[i];
    key[i] = {spread_bits(cell_coordinate(s.x())) | (spread_bits(cell_coordinate(s.y())) << 1) |
                  (spread_bits(cell_coordinate(s.z())) << 2),
              i};
  }
  std::sort(key.begin(), key.end());  // (code, index): ties in index order
  std::vector<std::size_t> perm(n);
  for (std::size_t k = 0; k < n; ++k) perm[k] = key[k].second;
  return perm;
}

void sort_grains_spatially(State& x) {
  const std::vector<std::size_t> perm = spatial_order(x);
  auto permuted = [&perm](const auto& v) {
    std::remove_cvref_t<decltype(v)> out(v.size());
    for (std::size_t k = 0; k < perm.size(); ++k) out[k] = v[perm[k]];
    return out;
  };
  x.s = permuted(x.s);
  x.s_unwrapped = permuted(x.s_unwrapped);
  x.q = permuted(x.q);
  if (!x.species.empty()) x.species = permuted(x.species);
}

}  // namespace creepkit::core
