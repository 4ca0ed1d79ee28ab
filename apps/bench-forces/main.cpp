// creepkit-bench-forces: times the whole-configuration force, moment and stress evaluation on one packing,
// so that exactly the same configuration can be timed beside another engine. The neighbour list
// is built once; after a warm-up the evaluation runs K times; JSON on stdout (wall-clock median and minimum,
// and the process CPU time per evaluation, which stays meaningful on a loaded machine), and a digest of the
// results' bits.
#include "cli.hpp"

#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/verlet_list.hpp"
#include "creepkit/core/random_packing.hpp"
#include "creepkit/core/state.hpp"
#include "creepkit/io/packing_parameters.hpp"
#include "creepkit/io/trajectory_reader.hpp"

#include <nlohmann/json.hpp>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace {

namespace ck = creepkit::core;
namespace po = boost::program_options;
using nlohmann::json;

// The contact model from /parameters (io::packing_parameters_from_json); without /parameters (another
// engine's file), octahedra of in-sphere diameter 1 with Y = 1, said once.
ck::ContactModel model_from(const std::optional<json>& params, bool quiet, const std::string& app) {
  if (params) return creepkit::io::packing_parameters_from_json(*params).model;
  if (!quiet)
    std::cerr << app << ": warning: the packing has no /parameters; taking octahedra of in-sphere diameter 1 "
                        "with Y = 1\n";
  ck::ContactModel m;
  m.shapes.push_back(ck::make_shape("octahedron", 1.0));
  m.law.modulus = 1.0;
  m.law.normalising_volume = m.shapes.front().volume();
  m.validate();
  return m;
}

// Frame `frame` of a stored configuration (negative: from the end) and its model; returns the source record.
json read_input(const std::string& input, std::int64_t frame, bool quiet, const std::string& app, ck::State& state,
                ck::ContactModel& model) {
  auto reader = creepkit::io::open_trajectory(input);
  const std::int64_t nf = reader->n_frames();
  const std::int64_t k = frame < 0 ? nf + frame : frame;
  if (k < 0 || k >= nf)
    throw std::invalid_argument("--frame = " + std::to_string(frame) + " outside the " + std::to_string(nf) +
                                " frames of " + input);
  state = ck::state_from_frame(reader->read_frame(k));
  try {
    model = model_from(reader->parameters(), quiet, app);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(input + ": " + e.what());
  }
  return {{"input", input}, {"frame", k}};
}

// CPU time of the whole process (all threads) [ms].
double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

