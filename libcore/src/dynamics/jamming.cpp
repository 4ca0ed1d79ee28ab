#include "creepkit/core/dynamics/jamming.hpp"
#include "creepkit/core/format.hpp"

#include "creepkit/core/dynamics/overdamped.hpp"
#include "creepkit/core/verlet_list.hpp"
#include "creepkit/core/orientation.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace creepkit::core {
namespace {

constexpr double kRefStiffness = 0.48714;  // k_ref = Y A_f²/V_p for octahedra with d_p = 1 (docs/model.md §2.6)

std::string num6(double x) { return format_number(x, 6); }

double grain_volume_sum(const State& x, const ContactModel& m) {
  double v = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) v += m.shapes[static_cast<std::size_t>(x.species_of(i))].volume();
  return v;
}

// Scaled generalized force −∂H/∂x of the DOF layout [Δu (3N) | ψ (3N) | cell (9)].
void scaled_force(const State& x, const Evaluation& ev, const ContactModel& m, double P, Eigen::VectorXd& f) {
  const auto n = static_cast<Eigen::Index>(x.size());
  f.resize(6 * n + 9);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double R = m.shapes[static_cast<std::size_t>(x.species_of(static_cast<std::size_t>(i)))].circumradius();
    f.segment<3>(3 * i) = ev.force[static_cast<std::size_t>(i)];
    f.segment<3>(3 * n + 3 * i) = ev.moment[static_cast<std::size_t>(i)] / R;
  }
  const double omega = x.cell.volume();
  const double Lc = std::cbrt(omega);
  const Eigen::Matrix3d fc = omega * (ev.sigma_int - P * Eigen::Matrix3d::Identity()) / Lc;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) f[6 * n + 3 * r + c] = fc(r, c);
}

void apply_displacement(State& x, const ContactModel& m, const Eigen::VectorXd& dx, CellUpdate mode) {
  const auto n = static_cast<Eigen::Index>(x.size());
  const Eigen::Matrix3d hi = x.cell.h_inv();
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double R = m.shapes[static_cast<std::size_t>(x.species_of(k))].circumradius();
    const Eigen::Vector3d ds = hi * dx.segment<3>(3 * i);
    x.s_unwrapped[k] += ds;
    x.s[k] = Cell::wrap(x.s[k] + ds);
    x.q[k] = apply_rotation_increment(x.q[k], dx.segment<3>(3 * n + 3 * i) / R);
  }
  const double Lc = std::cbrt(x.cell.volume());
  Eigen::Matrix3d de;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) de(r, c) = dx[6 * n + 3 * r + c] / Lc;
  de = (0.5 * (de + de.transpose())).eval();
  const Eigen::Matrix3d a = Eigen::Matrix3d::Identity() + de;
  const Eigen::Matrix3d& h = x.cell.h();
  if (mode == CellUpdate::kAffine)
    x.cell = Cell::from_h(a * h);
  else
    x.cell = Cell::from_metric(h * a * a * h);
}

}  // namespace

FireParams JammingParams::default_fire() {
  FireParams f;
  const double t = 1.0 / std::sqrt(kRefStiffness);
  f.dt_init = 0.1 * t;
  f.dt_max = 1.0 * t;  // docs/model.md §4.2 (0.7 t was a workaround for the biased FIRE power, fire.cpp)
  f.max_step = 0.01;
  return f;
}

void JammingParams::validate() const {
  if (!(pressure > 0.0) || !std::isfinite(pressure))
    throw std::invalid_argument("jamming: pressure = " + num6(pressure) + " must be > 0 [Y]");
  if (!(tolerance > 0.0)) throw std::invalid_argument("jamming: tolerance = " + num6(tolerance) + " must be > 0");
  if (max_iterations < 1) throw std::invalid_argument("jamming: max_iterations must be >= 1");
  if (!(cell_mass > 0.0)) throw std::invalid_argument("jamming: cell_mass = " + num6(cell_mass) + " must be > 0");
  if (!(skin >= 0.0)) throw std::invalid_argument("jamming: skin = " + num6(skin) + " must be >= 0 [d_p]");
  fire.validate();
}

