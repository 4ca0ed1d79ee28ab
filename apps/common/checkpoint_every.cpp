#include "checkpoint_every.hpp"

#include "creepkit/core/excerpt.hpp"

#include <boost/program_options/errors.hpp>

#include <cmath>
#include <stdexcept>

namespace creepkit::app {

CheckpointEvery parse_checkpoint_every(const std::string& s) {
  namespace po = boost::program_options;
  const std::string expected = "--checkpoint-every " + core::excerpt(s) + ": expected e.g. 10min, 90s or 5000steps";
  // Every number is checked before it is used or converted: finite, > 0, and a step count a whole number
  // an int64 holds (1e300steps must not reach the conversion).
  constexpr double kMaxSteps = 9.0e18;
  CheckpointEvery c;
  auto number = [&](std::size_t len) {
    const std::string n = s.substr(0, s.size() - len);
    std::size_t used = 0;
    const double v = std::stod(n, &used);
    if (used != n.size() || !(v > 0) || !std::isfinite(v)) throw po::error(expected);
    return v;
  };
  try {
    if (s.size() > 5 && s.substr(s.size() - 5) == "steps") {
      const double v = number(5);
      if (v != std::floor(v) || v > kMaxSteps) throw po::error(expected);
      c.steps = static_cast<std::int64_t>(v);
      c.seconds = 0;
    } else if (s.size() > 3 && s.substr(s.size() - 3) == "min") {
      c.seconds = 60.0 * number(3);
      if (!std::isfinite(c.seconds)) throw po::error(expected);
    } else if (s.size() > 1 && s.back() == 's') {
      c.seconds = number(1);
    } else {
      throw po::error(expected);
    }
  } catch (const std::invalid_argument&) {
    throw po::error(expected);
  } catch (const std::out_of_range&) {
    throw po::error(expected);
  }
  return c;
}

}  // namespace creepkit::app
