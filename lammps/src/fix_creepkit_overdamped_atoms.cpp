// fix creepkit/overdamped: its per-atom arrays through LAMMPS' atom migration and sorting, and its
// global and per-atom state in restart files.
#include "creepkit/lammps/fix_creepkit_overdamped.hpp"

#include <cstring>
#include <vector>

namespace creepkit::lammps {

namespace {

constexpr int kCols = kFixOverdampedColumns;

void put_cell(std::vector<double>& out, const core::Cell& c) {
  for (int k = 0; k < 9; ++k) out.push_back(c.h()(k / 3, k % 3));
  for (int k = 0; k < 9; ++k) out.push_back(c.h_inv()(k / 3, k % 3));
  out.push_back(c.volume());
}
void put_matrix(std::vector<double>& out, const Eigen::Matrix3d& m) {
  for (int k = 0; k < 9; ++k) out.push_back(m(k / 3, k % 3));
}
Eigen::Matrix3d take_matrix(const double*& p) {
  Eigen::Matrix3d m;
  for (int k = 0; k < 9; ++k) m(k / 3, k % 3) = p[k];
  p += 9;
  return m;
}
core::Cell take_cell(const double*& p) {
  const Eigen::Matrix3d h = take_matrix(p), h_inv = take_matrix(p);
  const double volume = *p++;
  return core::Cell::restore(h, h_inv, volume);
}

}  // namespace

void FixCreepkitOverdamped::grow_arrays(int nmax) { memory->grow(state_, nmax, kCols, "creepkit/overdamped:state"); }

void FixCreepkitOverdamped::copy_arrays(int i, int j, int /*delflag*/) {
  std::memcpy(state_[j], state_[i], sizeof(double) * kCols);
}

int FixCreepkitOverdamped::pack_exchange(int i, double* buf) {
  std::memcpy(buf, state_[i], sizeof(double) * kCols);
  return kCols;
}

int FixCreepkitOverdamped::unpack_exchange(int nlocal, double* buf) {
  std::memcpy(state_[nlocal], buf, sizeof(double) * kCols);
  return kCols;
}

// Global record: time, steps, stage, the current step's size, landing, event time, then the cell at the
// step start and the start cell (h, h⁻¹, Ω each, bit for bit), δg_{j−1}, δg_{j−2} and ġ_0.
void FixCreepkitOverdamped::write_restart(FILE* fp) {
  std::vector<double> v = {time_, static_cast<double>(steps_), static_cast<double>(stage_), h_,
                           landing_ ? 1.0 : 0.0, t_event_};
  put_cell(v, cell0_);
  put_cell(v, cell_start_);
  put_matrix(v, dg_prev_);
  put_matrix(v, dg_prev2_);
  put_matrix(v, g_dot0_);
  if (comm->me == 0) {
    const int size = static_cast<int>(v.size() * sizeof(double));
    std::fwrite(&size, sizeof(int), 1, fp);
    std::fwrite(v.data(), sizeof(double), v.size(), fp);
  }
}

void FixCreepkitOverdamped::restart(char* buf) {
  const double* p = reinterpret_cast<const double*>(buf);
  time_ = p[0];
  steps_ = static_cast<std::int64_t>(p[1]);
  stage_ = static_cast<int>(p[2]);
  h_ = p[3];
  landing_ = p[4] != 0.0;
  t_event_ = p[5];
  p += 6;
  cell0_ = take_cell(p);
  cell_start_ = take_cell(p);
  dg_prev_ = take_matrix(p);
  dg_prev2_ = take_matrix(p);
  g_dot0_ = take_matrix(p);
  if (stage_ >= scheme_.stages) fail("restart: stage " + std::to_string(stage_) + " of a " + scheme_.name + " step");
  set_frame(stage_ == 0 || params_.fixed_cell ? cell0_ : next_cell());  // the cell LAMMPS' box holds
  have_state_ = true;
}

int FixCreepkitOverdamped::pack_restart(int i, double* buf) {
  buf[0] = kCols + 1;
  std::memcpy(buf + 1, state_[i], sizeof(double) * kCols);
  return kCols + 1;
}

void FixCreepkitOverdamped::unpack_restart(int nlocal, int nth) {
  double** extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; ++k) m += static_cast<int>(extra[nlocal][m]);
  std::memcpy(state_[nlocal], &extra[nlocal][m + 1], sizeof(double) * kCols);
}

int FixCreepkitOverdamped::maxsize_restart() { return kCols + 1; }
int FixCreepkitOverdamped::size_restart(int /*nlocal*/) { return kCols + 1; }

}  // namespace creepkit::lammps
