#pragma once
// Exact constants of the octahedron geometry used by several tests. constexpr, so that other constants
// initialised from them at namespace scope never see them before their own initialisation (an inline
// variable initialised at run time by std::sqrt could be read as 0 from another unit of a unity build).

namespace creepkit::test {

inline constexpr double kSqrt3 = 1.7320508075688772935;  // √3, the same double as std::sqrt(3.0)

}  // namespace creepkit::test
