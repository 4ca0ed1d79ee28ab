#include "creepkit/lammps/lammps_backend.hpp"

#include "creepkit/lammps/fix_creepkit_overdamped.hpp"
#include "creepkit/lammps/register_styles.hpp"

#include "creepkit/core/dynamics/creep_loop.hpp"
#include "creepkit/core/format.hpp"
#include "creepkit/core/step_strain.hpp"

#include "library.h"
#include "modify.h"

#include <Eigen/Geometry>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace creepkit::lammps {

namespace {

// LAMMPS (Debian's build, without LAMMPS_EXCEPTIONS) ends the process with exit(1) after an ERROR, writing
// the message to its screen and log only. Its screen is off here, so while a LAMMPS command runs an exit
// handler copies the log's ERROR line to stderr, and the user sees why the run stopped.
std::string g_lammps_log;           // the log LAMMPS writes (rank 0)
std::atomic<bool> g_in_lammps{false};

void report_lammps_error() {
  if (!g_in_lammps.load() || g_lammps_log.empty()) return;
  std::ifstream in(g_lammps_log);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("ERROR", 0) == 0) {
      std::fprintf(stderr, "creepkit-creep: LAMMPS stopped: %s (log %s)\n", line.c_str(), g_lammps_log.c_str());
      return;
    }
  std::fprintf(stderr, "creepkit-creep: LAMMPS stopped (log %s)\n", g_lammps_log.c_str());
}

std::string shortest(double x) { return core::format_shortest(x); }

// The pair_coeff arguments of a preset shape: its name and in-sphere diameter.
std::string shape_coeff(const core::ConvexPolyhedron& shape) {
  try {
    (void)core::make_shape(shape.name(), 1.0);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("the LAMMPS backend needs preset shapes (octahedron | cube | tetrahedron); shape '" +
                                shape.name() + "' is not one");
  }
  return shape.name() + " " + shortest(2.0 * shape.inradius());
}

// LAMMPS, set up with the state x and the protocol, stepping through fix creepkit/overdamped.
class LammpsStepper final : public core::CreepStepper {
 public:
  LammpsStepper(const core::CreepProtocol& p, const core::ContactModel& model, const LammpsBackendOptions& o)
      : p_(p), model_(model), options_(o) {}
  ~LammpsStepper() override { delete lmp_; }

  void begin(const core::State& x) override {
    std::vector<std::string> args = {"creepkit", "-screen", "none", "-nocite", "-log",
                                     options_.log_file.empty() ? "none" : options_.log_file};
    if (!options_.log_file.empty()) {
      g_lammps_log = options_.log_file;
      static const bool registered = std::atexit(report_lammps_error) == 0;
      (void)registered;
    }
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    lmp_ = new LAMMPS_NS::LAMMPS(static_cast<int>(argv.size()), argv.data(), MPI_COMM_WORLD);
    register_styles(lmp_);
    create_system(x);
    LAMMPS_NS::Fix* f = lmp_->modify->fix[lmp_->modify->find_fix("ck_creep")];
    fix_ = dynamic_cast<FixCreepkitOverdamped*>(f);
    if (!fix_) throw std::logic_error("LAMMPS backend: fix ck_creep is not creepkit/overdamped");
    fix_->scatter_state(x);
  }

  core::StepBatch advance(core::State& x, double dt, double t_event) override {
    const core::StepPlan plan = core::plan_steps(x.time, dt, t_event, options_.max_batch_steps);
    const std::uint64_t steps = plan.full_steps + (plan.landing_step ? 1 : 0);
    fix_->set_event_time(t_event);
    if (steps > 0) {
      command("run " + std::to_string(steps * static_cast<std::uint64_t>(fix_->stages())) +
              (first_run_ ? " pre yes" : " pre no") + " post no");
      first_run_ = false;
    }
    if (plan.lands) fix_->set_time(t_event);
    x.time = fix_->time();
    x.step = static_cast<std::uint64_t>(fix_->steps_done());
    x.cell = fix_->cell();
    stale_ = stale_ || steps > 0;
    return {steps, plan.lands};
  }

  void sync(core::State& x) override {
    if (!stale_) return;
    fix_->gather_state(x, /*root_only=*/true);  // the observers, and so the evaluations, are rank 0's
    stale_ = false;
  }

  core::Action agree(core::Action a) override {
    int v = static_cast<int>(a);
    MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return static_cast<core::Action>(v);
  }

 private:
  void command(const std::string& line) {
    g_in_lammps = true;
    try {
      lmp_->input->one(line);
    } catch (const std::exception& e) {
      g_in_lammps = false;
      throw std::runtime_error(std::string("LAMMPS: ") + e.what() + " (command: " + line + ")");
    }
    g_in_lammps = false;
  }
  void create_system(const core::State& x);
  void create_atoms(const core::State& x, const core::Cell& tri);

  core::CreepProtocol p_;
  core::ContactModel model_;
  LammpsBackendOptions options_;
  LAMMPS_NS::LAMMPS* lmp_ = nullptr;
  FixCreepkitOverdamped* fix_ = nullptr;
  bool first_run_ = true;
  bool stale_ = false;
};

