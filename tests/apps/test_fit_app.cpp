// creepkit-fit end to end: synthetic creepkit-analyze outputs with γ(t) from the paper's Eq. 3 (known parameters,
// small deterministic noise) and S exactly linear in γ; the program must recover the parameters within a
// few standard errors, a and b to round-off, group runs by (P, σ_ext), and fail cleanly on bad input.
#include "creepkit/core/frame.hpp"
#include "creepkit/io/creep_parameters.hpp"
#include "creepkit/io/result_file.hpp"
#include "support/files.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace fs = std::filesystem;
using creepkit::test::slurp;
using namespace creepkit;
using nlohmann::json;

namespace {

const std::string kFit = std::string(CREEPKIT_BINARY_DIR) + "/bin/creepkit-fit";

// The /parameters of a creepkit-creep trajectory at (P, σ_ext), as creepkit-creep writes them.
json trajectory_parameters(double pressure, double sigma_ext) {
  io::CreepParameters run;
  run.packing = "/packings/p.h5";
  run.protocol.pressure = pressure;
  run.protocol.sigma_ext = sigma_ext;
  run.protocol.duration = 1e4;
  run.protocol.dt = 0.5;
  run.protocol.D_r = 1.0;
  run.protocol.frames_log_from = 5.0;
  return json{{"pressure", pressure}, {"creep", io::to_json(run)}};
}

struct Truth {
  double gamma0 = 2e-4, tau1 = 1500.0, gamma1 = 3e-5, tau2 = 800.0;  // Eq. 3 [t_0]
  double a = 0.37, b = -1.2e-6;                                       // S = a γ + b [d_p²]
};

double eq3(const Truth& p, double t) {
  return p.gamma0 * (1.0 - std::exp(-t / p.tau1)) + p.gamma1 * std::log(t / p.tau2 + 1.0);
}

struct Options {
  bool with_s = true;
  bool with_params = true;
  bool with_gamma = true;
  int n_log = 41;  // log frames from 1e-2 τ_1 to 1e2 τ_1
};

// The analyze-output layout (docs/analysis-output.md) of a run: /macro (every frame: start, log-spaced
// frames, uniform frames every 0.7 τ_1 up to 21 τ_1), /pairs + /stats/S on the consecutive uniform pairs.
void write_analysis(const fs::path& path, const Truth& p, double pressure, double sigma_ext, std::uint64_t seed,
                    const Options& o = {}) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1e-7);
  struct F {
    double t;
    std::int64_t kind;
  };
  std::vector<F> frames = {{0.0, core::kFrameStart}};
  for (int k = 0; k < o.n_log; ++k) frames.push_back({1500.0 * std::pow(10.0, -2.0 + 0.1 * k), core::kFrameLog});
  for (int k = 1; k <= 30; ++k) frames.push_back({1500.0 * 0.7 * k, core::kFrameUniform});
  std::stable_sort(frames.begin(), frames.end(), [](const F& x, const F& y) { return x.t < y.t; });
  std::vector<double> t, gamma;
  std::vector<std::int64_t> kind, step;
  for (const F& f : frames) {
    t.push_back(f.t);
    kind.push_back(f.kind);
    step.push_back(static_cast<std::int64_t>(f.t * 2));
    gamma.push_back(f.t > 0 ? eq3(p, f.t) + noise(rng) : 0.0);
  }
  io::ResultFile out(path);
  out.write_vector("/macro/time", t, "t_0");
  out.write_vector("/macro/step", step);
  if (o.with_gamma) out.write_vector("/macro/gamma", gamma);
  out.write_vector("/macro/kind", kind);
  if (o.with_s) {
    std::vector<std::int64_t> fa, fb;
    std::vector<double> ta, tb, S;
    std::int64_t prev = 0;  // the start frame belongs to the uniform selection
    for (std::size_t k = 1; k < frames.size(); ++k) {
      if (!(frames[k].kind & core::kFrameUniform)) continue;
      fa.push_back(prev);
      fb.push_back(static_cast<std::int64_t>(k));
      ta.push_back(t[static_cast<std::size_t>(prev)]);
      tb.push_back(t[k]);
      S.push_back(p.a * gamma[k] + p.b);
      prev = static_cast<std::int64_t>(k);
    }
    out.write_vector("/pairs/frame_a", fa);
    out.write_vector("/pairs/frame_b", fb);
    out.write_vector("/pairs/t_a", ta, "t_0");
    out.write_vector("/pairs/t_b", tb, "t_0");
    out.write_vector("/stats/S", S, "d_p^2");
  }
  if (o.with_params)
    out.write_json("/parameters/trajectory", trajectory_parameters(pressure, sigma_ext));
  out.close();
}

