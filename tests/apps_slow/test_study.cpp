// creepkit-study end to end on a tiny study (the committed N = 64 packing at P = 1e-3, σ_ext = 1e-5 and
// 4e-5, a σ_ext = 0 control; D_c = 0.1 so that τ_1 is a few hundred t_0): every output exists, the summary
// has one row per run, the physics goes the right way (the cell shortens along x; the larger σ_ext gives
// the larger γ and the larger S at the same times), the fits converge with finite standard errors; a second
// invocation runs no step and rewrites no output; after one analysis output is deleted only that analysis
// and the fit that reads it run again.
#include "creepkit/io/result_file.hpp"
#include "support/files.hpp"
#include "support/h5_values.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using creepkit::test::dataset;
using nlohmann::json;
using namespace creepkit;

namespace {

const fs::path kBinDir = fs::path(CREEPKIT_BINARY_DIR) / "bin";
const std::string kLow = "sigma1e-05_oct_n64_p1e-3_s3", kHigh = "sigma4e-05_oct_n64_p1e-3_s3",
                  kControl = "control_oct_n64_p1e-3_s3";

struct Invocation {
  int code = -1;
  std::string output;
};

Invocation run_study(const fs::path& ini, const fs::path& out, const std::string& extra = "") {
  const fs::path log = out.parent_path() / "study-stdout.txt";
  const std::string cmd = (kBinDir / "creepkit-study").string() + " " + ini.string() + " -o " + out.string() +
                          " --jobs 2 --threads 1 " + extra + " > " + log.string() + " 2>&1";
  Invocation r;
  const int status = std::system(cmd.c_str());
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  r.output = ss.str();
  return r;
}

std::vector<std::string> lines_starting(const std::string& text, const std::string& prefix) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (l.rfind(prefix, 0) == 0) out.push_back(l.substr(prefix.size()));
  return out;
}

std::map<std::string, fs::file_time_type> mtimes(const fs::path& dir) {
  std::map<std::string, fs::file_time_type> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) m[fs::relative(e.path(), dir).string()] = e.last_write_time();
  return m;
}

// summary.csv as rows of column → text.
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cols;
  {
    std::istringstream h(line);
    for (std::string c; std::getline(h, c, ',');) cols.push_back(c);
  }
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::map<std::string, std::string> row;
    std::size_t k = 0;
    for (std::string c; std::getline(r, c, ',') && k < cols.size(); ++k) row[cols[k]] = c;
    rows.push_back(row);
  }
  return rows;
}

double value(const std::map<std::string, std::string>& row, const std::string& col) {
  return std::stod(row.at(col));
}

}  // namespace

