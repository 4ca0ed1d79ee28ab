#pragma once
// Whether N grains can jam in a periodic cell that holds their contact range, known before any work.
//
// A jammed packing of N grains of volume V_g [d_p³] at packing fraction φ has Ω = N V_g / φ, and every
// cell has w_min ≤ Ω^{1/3} (Hadamard's inequality on the rows of h⁻¹: w_1 w_2 w_3 ≤ Ω, w_k = 1/|row k|),
// with equality for a cube. Every jammed packing of the built-in convex shapes is denser than
// kJammedPhiLowerBound = 0.5 (frictionless random jammed packings of spheres reach ≈ 0.64, of octahedra,
// cubes and tetrahedra ≳ 0.6; the committed octahedron packings have 0.76–0.85), so its w_min/2 is at
// most ½ (N V_g / 0.5)^{1/3}. Where that does not exceed the contact range r_c (the circumsphere
// diameter), no jammed cell can hold the neighbour list, whatever the pressure, and the run is refused
// up front. Passing this check is necessary, not sufficient: a denser or sheared final cell can still
// fall below r_c during the minimisation (the neighbour list then refuses it, verlet_list.hpp).
//
// Units: lengths d_p, volumes d_p³. Pure functions.
#include "creepkit/core/contact/evaluate.hpp"

#include <cstdint>

namespace creepkit::core {

/// Packing fraction below every jammed packing of the built-in shapes (see above).
inline constexpr double kJammedPhiLowerBound = 0.5;

/// ½ (n grain_volume / kJammedPhiLowerBound)^{1/3}: the largest w_min/2 a jammed cell of n grains can
/// have [d_p].
double jammed_half_width_bound(std::int64_t n, double grain_volume);

/// The smallest N with jammed_half_width_bound(N, grain_volume) > interaction_range.
std::int64_t smallest_jammable_n(double interaction_range, double grain_volume);

/// Throws std::invalid_argument, one line naming N, the bound, r_c and smallest_jammable_n, unless
/// jammed_half_width_bound(n, V_g) > r_c for shape 0 of the model.
void require_jammable(std::int64_t n, const ContactModel& model);

}  // namespace creepkit::core