int run_fit(const std::string& args, const fs::path& err) {
  const int rc = std::system((kFit + " " + args + " 2> " + err.string()).c_str());
  return WEXITSTATUS(rc);
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

void expect_within_se(const json& c, const char* key, double truth, double k_se = 4.0) {
  const double v = c[key].get<double>(), se = c["stderr"][key].get<double>();
  EXPECT_TRUE(std::isfinite(se) && se > 0.0) << key << " stderr " << se;
  EXPECT_LT(std::abs(v - truth), k_se * se) << key << " = " << v << " +- " << se << ", truth " << truth;
}

}  // namespace

TEST(FitApp, RecoversCreepLawWithinStandardErrorsAndExactLinearS) {
  ASSERT_TRUE(fs::exists(kFit)) << kFit;
  const fs::path dir = creepkit::test::scratch_dir("fit");
  const Truth p;
  write_analysis(dir / "a.h5", p, 1e-4, 4e-7, 7);
  const fs::path err = dir / "err.txt";
  ASSERT_EQ(run_fit((dir / "a.h5").string() + " -o " + (dir / "fit.json").string() + " --csv " + (dir / "fit.csv").string() +
                    " --label demo -q",
                err),
            0)
      << slurp(err);
  const json j = read_json(dir / "fit.json");
  ASSERT_EQ(j["runs"].size(), 1u);
  const json& r = j["runs"][0];
  EXPECT_EQ(r["input"], (dir / "a.h5").string());
  EXPECT_DOUBLE_EQ(r["pressure"].get<double>(), 1e-4);
  EXPECT_DOUBLE_EQ(r["sigma_ext"].get<double>(), 4e-7);
  EXPECT_EQ(j["label"], "demo");
  const json& c = r["creep_law"];
  EXPECT_TRUE(c["converged"].get<bool>());
  EXPECT_EQ(c["n"].get<int>(), 41);  // the log-spaced frames only
  expect_within_se(c, "gamma_0", p.gamma0);
  expect_within_se(c, "tau_1", p.tau1);
  expect_within_se(c, "gamma_1", p.gamma1);
  expect_within_se(c, "tau_2", p.tau2);
  EXPECT_NEAR(c["rms"].get<double>(), 1e-7, 0.3e-7);  // the noise level
  EXPECT_GT(c["r2"].get<double>(), 0.9999);
  EXPECT_DOUBLE_EQ(c["t_min"].get<double>(), 15.0);
  // S = a γ + b is exactly linear: a and b to round-off, over the uniform pairs with t ≥ 2 τ_1.
  const json& s = r["s_vs_gamma"];
  EXPECT_NEAR(s["a"].get<double>(), p.a, 1e-10 * p.a);
  EXPECT_NEAR(s["b"].get<double>(), p.b, 1e-12);
  EXPECT_NEAR(s["r2"].get<double>(), 1.0, 1e-12);
  const double tau1 = c["tau_1"].get<double>();
  int n_expect = 0;
  for (int k = 1; k <= 30; ++k) n_expect += 1500.0 * 0.7 * k >= 2.0 * tau1;
  EXPECT_EQ(s["n"].get<int>(), n_expect);
  EXPECT_DOUBLE_EQ(s["t_min"].get<double>(), 2.0 * tau1);
  // One group of one run: the same fit, no spread.
  ASSERT_EQ(j["groups"].size(), 1u);
  EXPECT_EQ(j["groups"][0]["n_runs"].get<int>(), 1);
  EXPECT_EQ(j["groups"][0]["creep_law"]["tau_1"], c["tau_1"]);
  EXPECT_TRUE(j["groups"][0]["spread"]["tau_1"].is_null());
  // CSV: header, one run row, one group row.
  const std::string csv = slurp(dir / "fit.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_EQ(csv.rfind("row,label,input,n_runs,pressure,sigma_ext,gamma_0,gamma_0_se,tau_1", 0), 0u);
  EXPECT_THAT(csv, ::testing::HasSubstr("\nrun,run0," + (dir / "a.h5").string() + ",1,"));
  EXPECT_THAT(csv, ::testing::HasSubstr("\ngroup,group0,"));
  // A larger --s-from-tau1 fits fewer points.
  ASSERT_EQ(run_fit((dir / "a.h5").string() + " -o " + (dir / "fit5.json").string() + " --s-from-tau1 5 -q", err), 0);
  const json j5 = read_json(dir / "fit5.json");
  int n5 = 0;
  for (int k = 1; k <= 30; ++k) n5 += 1500.0 * 0.7 * k >= 5.0 * tau1;
  EXPECT_EQ(j5["runs"][0]["s_vs_gamma"]["n"].get<int>(), n5);
  EXPECT_EQ(j5["s_window_tau1"], "fitted");
}

// --tau1 T measures the S window in a given time unit: t ≥ s_from_tau1 · T for every run and group, whatever
// τ_1 the creep-law fits find (three seeds whose fitted τ_1 differ by 100 t_0).
TEST(FitApp, GivenTau1SetsTheSWindowOfEveryRunAndGroup) {
  const fs::path dir = creepkit::test::scratch_dir("fit");
  std::string files;
  for (int k = 0; k < 3; ++k) {
    Truth p;
    p.tau1 = 1400.0 + 100.0 * k;
    const fs::path f = dir / ("seed" + std::to_string(k) + ".h5");
    write_analysis(f, p, 1e-4, 2e-7, 100 + k);
    files += f.string() + " ";
  }
  const fs::path err = dir / "err.txt";
  ASSERT_EQ(run_fit(files + "-o " + (dir / "t.json").string() + " --tau1 3000 --s-from-tau1 3 -q", err), 0) << slurp(err);
  const json j = read_json(dir / "t.json");
  EXPECT_DOUBLE_EQ(j["s_window_tau1"].get<double>(), 3000.0);
  int n_expect = 0;  // uniform pairs at t_b = 1050 k t_0, k = 1..30, with t_b >= 9000
  for (int k = 1; k <= 30; ++k) n_expect += 1500.0 * 0.7 * k >= 9000.0;
  ASSERT_EQ(j["runs"].size(), 3u);
  for (const json& r : j["runs"]) {
    EXPECT_GT(std::abs(r["creep_law"]["tau_1"].get<double>() - 3000.0), 1000.0);  // not the fitted one
    EXPECT_DOUBLE_EQ(r["s_vs_gamma"]["t_min"].get<double>(), 9000.0);
    EXPECT_EQ(r["s_vs_gamma"]["n"].get<int>(), n_expect);
    EXPECT_NEAR(r["s_vs_gamma"]["a"].get<double>(), 0.37, 1e-10);
  }
  ASSERT_EQ(j["groups"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["groups"][0]["s_vs_gamma"]["t_min"].get<double>(), 9000.0);
  EXPECT_EQ(j["groups"][0]["s_vs_gamma"]["n"].get<int>(), n_expect);
  // A non-positive or non-finite unit is a usage error naming the option.
  for (const char* bad : {"0", "-900", "nan", "inf"}) {
    EXPECT_EQ(run_fit(files + "-o " + (dir / "bad.json").string() + " --tau1 " + bad, err), 2) << bad;
    EXPECT_THAT(slurp(err), ::testing::HasSubstr("--tau1")) << bad;
    EXPECT_FALSE(fs::exists(dir / "bad.json"));
  }
}

TEST(FitApp, GroupsSeedsBySigmaAndReportsTheirSpread) {
  const fs::path dir = creepkit::test::scratch_dir("fit");
  std::vector<std::string> files;
  const double taus[3] = {1400.0, 1500.0, 1600.0};
  for (int k = 0; k < 3; ++k) {
    Truth p;
    p.tau1 = taus[k];
    const fs::path f = dir / ("seed" + std::to_string(k) + ".h5");
    write_analysis(f, p, 1e-4, 2e-7, 100 + k);
    files.push_back(f.string());
  }
  Truth other;
  other.gamma0 = 4e-4;  // twice the stress, twice the strain
  write_analysis(dir / "other.h5", other, 1e-4, 4e-7, 200);
  const fs::path err = dir / "err.txt";
  ASSERT_EQ(run_fit(files[0] + " " + files[1] + " " + (dir / "other.h5").string() + " " + files[2] + " -o " +
                    (dir / "g.json").string() + " --csv " + (dir / "g.csv").string() + " -q",
                err),
            0)
      << slurp(err);
  const json j = read_json(dir / "g.json");
  ASSERT_EQ(j["runs"].size(), 4u);
  ASSERT_EQ(j["groups"].size(), 2u);
  const json& g = j["groups"][0];
  EXPECT_DOUBLE_EQ(g["sigma_ext"].get<double>(), 2e-7);
  EXPECT_EQ(g["n_runs"].get<int>(), 3);
  EXPECT_EQ(g["inputs"], json({files[0], files[1], files[2]}));
  EXPECT_EQ(j["groups"][1]["n_runs"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(j["groups"][1]["sigma_ext"].get<double>(), 4e-7);
  // Spread = sample standard deviation of the per-run fits; the per-run τ_1 differ by 100 t_0.
  std::vector<double> t1;
  for (int k : {0, 1, 3}) t1.push_back(j["runs"][k]["creep_law"]["tau_1"].get<double>());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(t1[static_cast<std::size_t>(k)], taus[k], 0.05 * taus[k]);
  const double m = (t1[0] + t1[1] + t1[2]) / 3.0;
  const double sd = std::sqrt(((t1[0] - m) * (t1[0] - m) + (t1[1] - m) * (t1[1] - m) + (t1[2] - m) * (t1[2] - m)) / 2.0);
  EXPECT_NEAR(g["spread"]["tau_1"].get<double>(), sd, 1e-9 * sd);
  EXPECT_NEAR(sd, 100.0, 15.0);
  // The same a and b in every seed: the spread of a is round-off, the seed-mean S(γ) is exactly linear.
  EXPECT_LT(g["spread"]["a"].get<double>(), 1e-10);
  EXPECT_NEAR(g["s_vs_gamma"]["a"].get<double>(), 0.37, 1e-10);
  EXPECT_NEAR(g["s_vs_gamma"]["b"].get<double>(), -1.2e-6, 1e-12);
  // The seed-mean curve: a mean of three Kelvin terms is close to one with the mean τ_1.
  const json& gc = g["creep_law"];
  EXPECT_TRUE(gc["converged"].get<bool>());
  EXPECT_NEAR(gc["tau_1"].get<double>(), 1500.0, 75.0);
  EXPECT_NEAR(gc["gamma_0"].get<double>(), 2e-4, 1e-5);
  EXPECT_NEAR(j["groups"][1]["creep_law"]["gamma_0"].get<double>(), 4e-4, 2e-6);
  const std::string csv = slurp(dir / "g.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 4 + 2);
}

TEST(FitCommandLine, FailsWithOneLineNamingTheProblem) {
  const fs::path dir = creepkit::test::scratch_dir("fit");
  const fs::path err = dir / "err.txt";
  const std::string out = (dir / "bad.json").string();
  // Missing file.
  EXPECT_EQ(run_fit("/nonexistent/a.h5 -o " + out, err), 1);
  std::string msg = slurp(err);
  EXPECT_THAT(msg, ::testing::HasSubstr("/nonexistent/a.h5"));
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
  EXPECT_FALSE(fs::exists(out));
  // Missing dataset.
  Options no_gamma;
  no_gamma.with_gamma = false;
  write_analysis(dir / "nogamma.h5", Truth{}, 1e-4, 1e-7, 1, no_gamma);
  EXPECT_EQ(run_fit((dir / "nogamma.h5").string() + " -o " + out, err), 1);
  msg = slurp(err);
  EXPECT_THAT(msg, ::testing::HasSubstr("nogamma.h5"));
  EXPECT_THAT(msg, ::testing::HasSubstr("/macro/gamma"));
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
  // No (P, σ_ext) in the provenance.
  Options no_params;
  no_params.with_params = false;
  write_analysis(dir / "noparams.h5", Truth{}, 1e-4, 1e-7, 1, no_params);
  EXPECT_EQ(run_fit((dir / "noparams.h5").string() + " -o " + out, err), 1);
  EXPECT_THAT(slurp(err), ::testing::HasSubstr("/parameters/trajectory"));
  // Too few log-spaced frames.
  Options few;
  few.n_log = 4;
  write_analysis(dir / "few.h5", Truth{}, 1e-4, 1e-7, 1, few);
  EXPECT_EQ(run_fit((dir / "few.h5").string() + " -o " + out, err), 1);
  msg = slurp(err);
  EXPECT_THAT(msg, ::testing::HasSubstr("4 log-spaced frames"));
  EXPECT_FALSE(fs::exists(out));
  // Too few uniform pairs after s-from-tau1 τ_1.
  write_analysis(dir / "ok.h5", Truth{}, 1e-4, 1e-7, 1);
  EXPECT_EQ(run_fit((dir / "ok.h5").string() + " -o " + out + " --s-from-tau1 100", err), 1);
  EXPECT_THAT(slurp(err), ::testing::HasSubstr("need >= 2"));
  // Without /stats/S: the creep law only, with a warning.
  Options no_s;
  no_s.with_s = false;
  write_analysis(dir / "nos.h5", Truth{}, 1e-4, 1e-7, 1, no_s);
  EXPECT_EQ(run_fit((dir / "nos.h5").string() + " -o " + out, err), 0);
  EXPECT_THAT(slurp(err), ::testing::HasSubstr("no /stats/S"));
  EXPECT_TRUE(read_json(out)["runs"][0]["s_vs_gamma"].is_null());
  // Usage errors exit 2; --help lists the options.
  EXPECT_EQ(run_fit("--no-such-option", err), 2);
  EXPECT_EQ(run_fit((dir / "ok.h5").string(), err), 2);  // -o missing
  EXPECT_EQ(std::system((kFit + " --help > " + err.string()).c_str()), 0);
  msg = slurp(err);
  for (const char* opt : {"--output", "--csv", "--s-from-tau1", "--tau1", "--label", "--allow-unconverged", "--quiet"})
    EXPECT_THAT(msg, ::testing::HasSubstr(opt));
}
