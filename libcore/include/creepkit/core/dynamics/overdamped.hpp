#pragma once
// Overdamped equations of motion of grains and cell (the paper's Eqs. 1–2, SM Eqs. 9–10; docs/model.md §5.1):
//   Mode A (paper-literal):  D_g ṡ_i   = F̃_i = hᵀ F_i      (ṡ_i = hᵀ F_i / D_g)
//   Mode B (Cartesian RD):  D_g g ṡ_i = F̃_i              (h ṡ_i = F_i / D_g, i.e. ṡ_i = h⁻¹ F_i / D_g)
//   both:                   D_r ω_i   = M_i               (lab-frame angular velocity)
//   both:                   D_c ġ     = σ̃_int − σ̃_app,    σ̃_app = Ω h⁻¹ σ_app h⁻ᵀ (current cell)
// with σ_app = σ_ext e_x⊗e_x + P I (compressive-positive; σ_ext > 0 shortens the cell along x).
// Only the non-affine velocity h ṡ_i is damped; the Cartesian velocity is ṙ_i = h ṡ_i + ḣ s_i.
// Fixed cell (fixed_cell = true): ġ ≡ 0 instead of the cell law, so D_c and σ_app play no role; the grains
// follow the same Mode A/B law in the fixed h (a gradient flow of U alone: U(t) is non-increasing), and
// the rates carry cell_fixed so the integrators keep h bit for bit (heun.hpp). σ_ext must then be 0:
// it acts only through the cell law, and a non-zero value would record a load the run never applies.
//
// Units (docs/model.md §5.4): Mode B t_0 = D_g/(Y d_p) with D_g in force·time/length, D_r = D_g d_p²
// (default); Mode A t_0 = D_g/(Y d_p³), D_r = D_g. D_c in [Y d_p t_0] such that ġ [d_p²/t_0].
#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/dynamics/heun.hpp"
#include "creepkit/core/verlet_list.hpp"
#include "creepkit/core/state.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>

namespace creepkit::core {

/// What the translational drag D_g acts on (docs/model.md §5.1):
///   kLatticeDrag   (Mode A, paper-literal): the lattice velocity, D_g ṡ_i = hᵀ F_i
///   kCartesianDrag (Mode B, production):    the Cartesian non-affine velocity, D_g h ṡ_i = F_i
enum class DissipationMode { kLatticeDrag, kCartesianDrag };

/// "A" | "a" | "lattice-drag" → kLatticeDrag, "B" | "b" | "cartesian-drag" → kCartesianDrag; throws
/// std::invalid_argument otherwise. Files store "A" / "B" (io::dissipation_mode_name).
DissipationMode parse_dissipation_mode(const std::string& name);

struct OverdampedParams {
  DissipationMode mode = DissipationMode::kCartesianDrag;  ///< production default: Mode B (docs/model.md §5.4)
  double D_g = 1.0;        ///< translational dissipation constant (> 0)
  double D_r = 1.0;        ///< rotational dissipation constant (> 0); Mode B default D_g d_p², Mode A D_g
  double D_c = 1.0;        ///< cell dissipation constant (> 0)
  double pressure = 1e-4;  ///< P [Y] (> 0)
  double sigma_ext = 0.0;  ///< extra uniaxial compression along lab x [Y] (≥ 0 in the paper)
  bool fixed_cell = false; ///< ġ ≡ 0 (header comment); requires sigma_ext == 0
  /// Throws std::invalid_argument naming the first bad field, its value and the allowed range.
  void validate() const;
};

/// σ_app = σ_ext e_x⊗e_x + P I [Y], compressive-positive (docs/model.md §3.3).
Eigen::Matrix3d applied_stress(double pressure, double sigma_ext);

/// Rates of a state from its evaluation (forces, moments, σ̃_int); with params.fixed_cell, ġ = 0 and
/// out.cell_fixed = true.
void overdamped_rates(const State& state, const Evaluation& ev, const OverdampedParams& params, StateRates& out);

/// H_app = U + P Ω + Ω_0 σ_ext E_xx(g) [Y d_p³]: the Lyapunov function
/// of the creep dynamics, with E from the start cell h_0 (Green–Lagrange, tension-positive). With a fixed
/// cell it is U plus a constant, so U itself is the Lyapunov function.
double applied_enthalpy(double energy, const Cell& cell, const Cell& start_cell, const OverdampedParams& params);

/// The whole-configuration evaluation packaged as a rate function for the integrator: owns the neighbour
/// list (rebuilt whenever the state has moved out of it; its skin shrinks where the cell needs,
/// SkinFit::kShrinkToFit) and the workspaces. Every call evaluates the
/// state it is given; the last evaluation is kept. Deterministic: forces do not depend on when the list
/// was built (evaluate.hpp), so a resumed run reproduces an uninterrupted one bit for bit.
class OverdampedSystem {
 public:
  OverdampedSystem(ContactModel model, OverdampedParams params, double skin = kDefaultSkin);

  /// Fills `rates` for `state` (the RateFunction of heun.hpp). Throws std::domain_error naming the step,
  /// the grain and the quantity if a force, moment or the stress is not finite.
  void operator()(const State& state, StateRates& rates);
  /// Evaluates without computing rates (for diagnostics and output); same checks.
  const Evaluation& evaluate(const State& state, const EvaluationOptions& options = {});

  const Evaluation& last() const { return eval_; }
  const ContactModel& model() const { return model_; }
  const OverdampedParams& params() const { return params_; }
  void set_params(const OverdampedParams& p);
  const VerletList& verlet_list() const { return nl_; }

 private:
  ContactModel model_;
  OverdampedParams params_;
  VerletList nl_;
  Evaluation eval_;
  EvaluationWorkspace ws_;
};

/// Throws std::domain_error "step S (t = T): non-finite force on grain I ..." if the evaluation has a
/// flagged grain or a non-finite stress. Shared by every consumer of evaluations.
void check_evaluation_finite(const Evaluation& ev, const State& state);

}  // namespace creepkit::core
