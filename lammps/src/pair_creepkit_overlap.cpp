#include "creepkit/lammps/pair_creepkit_overlap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

namespace creepkit::lammps {

namespace {

constexpr int kSingleExtra = 10;  // F_{i←j} (3), M_{i←j} (3), M_{j←i} (3), V_ij

/// "*" → [1, n]; "K" → [K, K]; anything else or outside [1, n] → false.
bool type_range(const char* text, int n, int& lo, int& hi) {
  if (std::strcmp(text, "*") == 0) {
    lo = 1;
    hi = n;
    return n >= 1;
  }
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || v < 1 || v > n) return false;
  lo = hi = static_cast<int>(v);
  return true;
}

}  // namespace

PairCreepkitOverlap::PairCreepkitOverlap(LAMMPS_NS::LAMMPS* lmp) : Pair(lmp) {
  single_enable = 1;
  restartinfo = 0;
  one_coeff = 0;
  manybody_flag = 0;
  no_virial_fdotr_compute = 1;  // the virial is tallied per pair (the forces are not central)
  comm_forward = 4;             // the quaternions
  single_extra = kSingleExtra;
  svector = new double[kSingleExtra];
}

PairCreepkitOverlap::~PairCreepkitOverlap() {
  delete[] svector;
  svector = nullptr;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
}

LAMMPS_NS::Pair* PairCreepkitOverlap::create(LAMMPS_NS::LAMMPS* lmp) { return new PairCreepkitOverlap(lmp); }

void PairCreepkitOverlap::fail(const std::string& message) {
  error->all(FLERR, std::string("pair_style creepkit/overlap: ") + message);
}

void PairCreepkitOverlap::fail_one(const std::string& message) {
  error->one(FLERR, std::string("pair_style creepkit/overlap: ") + message);
}

void PairCreepkitOverlap::allocate() {
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; ++i)
    for (int j = i; j <= n; ++j) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  shape_of_type_.assign(static_cast<std::size_t>(n + 1), std::nullopt);
}

void PairCreepkitOverlap::settings(int narg, char** arg) {
  core::ContactLaw law;
  for (int k = 0; k < narg; k += 2) {
    const std::string key = arg[k];
    if (k + 1 >= narg) fail("'" + key + "' needs a value");
    const double v = LAMMPS_NS::utils::numeric(FLERR, arg[k + 1], false, lmp);
    if (key == "modulus") law.modulus = v;
    else if (key == "volume") law.normalising_volume = v;
    else fail("unknown keyword '" + key + "' (modulus Y | volume V_p)");
  }
  try {
    law.validate();
  } catch (const std::exception& e) {
    fail(e.what());
  }
  law_ = law;
}

void PairCreepkitOverlap::coeff(int narg, char** arg) {
  if (narg != 4) fail("pair_coeff I I SHAPE D_P (or * * SHAPE D_P)");
  if (!allocated) allocate();
  int ilo = 0, ihi = 0, jlo = 0, jhi = 0;
  if (!type_range(arg[0], atom->ntypes, ilo, ihi) || !type_range(arg[1], atom->ntypes, jlo, jhi))
    fail(std::string("pair_coeff: atom types '") + arg[0] + " " + arg[1] + "' are not in [1, " +
         std::to_string(atom->ntypes) + "] or *");
  if (ilo != jlo || ihi != jhi)
    fail("pair_coeff: shapes belong to atom types; give I I or * * (the pair I J follows from both shapes)");
  const double d_p = LAMMPS_NS::utils::numeric(FLERR, arg[3], false, lmp);
  core::ConvexPolyhedron shape = [&]() {
    try {
      return core::make_shape(arg[2], d_p);
    } catch (const std::exception& e) {
      fail(std::string("pair_coeff: shape '") + arg[2] + "' of in-sphere diameter " + arg[3] + ": " + e.what());
    }
  }();
  for (int t = ilo; t <= ihi; ++t) {
    shape_of_type_[static_cast<std::size_t>(t)] = shape;
    setflag[t][t] = 1;
  }
}

void PairCreepkitOverlap::init_style() {
  if (!atom->torque_flag)
    fail("needs per-atom torques: atom_style sphere (or another style with a torque array)");
  int flag = -1, cols = -1;
  quat_index_ = atom->find_custom("quat", flag, cols);
  if (quat_index_ < 0 || flag != 1 || cols != 4)
    fail("needs the per-atom array d2_quat of 4 columns (w x y z): fix ID all property/atom d2_quat 4 ghost yes");
  all_octahedra_ = true;
  for (int t = 1; t <= atom->ntypes; ++t)
    all_octahedra_ = all_octahedra_ && shape_of_type_[static_cast<std::size_t>(t)]->kind() == core::ShapeKind::octahedron;
  neighbor->request(this, instance_me);  // the default: a half list, newton_pair as set
}

double PairCreepkitOverlap::init_one(int itype, int jtype) {
  const auto& a = shape_of_type_[static_cast<std::size_t>(itype)];
  const auto& b = shape_of_type_[static_cast<std::size_t>(jtype)];
  if (!a || !b) fail("pair_coeff is missing for atom type " + std::to_string(a ? jtype : itype));
  return a->circumradius() + b->circumradius();
}

double** PairCreepkitOverlap::quaternions() { return atom->darray[quat_index_]; }

void PairCreepkitOverlap::prepare_grains(int n) {
  if (all_octahedra_) poses_.resize(static_cast<std::size_t>(n));
  else geometries_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) prepare_grain(i);
}

