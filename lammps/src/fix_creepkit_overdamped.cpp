#include "creepkit/lammps/fix_creepkit_overdamped.hpp"

#include "creepkit/core/dynamics/creep_loop.hpp"
#include "creepkit/core/format.hpp"
#include "creepkit/core/orientation.hpp"
#include "creepkit/core/strain.hpp"

#include "compute.h"
#include "modify.h"
#include "update.h"

#include <Eigen/Geometry>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

namespace creepkit::lammps {

namespace {

// Per-atom columns of state_.
constexpr int kS = 0, kSu = 3, kQ = 6, kD1 = 10, kD2 = 16, kF0 = 22;

Eigen::Vector3d vec(const double* p) { return {p[0], p[1], p[2]}; }
void put(double* p, const Eigen::Vector3d& v) {
  p[0] = v.x();
  p[1] = v.y();
  p[2] = v.z();
}
Eigen::Quaterniond quat(const double* p) { return {p[0], p[1], p[2], p[3]}; }
void put(double* p, const Eigen::Quaterniond& q) {
  p[0] = q.w();
  p[1] = q.x();
  p[2] = q.y();
  p[3] = q.z();
}

std::string num12(double x) { return core::format_number(x, 12); }

// s_u − s, rounded to whole periods: LAMMPS' image flags.
LAMMPS_NS::imageint image_of(const Eigen::Vector3d& su, const Eigen::Vector3d& s) {
  const auto i = [&](int k) { return static_cast<LAMMPS_NS::imageint>(std::lround(su[k] - s[k]) + IMGMAX); };
  return (i(0) & IMGMASK) | ((i(1) & IMGMASK) << IMGBITS) | ((i(2) & IMGMASK) << IMG2BITS);
}

}  // namespace

FixCreepkitOverdamped::FixCreepkitOverdamped(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  if (igroup != 0) fail("acts on group all only (the cell moves with every grain)");
  parse(narg - 3, arg + 3);
  time_integrate = 1;
  box_change = params_.fixed_cell ? NO_BOX_CHANGE : (BOX_CHANGE_SIZE | BOX_CHANGE_SHAPE);
  restart_global = 1;
  restart_peratom = 1;
  vector_flag = 1;
  size_vector = 6;
  global_freq = 1;
  extvector = 0;
  maxexchange = kFixOverdampedColumns;
  t_event_ = std::numeric_limits<double>::infinity();
  grow_arrays(atom->nmax);
  atom->add_callback(LAMMPS_NS::Atom::GROW);
  atom->add_callback(LAMMPS_NS::Atom::RESTART);
  id_pressure_ = std::string(id) + "_virial";
  modify->add_compute(id_pressure_ + " all pressure NULL virial");
}

FixCreepkitOverdamped::~FixCreepkitOverdamped() {
  atom->delete_callback(id, LAMMPS_NS::Atom::GROW);
  atom->delete_callback(id, LAMMPS_NS::Atom::RESTART);
  memory->destroy(state_);
  if (modify->find_compute(id_pressure_) >= 0) modify->delete_compute(id_pressure_);
}

LAMMPS_NS::Fix* FixCreepkitOverdamped::create(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
  return new FixCreepkitOverdamped(lmp, narg, arg);
}

void FixCreepkitOverdamped::fail(const std::string& message) {
  error->all(FLERR, std::string("fix creepkit/overdamped: ") + message);
}

void FixCreepkitOverdamped::parse(int narg, char** arg) {
  bool have_pressure = false, have_dr = false;
  std::string integrator = "heun";
  for (int k = 0; k < narg; k += 2) {
    const std::string key = arg[k];
    if (k + 1 >= narg) fail("'" + key + "' needs a value");
    const std::string text = arg[k + 1];
    auto number = [&]() { return LAMMPS_NS::utils::numeric(FLERR, arg[k + 1], false, lmp); };
    if (key == "pressure") params_.pressure = number(), have_pressure = true;
    else if (key == "sigma_ext") params_.sigma_ext = number();
    else if (key == "D_g") params_.D_g = number();
    else if (key == "D_r") params_.D_r = number(), have_dr = true;
    else if (key == "D_c") params_.D_c = number();
    else if (key == "dt") dt_ = number();
    else if (key == "integrator") integrator = text;
    else if (key == "fixed_cell") {
      if (text != "yes" && text != "no") fail("fixed_cell '" + text + "': yes or no");
      params_.fixed_cell = text == "yes";
    } else if (key == "mode") {
      try {
        params_.mode = core::parse_dissipation_mode(text);
      } catch (const std::exception& e) {
        fail(e.what());
      }
    } else {
      fail("unknown keyword '" + key + "' (pressure sigma_ext D_g D_r D_c mode integrator dt fixed_cell)");
    }
  }
  if (!have_pressure) fail("needs 'pressure P' [Y]");
  if (!have_dr) params_.D_r = params_.D_g;  // d_p = 1 in units lj: D_g d_p² (Mode B) and D_g (A) coincide
  if (!(dt_ > 0.0) || !std::isfinite(dt_)) fail("dt = " + num12(dt_) + " must be finite and > 0 [t_0]");
  try {
    params_.validate();
    scheme_ = StageScheme::make(integrator);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  h_ = dt_;
}

int FixCreepkitOverdamped::setmask() { return LAMMPS_NS::FixConst::FINAL_INTEGRATE; }

void FixCreepkitOverdamped::init() {
  if (!atom->torque_flag) fail("needs per-atom torques: atom_style sphere");
  int flag = -1, cols = -1;
  quat_index_ = atom->find_custom("quat", flag, cols);
  if (quat_index_ < 0 || flag != 1 || cols != 4)
    fail("needs the per-atom array d2_quat of 4 columns (w x y z): fix ID all property/atom d2_quat 4 ghost yes");
  if (domain->triclinic == 0) fail("needs a triclinic box (the cell shears): read_data with xy xz yz, or change_box triclinic");
  if (domain->xperiodic == 0 || domain->yperiodic == 0 || domain->zperiodic == 0)
    fail("needs a box periodic in x, y and z");
  const int ip = modify->find_compute(id_pressure_);
  if (ip < 0) fail("its compute " + id_pressure_ + " was deleted");
  pressure_ = modify->compute[ip];
}

void FixCreepkitOverdamped::setup(int /*vflag*/) {
  if (!have_state_) take_state_from_lammps();
  pressure_->addstep(update->ntimestep + 1);
}

}  // namespace creepkit::lammps

namespace creepkit::lammps {

void FixCreepkitOverdamped::take_state_from_lammps() {
  const double* hv = domain->h;  // xprd yprd zprd yz xz xy
  const core::Cell box = core::Cell::from_lammps(hv[0], hv[1], hv[2], hv[5], hv[4], hv[3]);
  cell0_ = core::Cell::from_metric(box.metric());
  cell_start_ = cell0_;
  const Eigen::Quaterniond rot(cell0_.rotation_from_triangular());  // LAMMPS' frame → creepkit's
  const Eigen::Vector3d lo(domain->boxlo[0], domain->boxlo[1], domain->boxlo[2]);
  double** x = atom->x;
  double** ql = atom->darray[quat_index_];
  for (int i = 0; i < atom->nlocal; ++i) {
    const LAMMPS_NS::imageint im = atom->image[i];
    const Eigen::Vector3d n(static_cast<double>((im & IMGMASK) - IMGMAX),
                            static_cast<double>((im >> IMGBITS & IMGMASK) - IMGMAX),
                            static_cast<double>((im >> IMG2BITS) - IMGMAX));
    const Eigen::Vector3d s = box.h_inv() * (vec(x[i]) - lo);
    put(state_[i] + kS, core::Cell::wrap(s));
    put(state_[i] + kSu, Eigen::Vector3d(s + n));
    put(state_[i] + kQ, Eigen::Quaterniond(rot * quat(ql[i])).normalized());
    std::memset(state_[i] + kD1, 0, sizeof(double) * (kFixOverdampedColumns - kD1));
  }
  dg_prev_.setZero();
  dg_prev2_.setZero();
  g_dot0_.setZero();
  stage_ = 0;
  steps_ = 0;
  time_ = 0.0;
  have_state_ = true;
  write_configuration(cell0_, false);  // LAMMPS now holds creepkit's cell exactly, in its triangular gauge
}

void FixCreepkitOverdamped::set_frame(const core::Cell& cell) {
  const core::Cell tri = cell.triangular_gauge();
  cell_now_ = cell;
  q_now_ = cell.rotation_from_triangular();
  hl_now_ = tri.h();
  hl_inv_now_ = tri.h_inv();
}

// The configuration the next force evaluation needs: X_0 (with_increment false) or X_0 ⊕ δ_{j−1}, in
// the cell `cell` (creepkit's frame), written into LAMMPS' box, x, image and d2_quat.
void FixCreepkitOverdamped::write_configuration(const core::Cell& cell, bool with_increment) {
  const core::Cell tri = cell.triangular_gauge();
  const Eigen::Matrix3d& hl = tri.h();
  if (!params_.fixed_cell) {
    for (int k = 0; k < 3; ++k) domain->boxhi[k] = domain->boxlo[k] + hl(k, k);
    domain->xy = hl(0, 1);
    domain->xz = hl(0, 2);
    domain->yz = hl(1, 2);
    domain->set_global_box();
    domain->set_local_box();
  }
  set_frame(cell);
  const Eigen::Quaterniond to_lammps(q_now_.transpose());
  const Eigen::Vector3d lo(domain->boxlo[0], domain->boxlo[1], domain->boxlo[2]);
  double** x = atom->x;
  double** ql = atom->darray[quat_index_];
  for (int i = 0; i < atom->nlocal; ++i) {
    const double* st = state_[i];
    Eigen::Vector3d s = vec(st + kS), su = vec(st + kSu);
    Eigen::Quaterniond q = quat(st + kQ);
    if (with_increment) {
      const Eigen::Vector3d ds = vec(st + kD1);
      s = core::Cell::wrap(s + ds);
      su += ds;
      q = core::apply_rotation_increment(q, vec(st + kD1 + 3));
    }
    put(x[i], Eigen::Vector3d(lo + hl * s));
    atom->image[i] = image_of(su, s);
    put(ql[i], Eigen::Quaterniond(to_lammps * q).normalized());
  }
}

Eigen::Matrix3d FixCreepkitOverdamped::internal_stress() {
  pressure_->compute_vector();
  const double* v = pressure_->vector;  // xx yy zz xy xz yz, LAMMPS' frame
  Eigen::Matrix3d s;
  s << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
  if (!s.allFinite())
    fail("creep step " + std::to_string(steps_) + " (t = " + num12(time_) + "): non-finite internal stress");
  return q_now_ * s * q_now_.transpose();
}

// ġ of the configuration LAMMPS holds (overdamped_rates' cell law).
Eigen::Matrix3d FixCreepkitOverdamped::cell_rate() {
  if (params_.fixed_cell) return Eigen::Matrix3d::Zero();
  const Eigen::Matrix3d st_int = cell_now_.stress_to_lattice(internal_stress());
  const Eigen::Matrix3d st_app = cell_now_.stress_to_lattice(core::applied_stress(params_.pressure, params_.sigma_ext));
  const Eigen::Matrix3d gd = (st_int - st_app) / params_.D_c;
  return 0.5 * (gd + gd.transpose());
}

void FixCreepkitOverdamped::final_integrate() {
  const Eigen::Matrix3d g_dot = cell_rate();
  advance_stage(g_dot);
  pressure_->addstep(update->ntimestep + 1);
}

// Rates of every local grain from LAMMPS' forces and torques, and the stage recurrence of
// stage_scheme.hpp; then the next configuration is written.
void FixCreepkitOverdamped::advance_stage(const Eigen::Matrix3d& g_dot) {
  if (stage_ == 0) {  // this evaluation was at X_0: a step starts
    h_ = dt_;
    landing_ = core::plan_steps(time_, dt_, t_event_, 1).lands;  // the shared landing rule (creep_loop.hpp)
    if (landing_) h_ = t_event_ - time_;
    if (!(h_ > 0.0)) fail("step size " + num12(h_) + " at t = " + num12(time_) + " (event time " + num12(t_event_) + ")");
  }
  const int j = stage_ + 1;
  const auto ju = static_cast<std::size_t>(j);
  const double mu = scheme_.mu[ju], nu = scheme_.nu[ju];
  const double mt = scheme_.mu_tilde[ju] * h_, gt = scheme_.gamma_tilde[ju] * h_;
  const bool lattice_drag = params_.mode == core::DissipationMode::kLatticeDrag;
  const double inv_dg = 1.0 / params_.D_g, inv_dr = 1.0 / params_.D_r;
  for (int i = 0; i < atom->nlocal; ++i) {
    const Eigen::Vector3d F = vec(atom->f[i]), M = vec(atom->torque[i]);
    if (!F.allFinite() || !M.allFinite())
      error->one(FLERR, "fix creepkit/overdamped: creep step " + std::to_string(steps_) + " (t = " + num12(time_) +
                            "): non-finite force or torque on atom " + std::to_string(atom->tag[i]) +
                            " (overlap too large? reduce dt)");
    Eigen::Matrix<double, 6, 1> r;
    r.head<3>() = lattice_drag ? Eigen::Vector3d(hl_now_.transpose() * F * inv_dg) : Eigen::Vector3d(hl_inv_now_ * F * inv_dg);
    r.tail<3>() = q_now_ * M * inv_dr;
    Eigen::Map<Eigen::Matrix<double, 6, 1>> d1(state_[i] + kD1), d2(state_[i] + kD2), f0(state_[i] + kF0);
    if (j == 1) {
      f0 = r;
      d2.setZero();
      d1 = mt * r;
    } else {
      const Eigen::Matrix<double, 6, 1> d = mu * d1 + nu * d2 + mt * r + gt * f0;
      d2 = d1;
      d1 = d;
    }
  }
  if (j == 1) {
    g_dot0_ = g_dot;
    dg_prev2_.setZero();
    dg_prev_ = mt * g_dot;
  } else {
    const Eigen::Matrix3d d = mu * dg_prev_ + nu * dg_prev2_ + mt * g_dot + gt * g_dot0_;
    dg_prev2_ = dg_prev_;
    dg_prev_ = d;
  }
  const core::Cell cell = params_.fixed_cell ? cell0_ : next_cell();
  if (j < scheme_.stages) {
    stage_ = j;
    write_configuration(cell, true);
    return;
  }
  finish_step(cell);
}

// The cell of X_0 ⊕ δ: h = sqrtm(sym(g_0 + Δg)), as libcore's RKC and Heun steps.
core::Cell FixCreepkitOverdamped::next_cell() {
  const Eigen::Matrix3d g = cell0_.metric() + dg_prev_;
  try {
    return core::Cell::from_metric(0.5 * (g + g.transpose()));
  } catch (const std::invalid_argument& e) {
    fail("creep step " + std::to_string(steps_) + " (t = " + num12(time_) + "), stage " + std::to_string(stage_ + 1) +
         ": cell update failed: " + e.what() + " (dt too large?)");
  }
}

// X_{n+1} = X_0 ⊕ δ_S becomes the next step's X_0.
void FixCreepkitOverdamped::finish_step(const core::Cell& cell) {
  for (int i = 0; i < atom->nlocal; ++i) {
    double* st = state_[i];
    const Eigen::Vector3d ds = vec(st + kD1);
    put(st + kSu, Eigen::Vector3d(vec(st + kSu) + ds));
    put(st + kS, core::Cell::wrap(vec(st + kS) + ds));
    put(st + kQ, core::apply_rotation_increment(quat(st + kQ), vec(st + kD1 + 3)));
  }
  cell0_ = cell;
  time_ = landing_ ? t_event_ : time_ + h_;
  ++steps_;
  stage_ = 0;
  write_configuration(cell0_, false);
}

double FixCreepkitOverdamped::compute_vector(int n) {
  if (n == 0) return time_;
  if (n == 1) return static_cast<double>(steps_);
  if (n == 5) return static_cast<double>(scheme_.stages);
  const core::CellStrain e = core::cell_strain(cell0_, cell_start_);
  if (n == 2) return e.eps_xx;
  if (n == 3) return e.eps_v;
  return e.gamma;
}

void FixCreepkitOverdamped::gather_state(core::State& out, bool root_only) {
  if (stage_ != 0) fail("the state is read between creep steps only (run a multiple of the stages)");
  out.cell = cell0_;
  out.step = static_cast<std::uint64_t>(steps_);
  out.time = time_;
  constexpr int kRecord = 12;  // tag, type, s (3), s_u (3), q (4)
  const int nlocal = atom->nlocal;
  std::vector<double> mine(static_cast<std::size_t>(nlocal) * kRecord);
  for (int i = 0; i < nlocal; ++i) {
    double* r = mine.data() + static_cast<std::size_t>(i) * kRecord;
    r[0] = static_cast<double>(atom->tag[i]);
    r[1] = static_cast<double>(atom->type[i]);
    std::memcpy(r + 2, state_[i], sizeof(double) * 10);
  }
  int nprocs = 0, me = 0;
  MPI_Comm_size(world, &nprocs);
  MPI_Comm_rank(world, &me);
  std::vector<int> counts(static_cast<std::size_t>(nprocs)), offsets(static_cast<std::size_t>(nprocs));
  const int my_count = nlocal * kRecord;
  MPI_Allgather(&my_count, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  int total = 0;
  for (int p = 0; p < nprocs; ++p) offsets[static_cast<std::size_t>(p)] = total, total += counts[static_cast<std::size_t>(p)];
  const bool receive = !root_only || me == 0;
  std::vector<double> all(receive ? static_cast<std::size_t>(total) : 0);
  if (root_only)
    MPI_Gatherv(mine.data(), my_count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, 0, world);
  else
    MPI_Allgatherv(mine.data(), my_count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, world);
  if (receive) unpack_grains(all, out);
}

void FixCreepkitOverdamped::unpack_grains(const std::vector<double>& all, core::State& out) {
  constexpr int kRecord = 12;
  const auto n = all.size() / kRecord;
  if (n != static_cast<std::size_t>(atom->natoms)) fail("gathered " + std::to_string(n) + " atoms of " + std::to_string(atom->natoms));
  out.s.assign(n, Eigen::Vector3d::Zero());
  out.s_unwrapped.assign(n, Eigen::Vector3d::Zero());
  out.q.assign(n, Eigen::Quaterniond::Identity());
  out.species.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const double* r = all.data() + k * kRecord;
    const auto id = static_cast<std::int64_t>(r[0]) - 1;
    if (id < 0 || id >= static_cast<std::int64_t>(n)) fail("atom IDs must be 1..N (atom " + std::to_string(id + 1) + ")");
    const auto g = static_cast<std::size_t>(id);
    out.species[g] = static_cast<std::int32_t>(r[1]) - 1;
    out.s[g] = vec(r + 2);
    out.s_unwrapped[g] = vec(r + 5);
    out.q[g] = quat(r + 8);
  }
}

void FixCreepkitOverdamped::scatter_state(const core::State& state) {
  if (static_cast<LAMMPS_NS::bigint>(state.size()) != atom->natoms)
    fail("state of " + std::to_string(state.size()) + " grains for " + std::to_string(atom->natoms) + " atoms");
  for (int i = 0; i < atom->nlocal; ++i) {
    const auto g = static_cast<std::size_t>(atom->tag[i] - 1);
    put(state_[i] + kS, state.s[g]);
    put(state_[i] + kSu, state.s_unwrapped[g]);
    put(state_[i] + kQ, state.q[g]);
    std::memset(state_[i] + kD1, 0, sizeof(double) * (kFixOverdampedColumns - kD1));
  }
  cell0_ = state.cell;
  if (!have_state_) cell_start_ = state.cell;
  dg_prev_.setZero();
  dg_prev2_.setZero();
  g_dot0_.setZero();
  stage_ = 0;
  steps_ = static_cast<std::int64_t>(state.step);
  time_ = state.time;
  have_state_ = true;
  if (quat_index_ < 0) init();
  write_configuration(cell0_, false);
}

}  // namespace creepkit::lammps