JammingResiduals jamming_residuals(const Evaluation& ev, double P) {
  JammingResiduals r;
  for (const auto& f : ev.force) r.force = std::max(r.force, f.norm());
  for (const auto& m : ev.moment) r.moment = std::max(r.moment, m.norm());
  r.force /= P;
  r.moment /= P;
  r.stress = (ev.sigma_int - P * Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() / P;
  return r;
}

JammingReport jam(State& x, const ContactModel& m, const JammingParams& p,
                  const std::function<void(const JammingProgress&)>& progress, std::int64_t progress_every) {
  JammingHooks hooks;
  hooks.progress = progress;
  hooks.progress_every = progress_every;
  return jam(x, m, p, hooks);
}

JammingReport jam(State& x, const ContactModel& m, const JammingParams& p, const JammingHooks& hooks) {
  p.validate();
  m.validate();
  if (hooks.resume) x = hooks.resume->state;
  x.validate(static_cast<std::int32_t>(m.shapes.size()));
  VerletList nl(m.interaction_range(), p.skin, SkinFit::kShrinkToFit);
  Evaluation ev;
  EvaluationWorkspace ws;
  EvaluationOptions eo;
  eo.classify_contacts = false;
  eo.collect_contacts = false;
  eo.check_neighbor_list = false;
  const auto n = static_cast<Eigen::Index>(x.size());
  Eigen::VectorXd inv_mass = Eigen::VectorXd::Ones(6 * n + 9);
  inv_mass.tail<9>().setConstant(1.0 / p.cell_mass);
  FireState fire = make_fire_state(6 * n + 9, p.fire);
  const double vgrains = grain_volume_sum(x, m);
  const std::int64_t progress_every = std::max<std::int64_t>(1, hooks.progress_every);
  Eigen::VectorXd f;
  JammingReport rep;
  auto evaluate = [&]() {
    nl.update(x.cell, x.s);
    evaluate_configuration(x, m, nl, ev, ws, eo);
    check_evaluation_finite(ev, x);
  };
  // FIRE until converged. With the affine cell update h leaves the symmetric gauge; once converged the
  // packing is rotated rigidly back into it. The residuals are re-checked there (the max-entry stress
  // residual is not rotation invariant), and FIRE continues in the symmetric gauge if they grew.
  CellUpdate mode = p.cell_update;
  std::int64_t it0 = 0;
  std::uint64_t builds0 = 0;
  if (hooks.resume) {
    const JammingCheckpoint& ck = *hooks.resume;
    if (ck.fire.velocity.size() != 6 * n + 9)
      throw std::invalid_argument("jamming: resume point has " + std::to_string(ck.fire.velocity.size()) +
                                  " FIRE degrees of freedom, expected 6 N + 9 = " + std::to_string(6 * n + 9));
    if (ck.iteration < 0 || ck.iteration > p.max_iterations)
      throw std::invalid_argument("jamming: resume point iteration " + std::to_string(ck.iteration) +
                                  " is outside [0, max_iterations = " + std::to_string(p.max_iterations) + "]");
    fire = ck.fire;
    mode = ck.cell_update;
    it0 = ck.iteration;
    builds0 = ck.neighbor_builds;
    rep.enthalpy_initial = ck.enthalpy_initial;
    evaluate();
  } else {
    evaluate();
    rep.enthalpy_initial = ev.energy + p.pressure * x.cell.volume();
  }
  for (std::int64_t it = it0;; ++it) {
    JammingResiduals res = jamming_residuals(ev, p.pressure);
    bool done = res.max() < p.tolerance;
    if (done && !x.cell.is_symmetric_gauge(0.0)) {
      rotate_to_symmetric_gauge(x);
      evaluate();
      res = jamming_residuals(ev, p.pressure);
      done = res.max() < p.tolerance;
      mode = CellUpdate::kSymmetricGauge;
    }
    const JammingProgress now{it, ev.energy + p.pressure * x.cell.volume(), vgrains / x.cell.volume(), res, nl.skin_in_use()};
    if (hooks.progress && (done || it % progress_every == 0)) hooks.progress(now);
    if (done) {
      rep.converged = true;
      rep.iterations = it;
      rep.residuals = res;
      break;
    }
    if (it >= p.max_iterations)
      throw std::runtime_error("jamming did not converge in " + std::to_string(p.max_iterations) +
                               " FIRE iterations: residuals force " + num6(res.force) + ", moment " + num6(res.moment) +
                               ", stress " + num6(res.stress) + " (relative to P; tolerance " + num6(p.tolerance) + ")");
    const JammingRequest req = hooks.control ? hooks.control(now) : JammingRequest::kContinue;
    if (req != JammingRequest::kContinue && hooks.checkpoint) {
      hooks.checkpoint(JammingCheckpoint{x, fire, mode, it, rep.enthalpy_initial, builds0 + nl.n_builds(), nl.skin_for(x.cell).skin});
    }
    if (req == JammingRequest::kCheckpointAndStop) {
      rep.stopped = true;
      rep.iterations = it;
      rep.residuals = res;
      break;
    }
    scaled_force(x, ev, m, p.pressure, f);
    const Eigen::VectorXd dx = fire_iteration(fire, f, inv_mass, p.fire);
    apply_displacement(x, m, dx, mode);
    x.step += 1;
    evaluate();
  }
  rep.enthalpy_final = ev.energy + p.pressure * x.cell.volume();
  rep.phi_final = vgrains / x.cell.volume();
  rep.fire_restarts = fire.n_restarts;
  rep.neighbor_builds = builds0 + nl.n_builds();
  rep.skin = nl.skin_for(x.cell);
  return rep;
}

double enthalpy(const State& x, const ContactModel& m, double P) {
  EvaluationOptions eo;
  eo.collect_contacts = false;
  eo.classify_contacts = false;
  const Evaluation ev = evaluate_configuration(x, m, eo);
  return ev.energy + P * x.cell.volume();
}

void rotate_to_symmetric_gauge(State& x) {
  const Cell sym = x.cell.symmetric_gauge();
  const Eigen::Matrix3d R = sym.h() * x.cell.h_inv();
  const Eigen::Quaterniond qr(R);
  for (auto& q : x.q) q = (qr * q).normalized();
  x.cell = sym;
}

double steepest_descent(State& x, const ContactModel& m, double P, double step, std::int64_t iterations, double skin,
                        CellUpdate mode) {
  VerletList nl(m.interaction_range(), skin, SkinFit::kShrinkToFit);
  Evaluation ev;
  EvaluationWorkspace ws;
  EvaluationOptions eo;
  eo.classify_contacts = false;
  eo.collect_contacts = false;
  eo.check_neighbor_list = false;
  Eigen::VectorXd f;
  for (std::int64_t it = 0; it < iterations; ++it) {
    nl.update(x.cell, x.s);
    evaluate_configuration(x, m, nl, ev, ws, eo);
    check_evaluation_finite(ev, x);
    scaled_force(x, ev, m, P, f);
    apply_displacement(x, m, step * f, mode);
  }
  nl.update(x.cell, x.s);
  evaluate_configuration(x, m, nl, ev, ws, eo);
  return ev.energy + P * x.cell.volume();
}

}  // namespace creepkit::core
