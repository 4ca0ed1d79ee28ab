// creepkit-creep: overdamped constant-stress creep of a jammed packing (docs/model.md §5): grains and cell
// integrated together (Heun's predictor-corrector by default, --integrator) under σ_app = σ_ext x̂x̂ + P I,
// σ_ext switched on at t = 0⁺. The run is core::OverdampedBackend::creep (dynamics/backend.hpp) with two
// observers: io::TrajectoryObserver writes the creepkit H5MD trajectory (frame 0 = the packing at t = 0,
// then log-spaced, uniform and requested frames, each with its contacts and observables) and the
// checkpoints; RunControl (below) asks for checkpoints by wall time, step count and on SIGINT/SIGTERM and
// prints the progress. --resume continues bit for bit.
// Stress relaxation (docs/relaxation.md): --fixed-cell freezes the cell (ġ ≡ 0, D_c unused; --sigma-ext
// may then be omitted and must be 0) and --step-strain-xx EPS applies h → (I + EPS x̂x̂) h, an affine step
// with lattice coordinates kept, at t = 0.
#include "checkpoint_every.hpp"
#include "cli.hpp"
#include "skin_notice.hpp"
#include "stop_signal.hpp"
#include "parse_numbers.hpp"

#include "creepkit/core/dynamics/builtin_backend.hpp"
#include "creepkit/core/dynamics/integrator_factory.hpp"
#include "creepkit/core/strain.hpp"
#include "creepkit/io/checkpoint.hpp"
#include "creepkit/io/creep_parameters.hpp"
#include "creepkit/io/packing_file.hpp"
#include "creepkit/io/trajectory_observer.hpp"

#ifdef CREEPKIT_HAVE_LAMMPS
#include "creepkit/lammps/lammps_backend.hpp"
#include "creepkit/lammps/mpi_launch.hpp"
#endif

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace po = boost::program_options;
namespace fs = std::filesystem;
using nlohmann::json;
using namespace creepkit;

namespace {

using app::CheckpointEvery;
using app::parse_checkpoint_every;

// Checkpoint policy (wall time / steps / SIGINT, SIGTERM) and the progress bar (a terminal) or periodic
// status line (otherwise) on stderr.
class RunControl final : public core::Observer {
 public:
  RunControl(CheckpointEvery every, std::uint64_t stop_at_step, bool quiet, bool tty)
      : every_(every), stop_at_step_(stop_at_step), quiet_(quiet), tty_(tty) {}

  void on_start(const core::RunInfo& info) override {
    step0_ = info.start_step;
    t_start_ = info.start_time;
  }
  void on_checkpoint(const core::CheckpointInfo& /*info*/) override {
    if (started_) last_ckpt_ = std::chrono::steady_clock::now();
  }
  core::Action on_progress(const core::Progress& p) override {
    const auto now = std::chrono::steady_clock::now();
    if (!started_) {  // the clocks start with the first step (after frame 0 and its checkpoint)
      started_ = true;
      wall0_ = last_ckpt_ = last_report_ = now;
    }
    signal_ = app::stop_signal();
    const double since = std::chrono::duration<double>(now - last_ckpt_).count();
    if (signal_) return core::Action::kCheckpointAndStop;
    if (stop_at_step_ > 0 && p.step >= stop_at_step_) {
      stopped_at_step_ = true;
      return core::Action::kCheckpointAndStop;
    }
    const bool due = app::checkpoint_due(every_, static_cast<std::int64_t>(p.steps_since_checkpoint), since);
    if (!quiet_ && std::chrono::duration<double>(now - last_report_).count() >= (tty_ ? 0.5 : 30.0)) {
      last_report_ = now;
      const double el = std::chrono::duration<double>(now - wall0_).count();
      const double rate = static_cast<double>(p.step - step0_) / std::max(el, 1e-9);
      const double frac = (p.time - t_start_) / std::max(p.duration - t_start_, 1e-300);
      const double eta = frac > 0 ? el * (1 - frac) / frac : 0.0;
      const int bar = static_cast<int>(30 * std::clamp(p.time / p.duration, 0.0, 1.0));
      std::fprintf(stderr, "%s[%-30s] t = %.4g / %.4g  step %llu  %.0f steps/s  ETA %.0f s  gamma %.3e%s", tty_ ? "\r" : "",
                   std::string(static_cast<std::size_t>(bar), '#').c_str(), p.time, p.duration,
                   static_cast<unsigned long long>(p.step), rate, eta, core::cell_strain(p.state->cell, *p.start_cell).gamma,
                   tty_ ? "" : "\n");
    }
    return due ? core::Action::kCheckpoint : core::Action::kContinue;
  }

