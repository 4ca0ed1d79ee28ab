#pragma once
// The explicit stage recurrence that fix creepkit/overdamped runs, one LAMMPS timestep per stage: Heun's
// predictor–corrector and RKC2 written in one form, as increments δ_j from the step's start X_0 in its
// tangent space (docs/model.md §5.2, libcore's heun.hpp and rkc.hpp):
//   δ_0 = 0,   δ_1 = μ̃_1 Δt F(X_0),
//   δ_j = μ_j δ_{j−1} + ν_j δ_{j−2} + μ̃_j Δt F(X_0 ⊕ δ_{j−1}) + γ̃_j Δt F(X_0),   j = 2..S,
//   X_{n+1} = X_0 ⊕ δ_S.
// Heun (S = 2): μ̃_1 = 1, μ_2 = ν_2 = 0, μ̃_2 = γ̃_2 = ½, i.e. X* = X_0 ⊕ Δt F_0 and
//   X_{n+1} = X_0 ⊕ (Δt/2)(F_0 + F(X*)), libcore's heun_step.
// RKC2 (S stages): the coefficients of core::RkcCoefficients::make(S), libcore's RkcIntegrator.
// The two engines therefore take the same steps; they differ by the order of floating-point operations
// (½Δt F_0 + ½Δt F_1 against ½Δt (F_0 + F_1)) and by LAMMPS' force summation order: round-off.
#include <string>
#include <vector>

namespace creepkit::lammps {

struct StageScheme {
  std::string name;  ///< "heun" or "rkc2:S", as core::make_integrator spells it
  int stages = 0;    ///< S: force evaluations (LAMMPS timesteps) per creep step
  /// Index j = 0..S (index 0 unused); c_j is the stage time of X_0 ⊕ δ_j as a fraction of Δt.
  std::vector<double> mu, nu, mu_tilde, gamma_tilde, c;

  /// "heun" or "rkc2:S" (2 ≤ S ≤ 200). Throws std::invalid_argument with core::make_integrator's message
  /// for any other name.
  static StageScheme make(const std::string& name);
};

}  // namespace creepkit::lammps
