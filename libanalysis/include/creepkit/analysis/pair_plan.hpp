#pragma once
// Which frame pairs [t_a, t_b] a trajectory analysis takes (creepkit-analyze and the Python module's
// analyze(); docs/analysis-output.md):
//   * frames are first filtered by kind (all | log | uniform | requested: core::FrameKind bits);
//   * --t-a T with --t-b T1,T2,…: frame a is the frame at time T, each frame b the frame at T_k
//     (a time matches the nearest frame within 1e-9 relative — else an error naming the time);
//   * otherwise --pairs consecutive: (f_0,f_1), (f_1,f_2), … over the filtered frames; or
//     --pairs reference: (K, f) for every filtered frame f after frame K (K = --reference, a frame index
//     of the file).
// Pairs come sorted by frame b, and always t_b > t_a (equal times are an error). Messages name a request
// field by its creepkit-analyze flag (--frames, --pairs, --reference, --t-a, --t-b).
#include "creepkit/analysis/frame_pair.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace creepkit::analysis {

struct PairPlanRequest {
  std::string frames = "all";        ///< all | log | uniform | requested
  std::string pairs = "consecutive"; ///< consecutive | reference
  std::int64_t reference = 0;        ///< frame index for pairs = reference
  std::optional<double> t_a;         ///< with t_b: explicit times
  std::vector<double> t_b;
};

/// The nearest frame to time t within 1e-9 relative (absolute 1e-12 near 0), else std::invalid_argument
/// naming t and the closest frame time.
std::int64_t frame_at_time(const std::vector<double>& times, double t);

/// Plans the pairs. `times` and `kinds` are per frame of the file. Throws std::invalid_argument with a
/// one-line message for an unknown mode, an empty selection, a reference outside the file, or a t_b ≤ t_a.
std::vector<FramePair> plan_pairs(const PairPlanRequest& request, const std::vector<double>& times,
                                  const std::vector<std::uint8_t>& kinds);

/// True if the pairs are consecutive in the filtered frame list and equally spaced in time (relative
/// spread of t_b − t_a below 1e-6): the condition under which S(t) is meaningful (docs/model.md §7.6).
bool uniformly_spaced(const std::vector<FramePair>& pairs, const std::vector<double>& times);

}  // namespace creepkit::analysis