  int signal() const { return signal_; }
  bool stopped_at_step() const { return stopped_at_step_; }

 private:
  CheckpointEvery every_;
  std::uint64_t stop_at_step_;
  bool quiet_, tty_;
  bool stopped_at_step_ = false;
  bool started_ = false;
  int signal_ = 0;
  std::chrono::steady_clock::time_point wall0_, last_ckpt_, last_report_;
  std::uint64_t step0_ = 0;
  double t_start_ = 0.0;
};

// A checkpoint written before an option existed lacks its key; its run had the option's default, so a
// resume with the default value drops the key from the comparison instead of refusing the run.
void accept_options_older_than_the_checkpoint(json& options, const std::string& ckpt_path) {
  if (!fs::exists(ckpt_path)) return;  // TrajectoryObserver::resume reports the missing file
  const json old = io::read_checkpoint(ckpt_path).options;
  const json defaults = {{"fixed_cell", false}, {"step_strain_xx", 0.0}, {"frames_every_until", 0.0}};
  for (auto it = defaults.begin(); it != defaults.end(); ++it)
    if (!old.contains(it.key()) && options[it.key()] == it.value()) options.erase(it.key());
}

// σ_int of the packing before the step strain, Voigt order xx yy zz yz xz xy [Y] (compressive-positive).
std::array<double, 6> sigma_int_voigt(const io::Packing& packing) {
  const core::Evaluation ev = core::evaluate_configuration(packing.state, packing.model, core::EvaluationOptions{});
  const Eigen::Matrix3d& s = ev.sigma_int;
  return {s(0, 0), s(1, 1), s(2, 2), s(1, 2), s(0, 2), s(0, 1)};
}

std::string integrator_list() {
  std::string s;
  for (const std::string& n : core::integrator_names()) s += (s.empty() ? "" : " | ") + n;
  return s;
}

// The command line.
struct CreepCli {
  app::CommonOptions common;
  std::string packing_path, output, mode_name = "B", frames_at, ckpt_every_s = "10min", ckpt_path, integrator = "heun";
  double sigma_ext = 0.0, duration = 0.0, dt = 0.0, t_log = 0.0, frames_every = 0.0, every_until = 0.0, obs_every = 0.0, skin = 0.3;
  double D_g = 1.0, D_r = 0.0, D_c = 1.0;
  int per_decade = 20;
  bool resume = false;
  std::uint64_t stop_at_step = 0;
  bool no_fsync = false;
  bool fixed_cell = false;
  double step_strain = 0.0;
  std::string backend = "builtin";
  int ranks = 1;
  po::variables_map vm;
};

void add_creep_options(po::options_description& desc, CreepCli& c, const std::string& integrator_help) {
  desc.add_options()                                                                                      //
      ("output,o", po::value<std::string>(&c.output)->required(), "trajectory (creepkit H5MD), appended frame by frame")  //
      ("sigma-ext", po::value<double>(&c.sigma_ext),
       "uniaxial compressive stress along x [Y], on at t = 0+ (required unless --fixed-cell; must then be 0)")  //
      ("duration", po::value<double>(&c.duration)->required(), "simulated time [t_0]")                  //
      ("mode", po::value<std::string>(&c.mode_name)->default_value("B"),
       "dissipation: B or cartesian-drag (drag on the Cartesian non-affine velocity, production) | A or "
       "lattice-drag (drag on the lattice velocity, paper-literal)")  //
      ("dt", po::value<double>(&c.dt)->default_value(0.0), "time step [t_0]; 0 = 0.25 D_g/(mu k_ref) (docs/model.md §5.3)")  //
      ("integrator", po::value<std::string>(&c.integrator)->default_value("heun"), integrator_help.c_str())  //
      ("D-g", po::value<double>(&c.D_g)->default_value(1.0), "translational dissipation constant")        //
      ("D-r", po::value<double>(&c.D_r)->default_value(0.0), "rotational dissipation; 0 = D_g d_p^2 (B) or D_g (A)")  //
      ("D-c", po::value<double>(&c.D_c)->default_value(1.0), "cell dissipation constant (unused with --fixed-cell)")  //
      ("fixed-cell", po::bool_switch(&c.fixed_cell),
       "keep the cell fixed bit for bit (cell rate 0, D_c and sigma_app unused): grain relaxation only; "
       "--sigma-ext must be 0 or omitted, since the applied stress acts only through the cell law")  //
      ("step-strain-xx", po::value<double>(&c.step_strain)->default_value(0.0),
       "affine step strain EPS along x at t = 0 (dimensionless, |EPS| < 1): h -> (I + EPS x x) h, lattice "
       "coordinates and orientations kept; EPS < 0 compresses (raises the compressive-positive sigma_xx)")  //
      ("frames-log-from", po::value<double>(&c.t_log)->default_value(0.0), "first log-spaced frame time [t_0]; 0 = 10 dt")  //
      ("frames-per-decade", po::value<int>(&c.per_decade)->default_value(20), "log-spaced frames per decade (0 = none)")  //
      ("frames-every", po::value<double>(&c.frames_every)->default_value(0.0), "uniform frames every this [t_0] (0 = none)")  //
      ("frames-every-until", po::value<double>(&c.every_until)->default_value(0.0),
       "no uniform frame after this time [t_0] (0 = to the end; log-spaced and requested frames go on)")  //
      ("frames-at", po::value<std::string>(&c.frames_at), "frames at these exact times T1,T2,... [t_0]")  //
      ("observables-every", po::value<double>(&c.obs_every)->default_value(0.0),
       "dense macroscopic series every this [t_0] (0 = only at frames)")  //
      ("checkpoint-every", po::value<std::string>(&c.ckpt_every_s)->default_value("10min"),
       "checkpoint interval: wall time (10min, 90s) or steps (5000steps); also on SIGINT/SIGTERM")  //
      ("checkpoint", po::value<std::string>(&c.ckpt_path), "checkpoint file (default OUTPUT.ckpt)")  //
      ("resume", po::bool_switch(&c.resume), "continue from the checkpoint; refuses changed options")  //
      ("no-fsync", po::bool_switch(&c.no_fsync),
       "commit frames without fsync: a killed run still leaves its last frame, a power cut or OS crash may "
       "not (faster when frames come every few steps)")  //
      ("stop-at-step", po::value<std::uint64_t>(&c.stop_at_step)->default_value(0),
       "checkpoint and exit with status 3 once this step is reached (0 = run to the end); --resume continues "
       "bit for bit, and this option is not one the resume compares")  //
      ("skin", po::value<double>(&c.skin)->default_value(0.0), "neighbour-list skin [d_p]; 0 = the packing's (else 0.3); smaller where the cell needs (said once)")  //
      ("backend", po::value<std::string>(&c.backend)->default_value("builtin"),
       "engine: builtin | lammps (LAMMPS with creepkit's pair style and fix, MPI; docs/lammps.md). Both write "
       "the same trajectory; a resume may switch engines. LAMMPS logs to OUTPUT.lammps.log")  //
      ("ranks", po::value<int>(&c.ranks)->default_value(1),
       "MPI ranks of --backend lammps: N > 1 runs this program again under mpiexec -n N (under your own "
       "mpirun, omit it or give the rank count)");
}

// Parses argv into `c`; false after --help or --version (nothing to run).
bool parse_creep_command_line(int argc, char** argv, const std::string& app, CreepCli& c) {
  const std::string integrator_help = "time integrator: " + integrator_list() + " (heun is the reference, docs/model.md §5.2)";
  po::options_description desc("Options (all times in simulation units t_0 = D_g/(Y d_p) in Mode B; stresses in Y)");
  add_creep_options(desc, c, integrator_help);
  app::add_common_options(desc, c.common);
  po::options_description hidden;
  hidden.add_options()("packing", po::value<std::string>(&c.packing_path)->required(), "packing file");
  po::positional_options_description pos;
  pos.add("packing", 1);
  return app::parse_command_line(argc, argv, app,
                                 app + " PACKING.h5 -o TRAJ.h5 --sigma-ext S --duration T [options]\n" + app +
                                     " PACKING.h5 -o TRAJ.h5 --fixed-cell --step-strain-xx EPS --duration T [options]\n\n"
                                     "Overdamped creep of grains and cell under sigma_app = sigma_ext x x + P I, or (--fixed-cell)\n"
                                     "grain relaxation in a fixed cell, e.g. after an affine step strain (--step-strain-xx).\n"
                                     "P, the shape and the modulus come from the packing's /parameters.",
                                 desc, pos, c.vm, c.common, &hidden);
}

// The usage errors that need no file.
void check_creep_options(const CreepCli& c) {
  if (!(c.duration > 0.0)) throw po::error("--duration must be > 0 [t_0]");
  if (!c.fixed_cell && !c.vm.count("sigma-ext")) throw po::error("--sigma-ext is required (unless --fixed-cell)");
  if (c.fixed_cell && c.sigma_ext != 0.0)
    throw po::error("--sigma-ext must be 0 with --fixed-cell: the applied stress acts only through the cell law");
  if (c.backend != "builtin" && c.backend != "lammps")
    throw po::error("--backend '" + c.backend + "': builtin or lammps");
  if (c.ranks < 1) throw po::error("--ranks must be >= 1");
  if (c.ranks > 1 && c.backend != "lammps") throw po::error("--ranks needs --backend lammps");
#ifndef CREEPKIT_HAVE_LAMMPS
  if (c.backend == "lammps")
    throw po::error("--backend lammps: this creepkit-creep was built without LAMMPS (sh scripts/install-deps.sh, "
                    "then rebuild; docs/lammps.md)");
#endif
}

// The resolved protocol of the run on `packing` (defaults filled in from the packing and the model).
core::CreepProtocol creep_protocol(const CreepCli& c, const io::Packing& packing, const std::vector<double>& requested,
                                   double skin) {
  core::CreepProtocol cp;
  cp.sigma_ext = c.sigma_ext;
  cp.pressure = packing.pressure;
  cp.duration = c.duration;
  cp.mode = core::parse_dissipation_mode(c.mode_name);
  cp.D_g = c.D_g;
  cp.D_r = c.D_r;
  cp.D_c = c.D_c;
  cp.dt = c.dt;
  cp.frames_log_from = c.t_log;
  cp.frames_per_decade = c.per_decade;
  cp.frames_every = c.frames_every;
  cp.frames_every_until = c.every_until;
  cp.frames_at = requested;
  cp.observables_every = c.obs_every;
  cp.skin = skin;
  cp.integrator = c.integrator;
  cp.fixed_cell = c.fixed_cell;
  cp.step_strain_xx = c.step_strain;
  return core::resolve_creep_protocol(cp, packing.model, packing.state.cell);
}

// The trajectory observer's configuration: the options that define the run (a resume must match them
// exactly) and the trajectory's record of it.
io::TrajectoryObserver::Config trajectory_config(const CreepCli& c, const io::Packing& packing, const core::CreepProtocol& cp,
                                                 int argc, char** argv) {
  io::CreepParameters run;
  run.packing = fs::absolute(c.packing_path).string();
  run.protocol = cp;
  if (c.step_strain != 0.0) run.sigma_int_before_step = sigma_int_voigt(packing);
  json options = io::creep_run_options(run);
  if (c.resume) accept_options_older_than_the_checkpoint(options, c.ckpt_path);

  io::TrajectoryObserver::Config tc;
  tc.trajectory = c.output;
  tc.checkpoint = c.ckpt_path;
  tc.run_options = options;
  tc.parameters = packing.parameters;
  tc.parameters["creep"] = io::to_json(run);
  const json all_options = io::creep_run_options(run);
  for (auto it = all_options.begin(); it != all_options.end(); ++it)  // as the checkpoint of an older run has them
    if (!options.contains(it.key())) tc.parameters["creep"].erase(it.key());
  tc.writer.command_line = app::command_line(argc, argv);
  tc.writer.fsync = !c.no_fsync;
  return tc;
}

// A new trajectory, or (--resume) the checkpointed one, truncated to the checkpoint, and its resume point.
std::unique_ptr<io::TrajectoryObserver> open_trajectory(const CreepCli& c, const io::TrajectoryObserver::Config& tc,
                                                        core::CreepStart& start) {
  if (!c.resume) return io::TrajectoryObserver::create(tc);
  core::ResumePoint point;
  if (c.stop_at_step > 0 && fs::exists(c.ckpt_path)) {  // refused before the trajectory is touched
    const std::uint64_t at = io::read_checkpoint(c.ckpt_path).state.step;
    if (c.stop_at_step <= at)
      throw po::error("--stop-at-step " + std::to_string(c.stop_at_step) + " is not after the checkpoint's step " +
                      std::to_string(at));
  }
  std::unique_ptr<io::TrajectoryObserver> trajectory;
  try {
    trajectory = io::TrajectoryObserver::resume(tc, point);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("--resume: ") + e.what());
  }
  start.resume = std::move(point);
  return trajectory;
}

