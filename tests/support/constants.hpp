#pragma once
// Exact constants of the octahedron geometry used by several tests.
#include <cmath>

namespace creepkit::test {

inline const double kSqrt3 = std::sqrt(3.0);

}  // namespace creepkit::test
