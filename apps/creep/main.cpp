// creepkit-creep: overdamped constant-stress creep of a jammed packing (physics.md §5): grains and cell
// integrated together by Heun's predictor-corrector under σ_app = σ_ext x̂x̂ + P I, σ_ext switched on at
// t = 0⁺. Writes a creepkit H5MD trajectory (frame 0 = the packing at t = 0, then log-spaced, uniform and
// requested frames, each with its contacts and observables), checkpoints, and resumes bit for bit.
#include "cli.hpp"
#include "parse_numbers.hpp"

#include "creepkit/core/contact/contact_statistics.hpp"
#include "creepkit/core/dynamics/heun.hpp"
#include "creepkit/core/dynamics/overdamped.hpp"
#include "creepkit/core/strain.hpp"
#include "creepkit/io/checkpoint.hpp"
#include "creepkit/io/h5md_writer.hpp"
#include "creepkit/io/packing_file.hpp"

#include <nlohmann/json.hpp>

#include <Eigen/Eigenvalues>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

namespace po = boost::program_options;
namespace fs = std::filesystem;
using nlohmann::json;
using namespace creepkit;

namespace {

std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) { g_signal = sig; }

constexpr double kRefStiffness = 0.48714;  // k_ref = Y A_f²/V_p, octahedra, d_p = 1 (physics.md §2.6, §5.3)

struct FrameEvent {
  double time;
  std::uint8_t kind;
};

// Frame times: log-spaced from t_log (K per decade), every dt_uniform, the requested ones, and the end.
std::vector<FrameEvent> frame_schedule(double duration, double t_log, int per_decade, double dt_uniform,
                                       const std::vector<double>& requested) {
  std::vector<FrameEvent> ev;
  if (t_log > 0.0 && per_decade > 0)
    for (int k = 0;; ++k) {
      const double t = t_log * std::pow(10.0, static_cast<double>(k) / per_decade);
      if (t > duration * (1 + 1e-12)) break;
      ev.push_back({t, core::kFrameLog});
    }
  if (dt_uniform > 0.0)
    for (std::int64_t k = 1;; ++k) {
      const double t = static_cast<double>(k) * dt_uniform;
      if (t > duration * (1 + 1e-12)) break;
      ev.push_back({t, core::kFrameUniform});
    }
  for (double t : requested)
    if (t > 0.0 && t <= duration * (1 + 1e-12)) ev.push_back({t, core::kFrameRequested});
  ev.push_back({duration, core::kFrameNone});
  std::sort(ev.begin(), ev.end(), [](const FrameEvent& a, const FrameEvent& b) { return a.time < b.time; });
  std::vector<FrameEvent> merged;
  for (const auto& e : ev) {
    if (!merged.empty() && std::abs(e.time - merged.back().time) <= 1e-9 * std::max(1.0, e.time))
      merged.back().kind |= e.kind;
    else
      merged.push_back(e);
  }
  return merged;
}

// A dense-series entry (kept until the next frame so a checkpoint can restore it after truncation).
struct SeriesEntry {
  std::string name, unit;
  std::int64_t step;
  double time;
  std::vector<double> value;  // 1 (scalar) or 9 (3×3)
};

json series_json(const std::vector<SeriesEntry>& v) {
  json a = json::array();
  for (const auto& e : v) a.push_back({{"name", e.name}, {"unit", e.unit}, {"step", e.step}, {"time", e.time}, {"value", e.value}});
  return a;
}

Eigen::Matrix3d mat9(const std::vector<double>& v) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = v[static_cast<std::size_t>(3 * r + c)];
  return m;
}

std::vector<double> vec9(const Eigen::Matrix3d& m) {
  std::vector<double> v;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) v.push_back(m(r, c));
  return v;
}

struct CheckpointEvery {
  double seconds = 600.0;
  std::int64_t steps = 0;
};

