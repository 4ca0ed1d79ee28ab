#pragma once
// creepkit::core::frame_schedule — when a creep run stores trajectory frames (issue 5): log-spaced in time
// from t_log with K frames per decade, uniformly every Δt_S, at requested exact times, and at the end of
// the run. Events closer than 1e−9 max(1, t) [t_0] are merged into one frame whose kind is the OR of their
// kinds (FrameKind, frame.hpp). Frame 0 (t = 0, kind kFrameStart) is not part of the schedule.
//
// Units: every time in t_0 (physics.md §5.4).
#include "creepkit/core/frame.hpp"

#include <cstdint>
#include <vector>

namespace creepkit::core {

/// One scheduled frame.
struct FrameEvent {
  double time = 0.0;            ///< [t_0], > 0
  std::uint8_t kind = kFrameNone;  ///< FrameKind bits (kFrameNone for the end-of-run frame alone)

  friend bool operator==(const FrameEvent&, const FrameEvent&) = default;
};

/// What frame_schedule needs (0 switches a family off).
struct FrameScheduleSpec {
  double duration = 0.0;           ///< end of the run T [t_0] (> 0)
  double log_from = 0.0;           ///< first log-spaced time t_log [t_0]; ≤ 0 = no log frames
  int per_decade = 0;              ///< log-spaced frames per decade K; ≤ 0 = no log frames
  double every = 0.0;              ///< uniform spacing Δt_S [t_0]; ≤ 0 = no uniform frames
  std::vector<double> at;          ///< requested exact times [t_0]; those ≤ 0 or > T are ignored
};

/// The frames of a run in increasing time: t_log·10^(k/K) (k = 0, 1, … while ≤ T(1+1e−12)), k·Δt_S
/// (k ≥ 1, same bound, as decimal_multiple(k, Δt_S)), the requested times in (0, T], and T itself (always
/// last). Throws std::invalid_argument if duration is not > 0 and finite, or if a spacing is not finite.
std::vector<FrameEvent> frame_schedule(const FrameScheduleSpec& spec);

/// k·x with x taken as the shortest decimal that reads back as x (0.1 as 1/10, 2.5e−05 as 25/10⁶): the
/// double nearest to that decimal times k, so that uniform times are the decimals a user wrote
/// (13271 × 0.1 gives 1327.1, where the product of doubles gives 1327.1000000000001). The plain product
/// k·x when the decimal's integers do not stay below 2⁵³ or its power of ten is beyond 10²².
double decimal_multiple(std::int64_t k, double x);

}  // namespace creepkit::core
