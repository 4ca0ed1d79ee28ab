#pragma once
// Jamming at a hydrostatic pressure P by the variable-cell enthalpy method (docs/model.md §4): minimise
//   H(s, q, g) = U(s, q, g) + P Ω(g)
// over grain translations, rotations and the cell with FIRE (fire.hpp) on length-scaled degrees of
// freedom (docs/model.md §4.2):
//   translation  Δu_i [d_p] (Cartesian, non-affine), applied as s_i += h⁻¹ Δu_i;      force F_i
//   rotation     ψ_i = R θ_i [d_p], applied as q_i ← Exp(Δψ_i/R) ⊗ q_i;              force M_i / R
//   cell         L_c ε [d_p] (symmetric strain, L_c = Ω^{1/3}), applied as g ← h (I+Δε)² h,
//                h ← sqrtm(g) at fixed s;                                            force Ω(σ_int − P I)/L_c
// (R = circumradius; −∂H/∂ε = Ω(σ_c − P I) for h → (I+ε)h, evaluate.hpp). The cell block is a full 3×3
// matrix of DOFs whose symmetric entries move together, so FIRE's inner products are Frobenius products.
// Converged when (docs/model.md §4.4) max_i |F_i| < tol P d_p², max_i |M_i| < tol P d_p³ and
// max_ab |σ_int − P I|_ab < tol P (tol = 1e−5). A minimum has F_i = 0, M_i = 0, σ_int = P I.
// The neighbour list shrinks its skin where the shrinking cell needs it (SkinFit::kShrinkToFit,
// verlet_list.hpp); the minimisation does not depend on the skin (forces do not).
#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/dynamics/fire.hpp"
#include "creepkit/core/verlet_list.hpp"
#include "creepkit/core/state.hpp"

#include <cstdint>
#include <functional>

