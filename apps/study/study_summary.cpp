// creepkit-study: OUTDIR/summary.csv and summary.json (columns documented in docs/study.md).
#include "study_pipeline.hpp"

#include "creepkit/core/format.hpp"
#include "creepkit/io/atomic_file.hpp"
#include "creepkit/io/result_file.hpp"
#include "creepkit/io/trajectory_reader.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <ostream>
#include <sstream>

namespace creepkit::study {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<std::string> kColumns = {
    "group", "kind", "run", "pressure", "sigma_ext", "packing", "phi", "z", "tau1", "tau1_pilot_fit", "D_c", "dt",
    "duration", "t_final", "t_over_tau1", "steps", "gamma_final", "E_xx_final", "eps_v_final", "S_final", "gamma_0",
    "gamma_0_err", "tau_1", "tau_1_err", "gamma_1", "gamma_1_err", "tau_2", "tau_2_err", "fit_rms", "fit_converged",
    "s_a", "s_a_err", "s_b", "s_b_err", "s_r2", "dt_check_rel_diff", "wall_per_step", "wall_seconds", "peak_rss_mb", "status"};

std::optional<json> try_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return std::nullopt;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

double num(const json& j, const std::string& key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return kNaN;
  return j[key].get<double>();
}

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  const fs::path x = fs::weakly_canonical(a, ec), y = fs::weakly_canonical(b, ec);
  return x == y;
}

// The fit JSON's entry for one input file (contract: {"runs":[{"input": …}]}).
std::optional<json> fit_entry(const std::optional<json>& fit, const fs::path& input) {
  if (!fit || !fit->contains("runs") || !(*fit)["runs"].is_array()) return std::nullopt;
  for (const json& r : (*fit)["runs"])
    if (r.contains("input") && r["input"].is_string() && same_file(r["input"].get<std::string>(), input)) return r;
  return std::nullopt;
}

struct Macro {
  std::vector<double> time, gamma, e_xx, eps_v;
  double s_final = kNaN;
};

