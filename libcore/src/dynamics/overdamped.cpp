#include "creepkit/core/dynamics/overdamped.hpp"
#include "creepkit/core/excerpt.hpp"
#include "creepkit/core/format.hpp"

#include "creepkit/core/strain.hpp"
#include "parallel_threshold.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace creepkit::core {
namespace {
using detail::kParallelMinGrains;
std::string num12(double x) { return format_number(x, 12); }

}  // namespace

DissipationMode parse_dissipation_mode(const std::string& name) {
  if (name == "A" || name == "a" || name == "lattice-drag") return DissipationMode::kLatticeDrag;
  if (name == "B" || name == "b" || name == "cartesian-drag") return DissipationMode::kCartesianDrag;
  throw std::invalid_argument("dissipation mode '" + excerpt(name) +
                              "': must be A or lattice-drag (paper-literal) or B or cartesian-drag (production)");
}

void OverdampedParams::validate() const {
  auto positive = [](double v, const char* name, const char* unit) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string(name) + " = " + num12(v) + " must be finite and > 0 " + unit);
  };
  positive(D_g, "D_g", "");
  positive(D_r, "D_r", "");
  positive(D_c, "D_c", "");
  positive(pressure, "pressure", "[Y]");
  if (!std::isfinite(sigma_ext)) throw std::invalid_argument("sigma_ext = " + num12(sigma_ext) + " must be finite [Y]");
  if (fixed_cell && sigma_ext != 0.0)
    throw std::invalid_argument("sigma_ext = " + num12(sigma_ext) +
                                " [Y] must be 0 with a fixed cell (the applied stress acts only through the cell law)");
}

Eigen::Matrix3d applied_stress(double pressure, double sigma_ext) {
  Eigen::Matrix3d s = pressure * Eigen::Matrix3d::Identity();
  s(0, 0) += sigma_ext;
  return s;
}

void overdamped_rates(const State& x, const Evaluation& ev, const OverdampedParams& p, StateRates& out) {
  const auto n = static_cast<std::int64_t>(x.size());
  out.s_dot.resize(x.size());
  out.omega.resize(x.size());
  const Eigen::Matrix3d& h = x.cell.h();
  const Eigen::Matrix3d& hi = x.cell.h_inv();
  const bool lattice_drag = p.mode == DissipationMode::kLatticeDrag;
  const double inv_dg = 1.0 / p.D_g, inv_dr = 1.0 / p.D_r;
#pragma omp parallel for schedule(static) if (n >= kParallelMinGrains)
  for (std::int64_t i = 0; i < n; ++i) {
    out.s_dot[i] = lattice_drag ? Eigen::Vector3d(h.transpose() * ev.force[i] * inv_dg) : Eigen::Vector3d(hi * ev.force[i] * inv_dg);
    out.omega[i] = ev.moment[i] * inv_dr;
  }
  out.cell_fixed = p.fixed_cell;
  if (p.fixed_cell) {
    out.g_dot.setZero();
    return;
  }
  const Eigen::Matrix3d st_app = x.cell.stress_to_lattice(applied_stress(p.pressure, p.sigma_ext));
  const Eigen::Matrix3d gd = (ev.sigma_int_lattice - st_app) / p.D_c;
  out.g_dot = 0.5 * (gd + gd.transpose());
}

double applied_enthalpy(double energy, const Cell& cell, const Cell& start, const OverdampedParams& p) {
  const CellStrain e = cell_strain(cell, start);
  return energy + p.pressure * cell.volume() + start.volume() * p.sigma_ext * e.E(0, 0);
}

void check_evaluation_finite(const Evaluation& ev, const State& x) {
  const std::string where = "step " + std::to_string(x.step) + " (t = " + num12(x.time) + "): ";
  if (ev.n_flagged_grains > 0) {
    for (std::size_t i = 0; i < ev.grain_flags.size(); ++i)
      if (ev.grain_flags[i] & kGrainNonFinite)
        throw std::domain_error(where + "non-finite force or moment on grain " + std::to_string(i) +
                                " (overlap too large? reduce the time step)");
    for (std::size_t i = 0; i < ev.grain_flags.size(); ++i)
      if (ev.grain_flags[i])
        throw std::domain_error(where + "contact kernel error on grain " + std::to_string(i) + " (" +
                                describe_pair_flags(ev.pair_flags) + ")");
  }
  if (!ev.sigma_int.allFinite() || !std::isfinite(ev.energy))
    throw std::domain_error(where + "non-finite internal stress or energy");
}

OverdampedSystem::OverdampedSystem(ContactModel model, OverdampedParams params, double skin)
    : model_(std::move(model)), params_(params), nl_(model_.interaction_range(), skin, SkinFit::kShrinkToFit) {
  model_.validate();
  params_.validate();
}

void OverdampedSystem::set_params(const OverdampedParams& p) {
  p.validate();
  params_ = p;
}

const Evaluation& OverdampedSystem::evaluate(const State& x, const EvaluationOptions& options) {
  nl_.update(x.cell, x.s);
  EvaluationOptions o = options;
  o.check_neighbor_list = false;  // update() just made it valid
  evaluate_configuration(x, model_, nl_, eval_, ws_, o);
  check_evaluation_finite(eval_, x);
  return eval_;
}

void OverdampedSystem::operator()(const State& x, StateRates& rates) {
  EvaluationOptions o;
  o.classify_contacts = false;
  o.collect_contacts = false;
  evaluate(x, o);
  overdamped_rates(x, eval_, params_, rates);
}

}  // namespace creepkit::core