// The exit status of a finished, stopped or interrupted run, with its one-line report on stderr.
int report_end(const std::string& app, const CreepCli& c, const core::CreepResult& res, const RunControl& control, bool tty) {
  if (!res.completed && control.stopped_at_step()) {
    if (!c.common.quiet)
      std::fprintf(stderr, "%s%s: stopped at step %llu (t = %.6g) as asked; checkpoint written to %s; continue with --resume\n",
                   tty ? "\n" : "", app.c_str(), static_cast<unsigned long long>(res.end.state.step), res.end.state.time,
                   c.ckpt_path.c_str());
    return app::kExitStoppedAtStep;
  }
  if (!res.completed) {
    const int sig = control.signal();
    if (!c.common.quiet)
      std::fprintf(stderr, "%s%s: signal %d: checkpoint written to %s at t = %.6g; resume with --resume\n", tty ? "\n" : "",
                   app.c_str(), sig, c.ckpt_path.c_str(), res.end.state.time);
    return 128 + sig;
  }
  if (tty) std::fprintf(stderr, "\n");
  if (!c.common.quiet)
    std::fprintf(stderr, "%s: %llu steps to t = %.6g; %lld frames in %s\n", app.c_str(),
                 static_cast<unsigned long long>(res.end.state.step), res.end.state.time,
                 static_cast<long long>(res.end.n_frames), c.output.c_str());
  return 0;
}