std::optional<Macro> read_macro(const fs::path& analysis) {
  if (!fs::exists(analysis)) return std::nullopt;
  try {
    Macro m;
    m.time = io::read_double_dataset(analysis, "/macro/time").data;
    m.gamma = io::read_double_dataset(analysis, "/macro/gamma").data;
    m.eps_v = io::read_double_dataset(analysis, "/macro/eps_v").data;
    const std::vector<double> e = io::read_double_dataset(analysis, "/macro/strain").data;
    for (std::size_t f = 0; f * 9 < e.size(); ++f) m.e_xx.push_back(e[9 * f]);
    if (io::has_object(analysis, "/stats/S")) {
      const std::vector<double> s = io::read_double_dataset(analysis, "/stats/S").data;
      if (!s.empty()) m.s_final = s.back();
    }
    return m;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string cell(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number()) {
    const double x = v.get<double>();
    return std::isfinite(x) ? core::format_shortest(x) : "nan";
  }
  return "nan";
}

// t_final, steps, t_over_tau1 from a run's trajectory; status "incomplete" or "unreadable trajectory".
void add_trajectory_columns(json& row, const fs::path& traj, double tau1, std::string& status) {
  try {
    if (fs::exists(traj)) {
      const auto t = io::open_trajectory(traj, io::TrajectoryFormat::kH5md);
      if (!t->times().empty()) {
        row["t_final"] = t->times().back();
        row["steps"] = static_cast<double>(t->steps().back());
        if (!std::isnan(tau1)) row["t_over_tau1"] = t->times().back() / tau1;
      }
      if (!t->complete().value_or(false) && status != "failed") status = "incomplete";
    }
  } catch (const std::exception&) {
    status = "unreadable trajectory";
  }
}

// The creep-law and S = a gamma + b columns from a run's entry of a fit JSON.
void add_fit_columns(json& row, const std::optional<json>& fe) {
  if (fe && fe->contains("creep_law")) {
    const json& law = (*fe)["creep_law"];
    const json se = law.contains("stderr") ? law["stderr"] : json::object();
    for (const char* k : {"gamma_0", "tau_1", "gamma_1", "tau_2"}) {
      row[k] = num(law, k);
      row[std::string(k) + "_err"] = num(se, k);
    }
    row["fit_rms"] = num(law, "rms");
    row["fit_converged"] = law.contains("converged") && law["converged"].is_boolean() ? json(law["converged"].get<bool>()) : json(kNaN);
  }
  if (fe && fe->contains("s_vs_gamma")) {
    const json& sg = (*fe)["s_vs_gamma"];
    const json se = sg.contains("stderr") ? sg["stderr"] : json::object();
    row["s_a"] = num(sg, "a");
    row["s_a_err"] = num(se, "a");
    row["s_b"] = num(sg, "b");
    row["s_b_err"] = num(se, "b");
    row["s_r2"] = num(sg, "r2");
  }
}

// Largest |Δγ| between a dt-check run and its main run at their common uniform times, relative to max |γ|.
std::optional<double> dt_check_rel_diff(const GroupPlan& g, const RunPlan& r) {
  for (const RunPlan& m : g.runs)
    if (m.kind == RunKind::kMain && m.packing == r.packing && m.sigma_ext == r.sigma_ext) {
      const std::optional<Macro> a = read_macro(r.uniform_analysis), b = read_macro(m.uniform_analysis);
      if (!a || !b) return std::nullopt;
      double dmax = 0.0, gmax = 0.0;
      std::size_t j = 0;
      for (std::size_t i = 0; i < a->time.size(); ++i) {
        while (j < b->time.size() && b->time[j] < a->time[i] * (1 - 1e-9)) ++j;
        if (j < b->time.size() && std::abs(b->time[j] - a->time[i]) <= 1e-9 * std::max(1.0, a->time[i])) {
          dmax = std::max(dmax, std::abs(a->gamma[i] - b->gamma[j]));
          gmax = std::max(gmax, std::abs(b->gamma[j]));
        }
      }
      return gmax > 0 ? dmax / gmax : kNaN;
    }
  return std::nullopt;
}

// CSV: one row per run, the columns above; numbers in shortest round-trip form, missing = nan.
std::string summary_csv(const json& rows) {
  std::ostringstream csv;
  for (std::size_t c = 0; c < kColumns.size(); ++c) csv << (c ? "," : "") << kColumns[c];
  csv << "\n";
  for (const json& row : rows) {
    for (std::size_t c = 0; c < kColumns.size(); ++c)
      csv << (c ? "," : "") << (row.contains(kColumns[c]) ? cell(row[kColumns[c]]) : std::string("nan"));
    csv << "\n";
  }
  return csv.str();
}

void write_text(const fs::path& p, const std::string& text) {
  io::AtomicFile f(p);
  {
    std::ofstream out(f.temp_path());
    out << text;
    if (!out) throw std::runtime_error(p.string() + ": write failed");
  }
  f.commit();
}

}  // namespace