void PairCreepkitOverlap::prepare_grain(int i) {
  const double* qa = quaternions()[i];
  const Eigen::Quaterniond q(qa[0], qa[1], qa[2], qa[3]);
  if (!(std::abs(q.norm() - 1.0) <= 1e-6))
    fail_one("atom " + std::to_string(atom->tag[i]) + ": d2_quat (" + std::to_string(qa[0]) + ", " +
         std::to_string(qa[1]) + ", " + std::to_string(qa[2]) + ", " + std::to_string(qa[3]) +
         ") is not a unit quaternion (|q| - 1 beyond 1e-6)");
  const core::ConvexPolyhedron& shape = *shape_of_type_[static_cast<std::size_t>(atom->type[i])];
  if (all_octahedra_) poses_[static_cast<std::size_t>(i)] = core::make_octahedron_pose(q, shape.circumradius());
  else geometries_[static_cast<std::size_t>(i)] = core::make_grain_geometry(shape, q);
}

core::PairResult PairCreepkitOverlap::evaluate(int i, int j) const {
  double** x = atom->x;
  const Eigen::Vector3d d(x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]);
  if (all_octahedra_)
    return core::evaluate_octahedron_pair(poses_[static_cast<std::size_t>(i)], poses_[static_cast<std::size_t>(j)], d,
                                          law_);
  return core::evaluate_pair(geometries_[static_cast<std::size_t>(i)], geometries_[static_cast<std::size_t>(j)], d,
                             law_, false);
}

void PairCreepkitOverlap::check_pair(int i, int j, const core::PairResult& r) {
  if (r.ok()) return;
  fail_one("atoms " + std::to_string(atom->tag[i]) + " and " + std::to_string(atom->tag[j]) +
           ": contact kernel error " + core::describe_pair_flags(r.flags));
}

void PairCreepkitOverlap::tally_energy(int i, int j, int nlocal, int newton, double energy) {
  // LAMMPS' convention for a half list (as Pair::ev_tally): with newton_pair off a pair with a ghost is
  // computed by both owners, each counting half.
  if (eflag_global) {
    if (newton) {
      eng_vdwl += energy;
    } else {
      if (i < nlocal) eng_vdwl += 0.5 * energy;
      if (j < nlocal) eng_vdwl += 0.5 * energy;
    }
  }
  if (eflag_atom) {
    if (newton || i < nlocal) eatom[i] += 0.5 * energy;
    if (newton || j < nlocal) eatom[j] += 0.5 * energy;
  }
}

void PairCreepkitOverlap::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  comm->forward_comm_pair(this);
  const int nlocal = atom->nlocal;
  const int newton = force->newton_pair;
  prepare_grains(nlocal + atom->nghost);
  double** x = atom->x;
  double** f = atom->f;
  double** torque = atom->torque;
  const int* type = atom->type;
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    const int* jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      if (dx * dx + dy * dy + dz * dz >= cutsq[type[i]][type[j]]) continue;
      const core::PairResult r = evaluate(i, j);
      check_pair(i, j, r);
      if (!r.overlapping()) continue;
      for (int a = 0; a < 3; ++a) {
        f[i][a] += r.force_i[a];
        torque[i][a] += r.moment_i[a];
      }
      if (newton || j < nlocal) {
        for (int a = 0; a < 3; ++a) {
          f[j][a] -= r.force_i[a];
          torque[j][a] += r.moment_j[a];
        }
      }
      if (eflag) tally_energy(i, j, nlocal, newton, r.energy);
      if (vflag_either) {
        const Eigen::Vector3d& F = r.force_i;
        v_tally_tensor(i, j, nlocal, newton, F[0] * dx, F[1] * dy, F[2] * dz, 0.5 * (F[0] * dy + F[1] * dx),
                       0.5 * (F[0] * dz + F[2] * dx), 0.5 * (F[1] * dz + F[2] * dy));
      }
    }
  }
}

double PairCreepkitOverlap::single(int i, int j, int /*itype*/, int /*jtype*/, double rsq, double /*factor_coul*/,
                                   double /*factor_lj*/, double& fforce) {
  const auto n = static_cast<std::size_t>(std::max(i, j) + 1);
  if (all_octahedra_ && poses_.size() < n) poses_.resize(n);
  if (!all_octahedra_ && geometries_.size() < n) geometries_.resize(n);
  prepare_grain(i);
  prepare_grain(j);
  const core::PairResult r = evaluate(i, j);
  check_pair(i, j, r);
  double** x = atom->x;
  const Eigen::Vector3d del(x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]);
  fforce = rsq > 0.0 ? r.force_i.dot(del) / rsq : 0.0;
  for (int a = 0; a < 3; ++a) {
    svector[a] = r.force_i[a];
    svector[3 + a] = r.moment_i[a];
    svector[6 + a] = r.moment_j[a];
  }
  svector[9] = r.volume;
  return r.energy;
}

int PairCreepkitOverlap::pack_forward_comm(int n, int* list_of_atoms, double* buf, int /*pbc_flag*/, int* /*pbc*/) {
  double** q = quaternions();
  int m = 0;
  for (int k = 0; k < n; ++k) {
    const int i = list_of_atoms[k];
    for (int c = 0; c < 4; ++c) buf[m++] = q[i][c];
  }
  return m;
}

void PairCreepkitOverlap::unpack_forward_comm(int n, int first, double* buf) {
  double** q = quaternions();
  int m = 0;
  for (int i = first; i < first + n; ++i)
    for (int c = 0; c < 4; ++c) q[i][c] = buf[m++];
}

}  // namespace creepkit::lammps
