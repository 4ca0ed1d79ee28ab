#include "creepkit/analysis/paired_frames.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace creepkit::analysis {

std::vector<std::size_t> id_order(const core::Frame& frame) {
  const std::size_t n = frame.position.size();
  if (frame.id.size() != n)
    throw std::invalid_argument("id_order: frame at step " + std::to_string(frame.step) + " has " +
                                std::to_string(frame.id.size()) + " ids for " + std::to_string(n) + " positions");
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return frame.id[x] < frame.id[y]; });
  for (std::size_t k = 1; k < n; ++k)
    if (frame.id[order[k]] == frame.id[order[k - 1]])
      throw std::invalid_argument("id_order: frame at step " + std::to_string(frame.step) + ": grain id " +
                                  std::to_string(frame.id[order[k]]) + " occurs more than once");
  return order;
}

PairedFrames pair_frames(const core::Frame& a, const core::Frame& b) {
  PairedFrames p;
  p.index_a = id_order(a);
  p.index_b = id_order(b);
  const std::size_t n = p.index_a.size();
  if (p.index_b.size() != n)
    throw std::invalid_argument("pair_frames: frame a (step " + std::to_string(a.step) + ") has " +
                                std::to_string(n) + " grains, frame b (step " + std::to_string(b.step) + ") has " +
                                std::to_string(p.index_b.size()));
  if (n == 0) throw std::invalid_argument("pair_frames: frames have no grains");
  p.id.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::int64_t ia = a.id[p.index_a[k]], ib = b.id[p.index_b[k]];
    if (ia != ib) {
      const std::int64_t missing = std::min(ia, ib);
      const bool in_a = ia < ib;  // the smaller id exists only in the frame that lists it here
      throw std::invalid_argument("pair_frames: grain id " + std::to_string(missing) + " is in frame " +
                                  (in_a ? "a" : "b") + " (step " + std::to_string(in_a ? a.step : b.step) +
                                  ") but not in frame " + (in_a ? "b" : "a") + " (step " +
                                  std::to_string(in_a ? b.step : a.step) + "); both frames need the same ids");
    }
    p.id[k] = ia;
  }
  p.cell_a = a.cell;
  p.cell_b = b.cell;
  p.t_a = a.time;
  p.t_b = b.time;
  p.step_a = a.step;
  p.step_b = b.step;
  const std::vector<Eigen::Vector3d> sa = a.unwrapped_lattice();
  const std::vector<Eigen::Vector3d> sb = b.unwrapped_lattice();
  p.su_a.resize(n);
  p.su_b.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    p.su_a[k] = sa[p.index_a[k]];
    p.su_b[k] = sb[p.index_b[k]];
    if (!p.su_a[k].allFinite() || !p.su_b[k].allFinite())
      throw std::invalid_argument("pair_frames: non-finite position of grain id " + std::to_string(p.id[k]));
  }
  if (a.has_orientation() && b.has_orientation()) {
    if (a.orientation.size() != n || b.orientation.size() != n)
      throw std::invalid_argument("pair_frames: orientation arrays do not match the number of grains");
    p.q_a.resize(n);
    p.q_b.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      p.q_a[k] = a.orientation[p.index_a[k]];
      p.q_b[k] = b.orientation[p.index_b[k]];
    }
  }
  return p;
}

}  // namespace creepkit::analysis
