#include "creepkit/core/random_packing.hpp"
#include "creepkit/core/spatial_order.hpp"
#include "creepkit/core/format.hpp"

#include "creepkit/core/orientation.hpp"

#include <Random123/boxmuller.hpp>
#include <Random123/philox.h>
#include <Random123/uniform.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace creepkit::core {
namespace {


// Stream ids of the generator (counter word 1), one per use.
constexpr std::uint64_t kStreamPosition = 0x7061636b706f73ULL;     // "packpos"
constexpr std::uint64_t kStreamOrientation = 0x7061636b6f7269ULL;  // "packori"

Eigen::Vector3d clamp_norm(const Eigen::Vector3d& v, double cap) {
  const double n = v.norm();
  return n > cap ? Eigen::Vector3d(v * (cap / n)) : v;
}

}  // namespace

void RandomPackingParams::validate() const {
  if (n < 1) throw std::invalid_argument("RandomPackingParams: n = " + std::to_string(n) + " must be >= 1");
  if (!(packing_fraction > 0.0 && packing_fraction <= 1.0))
    throw std::invalid_argument("RandomPackingParams: packing_fraction = " + format_number(packing_fraction) +
                                " must be in (0, 1]");
  if (relaxation_steps < 0)
    throw std::invalid_argument("RandomPackingParams: relaxation_steps = " + std::to_string(relaxation_steps) +
                                " must be >= 0");
  if (!(max_step > 0.0) || !std::isfinite(max_step))
    throw std::invalid_argument("RandomPackingParams: max_step = " + format_number(max_step) + " must be > 0 [d_p]");
  if (!(mobility > 0.0) || !std::isfinite(mobility))
    throw std::invalid_argument("RandomPackingParams: mobility = " + format_number(mobility) + " must be > 0 [d_p/(Y d_p^2)]");
  if (!(target_max_overlap >= 0.0))
    throw std::invalid_argument("RandomPackingParams: target_max_overlap = " + format_number(target_max_overlap) +
                                " must be >= 0 [d_p^3]");
  if (!(skin >= 0.0) || !std::isfinite(skin))
    throw std::invalid_argument("RandomPackingParams: skin = " + format_number(skin) + " must be >= 0 [d_p]");
}

State make_random_packing(const RandomPackingParams& params, const ContactModel& model, RandomPackingReport* report) {
  params.validate();
  model.validate();
  const std::int64_t n = params.n;
  const double vs = model.shapes.front().volume();
  const double L = std::cbrt(static_cast<double>(n) * vs / params.packing_fraction);
  const Cell cell = Cell::from_h(L * Eigen::Matrix3d::Identity());

  using Rng = r123::Philox4x64;
  Rng rng;
  const Rng::key_type key = {{params.seed, 0}};
  std::vector<Eigen::Vector3d> s(static_cast<std::size_t>(n));
  std::vector<Eigen::Quaterniond> q(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    const std::uint64_t id = static_cast<std::uint64_t>(i);
    const Rng::ctr_type cp = {{id, kStreamPosition, 0, 0}};
    const Rng::ctr_type rp = rng(cp, key);
    // u01 maps to (0,1]; 1 - u lies in [0,1).
    s[static_cast<std::size_t>(i)] = Eigen::Vector3d(1.0 - r123::u01<double>(rp[0]), 1.0 - r123::u01<double>(rp[1]),
                                                     1.0 - r123::u01<double>(rp[2]));
    for (std::uint64_t attempt = 0;; ++attempt) {
      const Rng::ctr_type co = {{id, kStreamOrientation, attempt, 0}};
      const Rng::ctr_type ro = rng(co, key);
      const r123::double2 g01 = r123::boxmuller(ro[0], ro[1]);
      const r123::double2 g23 = r123::boxmuller(ro[2], ro[3]);
      Eigen::Quaterniond qi(g01.x, g01.y, g23.x, g23.y);  // (w, x, y, z)
      const double nrm = qi.norm();
      if (nrm > 1e-6) {
        q[static_cast<std::size_t>(i)] = Eigen::Quaterniond(qi.coeffs() / nrm);
        break;
      }
    }
  }
  State state = make_state(cell, s, q);
  sort_grains_spatially(state);  // memory locality of the force loop (spatial_order.hpp)

  VerletList nl(model.interaction_range(), params.skin);
  nl.build(state.cell, state.s);
  const double R = model.shapes.front().circumradius();
  const double mu = params.mobility;  // [d_p / (Y d_p²)]
  EvaluationOptions opt;
  opt.classify_contacts = false;
  opt.collect_contacts = false;
  Evaluation ev;
  EvaluationWorkspace ws;
  int steps = 0;
  evaluate_configuration(state, model, nl, ev, ws, opt);
  while (steps < params.relaxation_steps && ev.max_overlap_volume > params.target_max_overlap) {
    if (!ev.ok())
      throw std::runtime_error("make_random_packing: relaxation step " + std::to_string(steps) + ": " +
                               std::to_string(ev.n_flagged_grains) + " flagged grains (" +
                               describe_pair_flags(ev.pair_flags) + ")");
#pragma omp parallel for schedule(static) if (n >= 1024)
    for (std::int64_t i = 0; i < n; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const Eigen::Vector3d dr = clamp_norm(mu * ev.force[k], params.max_step);
      const Eigen::Vector3d dth = clamp_norm(mu * ev.moment[k] / (R * R), params.max_step / R);
      const Eigen::Vector3d ds = state.cell.h_inv() * dr;
      state.s_unwrapped[k] += ds;
      state.s[k] = Cell::wrap(state.s[k] + ds);
      state.q[k] = apply_rotation_increment(state.q[k], dth);
    }
    ++steps;
    nl.update(state.cell, state.s);
    evaluate_configuration(state, model, nl, ev, ws, opt);
  }
  if (report) {
    report->steps = steps;
    report->energy = ev.energy;
    report->max_overlap_volume = ev.max_overlap_volume;
    report->contacts_per_grain = ev.contacts_per_grain();
    report->pressure = ev.pressure;
  }
  return state;
}

State replicate_packing(const State& state, int k) {
  if (k < 1) throw std::invalid_argument("replicate_packing: k = " + std::to_string(k) + " copies per axis must be >= 1");
  state.validate();
  const std::size_t n = state.size();
  const std::size_t copies = static_cast<std::size_t>(k) * static_cast<std::size_t>(k) * static_cast<std::size_t>(k);
  State out;
  out.cell = Cell::from_h(static_cast<double>(k) * state.cell.h());
  out.step = state.step;
  out.time = state.time;
  out.s.resize(n * copies);
  out.s_unwrapped.resize(n * copies);
  out.q.resize(n * copies);
  if (!state.species.empty()) out.species.resize(n * copies);
  const double inv = 1.0 / static_cast<double>(k);
  for (int cz = 0; cz < k; ++cz)
    for (int cy = 0; cy < k; ++cy)
      for (int cx = 0; cx < k; ++cx) {
        const std::size_t c = static_cast<std::size_t>(cx + k * (cy + k * cz));
        const Eigen::Vector3d shift(cx, cy, cz);
        for (std::size_t i = 0; i < n; ++i) {
          const std::size_t o = c * n + i;
          out.s[o] = Cell::wrap((state.s[i] + shift) * inv);
          out.s_unwrapped[o] = (state.s_unwrapped[i] + shift) * inv;
          out.q[o] = state.q[i];
          if (!state.species.empty()) out.species[o] = state.species[i];
        }
      }
  return out;
}

}  // namespace creepkit::core
