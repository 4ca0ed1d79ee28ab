#include "creepkit/core/dynamics/backend.hpp"

#include "creepkit/core/format.hpp"
#include "creepkit/core/step_strain.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <stdexcept>
#include <string>

namespace creepkit::core {
namespace {

constexpr double kRefStiffness = 0.48714;  // k_ref = Y A_f²/V_p for octahedra, d_p = 1 [Y d_p] (docs/model.md §2.6, §5.3)

[[noreturn]] void bad(const std::string& what, const std::string& field, double value, const std::string& allowed) {
  throw std::invalid_argument(what + ": " + field + " = " + format_number(value) + " " + allowed);
}

}  // namespace

void JamProtocol::validate() const {
  if (n < 1) bad("JamProtocol", "n", static_cast<double>(n), "must be >= 1");
  if (!(phi0 > 0.0 && phi0 < 1.0)) bad("JamProtocol", "phi0", phi0, "must be in (0, 1)");
  if (rsa_attempts < 1) bad("JamProtocol", "rsa_attempts", static_cast<double>(rsa_attempts), "must be >= 1");
  if (progress_every < 1) bad("JamProtocol", "progress_every", static_cast<double>(progress_every), "must be >= 1");
  model.validate();
  jamming.validate();
}

OverdampedParams CreepProtocol::overdamped_params() const {
  OverdampedParams p;
  p.mode = mode;
  p.D_g = D_g;
  p.D_r = D_r;
  p.D_c = D_c;
  p.pressure = pressure;
  p.sigma_ext = sigma_ext;
  p.fixed_cell = fixed_cell;
  return p;
}

FrameScheduleSpec CreepProtocol::schedule() const {
  FrameScheduleSpec s;
  s.duration = duration;
  s.log_from = frames_log_from;
  s.per_decade = frames_per_decade;
  s.every = frames_every;
  s.every_until = frames_every_until;
  s.at = frames_at;
  return s;
}

void CreepProtocol::validate() const {
  const std::string w = "CreepProtocol";
  if (!(duration > 0.0) || !std::isfinite(duration)) bad(w, "duration", duration, "[t_0] must be > 0 and finite");
  if (!(dt > 0.0) || !std::isfinite(dt)) bad(w, "dt", dt, "[t_0] must be > 0 and finite (0 = default before resolving)");
  if (!std::isfinite(frames_log_from)) bad(w, "frames_log_from", frames_log_from, "[t_0] must be finite");
  if (!std::isfinite(frames_every)) bad(w, "frames_every", frames_every, "[t_0] must be finite");
  if (!std::isfinite(frames_every_until)) bad(w, "frames_every_until", frames_every_until, "[t_0] must be finite");
  if (!std::isfinite(observables_every)) bad(w, "observables_every", observables_every, "[t_0] must be finite");
  for (double t : frames_at)
    if (!std::isfinite(t)) bad(w, "frames_at entry", t, "[t_0] must be finite");
  if (!(skin > 0.0) || !std::isfinite(skin)) bad(w, "skin", skin, "[d_p] must be > 0");
  if (integrator.empty()) throw std::invalid_argument(w + ": integrator name is empty");
  try {
    validate_step_strain(step_strain_xx);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(w + ": " + e.what());
  }
  overdamped_params().validate();
}

double default_time_step(const CreepProtocol& protocol, const ContactModel& model, const Cell& start_cell) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(start_cell.metric());
  const double mu = protocol.mode == DissipationMode::kCartesianDrag ? 1.0 : es.eigenvalues().maxCoeff();
  return 0.25 * protocol.D_g / (mu * kRefStiffness * model.law.modulus);
}

CreepProtocol resolve_creep_protocol(CreepProtocol p, const ContactModel& model, const Cell& start_cell) {
  model.validate();
  const double dp = 2.0 * model.shapes[0].inradius();
  if (!(p.D_r > 0.0)) p.D_r = p.mode == DissipationMode::kCartesianDrag ? p.D_g * dp * dp : p.D_g;
  if (!(p.dt > 0.0)) p.dt = default_time_step(p, model, start_cell);
  if (!(p.frames_log_from > 0.0)) p.frames_log_from = 10.0 * p.dt;
  p.validate();
  return p;
}

const std::vector<ObservableInfo>& creep_frame_observables() {
  static const std::vector<ObservableInfo> kSpecs = {
      {"pressure_internal", "Y", false}, {"energy", "Y d_p^3", false},     {"enthalpy_applied", "Y d_p^3", false},
      {"eps_v", "", false},              {"gamma", "", false},            {"eps_xx", "", false},
      {"eps_transverse", "", false},     {"max_force", "Y d_p^2", false}, {"z", "", false},
      {"z_no_rattlers", "", false},      {"n_rattlers", "", false},       {"max_overlap_volume", "d_p^3", false},
      {"n_vertex_face", "", false},      {"n_edge_edge", "", false},      {"n_edge_face", "", false},
      {"n_face_face", "", false},        {"sigma_int", "Y", true},        {"strain", "", true}};
  return kSpecs;
}

}  // namespace creepkit::core