void LammpsStepper::create_system(const core::State& x) {
  const core::Cell tri = x.cell.triangular_gauge();
  const Eigen::Matrix3d& hl = tri.h();
  command("units lj");
  command("atom_style sphere");
  command("atom_modify map array");
  command("boundary p p p");
  command(std::string("newton ") + (options_.newton_pair ? "on" : "off"));
  command("region ck_box prism 0 " + shortest(hl(0, 0)) + " 0 " + shortest(hl(1, 1)) + " 0 " + shortest(hl(2, 2)) + " " +
          shortest(hl(0, 1)) + " " + shortest(hl(0, 2)) + " " + shortest(hl(1, 2)) + " units box");
  command("create_box " + std::to_string(model_.shapes.size()) + " ck_box");
  command("fix ck_quat all property/atom d2_quat 4 ghost yes");
  create_atoms(x, tri);
  command("pair_style creepkit/overlap modulus " + shortest(model_.law.modulus) + " volume " + shortest(model_.law.normalising_volume));
  for (std::size_t k = 0; k < model_.shapes.size(); ++k)
    command("pair_coeff " + std::to_string(k + 1) + " " + std::to_string(k + 1) + " " + shape_coeff(model_.shapes[k]));
  command("neighbor " + shortest(p_.skin) + " bin");
  command("neigh_modify delay 0 every 1 check yes");
  command("thermo 0");
  command("fix ck_creep all creepkit/overdamped pressure " + shortest(p_.pressure) + " sigma_ext " + shortest(p_.sigma_ext) +
          " D_g " + shortest(p_.D_g) + " D_r " + shortest(p_.D_r) + " D_c " + shortest(p_.D_c) + " mode " +
          (p_.mode == core::DissipationMode::kLatticeDrag ? "A" : "B") + " integrator " + p_.integrator + " dt " +
          shortest(p_.dt) + " fixed_cell " + (p_.fixed_cell ? "yes" : "no"));
}

// Every rank passes every atom; LAMMPS keeps those of its sub-domain. Orientations are set on the
// owners (fix creepkit/overdamped::scatter_state then writes the exact state).
void LammpsStepper::create_atoms(const core::State& x, const core::Cell& tri) {
  const int n = static_cast<int>(x.size());
  const Eigen::Matrix3d qt = x.cell.rotation_from_triangular().transpose();
  std::vector<int> id(static_cast<std::size_t>(n)), type(static_cast<std::size_t>(n));
  std::vector<double> pos(3 * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    id[k] = i + 1;
    type[k] = x.species_of(k) + 1;
    const Eigen::Vector3d r = tri.h() * x.s[k];
    for (int c = 0; c < 3; ++c) pos[3 * k + static_cast<std::size_t>(c)] = r[c];
  }
  const int made = lammps_create_atoms(lmp_, n, id.data(), type.data(), pos.data(), nullptr, nullptr, 0);
  if (made != n)
    throw std::runtime_error("LAMMPS backend: LAMMPS created " + std::to_string(made) + " of " + std::to_string(n) +
                             " atoms (an atom on the box boundary?)");
  int flag = -1, cols = -1;
  const int iq = lmp_->atom->find_custom("quat", flag, cols);
  double** q = lmp_->atom->darray[iq];
  const Eigen::Quaterniond to_lammps(qt);
  for (int i = 0; i < lmp_->atom->nlocal; ++i) {
    const Eigen::Quaterniond ql = (to_lammps * x.q[static_cast<std::size_t>(lmp_->atom->tag[i] - 1)]).normalized();
    q[i][0] = ql.w();
    q[i][1] = ql.x();
    q[i][2] = ql.y();
    q[i][3] = ql.z();
  }
}

}  // namespace

LammpsBackend::LammpsBackend(LammpsBackendOptions options) : options_(std::move(options)) {
  if (options_.max_batch_steps < 1) throw std::invalid_argument("LammpsBackend: max_batch_steps must be >= 1");
}

core::JamResult LammpsBackend::jam(const core::JamProtocol&, const core::JammingCheckpoint*, std::span<core::Observer* const>) {
  throw std::runtime_error("the LAMMPS backend does not jam: jam with creepkit-jam (or in LAMMPS, then import the packing)");
}

core::CreepResult LammpsBackend::creep(const core::CreepProtocol& p, const core::CreepStart& start,
                                       std::span<core::Observer* const> observers) {
  p.validate();
  for (const auto& shape : start.model.shapes) (void)shape_coeff(shape);  // refused before any output
  core::State x = start.packing;
  x.step = 0;
  x.time = 0.0;
  const core::Cell h0 = x.cell;
  x = core::step_strain_xx(x, p.step_strain_xx);
  core::OverdampedSystem system(start.model, p.overdamped_params(), p.skin);
  if (!observers.empty()) system.evaluate(x);  // fails here, before any output, if the packing cannot be evaluated
  LammpsStepper stepper(p, start.model, options_);
  return core::run_creep_loop(p, start, std::move(x), h0, system, stepper, observers);
}

MpiSession::MpiSession(int* argc, char*** argv) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    MPI_Init(argc, argv);
    owner_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (owner_) MPI_Finalize();
}

}  // namespace creepkit::lammps
