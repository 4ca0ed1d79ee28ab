// creepkit-jam end to end on N = 64 grains: after SIGTERM (a checkpoint at the signal) and after SIGKILL
// (the last periodic checkpoint), --resume continues bit for bit, also on another thread count; a run
// stopped by --stop-at-step and resumed writes the packing of the uninterrupted run; a resume with a
// changed option or without a checkpoint is refused with a one-line error; a finished run removes its
// checkpoint. Signals are sent on observed checkpoints of runs that cannot end, never after a delay.
#include "creepkit/io/checkpoint.hpp"
#include "creepkit/io/result_file.hpp"
#include "support/files.hpp"
#include "support/h5_values.hpp"
#include "support/processes.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using creepkit::test::dataset;

// A named namespace around the helpers and the tests, not an anonymous one: the unity build compiles this
// file together with test_creep_app.cpp, whose helpers have the same names.
namespace jam_app_test {

const std::string kBin = std::string(CREEPKIT_BINARY_DIR) + "/bin/creepkit-jam";

// P = 1e-4: about 5000 FIRE iterations (~1 s), long enough to be interrupted after its first checkpoint.
std::vector<std::string> base_args(const fs::path& out) {
  return {kBin, "--n", "64", "--pressure", "1e-4", "--seed", "3", "--skin", "0.1", "-o", out.string(), "-q"};
}

int run(std::vector<std::string> args, const fs::path& stdout_to = {}) {
  std::string cmd;
  for (const auto& a : args) cmd += a + " ";
  if (!stdout_to.empty()) cmd += "> " + stdout_to.string();
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
}

std::string run_stderr(std::vector<std::string> args, const fs::path& err, int* code) {
  std::string cmd;
  for (const auto& a : args) cmd += a + " ";
  const int rc = std::system((cmd + "2> " + err.string()).c_str());
  *code = WEXITSTATUS(rc);
  std::ifstream in(err);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The same jam with a tolerance no FIRE run reaches and no step cap within a test: a signal sent after an
// observed checkpoint always lands on a running process, however fast the machine.
std::vector<std::string> endless_args(const fs::path& out) {
  auto args = base_args(out);
  args.insert(args.end(), {"--tolerance", "1e-300", "--max-iterations", "1000000000000"});
  return args;
}

// Starts a run, waits until its first checkpoint has been written, sends `sig`; returns the exit status.
int interrupt(std::vector<std::string> args, const fs::path& ckpt, int sig) {
  return creepkit::test::interrupt_after_checkpoints(std::move(args), ckpt, sig, 1);
}

// The FIRE position of two checkpoints is the same bit for bit: state, velocities, FIRE parameters, counters.
void expect_same_checkpoint(const fs::path& a, const fs::path& b) {
  const creepkit::io::Checkpoint x = creepkit::io::read_checkpoint(a), y = creepkit::io::read_checkpoint(b);
  EXPECT_TRUE(x.state == y.state) << a << " vs " << b;
  EXPECT_EQ(x.state.cell.h(), y.state.cell.h());
  EXPECT_EQ(x.velocity, y.velocity);
  EXPECT_EQ(x.extra.at("iteration"), y.extra.at("iteration"));
  EXPECT_EQ(x.extra.at("fire"), y.extra.at("fire"));
  EXPECT_EQ(x.extra.at("cell_update"), y.extra.at("cell_update"));
}

void expect_same_packing(const fs::path& a, const fs::path& b) {
  for (const char* name : {"/particles/grains/position/value", "/particles/grains/orientation/value",
                           "/particles/grains/image/value", "/particles/grains/box/edges/value", "/creepkit/frames/h",
                           "/creepkit/contacts/force", "/creepkit/contacts/volume"})
    EXPECT_EQ(dataset(a, name), dataset(b, name)) << name << ": " << a << " vs " << b;
}

// SIGTERM (a checkpoint at the signal) and SIGKILL (the last periodic checkpoint), then --resume on another
// thread count to a fixed iteration: the FIRE position of an uninterrupted run stopped there.
TEST(JamApp, ResumeAfterSigtermAndSigkillContinuesBitForBit) {
  const fs::path d = creepkit::test::scratch_dir("jam");
  for (int sig : {SIGTERM, SIGKILL}) {
    const fs::path out = d / ("run" + std::to_string(sig) + ".h5");
    const fs::path ckpt = fs::path(out.string() + ".ckpt");
    auto args = endless_args(out);
    args.insert(args.end(), {"--checkpoint-every", "200steps", "--threads", "1"});
    EXPECT_EQ(interrupt(args, ckpt, sig), 128 + sig) << "signal " << sig;
    ASSERT_TRUE(fs::exists(ckpt)) << "signal " << sig;
    EXPECT_FALSE(fs::exists(out));
    const creepkit::io::Checkpoint ck = creepkit::io::read_checkpoint(ckpt);
    EXPECT_EQ(ck.extra.at("kind").get<std::string>(), "jam");
    EXPECT_EQ(ck.velocity.size(), 6u * 64u + 9u);
    const std::int64_t at = ck.extra.at("iteration").get<std::int64_t>();
    ASSERT_GE(at, 200) << "signal " << sig;
    const std::string stop = std::to_string(at + 300);
    args[args.size() - 1] = "2";  // resume on another thread count
    args.insert(args.end(), {"--resume", "--stop-at-step", stop});
    EXPECT_EQ(run(args, d / "resumed.json"), 3) << "signal " << sig;
    const fs::path ref = d / ("ref" + std::to_string(sig) + ".h5");
    auto ref_args = endless_args(ref);
    ref_args.insert(ref_args.end(), {"--stop-at-step", stop});
    EXPECT_EQ(run(ref_args, d / "ref.json"), 3);
    expect_same_checkpoint(fs::path(ref.string() + ".ckpt"), ckpt);
    EXPECT_EQ(creepkit::io::read_checkpoint(ckpt).extra.at("iteration").get<std::int64_t>(), at + 300);
  }
}

// --stop-at-step, then --resume on another thread count to convergence: the packing of the uninterrupted
// run, bit for bit, and a summary whose wall time covers both segments.
TEST(JamApp, StopAtStepThenResumeWritesThePackingOfTheUninterruptedRun) {
  const fs::path d = creepkit::test::scratch_dir("jam");
  ASSERT_EQ(run(base_args(d / "ref.h5"), d / "ref.json"), 0);
  EXPECT_FALSE(fs::exists(d / "ref.h5.ckpt"));  // a finished run leaves no checkpoint
  const fs::path out = d / "parts.h5";
  const fs::path ckpt = d / "parts.h5.ckpt";
  auto args = base_args(out);
  args.insert(args.end(), {"--threads", "1"});
  auto first = args;
  first.insert(first.end(), {"--stop-at-step", "1000"});
  ASSERT_EQ(run(first), 3);
  const creepkit::io::Checkpoint ck = creepkit::io::read_checkpoint(ckpt);
  EXPECT_EQ(ck.extra.at("iteration").get<std::int64_t>(), 1000);
  const double wall_at_checkpoint = ck.extra.at("wall_seconds").get<double>();
  EXPECT_GT(wall_at_checkpoint, 0.0);
  args.back() = "2";
  args.push_back("--resume");
  const auto resume_start = std::chrono::steady_clock::now();
  ASSERT_EQ(run(args, d / "resumed.json"), 0);
  const double resume_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - resume_start).count();
  expect_same_packing(d / "ref.h5", out);
  // The summary's wall time covers the segment before the checkpoint and the resumed one, not only the last.
  std::ifstream summary_in(d / "resumed.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_in);
  EXPECT_EQ(summary.at("resumed_at_iteration").get<std::int64_t>(), 1000);
  EXPECT_EQ(summary.at("wall_seconds_before_resume").get<double>(), wall_at_checkpoint);
  EXPECT_GT(summary.at("wall_seconds").get<double>(), wall_at_checkpoint);
  EXPECT_LE(summary.at("wall_seconds").get<double>(), wall_at_checkpoint + resume_wall);
  EXPECT_FALSE(fs::exists(ckpt));
}

TEST(JamApp, ResumeRefusesChangedOptionsAndAMissingCheckpoint) {
  const fs::path d = creepkit::test::scratch_dir("jam");
  const fs::path out = d / "o.h5";
  auto args = base_args(out);
  args.insert(args.end(), {"--checkpoint-every", "200steps"});
  args.push_back("--stop-at-step");
  args.push_back("400");
  ASSERT_EQ(run(args), 3);
  auto changed = base_args(out);
  changed[4] = "2e-4";  // --pressure
  changed.push_back("--resume");
  int code = 0;
  std::string msg = run_stderr(changed, d / "err.txt", &code);
  EXPECT_EQ(code, 1);
  EXPECT_THAT(msg, ::testing::HasSubstr("option pressure"));
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
  auto missing = base_args(d / "never.h5");
  missing.push_back("--resume");
  msg = run_stderr(missing, d / "err2.txt", &code);
  EXPECT_EQ(code, 1);
  EXPECT_THAT(msg, ::testing::HasSubstr("never.h5.ckpt: no such checkpoint"));
}

}  // namespace jam_app_test
