#pragma once
// The parameters of a creep run as JSON: the block /parameters/creep of a creepkit-creep trajectory
// (docs/file-format.md) and the run options a checkpoint stores, which a resume compares key by key.
// One typed record, one writer and one reader, so that the run, its trajectory and every reader of it
// (creepkit-fit, creepkit-study, scripts) agree on the keys.
//
// Keys (units: times t_0, stresses Y, lengths d_p):
//   packing (absolute path), sigma_ext, duration, mode ("A" | "B"), dt, D_g, D_r, D_c, frames_log_from,
//   frames_per_decade, frames_every, frames_every_until, frames_at [...], observables_every, skin,
//   integrator, fixed_cell, step_strain_xx                 — the run options (creep_run_options)
//   pressure, t_0 (the time unit: "D_g/(Y d_p)" in Mode B, "D_g/(Y d_p^3)" in Mode A),
//   sigma_int_before_step [6] (Voigt xx yy zz yz xz xy, only after a step strain)   — the block adds these
// Values are those of the resolved protocol (core::resolve_creep_protocol: dt, D_r, frames_log_from
// filled in), so a trajectory states the run exactly.
// Older trajectories: integrator, fixed_cell, step_strain_xx, frames_every_until, frames_at,
// observables_every and the block's pressure came later; when absent they read as their defaults
// ("heun", false, 0, 0, none, 0, and the trajectory's top-level /parameters pressure, the packing's).
#include "creepkit/core/dynamics/backend.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <string>

namespace creepkit::io {

struct CreepParameters {
  std::string packing;            ///< the start packing (absolute path)
  core::CreepProtocol protocol;   ///< resolved; protocol.pressure = the packing's P [Y]
  /// σ_int of the packing before the step strain, Voigt order [Y] (compressive-positive); only with one.
  std::optional<std::array<double, 6>> sigma_int_before_step;
};

/// "A" (kLatticeDrag) or "B" (kCartesianDrag): the value stored in /parameters and in checkpoints, read
/// back by core::parse_dissipation_mode.
std::string dissipation_mode_name(core::DissipationMode mode);

/// The options that define the run (the keys of the first group above).
nlohmann::json creep_run_options(const CreepParameters& parameters);

/// The /parameters/creep block: the run options, pressure, t_0 and sigma_int_before_step if set.
nlohmann::json to_json(const CreepParameters& parameters);

/// Reads the creep block of a trajectory's whole /parameters (`trajectory_parameters["creep"]`). Throws
/// std::runtime_error "/parameters/creep/KEY: problem" for a missing block, a missing required key or a
/// value of the wrong type.
CreepParameters creep_parameters_from_json(const nlohmann::json& trajectory_parameters);

}  // namespace creepkit::io
