// creepkit-study's pure parts: the INI study description (values, defaults, relative paths, errors that
// name the file, the section and the key), the conversion of τ_1 times into t_0 with the D_c rule of
// docs/model.md §5.4, and the skip/resume rule on files with controlled modification times.
#include "../../apps/study/skip_rule.hpp"
#include "../../apps/study/study_config.hpp"

#include "creepkit/io/h5md_writer.hpp"
#include "support/files.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace fs = std::filesystem;
using namespace creepkit;
using ::testing::HasSubstr;

namespace {

fs::path write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p;
}


std::string error_of(const fs::path& ini) {
  try {
    study::parse_study_config(ini);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

std::string group_text(const std::string& extra) {
  return "[study]\noutput = out/x\njobs = 3\n\n[g1]\npressure = 1e-3\npackings = " + creepkit::test::kSmallPacking +
         "\nsigma_ext = 4e-5, 1e-5\npilot_duration = 1000\n" + extra;
}

}  // namespace

TEST(StudyConfig, ReadsValuesDefaultsAndSortsSigmaExt) {
  const fs::path d = creepkit::test::fresh_dir("study", "values");
  const fs::path ini = write_file(d / "sub" / "s.ini", group_text("frames_at = 2, 3 ; requested\ncontrol = yes\n"
                                                                  "creep_args = --skin 0.15   --D-g 1\n"));
  const study::StudyConfig c = study::parse_study_config(ini);
  EXPECT_EQ(c.output, (d / "sub" / "out" / "x").lexically_normal());  // relative to the file's directory
  EXPECT_EQ(c.jobs, 3);
  EXPECT_EQ(c.threads, 1);
  ASSERT_EQ(c.groups.size(), 1u);
  const study::GroupConfig& g = c.groups[0];
  EXPECT_EQ(g.name, "g1");
  EXPECT_EQ(g.stage, study::GroupStage::kCreep);
  EXPECT_DOUBLE_EQ(g.pressure, 1e-3);
  EXPECT_THAT(g.sigma_ext, ::testing::ElementsAre(1e-5, 4e-5));
  EXPECT_DOUBLE_EQ(g.pilot_sigma_ext, 1e-5);     // the smallest σ_ext by default
  EXPECT_DOUBLE_EQ(g.dt_check_sigma_ext, 4e-5);  // the largest
  EXPECT_THAT(g.frames_at, ::testing::ElementsAre(2.0, 3.0));  // the inline comment is dropped
  EXPECT_TRUE(g.control);
  EXPECT_DOUBLE_EQ(g.duration, 10.0);
  EXPECT_DOUBLE_EQ(g.uniform_every, 0.1);
  EXPECT_DOUBLE_EQ(g.frames_from, 1e-3);
  EXPECT_EQ(g.frames_per_decade, 20);
  EXPECT_DOUBLE_EQ(g.max_steps_per_tau1, 20000.0);
  EXPECT_THAT(g.creep_args, ::testing::ElementsAre("--skin", "0.15", "--D-g", "1"));
  EXPECT_THAT(g.analyze_log_args, ::testing::ElementsAre("--no-tensors", "--correlation", "none"));
  ASSERT_EQ(g.packings.size(), 1u);
  EXPECT_EQ(g.packings[0], fs::path(creepkit::test::kSmallPacking).lexically_normal());
}

TEST(StudyConfig, SeedsJamOnlyGroupAndSensitivityParse) {
  const fs::path d = creepkit::test::fresh_dir("study", "seeds");
  const fs::path ini = write_file(d / "s.ini",
                                  "[series_p1e-6]\nstage = pilot\nn = 512\npressure = 1e-6\nseeds = 1, 2\n"
                                  "pilot_sigma_ext = 1e-9\npilot_duration = 5e4\n"
                                  "[jam]\nstage = jam\nn = 64\npressure = 1e-3\nseeds = 7\n"
                                  "[main]\nn = 64\npressure = 1e-3\nseeds = 3\nsigma_ext = 1e-5\ntau1 = 250\n"
                                  "sensitivity = dc:0.1\nsensitivity_duration = 3\ndt_check = yes\n");
  const study::StudyConfig c = study::parse_study_config(ini);
  ASSERT_EQ(c.groups.size(), 3u);
  EXPECT_EQ(c.groups[0].stage, study::GroupStage::kPilot);
  EXPECT_THAT(c.groups[0].seeds, ::testing::ElementsAre(1u, 2u));
  EXPECT_DOUBLE_EQ(c.groups[0].pilot_sigma_ext, 1e-9);
  EXPECT_EQ(c.groups[1].stage, study::GroupStage::kJam);
  EXPECT_EQ(c.groups[2].sensitivity.kind, study::Sensitivity::Kind::kDcFactor);
  EXPECT_DOUBLE_EQ(c.groups[2].sensitivity.dc_factor, 0.1);
  EXPECT_DOUBLE_EQ(c.groups[2].sensitivity.duration, 3.0);
  EXPECT_DOUBLE_EQ(c.groups[2].sensitivity.sigma_ext, 1e-5);
  ASSERT_TRUE(c.groups[2].tau1.has_value());
  EXPECT_DOUBLE_EQ(*c.groups[2].tau1, 250.0);
  EXPECT_TRUE(c.groups[2].dt_check);
  EXPECT_EQ(c.groups[2].mode, "B");  // the default
}

// The long mode names reach creepkit-creep as the letters its files store.
TEST(StudyConfig, LongDissipationModeNamesBecomeTheirLetters) {
  const fs::path d = creepkit::test::fresh_dir("study", "mode");
  EXPECT_EQ(study::parse_study_config(write_file(d / "a.ini", group_text("mode = lattice-drag\n"))).groups[0].mode, "A");
  EXPECT_EQ(study::parse_study_config(write_file(d / "b.ini", group_text("mode = cartesian-drag\n"))).groups[0].mode, "B");
  EXPECT_EQ(study::parse_study_config(write_file(d / "c.ini", group_text("mode = A\n"))).groups[0].mode, "A");
}

TEST(StudyConfig, BackendAndRanksArePerGroupAndRanksNeedTheLammpsBackend) {
  const fs::path d = creepkit::test::fresh_dir("study", "backend");
  const auto g0 = study::parse_study_config(write_file(d / "a.ini", group_text(""))).groups[0];
  EXPECT_EQ(g0.backend, "builtin");
  EXPECT_EQ(g0.ranks, 1);
  const auto g1 = study::parse_study_config(write_file(d / "b.ini", group_text("backend = lammps\nranks = 4\n"))).groups[0];
  EXPECT_EQ(g1.backend, "lammps");
  EXPECT_EQ(g1.ranks, 4);
  EXPECT_THAT(error_of(write_file(d / "c.ini", group_text("backend = gromacs\n"))),
              HasSubstr("[g1] backend = gromacs: expected builtin | lammps"));
  EXPECT_THAT(error_of(write_file(d / "e.ini", group_text("ranks = 2\n"))), HasSubstr("[g1] ranks = 2: needs backend = lammps"));
  EXPECT_THAT(error_of(write_file(d / "f.ini", group_text("backend = lammps\nranks = 0\n"))), HasSubstr("[g1] ranks = 0"));
}

TEST(StudyConfig, ErrorsNameTheFileSectionKeyAndAllowedRange) {
  const fs::path d = creepkit::test::fresh_dir("study", "errors");
  const fs::path a = write_file(d / "a.ini", group_text("durration = 5\n"));
  EXPECT_THAT(error_of(a), HasSubstr(a.string() + ": [g1] durration = 5: unknown key (allowed: stage,"));
  const fs::path b = write_file(d / "b.ini", group_text("duration = -1\n"));
  EXPECT_THAT(error_of(b), HasSubstr(b.string() + ": [g1] duration = -1: must be in (0, inf] [tau_1]"));
  const fs::path c = write_file(d / "c.ini", group_text("frames_per_decade = ten\n"));
  EXPECT_THAT(error_of(c), HasSubstr("[g1] frames_per_decade = ten: not an integer"));
  const fs::path e = write_file(d / "e.ini", "[g]\npressure = 1e-3\nsigma_ext = 1e-5\npilot_duration = 10\n");
  EXPECT_THAT(error_of(e), HasSubstr(e.string() + ": [g] packings = : give packings = FILE,... and/or seeds = S,..."));
  const fs::path e2 = write_file(d / "e2.ini", group_text("seeds = 1\n"));
  EXPECT_THAT(error_of(e2), HasSubstr("[g1] n = 0: seeds need n >= 1 grains to jam"));
  const fs::path f = write_file(d / "f.ini", "[g]\nsigma_ext = 1e-5\npackings = " + creepkit::test::kSmallPacking + "\n");
  EXPECT_THAT(error_of(f), HasSubstr(f.string() + ": [g] pressure = : missing"));
  const fs::path g = write_file(d / "g.ini", "[g]\npressure = 1e-3\npackings = nowhere.h5\n");
  EXPECT_THAT(error_of(g), HasSubstr("[g] packings = " + (d / "nowhere.h5").string() + ": no such file"));
  const fs::path h = write_file(d / "h.ini", "[g]\npressure 1e-3\n");
  EXPECT_THAT(error_of(h), HasSubstr(h.string() + ": line 2: '=' character not found in line"));
  const fs::path i = write_file(d / "i.ini", group_text("frames_at = 2, 30\nduration = 10\n"));
  EXPECT_THAT(error_of(i), HasSubstr("[g1] frames_at = 30"));
  const fs::path j = write_file(d / "j.ini", group_text("sensitivity = dc:2\n"));
  EXPECT_THAT(error_of(j), HasSubstr("[g1] sensitivity = dc:2: dc:F needs a factor F in (0, 1]"));
  EXPECT_THAT(error_of(d / "missing.ini"), HasSubstr((d / "missing.ini").string() + ": cannot open file"));
  const fs::path m = write_file(d / "m.ini", group_text("mode = C\n"));
  EXPECT_THAT(error_of(m), HasSubstr("[g1] mode = C: expected A | B | lattice-drag | cartesian-drag"));
  const fs::path k = write_file(d / "k.ini", "[g]\npressure = 1e-3\npackings = " + creepkit::test::kSmallPacking + "\nsigma_ext = 1e-5\n");
  EXPECT_THAT(error_of(k), HasSubstr("[g] pilot_duration = : missing"));
}

TEST(StudyTimes, EveryTauOneTimeIsConvertedAndAnalysisTimesBecomeFrames) {
  const fs::path d = creepkit::test::fresh_dir("study", "times");
  const fs::path ini = write_file(d / "s.ini", group_text("duration = 10\nframes_at = 2, 3, 6, 10\n"
                                                          "analysis_t_a = 2\nobservables_every = 0.05\n"));
  const study::GroupConfig g = study::parse_study_config(ini).groups[0];
  const study::RunTimes t = study::run_times(g, 257.0, 10.0);
  EXPECT_DOUBLE_EQ(t.duration, 2570.0);
  EXPECT_DOUBLE_EQ(t.frames_from, 0.257);
  EXPECT_DOUBLE_EQ(t.uniform_every, 26.0);  // 25.7 rounded to 2 significant digits
  EXPECT_DOUBLE_EQ(t.observables_every, 12.85);
  EXPECT_DOUBLE_EQ(t.t_a, 514.0);
  EXPECT_THAT(t.t_b, ::testing::ElementsAre(771.0, 1542.0, 2570.0));
  EXPECT_THAT(t.frames_at, ::testing::ElementsAre(514.0, 771.0, 1542.0, 2570.0));
  // A shorter run (a dt-check to 5 τ_1) keeps only the times inside it.
  const study::RunTimes s = study::run_times(g, 257.0, 5.0);
  EXPECT_THAT(s.t_b, ::testing::ElementsAre(771.0));
  EXPECT_THAT(s.frames_at, ::testing::ElementsAre(514.0, 771.0));
  EXPECT_THROW(study::run_times(g, 0.0, 5.0), std::invalid_argument);
  EXPECT_EQ(t.uniform_until, 0.0);  // not given: uniform frames to the end
}

TEST(StudyTimes, UniformUntilStopsUniformFramesOnlyInsideLongerRuns) {
  const fs::path d = creepkit::test::fresh_dir("study", "uniform_until");
  const fs::path ini = write_file(d / "s.ini", group_text("duration = 1000\nuniform_until = 100\n"));
  const study::GroupConfig g = study::parse_study_config(ini).groups[0];
  EXPECT_DOUBLE_EQ(g.uniform_until, 100.0);
  EXPECT_DOUBLE_EQ(study::run_times(g, 900.0, 1000.0).uniform_until, 9e4);  // [t_0]
  EXPECT_EQ(study::run_times(g, 900.0, 50.0).uniform_until, 0.0);  // a dt-check to 50 τ_1: uniform to its end
  const fs::path bad = write_file(d / "bad.ini", group_text("duration = 10\nuniform_until = -1\n"));
  EXPECT_THAT(error_of(bad), HasSubstr("uniform_until = -1: must be in [0,"));
}

TEST(StudyConfig, RunsTooShortForTheSWindowOfTheGroupFitAreRefusedBeforeAnyRun) {
  const fs::path d = creepkit::test::fresh_dir("study", "s_window");
  // S over t >= 2 tau_1 needs uniform frames at 2 and 2.1 tau_1 (uniform_every = 0.1)
  const fs::path a = write_file(d / "a.ini", group_text("duration = 2\n"));
  EXPECT_THAT(error_of(a), HasSubstr(a.string() + ": [g1] duration = 2: the S(gamma) fit needs two uniform frames at "
                                     "t >= 2 tau_1 (creepkit-fit --s-from-tau1): the uniform frames must reach 2.1 tau_1"));
  const fs::path b = write_file(d / "b.ini", group_text("duration = 10\nuniform_until = 2.05\n"));
  EXPECT_THAT(error_of(b), HasSubstr("[g1] uniform_until = 2.05: the S(gamma) fit"));
  EXPECT_EQ(error_of(write_file(d / "c.ini", group_text("duration = 2.1\n"))), "(no error)");
  EXPECT_EQ(error_of(write_file(d / "e.ini", group_text("duration = 2\nfit_args = --s-from-tau1 1\n"))), "(no error)");
  EXPECT_THAT(error_of(write_file(d / "f.ini", group_text("duration = 1.5\nfit_args = --s-from-tau1 1.5\n"))),
              HasSubstr("must reach 1.6 tau_1"));
  // the fit's options in the form --name=value count the same
  EXPECT_EQ(error_of(write_file(d / "h.ini", group_text("duration = 2\nfit_args = --s-from-tau1=1\n"))), "(no error)");
  EXPECT_THAT(error_of(write_file(d / "i.ini", group_text("duration = 1.5\nfit_args = -q --s-from-tau1=1.5\n"))),
              HasSubstr("must reach 1.6 tau_1"));
  EXPECT_EQ(error_of(write_file(d / "j.ini", group_text("duration = 1\nfit_args = --tau1=500\n"))), "(no error)");
  // a window that is not a number is refused when the file is read, not after the runs
  for (const char* bad : {"--s-from-tau1 x", "--s-from-tau1=", "--s-from-tau1", "--s-from-tau1 -1", "--s-from-tau1=nan"})
    EXPECT_THAT(error_of(write_file(d / "k.ini", group_text("duration = 10\nfit_args = " + std::string(bad) + "\n"))),
                HasSubstr("[g1] fit_args = "))
        << bad;
  for (const char* bad : {"--tau1 0", "--tau1=-5", "--tau1 inf", "--tau1"})
    EXPECT_THAT(error_of(write_file(d / "l.ini", group_text("duration = 10\nfit_args = " + std::string(bad) + "\n"))),
                HasSubstr("--tau1 needs a finite number > 0 [t_0]"))
        << bad;
  EXPECT_THAT(error_of(write_file(d / "k.ini", group_text("duration = 10\nfit_args = --s-from-tau1 x\n"))),
              HasSubstr("[g1] fit_args = --s-from-tau1 x: --s-from-tau1 needs a finite number >= 0 [tau_1]"));
  // a pilot-only group runs no group fit
  EXPECT_EQ(error_of(write_file(d / "g.ini", group_text("stage = pilot\nduration = 1\n"))), "(no error)");
}

TEST(StudyConfig, OptionValueReadsALongOptionInBothFormsOfTheAppsParsers) {
  const std::vector<std::string> a{"-q", "--tau1=900", "--s-from-tau1", "3", "--tau1x", "1"};
  EXPECT_EQ(study::detail::option_value(a, "--tau1"), "900");
  EXPECT_EQ(study::detail::option_value(a, "--s-from-tau1"), "3");
  EXPECT_EQ(study::detail::option_value({"--tau1x", "1", "--tau10=2"}, "--tau1"), std::nullopt);
  EXPECT_EQ(study::detail::option_value({"-q", "--tau1"}, "--tau1"), "");
  EXPECT_EQ(study::detail::option_value({}, "--tau1"), std::nullopt);
}

TEST(StudyTimes, DcIsLoweredInProportionOnlyWhenTauOneExceedsTheStepBudget) {
  // τ_1 = 1e5 t_0 at Δt = 0.5: 2e5 steps > 2e4 → D_c × 0.1 and τ_1 × 0.1.
  const study::Tau1Decision a = study::decide_tau1(1.0e5, 1.0, 0.5, 2.0e4);
  EXPECT_TRUE(a.lowered);
  EXPECT_DOUBLE_EQ(a.D_c, 0.1);
  EXPECT_DOUBLE_EQ(a.tau1, 1.0e4);
  EXPECT_DOUBLE_EQ(a.tau1_fit, 1.0e5);
  // Within the budget: D_c unchanged, τ_1 rounded to 3 significant digits.
  const study::Tau1Decision b = study::decide_tau1(1234.5678, 1.0, 0.5, 2.0e4);
  EXPECT_FALSE(b.lowered);
  EXPECT_DOUBLE_EQ(b.D_c, 1.0);
  EXPECT_DOUBLE_EQ(b.tau1, 1230.0);
  // A factor that is not a round number: D_c = 3 × (1e4 / 3.7e4) = 0.810810… → 0.811, τ_1 = 3.7e4 × 0.811 / 3.
  const study::Tau1Decision c = study::decide_tau1(3.7e4, 3.0, 0.5, 2.0e4);
  EXPECT_DOUBLE_EQ(c.D_c, 0.811);
  EXPECT_DOUBLE_EQ(c.tau1, 10000.0);  // 10002.33… rounded
  EXPECT_THROW(study::decide_tau1(std::nan(""), 1.0, 0.5, 2e4), std::invalid_argument);
  EXPECT_DOUBLE_EQ(study::round_significant(0.0123456, 2), 0.012);
}

TEST(StudySkipRule, SkipsOnlyWithMatchingStampExistingOutputsNotOlderThanInputs) {
  const fs::path d = creepkit::test::fresh_dir("study", "skip");
  const fs::path in = write_file(d / "in.h5", "input"), out = write_file(d / "out.h5", "output");
  study::StepFiles f;
  f.inputs = {in};
  f.outputs = {out};
  f.stamp = d / "state" / "x.json";
  f.command = "creepkit-analyze in.h5 -o out.h5";
  const auto now = fs::file_time_type::clock::now();
  fs::last_write_time(in, now - std::chrono::hours(2));
  fs::last_write_time(out, now - std::chrono::hours(1));
  EXPECT_EQ(study::decide_step(f), study::StepAction::kRun);  // no stamp yet
  write_file(f.stamp, R"({"command": "creepkit-analyze in.h5 -o out.h5"})");
  EXPECT_EQ(study::decide_step(f), study::StepAction::kSkip);
  f.command = "creepkit-analyze in.h5 -o out.h5 --threads 2";  // a changed command runs again
  EXPECT_EQ(study::decide_step(f), study::StepAction::kRun);
  f.command = "creepkit-analyze in.h5 -o out.h5";
  fs::last_write_time(in, now);  // the input was rewritten after the output
  EXPECT_EQ(study::decide_step(f), study::StepAction::kRun);
  fs::last_write_time(in, now - std::chrono::hours(2));
  fs::remove(out);
  EXPECT_EQ(study::decide_step(f), study::StepAction::kRun);
}

TEST(StudySkipRule, IncompleteTrajectoryWithCheckpointAndSameCommandIsResumed) {
  const fs::path d = creepkit::test::fresh_dir("study", "resume");
  const fs::path packing = d / "packing.h5", traj = d / "traj.h5", ckpt = d / "traj.h5.ckpt";
  fs::copy_file(creepkit::test::kSmallPacking, packing);
  fs::copy_file(creepkit::test::kSmallPacking, traj);  // a complete one-frame creepkit trajectory
  study::StepFiles f;
  f.inputs = {packing};
  f.outputs = {traj};
  f.trajectories = {traj};
  f.checkpoint = ckpt;
  f.stamp = d / "state" / "run.json";
  f.command = "creepkit-creep packing.h5 -o traj.h5";
  const auto now = fs::file_time_type::clock::now();
  fs::last_write_time(packing, now - std::chrono::hours(3));
  write_file(f.stamp, R"({"command": "creepkit-creep packing.h5 -o traj.h5"})");
  fs::last_write_time(traj, now - std::chrono::hours(1));
  EXPECT_TRUE(study::trajectory_complete(traj));
  EXPECT_EQ(study::decide_step(f), study::StepAction::kSkip);
  // Reopened for appending and dropped without close(): complete = 0, as after a kill.
  { io::H5mdWriter w = io::H5mdWriter::open_append(traj); }
  EXPECT_FALSE(study::trajectory_complete(traj));
  fs::remove(f.stamp);
  EXPECT_EQ(study::decide_step(f), study::StepAction::kRun);  // no start stamp, no checkpoint
  write_file(study::started_stamp(f.stamp), R"({"command": "creepkit-creep packing.h5 -o traj.h5"})");
  EXPECT_EQ(study::decide_step(f), study::StepAction::kRun);  // still no checkpoint
  write_file(ckpt, "checkpoint");
  EXPECT_EQ(study::decide_step(f), study::StepAction::kResume);
  f.command = "creepkit-creep packing.h5 -o traj.h5 --duration 2";  // another run: start afresh
  EXPECT_EQ(study::decide_step(f), study::StepAction::kRun);
  f.command = "creepkit-creep packing.h5 -o traj.h5";
  fs::last_write_time(packing, now + std::chrono::hours(1));  // the packing changed since the start
  EXPECT_EQ(study::decide_step(f), study::StepAction::kRun);
}

TEST(StudySkipRule, InterruptedJamWithCheckpointAndSameCommandIsResumed) {
  const fs::path d = creepkit::test::fresh_dir("study", "resume_jam");
  const fs::path packing = d / "seed1.h5", summary = d / "seed1.json", ckpt = d / "seed1.h5.ckpt";
  study::StepFiles f;
  f.outputs = {packing, summary};
  f.trajectories = {packing};
  f.checkpoint = ckpt;
  f.resumable_without_output = true;
  f.stamp = d / "state" / "jam.json";
  f.command = "creepkit-jam --n 64 --pressure 0.0001 --seed 1 -o seed1.h5";
  EXPECT_EQ(study::decide_step(f), study::StepAction::kRun);  // never started
  write_file(study::started_stamp(f.stamp), R"({"command": "creepkit-jam --n 64 --pressure 0.0001 --seed 1 -o seed1.h5"})");
  EXPECT_EQ(study::decide_step(f), study::StepAction::kRun);  // started, killed before its first checkpoint
  write_file(ckpt, "checkpoint");
  EXPECT_EQ(study::decide_step(f), study::StepAction::kResume);  // no packing yet: the checkpoint suffices
  f.command = "creepkit-jam --n 64 --pressure 0.0002 --seed 1 -o seed1.h5";  // another run: start afresh
  EXPECT_EQ(study::decide_step(f), study::StepAction::kRun);
  f.resumable_without_output = false;  // a creep step needs its incomplete trajectory to resume
  f.command = "creepkit-jam --n 64 --pressure 0.0001 --seed 1 -o seed1.h5";
  EXPECT_EQ(study::decide_step(f), study::StepAction::kRun);
}

TEST(StudyConfig, PackingFilesAndSeedsTogether) {
  const fs::path d = creepkit::test::fresh_dir("study", "both");
  const fs::path a = write_file(d / "a.ini", group_text("n = 64\nseeds = 7, 8\n"));
  const study::StudyConfig c = study::parse_study_config(a);
  ASSERT_EQ(c.groups.size(), 1u);
  EXPECT_EQ(c.groups[0].packings.size(), 1u);
  EXPECT_EQ(c.groups[0].seeds, (std::vector<std::uint64_t>{7, 8}));
}

namespace {

// The paper's design (docs/model.md §8.1) in a study file: N = 4096, two pressures with four sigma_ext each,
// at least three packings per pressure, a control, frames at 20, 30, 60, 100 tau_1, intervals from 20 tau_1,
// uniform frames every 0.1 tau_1, at least 100 tau_1.
std::map<std::string, const study::GroupConfig*> expect_the_papers_design(const study::StudyConfig& c) {
  std::map<std::string, const study::GroupConfig*> g;
  for (const auto& x : c.groups) g[x.name] = &x;
  EXPECT_EQ(g.count("p1e-4"), 1u);
  EXPECT_EQ(g.count("p2e-5"), 1u);
  if (g.count("p1e-4") == 0 || g.count("p2e-5") == 0) return g;
  const std::map<std::string, std::vector<double>> sigma = {{"p1e-4", {1e-7, 2e-7, 3e-7, 4e-7}},
                                                            {"p2e-5", {2e-8, 4e-8, 6e-8, 8e-8}}};
  for (const auto& [name, s] : sigma) {
    const study::GroupConfig& x = *g[name];
    EXPECT_EQ(x.n, 4096) << name;
    EXPECT_EQ(x.sigma_ext, s) << name;
    EXPECT_GE(x.packings.size() + x.seeds.size(), 3u) << name;  // at least three packings per pressure
    EXPECT_TRUE(x.control) << name;
    EXPECT_GE(x.duration, 100.0) << name;
    for (double t : {20.0, 30.0, 60.0, 100.0})
      EXPECT_NE(std::find(x.frames_at.begin(), x.frames_at.end(), t), x.frames_at.end()) << name << " " << t;
    EXPECT_DOUBLE_EQ(x.analysis_t_a, 20.0) << name;
    EXPECT_DOUBLE_EQ(x.uniform_every, 0.1) << name;  // Delta t_S = 0.1 tau_1 (docs/model.md §7.6)
  }
  EXPECT_DOUBLE_EQ(g["p1e-4"]->pressure, 1e-4);
  EXPECT_DOUBLE_EQ(g["p2e-5"]->pressure, 2e-5);
  return g;
}

}  // namespace

// The shipped study files parse; data/paper.ini is the paper's study at the D_c of the D_c map
// (docs/dc-map.md: 0.05, RKC2, past the terminal grain time, uniform frames only to 100 tau_1).
TEST(StudyConfig, ShippedStudyFilesParseAndPaperIniIsThePapersStudyAtTheChosenDc) {
  const fs::path data = fs::path(CREEPKIT_TEST_DATA_DIR).parent_path().parent_path() / "data";
  for (const char* f : {"demo.ini", "n4096.ini", "paper.ini", "paper-dc0.01.ini"}) {
    EXPECT_NO_THROW(study::parse_study_config(data / f)) << f;
  }
  const study::StudyConfig c = study::parse_study_config(data / "paper.ini");
  for (const auto& [name, x] : expect_the_papers_design(c)) {
    EXPECT_DOUBLE_EQ(x->D_c, 0.05) << name;
    EXPECT_EQ(x->integrator.rfind("rkc2:", 0), 0u) << name;
    ASSERT_TRUE(x->tau1.has_value()) << name;
    EXPECT_GE(x->duration * *x->tau1, 9e5) << name;  // [t_0]: past the terminal grain relaxation time
    EXPECT_DOUBLE_EQ(x->uniform_until, 100.0) << name;
    EXPECT_TRUE(x->dt_check) << name;  // a Δt/2 run at each pressure
  }
}

// data/paper-dc0.01.ini, the study as first run (docs/reproduction.md compares it with paper.ini): D_c = 0.01,
// a D_c/10 sensitivity run, and the N = 512 pressure series down to P = 1e-6.
TEST(StudyConfig, PaperDc001IniIsTheFirstStudyWithItsSensitivityRunAndPressureSeries) {
  const fs::path data = fs::path(CREEPKIT_TEST_DATA_DIR).parent_path().parent_path() / "data";
  const study::StudyConfig c = study::parse_study_config(data / "paper-dc0.01.ini");
  std::map<std::string, const study::GroupConfig*> g = expect_the_papers_design(c);
  ASSERT_EQ(g.count("p1e-4"), 1u);
  EXPECT_DOUBLE_EQ(g["p1e-4"]->D_c, 0.01);
  EXPECT_TRUE(g["p1e-4"]->dt_check);
  EXPECT_EQ(g["p1e-4"]->sensitivity.kind, study::Sensitivity::Kind::kDcFactor);
  EXPECT_DOUBLE_EQ(g["p1e-4"]->sensitivity.dc_factor, 0.1);
  EXPECT_GE(g["p1e-4"]->sensitivity.duration, 30.0);
  double lowest = 1.0;
  for (const auto& x : c.groups)
    if (x.n == 512) lowest = std::min(lowest, x.pressure);
  EXPECT_LE(lowest, 1e-6);
}

TEST(StudyConfig, BinaryOrLongValuesAreQuotedOnOneLine) {
  const fs::path d = creepkit::test::fresh_dir("study", "binary");
  const fs::path a = write_file(d / "a.ini", group_text(std::string("duration = 5\x01\x7f") + std::string(200, 'x') + "\n"));
  const std::string m = error_of(a);
  EXPECT_THAT(m, HasSubstr("[g1] duration = 5\\x01\\x7fxxx"));
  EXPECT_THAT(m, HasSubstr("...: '5\\x01\\x7fxxx"));
  EXPECT_EQ(m.find('\x01'), std::string::npos);
  EXPECT_LT(m.size(), a.string().size() + 400);
}

TEST(StudyConfig, PackingPathTooLongToLookUpIsAQuotedErrorNotARawFilesystemError) {
  // A packing path the file system cannot even look up (a name of 5000 bytes with binary ones): checking
  // it threw a std::filesystem_error whose message carried the raw path.
  const fs::path d = creepkit::test::fresh_dir("study", "long-path");
  const std::string name = "p\xfa\x01" + std::string(5000, 'y') + ".h5";
  const fs::path a = write_file(d / "a.ini", "[study]\noutput = out/x\n\n[g1]\npressure = 1e-3\npackings = " + name +
                                                 "\nsigma_ext = 1e-5\n");
  const std::string m = error_of(a);
  EXPECT_THAT(m, HasSubstr("[g1] packings = "));
  EXPECT_THAT(m, HasSubstr("p\\xfa\\x01yyy"));
  EXPECT_EQ(m.find('\x01'), std::string::npos);
  EXPECT_LT(m.size(), a.string().size() + 600);
}