void Study::write_summary(std::ostream& progress) const {
  json rows = json::array();
  json groups = json::object();
  auto state_of = [&](const std::vector<std::size_t>& steps) -> std::string {
    bool all = true;
    for (std::size_t k : steps) {
      if (steps_[k].state == Step::State::kFailed) return "failed";
      all = all && (steps_[k].state == Step::State::kDone || steps_[k].state == Step::State::kSkipped);
    }
    return all ? "done" : "not run";
  };
  for (const GroupPlan& g : groups_) {
    const GroupConfig& gc = g.cfg;
    json gj = {{"pressure", gc.pressure}, {"n", gc.n}, {"packings", json::array()}};
    for (std::size_t p = 0; p < g.packings.size(); ++p) {
      json pj = {{"file", g.packings[p].string()}, {"label", g.packing_labels[p]}};
      try {
        const auto t = io::open_trajectory(g.packings[p], io::TrajectoryFormat::kH5md);
        const std::optional<json> par = t->parameters();
        if (par && par->contains("jamming")) pj["jamming"] = (*par)["jamming"];
      } catch (const std::exception&) {
      }
      gj["packings"].push_back(pj);
    }
    if (g.tau1) gj["tau1"] = *g.tau1;
    if (const auto f = try_json(g.fit)) gj["fit"] = *f;
    if (const auto f = try_json(g.fit_sensitivity)) gj["fit_sensitivity"] = *f;
    groups[gc.name] = gj;

    auto packing_info = [&](std::size_t p, json& row) {
      row["packing"] = g.packing_labels[p];
      const json& pj = gj["packings"][p];
      row["phi"] = pj.contains("jamming") ? num(pj["jamming"], "phi") : kNaN;
      row["z"] = pj.contains("jamming") ? num(pj["jamming"], "z_mean") : kNaN;
    };
    if (gc.stage == GroupStage::kJam) {
      for (std::size_t p = 0; p < g.packings.size(); ++p) {
        json row = {{"group", gc.name}, {"kind", "packing"}, {"run", g.packing_labels[p]}, {"pressure", gc.pressure}};
        packing_info(p, row);
        row["status"] = g.jam_steps[p] == static_cast<std::size_t>(-1) ? "given" : state_of({g.jam_steps[p]});
        rows.push_back(row);
      }
      continue;
    }
    const std::optional<json> main_fit = try_json(g.fit), sens_fit = try_json(g.fit_sensitivity),
                              pilot_fit = try_json(g.pilot_fit);
    std::vector<const RunPlan*> runs;
    if (!gc.tau1) runs.push_back(&g.pilot);
    for (const RunPlan& r : g.runs)
      if (r.selected) runs.push_back(&r);  // --only GROUP/RUN: the runs of this invocation
    for (const RunPlan* r : runs) {
      json row = {{"group", gc.name}, {"kind", to_string(r->kind)}, {"run", r->name}, {"pressure", gc.pressure},
                  {"sigma_ext", r->sigma_ext}};
      packing_info(r->packing, row);
      const double tau1 = g.tau1 ? (*g.tau1)["tau1"].get<double>() * r->dc_factor : kNaN;
      row["tau1"] = tau1;
      row["tau1_pilot_fit"] = g.tau1 ? num(*g.tau1, "tau1_fit") : kNaN;
      row["D_c"] = r->kind == RunKind::kPilot ? gc.D_c : (g.tau1 ? (*g.tau1)["D_c"].get<double>() * r->dc_factor : kNaN);
      row["dt"] = g.tau1 ? num(*g.tau1, "dt") * r->dt_factor : kNaN;
      row["duration"] = r->kind == RunKind::kPilot ? gc.pilot_duration : r->duration_tau1 * tau1;
      std::string status = state_of(r->steps);
      add_trajectory_columns(row, r->traj, g.tau1 ? tau1 : kNaN, status);
      if (const std::optional<Macro> m = read_macro(r->uniform_analysis); m && !m->time.empty()) {
        row["gamma_final"] = m->gamma.back();
        row["E_xx_final"] = m->e_xx.empty() ? kNaN : m->e_xx.back();
        row["eps_v_final"] = m->eps_v.back();
        row["S_final"] = m->s_final;
      }
      const std::optional<json> fe =
          fit_entry(r->kind == RunKind::kPilot ? pilot_fit : r->kind == RunKind::kSensitivity ? sens_fit : main_fit, r->uniform_analysis);
      add_fit_columns(row, fe);
      if (r->kind == RunKind::kDtCheck)
        if (const std::optional<double> d = dt_check_rel_diff(g, *r)) row["dt_check_rel_diff"] = *d;
      if (!r->steps.empty()) {
        const std::optional<json> st = read_stamp(opt_.outdir / "state" / (steps_[r->steps[0]].id + ".json"));
        if (st && st->contains("wall_per_step")) row["wall_per_step"] = (*st)["wall_per_step"];
      }
      // The run's own steps (creep, analyses, a fit of its own): wall seconds summed, peak memory the largest
      // (stamps of the last successful execution; a resumed creep step counts its last piece only).
      double wall = 0.0, rss = 0.0;
      bool stamped = false;
      for (std::size_t k : r->steps) {
        const std::optional<json> st = read_stamp(opt_.outdir / "state" / (steps_[k].id + ".json"));
        if (!st) continue;
        stamped = true;
        wall += num(*st, "wall_seconds");
        if (st->contains("peak_rss_mb")) rss = std::max(rss, num(*st, "peak_rss_mb"));
      }
      row["wall_seconds"] = stamped ? wall : kNaN;
      row["peak_rss_mb"] = stamped && rss > 0.0 ? rss : kNaN;
      row["status"] = status;
      rows.push_back(row);
    }
  }
  write_text(opt_.outdir / "summary.csv", summary_csv(rows));
  const json summary = {{"study", fs::absolute(cfg_.file).string()}, {"outdir", opt_.outdir.string()},
                        {"description", cfg_.description}, {"columns", kColumns},
                        {"groups", groups}, {"rows", rows}};
  write_text(opt_.outdir / "summary.json", summary.dump(2) + "\n");
  if (!opt_.quiet)
    progress << "creepkit-study: summary in " << (opt_.outdir / "summary.csv").string() << " and summary.json ("
             << rows.size() << " rows)" << std::endl;
}

}  // namespace creepkit::study