CheckpointEvery parse_checkpoint_every(const std::string& s) {
  CheckpointEvery c;
  auto number = [&](std::size_t len) {
    const std::string n = s.substr(0, s.size() - len);
    std::size_t used = 0;
    const double v = std::stod(n, &used);
    if (used != n.size() || !(v > 0)) throw po::error("--checkpoint-every " + s + ": expected e.g. 10min, 90s or 5000steps");
    return v;
  };
  try {
    if (s.size() > 5 && s.substr(s.size() - 5) == "steps") {
      c.steps = static_cast<std::int64_t>(number(5));
      c.seconds = 0;
    } else if (s.size() > 3 && s.substr(s.size() - 3) == "min") {
      c.seconds = 60.0 * number(3);
    } else if (s.size() > 1 && s.back() == 's') {
      c.seconds = number(1);
    } else {
      throw po::error("--checkpoint-every " + s + ": expected e.g. 10min, 90s or 5000steps");
    }
  } catch (const std::invalid_argument&) {
    throw po::error("--checkpoint-every " + s + ": expected e.g. 10min, 90s or 5000steps");
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string app = "creepkit-creep";
  return app::run_app(app, [&]() {
    app::CommonOptions common;
    std::string packing_path, output, mode_name = "B", frames_at, ckpt_every_s = "10min", ckpt_path;
    double sigma_ext = 0.0, duration = 0.0, dt = 0.0, t_log = 0.0, frames_every = 0.0, obs_every = 0.0, skin = 0.3;
    double D_g = 1.0, D_r = 0.0, D_c = 1.0;
    int per_decade = 20;
    bool resume = false;
    po::options_description desc("Options (all times in simulation units t_0 = D_g/(Y d_p) in Mode B; stresses in Y)");
    desc.add_options()                                                                                      //
        ("output,o", po::value<std::string>(&output)->required(), "trajectory (creepkit H5MD), appended frame by frame")  //
        ("sigma-ext", po::value<double>(&sigma_ext)->required(), "uniaxial compressive stress along x [Y], on at t = 0+")  //
        ("duration", po::value<double>(&duration)->required(), "simulated time [t_0]")                  //
        ("mode", po::value<std::string>(&mode_name)->default_value("B"), "dissipation: B (Cartesian, production) | A (seed-literal lattice)")  //
        ("dt", po::value<double>(&dt)->default_value(0.0), "time step [t_0]; 0 = 0.25 D_g/(mu k_ref) (physics.md 5.3)")  //
        ("D-g", po::value<double>(&D_g)->default_value(1.0), "translational dissipation constant")        //
        ("D-r", po::value<double>(&D_r)->default_value(0.0), "rotational dissipation; 0 = D_g d_p^2 (B) or D_g (A)")  //
        ("D-c", po::value<double>(&D_c)->default_value(1.0), "cell dissipation constant")                 //
        ("frames-log-from", po::value<double>(&t_log)->default_value(0.0), "first log-spaced frame time [t_0]; 0 = 10 dt")  //
        ("frames-per-decade", po::value<int>(&per_decade)->default_value(20), "log-spaced frames per decade (0 = none)")  //
        ("frames-every", po::value<double>(&frames_every)->default_value(0.0), "uniform frames every this [t_0] (0 = none)")  //
        ("frames-at", po::value<std::string>(&frames_at), "frames at these exact times T1,T2,... [t_0]")  //
        ("observables-every", po::value<double>(&obs_every)->default_value(0.0),
         "dense macroscopic series every this [t_0] (0 = only at frames)")  //
        ("checkpoint-every", po::value<std::string>(&ckpt_every_s)->default_value("10min"),
         "checkpoint interval: wall time (10min, 90s) or steps (5000steps); also on SIGINT/SIGTERM")  //
        ("checkpoint", po::value<std::string>(&ckpt_path), "checkpoint file (default OUTPUT.ckpt)")  //
        ("resume", po::bool_switch(&resume), "continue from the checkpoint; refuses changed options")  //
        ("skin", po::value<double>(&skin)->default_value(0.0), "neighbour-list skin [d_p]; 0 = the packing's (else 0.3)");
    app::add_common_options(desc, common);
    po::options_description hidden;
    hidden.add_options()("packing", po::value<std::string>(&packing_path)->required(), "packing file");
    po::positional_options_description pos;
    pos.add("packing", 1);
    po::variables_map vm;
    if (!app::parse_command_line(argc, argv, app,
                                 app + " PACKING.h5 -o TRAJ.h5 --sigma-ext S --duration T [options]\n\n"
                                       "Overdamped creep of grains and cell (Heun) under sigma_app = sigma_ext x x + P I.\n"
                                       "P, the shape and the modulus come from the packing's /parameters.",
                                 desc, pos, vm, common, &hidden))
      return 0;
    app::apply_threads(common.threads);
    if (!(duration > 0.0)) throw po::error("--duration must be > 0 [t_0]");
    if (ckpt_path.empty()) ckpt_path = output + ".ckpt";
    const CheckpointEvery ckpt_every = parse_checkpoint_every(ckpt_every_s);
    const std::vector<double> requested = frames_at.empty() ? std::vector<double>{} : app::parse_number_list(frames_at, "--frames-at");

    const io::Packing packing = io::read_packing(packing_path);
    core::OverdampedParams op;
    op.mode = core::parse_dissipation_mode(mode_name);
    op.D_g = D_g;
    op.D_c = D_c;
    const double dp = 2.0 * packing.model.shapes[0].inradius();
    op.D_r = D_r > 0.0 ? D_r : (op.mode == core::DissipationMode::kB ? D_g * dp * dp : D_g);
    op.pressure = packing.pressure;
    op.sigma_ext = sigma_ext;
    op.validate();
    if (dt <= 0.0) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(packing.state.cell.metric());
      const double mu = op.mode == core::DissipationMode::kB ? 1.0 : es.eigenvalues().maxCoeff();
      dt = 0.25 * D_g / (mu * kRefStiffness * packing.model.law.modulus);
    }
    if (t_log <= 0.0) t_log = 10.0 * dt;
    const std::vector<FrameEvent> frames = frame_schedule(duration, t_log, per_decade, frames_every, requested);

    // The options that define the run (a resume must match them exactly).
    json options = {{"packing", fs::absolute(packing_path).string()},
                    {"sigma_ext", sigma_ext},
                    {"duration", duration},
                    {"mode", mode_name},
                    {"dt", dt},
                    {"D_g", op.D_g},
                    {"D_r", op.D_r},
                    {"D_c", op.D_c},
                    {"frames_log_from", t_log},
                    {"frames_per_decade", per_decade},
                    {"frames_every", frames_every},
                    {"frames_at", requested},
                    {"observables_every", obs_every},
                    {"skin", skin}};

    if (skin <= 0.0) skin = packing.parameters.contains("skin") ? packing.parameters["skin"].get<double>() : 0.3;
    options["skin"] = skin;
    core::State x = packing.state;
    x.step = 0;
    x.time = 0.0;
    const core::Cell start_cell = x.cell;
    core::OverdampedSystem system(packing.model, op, skin);
    core::HeunWorkspace ws;
    system.evaluate(x);  // fails here (before any output exists) if the packing cannot be evaluated

    const std::vector<io::ObservableSpec> obs_specs = {
        {"pressure_internal", "Y", false}, {"energy", "Y d_p^3", false},   {"enthalpy_applied", "Y d_p^3", false},
        {"eps_v", "", false},              {"gamma", "", false},          {"eps_xx", "", false},
        {"eps_transverse", "", false},     {"max_force", "Y d_p^2", false}, {"z", "", false},
        {"z_no_rattlers", "", false},      {"n_rattlers", "", false},     {"max_overlap_volume", "d_p^3", false},
        {"n_vertex_face", "", false},      {"n_edge_edge", "", false},    {"n_edge_face", "", false},
        {"n_face_face", "", false},        {"sigma_int", "Y", true},      {"strain", "", true}};

    std::int64_t next_frame = 0;  // index into `frames` of the next frame to write (after frame 0)
    std::vector<SeriesEntry> pending;  // dense-series entries since the last frame
    // Step of the last frame written. truncate_to_frames keeps series entries with step <= that frame's
    // step, so an entry at the same step (written just after the frame) must not be re-appended on resume.
    std::int64_t last_frame_step = -1;
    std::int64_t n_series = 0;
    io::H5mdWriter writer = [&]() {
      if (resume) {
        const io::Checkpoint ck = io::read_checkpoint(ckpt_path);
        for (auto it = options.begin(); it != options.end(); ++it)
          if (!ck.options.contains(it.key()) || ck.options[it.key()] != it.value())
            throw std::runtime_error("--resume: option " + it.key() + " = " + it.value().dump() + " differs from the checkpointed run (" +
                                     (ck.options.contains(it.key()) ? ck.options[it.key()].dump() : "absent") + ") in " + ckpt_path);
        x = ck.state;
        n_series = ck.n_series;
        io::H5mdWriter w = io::H5mdWriter::open_append(output);
        if (w.n_frames() < ck.n_frames)
          throw std::runtime_error(output + ": has " + std::to_string(w.n_frames()) + " frames, the checkpoint needs " +
                                   std::to_string(ck.n_frames));
        w.truncate_to_frames(ck.n_frames);
        for (const auto& e : ck.extra.at("pending_series")) {
          SeriesEntry s{e["name"], e["unit"], e["step"], e["time"], e["value"].get<std::vector<double>>()};
          if (s.name == "h")
            w.append_macro(s.step, s.time, core::Cell::from_h(mat9(s.value)));
          else if (s.value.size() == 9)
            w.append_series(s.name, s.unit, s.step, s.time, mat9(s.value));
          else
            w.append_series(s.name, s.unit, s.step, s.time, s.value[0]);
          pending.push_back(std::move(s));
        }
        w.flush();
        next_frame = ck.n_frames - 1;  // frame 0 is the start
        return w;
      }
      io::H5mdLayout layout;
      layout.n_grains = static_cast<std::int64_t>(x.size());
      layout.orientation = true;
      layout.image = true;
      layout.contacts = true;
      layout.observables = obs_specs;
      json params = packing.parameters;
      params["creep"] = options;
      params["creep"]["pressure"] = op.pressure;
      params["creep"]["t_0"] = op.mode == core::DissipationMode::kB ? "D_g/(Y d_p)" : "D_g/(Y d_p^3)";
      io::H5mdWriterOptions wo;
      wo.command_line = app::command_line(argc, argv);
      return io::H5mdWriter::create(output, layout, params, wo);
    }();
    const core::Cell& h0 = start_cell;

    auto write_frame = [&](std::uint8_t kind) {
      core::EvaluationOptions eo;
      const core::Evaluation& ev = system.evaluate(x, eo);
      const core::ContactStatistics cs = core::contact_statistics(ev);
      const core::CellStrain e = core::cell_strain(x.cell, h0);
      core::Frame f = core::frame_from_state(x);
      f.step = static_cast<std::int64_t>(x.step);
      f.time = x.time;
      f.kind = kind;
      std::vector<core::Contact> contacts;
      for (const auto& c : ev.contacts) contacts.push_back({c.i, c.j, c.volume, c.force});
      f.contacts = std::move(contacts);
      double fmax = 0.0;
      for (const auto& F : ev.force) fmax = std::max(fmax, F.norm());
      auto tc = [&](core::ContactType t) { return static_cast<double>(cs.type_counts[static_cast<std::size_t>(t)]); };
      std::map<std::string, io::ObservableValue> obs = {
          {"pressure_internal", ev.pressure},
          {"energy", ev.energy},
          {"enthalpy_applied", core::applied_enthalpy(ev.energy, x.cell, h0, op)},
          {"eps_v", e.eps_v},
          {"gamma", e.gamma},
          {"eps_xx", e.eps_xx},
          {"eps_transverse", e.eps_transverse},
          {"max_force", fmax},
          {"z", cs.z_mean},
          {"z_no_rattlers", cs.z_no_rattlers},
          {"n_rattlers", static_cast<double>(cs.n_rattlers)},
          {"max_overlap_volume", ev.max_overlap_volume},
          {"n_vertex_face", tc(core::ContactType::vertex_face)},
          {"n_edge_edge", tc(core::ContactType::edge_edge)},
          {"n_edge_face", tc(core::ContactType::edge_face)},
          {"n_face_face", tc(core::ContactType::face_face)},
          {"sigma_int", ev.sigma_int},
          {"strain", e.E}};
      writer.append(f, obs);
      pending.clear();
      last_frame_step = f.step;
    };
    auto write_series = [&]() {
      core::EvaluationOptions eo;
      eo.collect_contacts = false;
      eo.classify_contacts = false;
      const core::Evaluation& e2 = system.evaluate(x, eo);
      const core::CellStrain e = core::cell_strain(x.cell, h0);
      const auto step = static_cast<std::int64_t>(x.step);
      const std::vector<SeriesEntry> entries = {
          {"h", "d_p", step, x.time, vec9(x.cell.h())},
          {"sigma_int", "Y", step, x.time, vec9(e2.sigma_int)},
          {"pressure_internal", "Y", step, x.time, {e2.pressure}},
          {"energy", "Y d_p^3", step, x.time, {e2.energy}},
          {"enthalpy_applied", "Y d_p^3", step, x.time, {core::applied_enthalpy(e2.energy, x.cell, h0, op)}},
          {"gamma", "", step, x.time, {e.gamma}},
          {"eps_v", "", step, x.time, {e.eps_v}},
          {"eps_xx", "", step, x.time, {e.eps_xx}},
          {"eps_transverse", "", step, x.time, {e.eps_transverse}},
          {"z", "", step, x.time, {e2.contacts_per_grain()}}};
      for (const auto& s : entries) {
        if (s.name == "h")
          writer.append_macro(s.step, s.time, x.cell);
        else if (s.value.size() == 9)
          writer.append_series(s.name, s.unit, s.step, s.time, mat9(s.value));
        else
          writer.append_series(s.name, s.unit, s.step, s.time, s.value[0]);
        if (s.step > last_frame_step) pending.push_back(s);  // else truncate_to_frames keeps it
      }
      ++n_series;
    };
    auto checkpoint = [&]() {
      writer.flush();
      io::Checkpoint ck;
      ck.state = x;
      ck.n_frames = writer.n_frames();
      ck.n_series = n_series;
      ck.options = options;
      ck.extra = {{"pending_series", series_json(pending)}};
      io::write_checkpoint(ckpt_path, ck);
    };

    if (!resume) {
      write_frame(core::kFrameStart);  // t = 0: the packing, before σ_ext acts
      if (obs_every > 0.0) write_series();
      checkpoint();  // a run killed at any later point can be resumed (replaces a stale checkpoint)
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const auto wall0 = std::chrono::steady_clock::now();
    auto last_ckpt = wall0;
    std::int64_t steps_since_ckpt = 0;
    const bool tty = ::isatty(2) && !common.quiet;
    auto last_report = wall0;
    const std::uint64_t step0 = x.step;
    const double t_start = x.time;
    auto next_series_time = [&]() {
      if (!(obs_every > 0.0)) return std::numeric_limits<double>::infinity();
      return static_cast<double>(n_series) * obs_every;  // entry k at k·obs_every (k = 0 at t = 0)
    };
    while (next_frame < static_cast<std::int64_t>(frames.size())) {
      const double t_frame = frames[static_cast<std::size_t>(next_frame)].time;
      const double t_series = next_series_time();
      const double t_event = std::min(t_frame, t_series);
      double h = dt;
      bool land = false;
      if (x.time + dt >= t_event - 1e-9 * dt) {
        h = t_event - x.time;
        land = true;
      }
      if (h > 1e-12 * dt) {
        core::heun_step(x, h, system, ws);
        ++steps_since_ckpt;
      }
      if (land) {
        x.time = t_event;
        if (t_frame <= t_event) {
          write_frame(frames[static_cast<std::size_t>(next_frame)].kind);
          ++next_frame;
        }
        if (t_series <= t_event) write_series();
      }
      const auto now = std::chrono::steady_clock::now();
      const double since = std::chrono::duration<double>(now - last_ckpt).count();
      const int sig = g_signal.load();
      if (sig || (ckpt_every.steps > 0 && steps_since_ckpt >= ckpt_every.steps) ||
          (ckpt_every.seconds > 0 && since >= ckpt_every.seconds)) {
        checkpoint();
        last_ckpt = now;
        steps_since_ckpt = 0;
        if (sig) {
          if (!common.quiet)
            std::fprintf(stderr, "%s%s: signal %d: checkpoint written to %s at t = %.6g; resume with --resume\n",
                         tty ? "\n" : "", app.c_str(), sig, ckpt_path.c_str(), x.time);
          return 128 + sig;
        }
      }
      if (!common.quiet && std::chrono::duration<double>(now - last_report).count() >= (tty ? 0.5 : 30.0)) {
        last_report = now;
        const double el = std::chrono::duration<double>(now - wall0).count();
        const double rate = static_cast<double>(x.step - step0) / std::max(el, 1e-9);
        const double frac = (x.time - t_start) / std::max(duration - t_start, 1e-300);
        const double eta = frac > 0 ? el * (1 - frac) / frac : 0.0;
        const int bar = static_cast<int>(30 * std::clamp(x.time / duration, 0.0, 1.0));
        std::fprintf(stderr, "%s[%-30s] t = %.4g / %.4g  step %llu  %.0f steps/s  ETA %.0f s  gamma %.3e%s",
                     tty ? "\r" : "", std::string(static_cast<std::size_t>(bar), '#').c_str(), x.time, duration,
                     static_cast<unsigned long long>(x.step), rate, eta, core::cell_strain(x.cell, h0).gamma,
                     tty ? "" : "\n");
      }
    }
    checkpoint();
    const std::int64_t n_written = writer.n_frames();
    writer.close();
    if (tty) std::fprintf(stderr, "\n");
    if (!common.quiet)
      std::fprintf(stderr, "%s: %llu steps to t = %.6g; %lld frames in %s\n", app.c_str(),
                   static_cast<unsigned long long>(x.step), x.time, static_cast<long long>(n_written), output.c_str());
    return 0;
  });
}