// Outside the anonymous namespace: the TEST_F classes derive from it (GCC -Wsubobject-linkage in unity builds).
class StudyEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("creepkit-test-study-e2e-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    ini_ = dir_ / "tiny.ini";
    std::ofstream(ini_) << "[study]\n"
                           "description = tiny end-to-end test study\n"
                           "[tiny]\n"
                           "shape = octahedron\n"
                           "pressure = 1e-3\n"
                           "packings = " << creepkit::test::kSmallPacking << "\n"
                           "sigma_ext = 4e-5, 1e-5\n"
                           "control = yes\n"
                           "D_c = 0.1\n"
                           "pilot_duration = 1500\n"
                           "duration = 6\n"
                           "frames_at = 3, 4.5, 6\n"
                           "frames_from = 0.01\n"
                           "frames_per_decade = 10\n"
                           "uniform_every = 0.2\n"
                           "analysis_t_a = 3\n";
    out_ = dir_ / "out";
    first_ = run_study(ini_, out_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static inline fs::path dir_, ini_, out_;
  static inline Invocation first_;
};

TEST_F(StudyEndToEnd, FirstRunSucceedsAndWritesEveryOutput) {
  ASSERT_EQ(first_.code, 0) << first_.output;
  const fs::path g = out_ / "tiny";
  for (const char* f : {"tau1.json", "fit.json", "fit.csv", "pilot/traj.h5", "pilot/uniform.h5", "pilot/fit.json"})
    EXPECT_TRUE(fs::exists(g / f)) << f;
  for (const std::string& run : {kLow, kHigh, kControl}) {
    for (const char* f : {"traj.h5", "log.h5", "uniform.h5", "intervals.h5", "log_csv/pairs.csv", "log_csv/macro.csv",
                          "uniform_csv/pairs.csv", "intervals_csv/pairs.csv", "intervals_csv/correlation.csv"})
      EXPECT_TRUE(fs::exists(g / run / f)) << run << "/" << f;
    for (const char* step : {"creep", "analyze-uniform", "analyze-log", "analyze-intervals"}) {
      EXPECT_TRUE(fs::exists(out_ / "logs" / ("tiny." + run + "." + step + ".log"))) << run << " " << step;
      EXPECT_TRUE(fs::exists(out_ / "state" / ("tiny." + run + "." + step + ".json"))) << run << " " << step;
    }
  }
  EXPECT_TRUE(fs::exists(out_ / "summary.csv"));
  EXPECT_TRUE(fs::exists(out_ / "summary.json"));
  // Every step was started and finished once; no failure.
  EXPECT_EQ(lines_starting(first_.output, "creepkit-study: start  ").size(), 3u + 3u * 4u + 1u);
  EXPECT_THAT(first_.output, ::testing::Not(::testing::HasSubstr("FAILED")));
}

TEST_F(StudyEndToEnd, TauOneComesFromThePilotAndEveryTimeIsInItsUnits) {
  ASSERT_EQ(first_.code, 0) << first_.output;
  std::ifstream in(out_ / "tiny" / "tau1.json");
  const json t = json::parse(in);
  EXPECT_EQ(t["source"], "pilot");
  const double tau1 = t["tau1"].get<double>();
  EXPECT_GT(tau1, 0.0);
  EXPECT_LT(tau1, 1500.0);  // within the pilot
  EXPECT_NEAR(tau1, t["tau1_fit"].get<double>(), 0.005 * tau1);  // 3 significant digits, D_c not lowered
  EXPECT_FALSE(t["D_c_lowered"].get<bool>());
  EXPECT_DOUBLE_EQ(t["D_c"].get<double>(), 0.1);
  // The runs end at 6 τ_1, have frames at 3, 4.5, 6 τ_1, and their intervals are (3, 4.5, 6) τ_1.
  const fs::path run = out_ / "tiny" / kHigh;
  const std::vector<double> time = dataset(run / "uniform.h5", "/macro/time");
  EXPECT_NEAR(time.back(), 6.0 * tau1, 1e-9 * tau1);
  const std::vector<double> ta = dataset(run / "intervals.h5", "/pairs/t_a"), tb = dataset(run / "intervals.h5", "/pairs/t_b");
  ASSERT_EQ(tb.size(), 2u);
  EXPECT_NEAR(ta[0], 3.0 * tau1, 1e-9 * tau1);
  EXPECT_NEAR(tb[0], 4.5 * tau1, 1e-9 * tau1);
  EXPECT_NEAR(tb[1], 6.0 * tau1, 1e-9 * tau1);
  // The group's fit measures the S window in the same unit: t >= 2 tau_1 of the study, not of each run's fit.
  std::ifstream fit_in(out_ / "tiny" / "fit.json");
  const json fit = json::parse(fit_in);
  EXPECT_DOUBLE_EQ(fit.at("s_window_tau1").get<double>(), tau1);
  ASSERT_FALSE(fit.at("runs").empty());
  for (const json& r : fit.at("runs")) EXPECT_DOUBLE_EQ(r.at("s_vs_gamma").at("t_min").get<double>(), 2.0 * tau1);
}

TEST_F(StudyEndToEnd, SummaryHasOneRowPerRunAndThePhysicsGoesTheRightWay) {
  ASSERT_EQ(first_.code, 0) << first_.output;
  const auto rows = read_csv(out_ / "summary.csv");
  ASSERT_EQ(rows.size(), 4u);  // pilot, two main runs, control
  std::map<std::string, std::map<std::string, std::string>> by_run;
  for (const auto& r : rows) {
    by_run[r.at("run")] = r;
    EXPECT_EQ(r.at("status"), "done") << r.at("run");
    EXPECT_EQ(r.at("group"), "tiny");
    EXPECT_DOUBLE_EQ(value(r, "pressure"), 1e-3);
  }
  ASSERT_EQ(by_run.count(kLow), 1u);
  ASSERT_EQ(by_run.count(kHigh), 1u);
  ASSERT_EQ(by_run.count(kControl), 1u);
  EXPECT_EQ(by_run["pilot"].at("kind"), "pilot");
  EXPECT_EQ(by_run[kControl].at("kind"), "control");
  const auto& lo = by_run[kLow];
  const auto& hi = by_run[kHigh];
  EXPECT_DOUBLE_EQ(value(lo, "sigma_ext"), 1e-5);
  EXPECT_DOUBLE_EQ(value(hi, "sigma_ext"), 4e-5);
  for (const auto* r : {&lo, &hi}) {
    EXPECT_LT(value(*r, "E_xx_final"), 0.0);  // the cell shortens along x
    EXPECT_NEAR(value(*r, "t_over_tau1"), 6.0, 1e-9);
    EXPECT_EQ(r->at("fit_converged"), "1");
    for (const char* k : {"gamma_0_err", "tau_1_err", "gamma_1_err", "tau_2_err", "s_a_err", "s_b_err"}) {
      EXPECT_TRUE(std::isfinite(value(*r, k))) << k;
      EXPECT_GT(value(*r, k), 0.0) << k;
    }
    EXPECT_GT(value(*r, "wall_per_step"), 0.0);
    // wall_seconds sums the run's steps (creep + analyses), so it covers the creep step's own wall time.
    EXPECT_GE(value(*r, "wall_seconds"), 0.999 * value(*r, "wall_per_step") * value(*r, "steps"));
    EXPECT_GT(value(*r, "peak_rss_mb"), 1.0);     // a running program, measured by wait4
    EXPECT_LT(value(*r, "peak_rss_mb"), 4096.0);  // in MiB, not bytes or kB
  }
  EXPECT_GT(value(hi, "gamma_final"), value(lo, "gamma_final"));
  EXPECT_GT(value(hi, "S_final"), value(lo, "S_final"));
  // The control's drift is far below the smallest creep signal.
  EXPECT_LT(std::abs(value(by_run[kControl], "gamma_final")), 0.1 * value(lo, "gamma_final"));

  // At every common time: γ and S of the larger σ_ext are larger (same τ_1 → same frame times).
  const fs::path a = out_ / "tiny" / kLow / "uniform.h5", b = out_ / "tiny" / kHigh / "uniform.h5";
  const std::vector<double> ta = dataset(a, "/pairs/t_b"), tb = dataset(b, "/pairs/t_b");
  ASSERT_EQ(ta, tb);
  const std::vector<double> sa = dataset(a, "/stats/S"), sb = dataset(b, "/stats/S");
  for (std::size_t k = 0; k < ta.size(); ++k) EXPECT_GT(sb[k], sa[k]) << "t = " << ta[k];
  const std::vector<double> ga = dataset(a, "/macro/gamma"), gb = dataset(b, "/macro/gamma");
  ASSERT_EQ(ga.size(), gb.size());
  for (std::size_t k = 1; k < ga.size(); ++k) EXPECT_GT(gb[k], ga[k]) << "frame " << k;
}

TEST_F(StudyEndToEnd, SecondRunSkipsEverythingAndDeletingOneAnalysisRerunsOnlyItAndTheFit) {
  ASSERT_EQ(first_.code, 0) << first_.output;
  const auto before = mtimes(out_ / "tiny");
  const Invocation second = run_study(ini_, out_);
  ASSERT_EQ(second.code, 0) << second.output;
  EXPECT_TRUE(lines_starting(second.output, "creepkit-study: start  ").empty()) << second.output;
  EXPECT_TRUE(lines_starting(second.output, "creepkit-study: resume ").empty()) << second.output;
  EXPECT_EQ(lines_starting(second.output, "creepkit-study: skip   ").size(), 3u + 3u * 4u + 1u) << second.output;
  EXPECT_EQ(mtimes(out_ / "tiny"), before);  // no output rewritten (tau1.json included)

  // --dry-run now knows τ_1: every step is printed as a skip, with its command.
  const Invocation dry = run_study(ini_, out_, "--dry-run");
  ASSERT_EQ(dry.code, 0) << dry.output;
  EXPECT_EQ(lines_starting(dry.output, "[skip] ").size(), 3u + 3u * 4u + 1u) << dry.output;
  EXPECT_TRUE(lines_starting(dry.output, "[run] ").empty()) << dry.output;
  EXPECT_THAT(dry.output, ::testing::HasSubstr("creepkit-creep " + creepkit::test::kSmallPacking));

  fs::remove(out_ / "tiny" / kLow / "uniform.h5");
  const Invocation third = run_study(ini_, out_);
  ASSERT_EQ(third.code, 0) << third.output;
  std::vector<std::string> started = lines_starting(third.output, "creepkit-study: start  ");
  for (auto& s : started) s = s.substr(0, s.find(" log "));
  EXPECT_THAT(started, ::testing::UnorderedElementsAre("tiny/" + kLow + " analyze uniform", "tiny fit"));
  const auto after = mtimes(out_ / "tiny");
  for (const auto& [file, t] : before) {
    const bool rerun = file.rfind(kLow + "/uniform", 0) == 0 || file == "fit.json" || file == "fit.csv";
    if (!rerun) {
      EXPECT_EQ(after.at(file), t) << file;
    }
  }
}

TEST(StudyApp, FailingStepStopsTheStudyWithOneLineNamingTheRunAndItsLog) {
  const fs::path dir = fs::temp_directory_path() / ("creepkit-test-study-fail-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // creepkit-creep rejects this skin (a bad extra argument): the pilot fails.
  std::ofstream(dir / "bad.ini") << "[bad]\npressure = 1e-3\npackings = " << creepkit::test::kSmallPacking
                                 << "\nsigma_ext = 1e-5\npilot_duration = 10\ncreep_args = --no-such-option\n";
  const Invocation r = run_study(dir / "bad.ini", dir / "out");
  EXPECT_EQ(r.code, 1) << r.output;
  const fs::path log = dir / "out" / "logs" / "bad.pilot.creep.log";
  EXPECT_THAT(r.output, ::testing::HasSubstr("creepkit-study: error: step bad/pilot creep failed (exit 2); see " +
                                             log.string()));
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_THAT(ss.str(), ::testing::HasSubstr("no-such-option"));
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.csv"));  // written even after a failure: status "failed"
  fs::remove_all(dir);
}

TEST_F(StudyEndToEnd, SummaryOnlyStartsNothingAndReportsWhatExists) {
  ASSERT_EQ(first_.code, 0) << first_.output;
  const Invocation settle = run_study(ini_, out_);  // after the test above: everything up to date again
  ASSERT_EQ(settle.code, 0) << settle.output;
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string csv = slurp(out_ / "summary.csv");
  const auto before = mtimes(out_ / "tiny");
  const Invocation s = run_study(ini_, out_, "--summary-only");
  ASSERT_EQ(s.code, 0) << s.output;
  EXPECT_TRUE(lines_starting(s.output, "creepkit-study: start  ").empty()) << s.output;
  EXPECT_EQ(slurp(out_ / "summary.csv"), csv);
  EXPECT_EQ(mtimes(out_ / "tiny"), before);

  // One analysis gone: its run is reported as not run, nothing is re-made.
  fs::remove(out_ / "tiny" / kHigh / "log.h5");
  const Invocation t = run_study(ini_, out_, "--summary-only");
  ASSERT_EQ(t.code, 0) << t.output;
  EXPECT_TRUE(lines_starting(t.output, "creepkit-study: start  ").empty()) << t.output;
  EXPECT_FALSE(fs::exists(out_ / "tiny" / kHigh / "log.h5"));
  for (const auto& r : read_csv(out_ / "summary.csv"))
    EXPECT_EQ(r.at("status"), r.at("run") == kHigh ? "not run" : "done") << r.at("run");

  const Invocation both = run_study(ini_, out_, "--summary-only --dry-run");
  EXPECT_NE(both.code, 0);
  ASSERT_EQ(run_study(ini_, out_).code, 0);  // re-make the analysis for the tests after this one
}

TEST_F(StudyEndToEnd, ReproductionChecksJudgeEveryResultWithItsNumbers) {
  ASSERT_EQ(first_.code, 0) << first_.output;
  const fs::path script = fs::path(CREEPKIT_TEST_DATA_DIR).parent_path().parent_path() / "scripts" /
                          "reproduction_checks.py";
  ASSERT_EQ(run_study(ini_, out_).code, 0);  // up to date: the summary describes every run as done
  const fs::path report = dir_ / "checks.json";
  const std::string cmd = "/usr/bin/python3 " + script.string() + " " + out_.string() +
                          " --main tiny --other none --shown 4e-5 --json " + report.string() + " > " +
                          (dir_ / "checks.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j.at("results").size(), 8u);
  for (std::size_t k = 0; k < 8; ++k) {
    const auto& r = j["results"][k];
    EXPECT_EQ(r.at("result").get<int>(), static_cast<int>(k) + 1);
    EXPECT_TRUE(r.at("reproduced").is_boolean());
    EXPECT_FALSE(r.at("criterion").get<std::string>().empty());
    EXPECT_FALSE(r.at("numbers").empty());
  }
  // Both sigma_ext of the tiny study are judged; gamma / sigma_ext is positive and finite.
  const auto& per = j["results"][0]["numbers"]["per_sigma"];
  ASSERT_EQ(per.size(), 2u);
  for (const auto& [s, v] : per.items()) {
    EXPECT_GT(v.at("gamma_100_over_sigma").get<double>(), 0.0) << s;
  }
  // Result 8 needs a second pressure: without one it cannot count as reproduced.
  EXPECT_FALSE(j["results"][7]["reproduced"].get<bool>());
  EXPECT_TRUE(j["results"][7]["numbers"].at("slope_ratio_higher_over_lower_P").is_null());
  // The control drifts far less than the smallest creep signal.
  EXPECT_LT(j.at("controls").at("tiny").at("ratio").get<double>(), 0.1);
  // Every run is listed with its status.
  EXPECT_EQ(j.at("status").size(), 4u);
}

TEST(StudyApp, OnlyGroupSlashRunPlansThatRunItsPackingsJamAndTheGroupTauOneButNoGroupFit) {
  const fs::path dir = fs::temp_directory_path() / ("creepkit-test-study-only-run-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "only.ini") << "[g]\nn = 64\npressure = 1e-3\npackings = " << creepkit::test::kSmallPacking
                                  << "\nseeds = 7, 8\nsigma_ext = 4e-5, 1e-5\ncontrol = yes\ntau1 = 100\nduration = 2.2\n"
                                     "[h]\npressure = 1e-3\npackings = " << creepkit::test::kSmallPacking
                                  << "\nsigma_ext = 1e-5\ntau1 = 100\nduration = 2.2\n";
  const Invocation r = run_study(dir / "only.ini", dir / "out", "--dry-run --only g/sigma4e-05_seed8,g/control_oct_n64_p1e-3_s3");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(lines_starting(r.output, "[run] "),
              ::testing::ElementsAre("g/seed8 jam", "g/control_oct_n64_p1e-3_s3 creep  (428.7 steps)",
                                     "g/control_oct_n64_p1e-3_s3 analyze uniform", "g/control_oct_n64_p1e-3_s3 analyze log",
                                     "g/sigma4e-05_seed8 creep  (428.7 steps)", "g/sigma4e-05_seed8 analyze uniform",
                                     "g/sigma4e-05_seed8 analyze log"))
      << r.output;  // no jam of seed 7, no other run, no group fit, nothing of group h
  // a group named whole as well runs whole, fit included
  const Invocation w = run_study(dir / "only.ini", dir / "out", "--dry-run --only g/sigma4e-05_seed8 --only g");
  ASSERT_EQ(w.code, 0) << w.output;
  EXPECT_EQ(lines_starting(w.output, "[run] g fit").size(), 1u) << w.output;
  // run for real: the selected run is done and the summary lists it alone; no group fit is written
  const Invocation h = run_study(dir / "only.ini", dir / "out", "--only h/sigma1e-05_oct_n64_p1e-3_s3");
  ASSERT_EQ(h.code, 0) << h.output;
  const nlohmann::json sum = nlohmann::json::parse(std::ifstream(dir / "out" / "summary.json"));
  std::vector<std::string> rows;
  for (const auto& row : sum.at("rows")) rows.push_back(row.at("run").get<std::string>() + " " + row.at("status").get<std::string>());
  EXPECT_THAT(rows, ::testing::ElementsAre("sigma1e-05_oct_n64_p1e-3_s3 done")) << sum.dump(1);
  EXPECT_FALSE(fs::exists(dir / "out" / "h" / "fit.json"));
  const Invocation bad = run_study(dir / "only.ini", dir / "out", "--dry-run --only g/sigma9e-05_seed8");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_THAT(bad.output, ::testing::HasSubstr("--only g/sigma9e-05_seed8: no such run in group g of"));
  EXPECT_THAT(bad.output, ::testing::HasSubstr("(its runs: sigma1e-05_oct_n64_p1e-3_s3, "));
  fs::remove_all(dir);
}

TEST(StudyApp, DryRunStartsWithTheFirstPackingCompleteThenTheOthersSmallestSigmaFirst) {
  const fs::path dir = fs::temp_directory_path() / ("creepkit-test-study-order-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string second = std::string(CREEPKIT_TEST_DATA_DIR) + "/packings/oct_n64_p1e-4_s4.h5";
  std::ofstream(dir / "order.ini") << "[g]\npressure = 1e-3\npackings = " << creepkit::test::kSmallPacking << ", " << second
                                   << "\nsigma_ext = 4e-5, 1e-5\ncontrol = yes\ntau1 = 100\nduration = 2.2\n"
                                      "dt_check = yes\nsensitivity = dc:0.5\n";
  const Invocation r = run_study(dir / "order.ini", dir / "out", "--dry-run");
  ASSERT_EQ(r.code, 0) << r.output;
  std::vector<std::string> creeps;
  for (const std::string& l : lines_starting(r.output, "[run] g/"))
    if (const std::size_t k = l.find(" creep"); k != std::string::npos && (k + 6 == l.size() || l[k + 6] == ' '))
      creeps.push_back(l.substr(0, k));
  const std::string p0 = "oct_n64_p1e-3_s3", p1 = "oct_n64_p1e-4_s4";
  EXPECT_THAT(creeps, ::testing::ElementsAre("sigma1e-05_" + p0, "sigma4e-05_" + p0, "control_" + p0,
                                             "dtcheck_sigma4e-05_" + p0, "sens-dc0.5_sigma4e-05_" + p0,
                                             "sigma1e-05_" + p1, "sigma4e-05_" + p1))
      << r.output;
  fs::remove_all(dir);
}

TEST(StudyApp, FitArgsInTheFormNameEqualsValueReplaceTheGroupTauOneInsteadOfRepeatingIt) {
  const fs::path dir = fs::temp_directory_path() / ("creepkit-test-study-fit-args-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // duration 1.5 tau_1 is too short for the default S window (2 tau_1), not for --s-from-tau1=1
  std::ofstream(dir / "fit.ini") << "[g]\npressure = 1e-3\npackings = " << creepkit::test::kSmallPacking
                                 << "\nsigma_ext = 1e-5\ntau1 = 100\nduration = 1.5\nfit_args = --tau1=500 --s-from-tau1=1\n";
  const Invocation r = run_study(dir / "fit.ini", dir / "out", "--dry-run");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::size_t fit = r.output.find("creepkit-fit ");
  ASSERT_NE(fit, std::string::npos) << r.output;
  const std::string line = r.output.substr(fit, r.output.find('\n', fit) - fit);
  EXPECT_THAT(line, ::testing::EndsWith("--allow-unconverged --tau1=500 --s-from-tau1=1")) << line;
  EXPECT_EQ(line.find("--tau1 "), std::string::npos) << line;  // the group's tau_1 is not added beside it
  fs::remove_all(dir);
}
