#include "creepkit/analysis/pair_plan.hpp"

#include "creepkit/core/format.hpp"

#include "creepkit/core/frame.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace creepkit::analysis {
namespace {

std::string num12(double x) { return core::format_number(x, 12); }

std::vector<std::int64_t> filter_frames(const std::string& which, const std::vector<std::uint8_t>& kinds) {
  std::uint8_t mask = 0;
  if (which == "all")
    mask = 0;
  else if (which == "log")
    mask = core::kFrameLog;
  else if (which == "uniform")
    mask = core::kFrameUniform;
  else if (which == "requested")
    mask = core::kFrameRequested;
  else
    throw std::invalid_argument("--frames " + which + ": must be all, log, uniform or requested");
  std::vector<std::int64_t> out;
  for (std::size_t k = 0; k < kinds.size(); ++k)
    if (mask == 0 || (kinds[k] & mask) || (kinds[k] & core::kFrameStart)) out.push_back(static_cast<std::int64_t>(k));
  // The start frame (t = 0) belongs to every series; for foreign files (kinds all 0) only "all" selects.
  if (mask != 0 && out.size() <= 1)
    throw std::invalid_argument("--frames " + which + ": the trajectory has no frames of that kind (foreign files "
                                "carry no frame kinds: use --frames all)");
  return out;
}

}  // namespace

std::int64_t frame_at_time(const std::vector<double>& times, double t) {
  if (times.empty()) throw std::invalid_argument("the trajectory has no frames");
  std::size_t best = 0;
  for (std::size_t k = 1; k < times.size(); ++k)
    if (std::abs(times[k] - t) < std::abs(times[best] - t)) best = k;
  const double tol = std::max(1e-9 * std::abs(t), 1e-12);
  if (!(std::abs(times[best] - t) <= tol))
    throw std::invalid_argument("no frame at time " + num12(t) + " (nearest: frame " + std::to_string(best) +
                                " at t = " + num12(times[best]) + ")");
  return static_cast<std::int64_t>(best);
}

std::vector<FramePair> plan_pairs(const PairPlanRequest& rq, const std::vector<double>& times,
                                  const std::vector<std::uint8_t>& kinds) {
  if (times.size() != kinds.size()) throw std::invalid_argument("plan_pairs: times and kinds differ in length");
  std::vector<FramePair> pairs;
  if (rq.t_a) {
    if (rq.t_b.empty()) throw std::invalid_argument("--t-a needs --t-b T1,T2,...");
    const std::int64_t a = frame_at_time(times, *rq.t_a);
    for (double tb : rq.t_b) {
      const std::int64_t b = frame_at_time(times, tb);
      if (!(times[b] > times[a]))
        throw std::invalid_argument("--t-b " + num12(tb) + " must be later than --t-a " + num12(*rq.t_a));
      pairs.push_back({a, b});
    }
  } else {
    if (!rq.t_b.empty()) throw std::invalid_argument("--t-b needs --t-a");
    const std::vector<std::int64_t> f = filter_frames(rq.frames, kinds);
    if (rq.pairs == "consecutive") {
      for (std::size_t k = 1; k < f.size(); ++k) pairs.push_back({f[k - 1], f[k]});
    } else if (rq.pairs == "reference") {
      const auto nf = static_cast<std::int64_t>(times.size());
      if (rq.reference < 0 || rq.reference >= nf)
        throw std::invalid_argument("--reference " + std::to_string(rq.reference) + ": the trajectory has frames 0.." +
                                    std::to_string(nf - 1));
      for (std::int64_t k : f)
        if (k > rq.reference) pairs.push_back({rq.reference, k});
    } else {
      throw std::invalid_argument("--pairs " + rq.pairs + ": must be consecutive or reference");
    }
    for (const auto& p : pairs)
      if (!(times[p.b] > times[p.a]))
        throw std::invalid_argument("frames " + std::to_string(p.a) + " and " + std::to_string(p.b) +
                                    " have times " + num12(times[p.a]) + " and " + num12(times[p.b]) +
                                    ": t_b must be later than t_a");
  }
  if (pairs.empty()) throw std::invalid_argument("no frame pairs selected (the trajectory needs at least two frames)");
  std::stable_sort(pairs.begin(), pairs.end(), [](const FramePair& x, const FramePair& y) { return x.b < y.b; });
  return pairs;
}

bool uniformly_spaced(const std::vector<FramePair>& pairs, const std::vector<double>& times) {
  if (pairs.empty()) return false;
  double lo = 1e300, hi = -1e300;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (k > 0 && pairs[k].a != pairs[k - 1].b) return false;
    const double dt = times[pairs[k].b] - times[pairs[k].a];
    lo = std::min(lo, dt);
    hi = std::max(hi, dt);
  }
  return hi - lo <= 1e-6 * hi;
}

}  // namespace creepkit::analysis