// The run of this process with `backend`. The root (the only process, or rank 0 of the LAMMPS backend)
// writes the trajectory and the checkpoints and reports; another rank only steps, from the same start.
int run_creep(const std::string& app, CreepCli& c, int argc, char** argv, core::SimulationBackend& backend, bool root) {
  if (c.ckpt_path.empty()) c.ckpt_path = c.output + ".ckpt";
  const CheckpointEvery ckpt_every = parse_checkpoint_every(c.ckpt_every_s);
  const std::vector<double> requested =
      c.frames_at.empty() ? std::vector<double>{} : app::parse_number_list(c.frames_at, "--frames-at");
  (void)core::make_integrator(c.integrator);  // an unknown name fails before anything is read or written

  const io::Packing packing = io::read_packing(c.packing_path);
  double skin = c.skin;
  if (skin <= 0.0) skin = packing.parameters.contains("skin") ? packing.parameters["skin"].get<double>() : 0.3;
  const core::CreepProtocol cp = creep_protocol(c, packing, requested, skin);
  const io::TrajectoryObserver::Config tc = trajectory_config(c, packing, cp, argc, argv);
  core::CreepStart start;
  start.packing = packing.state;
  start.model = packing.model;
  std::unique_ptr<io::TrajectoryObserver> trajectory;
  if (root) {
    trajectory = open_trajectory(c, tc, start);
  } else if (c.resume) {
    const io::Checkpoint ck = io::read_checkpoint(c.ckpt_path);
    start.resume = core::ResumePoint{ck.state, ck.n_frames, ck.n_series};
  }
  const bool tty = root && ::isatty(2) && !c.common.quiet;
  RunControl control(ckpt_every, c.stop_at_step, c.common.quiet || !root, tty);
  app::SkinNotice skin_notice(app, cp.skin, packing.model.interaction_range());
  core::Observer* const observers[] = {trajectory.get(), &control, &skin_notice};
  app::catch_stop_signals();
  const std::span<core::Observer* const> mine = root ? std::span<core::Observer* const>(observers)
                                                     : std::span<core::Observer* const>();
  const core::CreepResult res = backend.creep(cp, start, mine);
  return root ? report_end(app, c, res, control, tty) : 0;
}

