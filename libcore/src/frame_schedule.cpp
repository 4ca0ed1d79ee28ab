#include "creepkit/core/dynamics/frame_schedule.hpp"

#include "creepkit/core/format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace creepkit::core {

std::vector<FrameEvent> frame_schedule(const FrameScheduleSpec& spec) {
  const double T = spec.duration;
  if (!(T > 0.0) || !std::isfinite(T))
    throw std::invalid_argument("frame_schedule: duration = " + format_number(T) + " [t_0] must be > 0 and finite");
  if (!std::isfinite(spec.log_from) || !std::isfinite(spec.every))
    throw std::invalid_argument("frame_schedule: frames-log-from = " + format_number(spec.log_from) + ", frames-every = " +
                                format_number(spec.every) + " [t_0] must be finite");
  const double bound = T * (1 + 1e-12);
  std::vector<FrameEvent> ev;
  if (spec.log_from > 0.0 && spec.per_decade > 0)
    for (int k = 0;; ++k) {
      const double t = spec.log_from * std::pow(10.0, static_cast<double>(k) / spec.per_decade);
      if (t > bound) break;
      ev.push_back({t, kFrameLog});
    }
  if (spec.every > 0.0)
    for (std::int64_t k = 1;; ++k) {
      const double t = decimal_multiple(k, spec.every);
      if (t > bound) break;
      ev.push_back({t, kFrameUniform});
    }
  for (double t : spec.at)
    if (t > 0.0 && t <= bound) ev.push_back({t, kFrameRequested});
  ev.push_back({T, kFrameNone});
  // Stable: equal times keep the order log, uniform, requested, end (the kinds are OR-ed anyway).
  std::stable_sort(ev.begin(), ev.end(), [](const FrameEvent& a, const FrameEvent& b) { return a.time < b.time; });
  std::vector<FrameEvent> merged;
  for (const FrameEvent& e : ev) {
    if (!merged.empty() && std::abs(e.time - merged.back().time) <= 1e-9 * std::max(1.0, e.time))
      merged.back().kind = static_cast<std::uint8_t>(merged.back().kind | e.kind);
    else
      merged.push_back(e);
  }
  return merged;
}

double decimal_multiple(std::int64_t k, double x) {
  const double plain = static_cast<double>(k) * x;
  if (!std::isfinite(x) || x == 0.0) return plain;
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, std::abs(x));  // shortest round-trip form
  if (res.ec != std::errc()) return plain;
  // digits [. digits] [e ±exp]: x = m · 10^p with the integer m of all digits
  std::int64_t m = 0;
  int p = 0;
  bool after_point = false;
  const char* c = buf;
  for (; c != res.ptr && *c != 'e'; ++c) {
    if (*c == '.') {
      after_point = true;
      continue;
    }
    if (m > (std::int64_t{1} << 53) / 10) return plain;
    m = 10 * m + (*c - '0');
    if (after_point) --p;
  }
  if (c != res.ptr) {  // exponent
    int e = 0;
    const auto er = std::from_chars(c + 1 + (c[1] == '+' ? 1 : 0), res.ptr, e);
    if (er.ec != std::errc()) return plain;
    p += e;
  }
  constexpr std::int64_t kExact = std::int64_t{1} << 53;
  const std::int64_t ak = k < 0 ? -k : k;
  if (m == 0 || ak > kExact / m) return plain;
  const double sign = (k < 0) != (x < 0) ? -1.0 : 1.0;
  const double km = sign * static_cast<double>(ak * m);  // exact: |k m| < 2⁵³
  // Powers of ten up to 10²² are exact doubles, so one multiplication or division rounds once: the result
  // is the double nearest to k·m·10^p.
  static constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                        1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  if (p >= 0) return p <= 22 ? km * kPow10[p] : plain;
  return -p <= 22 ? km / kPow10[-p] : plain;
}

}  // namespace creepkit::core