// A 64-bit FNV-1a hash of the bits of every grain's force and moment, the energy and the stress: equal digests
// mean bitwise-equal results (to compare builds, thread counts or kernel changes on the same packing).
std::string results_digest(const ck::Evaluation& ev) {
  std::uint64_t h = 14695981039346656037ULL;
  const auto add = [&h](const double* x, std::size_t count) {
    const auto* b = reinterpret_cast<const unsigned char*>(x);
    for (std::size_t k = 0; k < count * sizeof(double); ++k) h = (h ^ b[k]) * 1099511628211ULL;
  };
  for (std::size_t i = 0; i < ev.force.size(); ++i) {
    add(ev.force[i].data(), 3);
    add(ev.moment[i].data(), 3);
  }
  add(&ev.energy, 1);
  add(ev.sigma_int.data(), 9);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string app = "creepkit-bench-forces";
  return creepkit::app::run_app(app, [&]() {
    creepkit::app::CommonOptions common;
    std::string input;
    std::int64_t frame = -1;
    std::int64_t random_n = 0;
    double phi = 0.55;
    std::uint64_t seed = 42;
    int evaluations = 20;
    int warmup = 2;
    double skin = ck::kDefaultSkin;
    bool full = false;
    po::options_description desc("Options");
    desc.add_options()                                                                                       //
        ("input", po::value<std::string>(&input), "packing file (creepkit H5MD, any H5MD, or LAMMPS dump)")  //
        ("frame", po::value<std::int64_t>(&frame)->default_value(-1), "frame of --input to use (-1 = last)")  //
        ("random", po::value<std::int64_t>(&random_n), "instead of --input: a random packing of N octahedra "
                                                       "(d_p = 1, Y = 1; make_random_packing)")             //
        ("phi", po::value<double>(&phi)->default_value(0.55, "0.55"), "packing fraction of --random, N V_p / Omega")  //
        ("seed", po::value<std::uint64_t>(&seed)->default_value(42), "RNG seed of --random")                //
        ("evaluations", po::value<int>(&evaluations)->default_value(20), "timed evaluations K (>= 1)")      //
        ("warmup", po::value<int>(&warmup)->default_value(2), "untimed evaluations before timing (>= 0)")   //
        ("skin", po::value<double>(&skin)->default_value(ck::kDefaultSkin, "0.3"), "neighbour-list skin [d_p]")     //
        ("full", po::bool_switch(&full), "also classify contacts and build the contact list (default: forces, "
                                         "moments, energy and stresses only)");
    creepkit::app::add_common_options(desc, common);
    po::variables_map vm;
    po::positional_options_description pos;
    if (!creepkit::app::parse_command_line(
            argc, argv, app,
            app + " (--input PACKING.h5 [--frame K] | --random N [--phi X] [--seed S]) [--threads N] [--evaluations K]",
            desc, pos, vm, common))
      return 0;
    if (vm.count("input") == vm.count("random")) throw po::error("give exactly one of --input and --random");
    if (evaluations < 1) throw po::error("--evaluations = " + std::to_string(evaluations) + " must be >= 1");
    if (warmup < 0) throw po::error("--warmup = " + std::to_string(warmup) + " must be >= 0");
    creepkit::app::apply_threads(common.threads);

    ck::State state;
    ck::ContactModel model;
    json source;
    if (vm.count("input")) {
      source = read_input(input, frame, common.quiet, app, state, model);
    } else {
      model = ck::ContactModel::octahedra();
      ck::RandomPackingParams rp;
      rp.n = random_n;
      rp.packing_fraction = phi;
      rp.seed = seed;
      if (!common.quiet) std::cerr << app << ": generating a random packing of " << random_n << " octahedra\n";
      state = ck::make_random_packing(rp, model);
      source = {{"random", random_n}, {"phi", phi}, {"seed", seed}};
    }

    ck::VerletList nl(model.interaction_range(), skin);
    const auto tb = std::chrono::steady_clock::now();
    nl.build(state.cell, state.s);
    const double build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tb).count();

    ck::EvaluationOptions opt;
    opt.classify_contacts = full;
    opt.collect_contacts = full;
    opt.check_neighbor_list = false;  // the state does not move; checked once below
    if (nl.needs_rebuild(state.cell, state.s)) throw std::runtime_error("neighbour list invalid right after its build");
    ck::Evaluation ev;
    ck::EvaluationWorkspace ws;
    for (int w = 0; w < warmup; ++w) ck::evaluate_configuration(state, model, nl, ev, ws, opt);
    std::vector<double> ms;
    std::vector<double> cpu_ms;  // process CPU time (all threads): robust on a loaded machine
    ms.reserve(static_cast<std::size_t>(evaluations));
    cpu_ms.reserve(static_cast<std::size_t>(evaluations));
    for (int e = 0; e < evaluations; ++e) {
      const double c0 = process_cpu_ms();
      const auto t0 = std::chrono::steady_clock::now();
      ck::evaluate_configuration(state, model, nl, ev, ws, opt);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      cpu_ms.push_back(process_cpu_ms() - c0);
    }
    if (!ev.ok() && !common.quiet)
      std::cerr << app << ": warning: " << ev.n_flagged_grains << " flagged grains, " << ev.n_pair_errors
                << " pair errors (" << ck::describe_pair_flags(ev.pair_flags) << ")\n";

    const double n = static_cast<double>(state.size());
    json out;
    out["n"] = state.size();
    out["contacts_per_grain"] = ev.contacts_per_grain();
    out["contacts"] = ev.n_contacts;
    out["pairs_per_grain"] = static_cast<double>(nl.n_pairs()) / n;
    out["threads"] = omp_get_max_threads();
    out["evaluations"] = evaluations;
    out["ms_per_evaluation"] = median(ms);
    out["ms_min"] = *std::min_element(ms.begin(), ms.end());
    out["ms_max"] = *std::max_element(ms.begin(), ms.end());
    out["cpu_ms_per_evaluation"] = median(cpu_ms);
    out["cpu_ms_min"] = *std::min_element(cpu_ms.begin(), cpu_ms.end());
    out["grains_per_second"] = n / (median(ms) * 1e-3);
    out["us_per_contact"] = ev.n_contacts > 0 ? median(ms) * 1e3 / static_cast<double>(ev.n_contacts) : 0.0;
    out["neighbor_list_build_ms"] = build_ms;
    out["mode"] = full ? "full" : "forces-moments-stress";
    out["energy"] = ev.energy;
    out["pressure"] = ev.pressure;
    out["max_overlap_volume"] = ev.max_overlap_volume;
    out["results_digest"] = results_digest(ev);
    out["packing_fraction"] = n * model.shapes.front().volume() / state.cell.volume();
    if (full) {
      json types = json::object();
      for (int k = 1; k < ck::kNumContactTypes; ++k)
        types[std::string(ck::to_string(static_cast<ck::ContactType>(k)))] = ev.contact_type_counts[static_cast<std::size_t>(k)];
      out["contact_types"] = types;
    }
    out["source"] = source;
    std::cout << out.dump(2) << "\n";
    return 0;
  });
}