#ifdef CREEPKIT_HAVE_LAMMPS
// --backend lammps: relaunched under mpiexec for --ranks N > 1, then one LAMMPS run over the MPI ranks.
int run_lammps(const std::string& app, CreepCli& c, int argc, char** argv) {
  if (c.ranks > 1 && !lammps::started_by_mpi_launcher()) {
    app::relay_stop_with_parent();
    lammps::relaunch_under_mpiexec(c.ranks, argc, argv);
  }
  const lammps::MpiSession mpi(&argc, &argv);
  if (!c.vm["ranks"].defaulted() && mpi.size() != c.ranks)
    throw po::error("--ranks " + std::to_string(c.ranks) + ", but this program runs on " + std::to_string(mpi.size()) +
                    " MPI ranks");
  if (mpi.rank() == 0 && !c.common.quiet)
    std::fprintf(stderr, "%s: LAMMPS backend on %d MPI rank%s\n", app.c_str(), mpi.size(), mpi.size() == 1 ? "" : "s");
  lammps::LammpsBackendOptions options;
  options.log_file = c.output + ".lammps.log";  // written by rank 0
  lammps::LammpsBackend backend(options);
  return run_creep(app, c, argc, argv, backend, mpi.rank() == 0);
}
#endif

}  // namespace

int main(int argc, char** argv) {
  const std::string app = "creepkit-creep";
  return app::run_app(app, [&]() {
    CreepCli c;
    if (!parse_creep_command_line(argc, argv, app, c)) return 0;
    app::apply_threads(c.common.threads);
    check_creep_options(c);
#ifdef CREEPKIT_HAVE_LAMMPS
    if (c.backend == "lammps") return run_lammps(app, c, argc, argv);
#endif
    core::OverdampedBackend backend;
    return run_creep(app, c, argc, argv, backend, true);
  });
}
