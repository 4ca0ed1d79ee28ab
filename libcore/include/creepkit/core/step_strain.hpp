#pragma once
// Affine uniaxial step strain of a configuration (the start of a stress-relaxation run, backend.hpp):
//   h → (I + ε x̂x̂) h,   s_i, s_i^u, q_i unchanged,   so r_i = h s_i → (I + ε x̂x̂) r_i.
// Only row x of h is scaled, by (1 + ε): every lab-frame x coordinate (cell vectors and grain positions)
// is multiplied by 1 + ε, y and z are untouched, and orientations keep their lab-frame values. The gauge
// of h is kept as given (a symmetric h becomes non-symmetric; no re-gauging, which would rotate the
// lab frame). Grains move exactly affinely: lattice coordinates are bit for bit those of the input.
//
// Sign convention: ε is the engineering strain along x, tension-positive like the Green–Lagrange strain of
// strain.hpp (E_xx = ε + ε²/2 against the unstrained cell). A compressive step is ε < 0 and shortens the
// cell along x; with creepkit's compressive-positive stresses it raises σ_xx. Dimensionless.
// Validity: −1 < ε < 1 (det h > 0 needs 1 + ε > 0; the upper bound only rejects nonsense). Pure and
// deterministic.
#include "creepkit/core/state.hpp"

namespace creepkit::core {

/// Largest |ε| accepted by step_strain_xx.
inline constexpr double kMaxStepStrain = 1.0;

/// Throws std::invalid_argument naming the value unless ε is finite and |ε| < kMaxStepStrain.
void validate_step_strain(double eps_xx);

/// The cell (I + ε x̂x̂) h (gauge kept; validates ε).
Cell step_strained_cell(const Cell& cell, double eps_xx);

/// `state` with its cell step-strained and everything else (lattice coordinates, orientations, species,
/// step, time) unchanged. ε = 0 returns the state bit for bit.
State step_strain_xx(const State& state, double eps_xx);

}  // namespace creepkit::core