namespace creepkit::core {

/// How a cell step Δε is applied during the minimisation.
enum class CellUpdate {
  /// h ← (I+Δε) h at fixed s: exactly the affine map whose energy gradient is −Ω(σ_c − P I), so FIRE's
  /// force and step agree. h leaves the symmetric gauge during the minimisation; at the end the packing
  /// is rotated rigidly (positions through s, orientations q ← R q with R = sqrtm(g) h⁻¹) into it.
  kAffine,
  /// g ← h (I+Δε)² h, h ← sqrtm(g) at fixed s (the alternative of docs/model.md §4.2): stays in the symmetric gauge,
  /// but each step also rotates the positions by O(anisotropy × Δε) relative to the orientations, which
  /// the force does not account for (docs/model.md §4.2).
  kSymmetricGauge,
};

struct JammingParams {
  double pressure = 1e-4;             ///< target P [Y] (> 0)
  double tolerance = 1e-5;            ///< residual tolerance relative to P (docs/model.md §4.4)
  std::int64_t max_iterations = 2000000;  ///< step cap; reaching it is a failure
  double cell_mass = 1.0;             ///< m_c of the cell DOFs (grain masses are 1)
  double skin = 0.3;                  ///< requested neighbour-list skin [d_p]; smaller where the cell needs (fitted_skin)
  CellUpdate cell_update = CellUpdate::kAffine;
  FireParams fire = default_fire();   ///< Δt in units of sqrt(m/k_ref), k_ref = Y A_f²/V_p (set by default_fire)
  /// FIRE defaults of docs/model.md §4.2: Δt_init = 0.1 and Δt_max = 1 in sqrt(m/k_ref) units for octahedra
  /// (k_ref = 0.48714 Y d_p), and a 0.01 d_p step cap. Δt_max = 1 converges since FIRE measures its power
  /// before the kick (fire.hpp; docs/model.md §4.2 gives the measurements).
  static FireParams default_fire();
  void validate() const;
};

/// Residuals of a configuration relative to P (docs/model.md §4.4, dimensionless).
struct JammingResiduals {
  double force = 0.0;   ///< max_i |F_i| / (P d_p²)
  double moment = 0.0;  ///< max_i |M_i| / (P d_p³)
  double stress = 0.0;  ///< max_ab |σ_int − P I|_ab / P
  double max() const { return std::max(force, std::max(moment, stress)); }
};

JammingResiduals jamming_residuals(const Evaluation& ev, double pressure);

struct JammingProgress {
  std::int64_t iteration = 0;
  double enthalpy = 0.0;  ///< H = U + PΩ [Y d_p³]
  double phi = 0.0;       ///< N V_grain / Ω
  JammingResiduals residuals;
  ListSkin skin;          ///< the neighbour list's skin in use and the cell it was fitted to
};

struct JammingReport {
  std::int64_t iterations = 0;
  bool converged = false;
  double enthalpy_initial = 0.0;  ///< [Y d_p³]
  double enthalpy_final = 0.0;
  double phi_final = 0.0;         ///< N V_grain / Ω at the final state
  JammingResiduals residuals;     ///< at the final state
  std::int64_t fire_restarts = 0;
  std::uint64_t neighbor_builds = 0;
  ListSkin skin;                  ///< the skin that fits the final cell (VerletList::skin_for, ≤ JammingParams::skin)
  bool stopped = false;           ///< returned on a kCheckpointAndStop request (not converged)
};

/// The resumable position of a jamming run, taken at the start of an iteration (after the configuration
/// was evaluated, before the FIRE step): resuming from it continues bit for bit as the uninterrupted run
/// (the evaluation does not depend on when the neighbour list was built: per-grain sums in ascending
/// neighbour order, fixed blocks of grains).
struct JammingCheckpoint {
  State state;                             ///< the configuration (its step counts the FIRE iterations)
  FireState fire;                          ///< FIRE's velocities, Δt, α and counters
  CellUpdate cell_update = CellUpdate::kAffine;  ///< the update in use (kSymmetricGauge after a gauge rotation)
  std::int64_t iteration = 0;              ///< the iteration about to be taken
  double enthalpy_initial = 0.0;           ///< H of the start configuration [Y d_p³]
  std::uint64_t neighbor_builds = 0;       ///< neighbour-list builds so far
  double skin = 0.0;                       ///< the skin that fits this state's cell [d_p] (recorded; a resume refits it)
};

/// What the caller asks for after an iteration's residuals are known.
enum class JammingRequest { kContinue, kCheckpoint, kCheckpointAndStop };

/// Optional hooks of jam(). `control` is called once per iteration (after the residuals are known and the
/// convergence check, so not at the converged iteration) with the progress and `report` = true every
/// `progress_every` iterations; it may ask for a checkpoint, which is handed to `checkpoint` before the
/// FIRE step (kCheckpointAndStop then returns with stopped = true). `resume`: continue from a checkpoint
/// of the same run (same model, parameters and N) instead of from `state` (which is overwritten).
struct JammingHooks {
  std::function<void(const JammingProgress&)> progress;  ///< every progress_every iterations and at the end
  std::int64_t progress_every = 1000;
  std::function<JammingRequest(const JammingProgress&)> control;
  std::function<void(const JammingCheckpoint&)> checkpoint;
  const JammingCheckpoint* resume = nullptr;
};

/// Minimises H in place. `progress` (optional) is called every `progress_every` iterations and at the end.
/// Throws std::runtime_error if the step cap is reached without convergence (message gives the residuals),
/// std::domain_error if the configuration becomes non-finite.
JammingReport jam(State& state, const ContactModel& model, const JammingParams& params,
                  const std::function<void(const JammingProgress&)>& progress = {},
                  std::int64_t progress_every = 1000);

/// The same with checkpoint hooks and resume (JammingHooks). Throws std::invalid_argument if the resume
/// point does not fit (N, FIRE DOF count, iteration beyond the step cap).
JammingReport jam(State& state, const ContactModel& model, const JammingParams& params, const JammingHooks& hooks);

/// Plain steepest descent on the same scaled DOFs: x ← x + η F for `iterations` steps (η [d_p per unit
/// scaled force]). Returns H after the last step. Used to check that a jammed state is a minimum.
double steepest_descent(State& state, const ContactModel& model, double pressure, double step, std::int64_t iterations,
                        double skin = 0.3, CellUpdate cell_update = CellUpdate::kAffine);

/// Rotates a state rigidly into the symmetric gauge: h → sqrtm(hᵀh) = R h (R proper orthogonal), s kept
/// (so positions rotate by R), q_i ← R q_i. Energy, forces (rotated) and stress invariants are unchanged.
void rotate_to_symmetric_gauge(State& state);

/// H = U + P Ω of a state [Y d_p³] (evaluates it).
double enthalpy(const State& state, const ContactModel& model, double pressure);

}  // namespace creepkit::core
