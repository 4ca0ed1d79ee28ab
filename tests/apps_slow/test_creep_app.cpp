// creepkit-creep end to end on the committed N = 64 packing (tests/data/packings): the direction of the
// physics, the Lyapunov bound, time-step convergence, thread-count invariance, and bit-identical resume
// after SIGKILL and after SIGTERM (signals sent on observed checkpoints, never after a delay).
#include "creepkit/io/checkpoint.hpp"
#include "creepkit/io/result_file.hpp"
#include "support/files.hpp"
#include "support/h5_values.hpp"
#include "support/processes.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using creepkit::test::dataset;
using namespace creepkit;

namespace {

const std::string kBin = std::string(CREEPKIT_BINARY_DIR) + "/bin/creepkit-creep";
constexpr double kP = 1e-3;

std::vector<std::string> base_args(const fs::path& out, double sigma_ext, double duration) {
  return {kBin, creepkit::test::kSmallPacking, "-o", out.string(), "--sigma-ext", std::to_string(sigma_ext), "--duration",
          std::to_string(duration), "--frames-per-decade", "10", "--frames-every", "100", "--observables-every", "25",
          "-q"};
}

int run(std::vector<std::string> args) { return creepkit::test::run(std::move(args)); }

void expect_same_state(const fs::path& a, const fs::path& b) {
  const io::Checkpoint x = io::read_checkpoint(a), y = io::read_checkpoint(b);
  EXPECT_TRUE(x.state == y.state) << a << " vs " << b;
  EXPECT_EQ(x.state.cell.h(), y.state.cell.h());
  EXPECT_EQ(x.state.time, y.state.time);
  EXPECT_EQ(x.state.step, y.state.step);
}

// A duration no run reaches within a test (2e7 steps of N = 64): a signal sent after an observed checkpoint
// always lands on a running process, however fast the machine.
constexpr double kNeverEnds = 1e7;

// The status and checkpointed step of a run interrupted by `sig` after its second checkpoint (the first is
// written right after frame 0, the second after `--checkpoint-every` steps).
std::uint64_t interrupt(std::vector<std::string> args, const fs::path& ckpt, int sig) {
  const int status = creepkit::test::interrupt_after_checkpoints(std::move(args), ckpt, sig, 2);
  EXPECT_EQ(status, 128 + sig);
  return io::read_checkpoint(ckpt).state.step;
}

}  // namespace

TEST(CreepApp, ShortensAlongXFirstAndIsDriftFreeWithoutLoad) {
  const fs::path d = creepkit::test::scratch_dir("creep");
  ASSERT_EQ(run(base_args(d / "load.h5", 1e-2 * kP, 400)), 0);
  ASSERT_EQ(run(base_args(d / "zero.h5", 0.0, 400)), 0);
  const auto exx = dataset(d / "load.h5", "/observables/eps_xx/value");
  const auto etr = dataset(d / "load.h5", "/observables/eps_transverse/value");
  const auto t = dataset(d / "load.h5", "/particles/grains/position/time");
  const auto g_load = dataset(d / "load.h5", "/observables/gamma/value");
  const auto g_zero = dataset(d / "zero.h5", "/observables/gamma/value");
  ASSERT_GT(exx.size(), 10u);
  for (std::size_t k = 1; k < exx.size(); ++k) EXPECT_LT(exx[k], 0.0) << "t = " << t[k];
  // Early on the transverse strain is tiny next to the axial one (it only grows through the packing).
  EXPECT_LT(std::abs(etr[1]), 0.05 * std::abs(exx[1]));
  const double gmax = *std::max_element(g_load.begin(), g_load.end());
  for (double g : g_zero) EXPECT_LT(g, 0.01 * gmax);
}

TEST(CreepApp, AppliedEnthalpyIsNonIncreasingWithinTheStatedBound) {
  const fs::path d = creepkit::test::scratch_dir("creep");
  ASSERT_EQ(run(base_args(d / "h.h5", 1e-2 * kP, 300)), 0);
  const auto H = dataset(d / "h.h5", "/creepkit/series/enthalpy_applied/value");
  const auto E = dataset(d / "h.h5", "/creepkit/series/eps_xx/value");
  // H_app(n+1) − H_app(n) ≤ 1e−12 |H_app| + Ω_0 σ_ext ‖ΔE‖ (docs/model.md §5.1): the start-cell reference of
  // σ̃_ext makes H_app exact only to O(E σ_ext). Ω_0 from the first box.
  const auto edges = dataset(d / "h.h5", "/particles/grains/box/edges/value");
  const double a = edges[0] * (edges[4] * edges[8] - edges[5] * edges[7]) - edges[1] * (edges[3] * edges[8] - edges[5] * edges[6]) +
                   edges[2] * (edges[3] * edges[7] - edges[4] * edges[6]);
  ASSERT_GT(H.size(), 5u);
  for (std::size_t k = 1; k < H.size(); ++k)
    EXPECT_LE(H[k] - H[k - 1], 1e-12 * std::abs(H[k]) + std::abs(a) * 1e-2 * kP * std::abs(E[k] - E[k - 1])) << k;
  EXPECT_LT(H.back(), H.front());
}

TEST(CreepApp, HalvingTheTimeStepChangesGammaByLessThanOnePercent) {
  const fs::path d = creepkit::test::scratch_dir("creep");
  auto a = base_args(d / "dt1.h5", 1e-2 * kP, 300);
  auto b = base_args(d / "dt2.h5", 1e-2 * kP, 300);
  a.insert(a.end(), {"--dt", "0.5"});
  b.insert(b.end(), {"--dt", "0.25"});
  ASSERT_EQ(run(a), 0);
  ASSERT_EQ(run(b), 0);
  const auto g1 = dataset(d / "dt1.h5", "/creepkit/series/gamma/value");
  const auto g2 = dataset(d / "dt2.h5", "/creepkit/series/gamma/value");
  ASSERT_EQ(g1.size(), g2.size());
  const double gmax = *std::max_element(g2.begin(), g2.end());
  for (std::size_t k = 0; k < g1.size(); ++k) EXPECT_LE(std::abs(g1[k] - g2[k]), 0.01 * gmax) << k;
}

TEST(CreepApp, IdenticalOnOneTwoAndFourThreads) {
  const fs::path d = creepkit::test::scratch_dir("creep");
  for (const char* t : {"1", "2", "4"}) {
    fs::path out = d / "t";
    out += t;
    out += ".h5";
    auto args = base_args(out, 1e-2 * kP, 150);
    args.insert(args.end(), {"--threads", t});
    ASSERT_EQ(run(args), 0);
  }
  expect_same_state(d / "t1.h5.ckpt", d / "t2.h5.ckpt");
  expect_same_state(d / "t1.h5.ckpt", d / "t4.h5.ckpt");
  EXPECT_EQ(dataset(d / "t1.h5", "/particles/grains/position/value"), dataset(d / "t4.h5", "/particles/grains/position/value"));
}

// A run killed (SIGKILL: the last periodic checkpoint) or stopped (SIGTERM: a checkpoint at the signal)
// and resumed to a fixed step gives the state and trajectory of an uninterrupted run stopped at the same
// step by --stop-at-step, on another thread count and checkpoint cadence.
TEST(CreepApp, ResumeAfterSigkillAndSigtermIsBitIdentical) {
  const fs::path d = creepkit::test::scratch_dir("creep");
  for (int sig : {SIGKILL, SIGTERM}) {
    const fs::path out = d / ("run" + std::to_string(sig) + ".h5");
    const fs::path ref = d / ("ref" + std::to_string(sig) + ".h5");
    auto args = base_args(out, 1e-2 * kP, kNeverEnds);
    args.insert(args.end(), {"--checkpoint-every", "100steps", "--threads", "2"});
    const std::uint64_t at = interrupt(args, fs::path(out.string() + ".ckpt"), sig);
    ASSERT_GE(at, 100u) << "signal " << sig;
    EXPECT_GT(io::read_int_dataset(out, "/particles/grains/position/step").size(), 0u);
    const std::string stop = std::to_string(at + 250);
    args.insert(args.end(), {"--resume", "--stop-at-step", stop});
    ASSERT_EQ(run(args), 3) << "signal " << sig;
    auto ref_args = base_args(ref, 1e-2 * kP, kNeverEnds);
    ref_args.insert(ref_args.end(), {"--threads", "1", "--stop-at-step", stop});
    ASSERT_EQ(run(ref_args), 3);
    expect_same_state(fs::path(ref.string() + ".ckpt"), fs::path(out.string() + ".ckpt"));
    EXPECT_EQ(io::read_checkpoint(fs::path(out.string() + ".ckpt")).state.step, at + 250);
    EXPECT_EQ(dataset(ref, "/particles/grains/position/value"), dataset(out, "/particles/grains/position/value"));
    EXPECT_EQ(dataset(ref, "/creepkit/series/gamma/value"), dataset(out, "/creepkit/series/gamma/value"));
    EXPECT_EQ(dataset(ref, "/observables/gamma/value"), dataset(out, "/observables/gamma/value"));
  }
}

// --stop-at-step then --resume to the end writes the trajectory of the uninterrupted run; a stop step that
// is not after the checkpoint is refused before anything is touched.
TEST(CreepApp, StopAtStepThenResumeToTheEndIsBitIdentical) {
  const fs::path d = creepkit::test::scratch_dir("creep");
  ASSERT_EQ(run(base_args(d / "whole.h5", 1e-2 * kP, 300)), 0);
  auto args = base_args(d / "parts.h5", 1e-2 * kP, 300);
  auto first = args;
  first.insert(first.end(), {"--stop-at-step", "217"});
  ASSERT_EQ(run(first), 3);
  EXPECT_EQ(io::read_checkpoint(d / "parts.h5.ckpt").state.step, 217u);
  auto again = args;
  again.insert(again.end(), {"--resume", "--stop-at-step", "217"});
  EXPECT_EQ(run(again), 2);  // a usage error
  args.push_back("--resume");
  ASSERT_EQ(run(args), 0);
  expect_same_state(d / "whole.h5.ckpt", d / "parts.h5.ckpt");
  for (const char* name : {"/particles/grains/position/value", "/particles/grains/orientation/value",
                           "/creepkit/series/gamma/value", "/observables/gamma/value", "/creepkit/contacts/force"})
    EXPECT_EQ(dataset(d / "whole.h5", name), dataset(d / "parts.h5", name)) << name;
}

TEST(CreepApp, ResumeRefusesChangedOptions) {
  const fs::path d = creepkit::test::scratch_dir("creep");
  auto args = base_args(d / "o.h5", 1e-2 * kP, 60);
  ASSERT_EQ(run(args), 0);
  auto changed = base_args(d / "o.h5", 2e-2 * kP, 60);
  changed.push_back("--resume");
  const fs::path err = d / "err.txt";
  std::string cmd;
  for (const auto& a : changed) cmd += a + " ";
  const int rc = std::system((cmd + "2> " + err.string()).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  std::ifstream in(err);
  std::string msg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(msg, ::testing::HasSubstr("option sigma_ext"));
}

// --mode takes the long names too; the run stores the letter it has always stored, so a run started with
// a long name resumes under the letter and the other way round.
TEST(CreepApp, LongModeNamesStoreTheLetterAndResumeUnderIt) {
  const fs::path d = creepkit::test::scratch_dir("creep");
  auto args = base_args(d / "m.h5", 1e-2 * kP, 60);
  auto first = args;
  first.insert(first.end(), {"--mode", "cartesian-drag", "--stop-at-step", "40"});
  ASSERT_EQ(run(first), 3);
  EXPECT_EQ(io::read_checkpoint(d / "m.h5.ckpt").options.at("mode").get<std::string>(), "B");
  auto again = args;
  again.insert(again.end(), {"--mode", "B", "--resume"});
  ASSERT_EQ(run(again), 0);
  auto lattice = base_args(d / "a.h5", 1e-2 * kP, 1);
  lattice.insert(lattice.end(), {"--mode", "lattice-drag"});
  ASSERT_EQ(run(lattice), 0);
  EXPECT_EQ(io::read_checkpoint(d / "a.h5.ckpt").options.at("mode").get<std::string>(), "A");
}

// The last frame (t = 100) and a dense-series entry (t = 100) share a step: resuming from the checkpoint
// taken there must not append that entry a second time (truncate_to_frames keeps it).
TEST(CreepApp, ResumeDoesNotDuplicateTheSeriesEntryAtTheLastFrame) {
  const fs::path d = creepkit::test::scratch_dir("creep");
  auto args = base_args(d / "dup.h5", 1e-2 * kP, 100);
  ASSERT_EQ(run(args), 0);
  const auto before = io::read_int_dataset(d / "dup.h5", "/creepkit/series/gamma/step").data;
  const auto gamma = dataset(d / "dup.h5", "/creepkit/series/gamma/value");
  args.push_back("--resume");
  ASSERT_EQ(run(args), 0);
  const auto after = io::read_int_dataset(d / "dup.h5", "/creepkit/series/gamma/step").data;
  EXPECT_EQ(after, before);
  EXPECT_EQ(dataset(d / "dup.h5", "/creepkit/series/gamma/value"), gamma);
  for (std::size_t k = 1; k < after.size(); ++k) EXPECT_LT(after[k - 1], after[k]) << "entry " << k;
}

// --integrator: the default (heun) is recorded in the checkpointed options so --resume compares it, and an
// unknown name is refused before anything is written.
TEST(CreepApp, RecordsTheIntegratorAndRefusesAnUnknownOne) {
  const fs::path d = creepkit::test::scratch_dir("creep");
  ASSERT_EQ(run(base_args(d / "i.h5", 1e-2 * kP, 30)), 0);
  const io::Checkpoint ck = io::read_checkpoint(d / "i.h5.ckpt");
  ASSERT_TRUE(ck.options.contains("integrator"));
  EXPECT_EQ(ck.options["integrator"].get<std::string>(), "heun");
  auto bad = base_args(d / "bad.h5", 1e-2 * kP, 30);
  bad.insert(bad.end(), {"--integrator", "leapfrog"});
  const fs::path err = d / "err_integrator.txt";
  std::string cmd;
  for (const auto& a : bad) cmd += a + " ";
  const int rc = std::system((cmd + "2> " + err.string()).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  std::ifstream in(err);
  std::string msg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(msg, ::testing::HasSubstr("leapfrog"));
  EXPECT_FALSE(fs::exists(d / "bad.h5"));
}

// --fixed-cell --step-strain-xx: both options are recorded in the checkpointed options (a resume with
// another step strain is refused), the cell in every stored frame is the step-strained packing cell, and
// --stop-at-step then --resume reproduces the uninterrupted relaxation run bit for bit.
TEST(CreepApp, FixedCellRelaxationRecordsItsOptionsAndResumesBitForBit) {
  const fs::path d = creepkit::test::scratch_dir("creep");
  auto relax = [&](const fs::path& out, const char* eps) {
    return std::vector<std::string>{kBin, creepkit::test::kSmallPacking, "-o", out.string(), "--fixed-cell",
                                    "--step-strain-xx", eps, "--duration", "300", "--frames-per-decade", "10",
                                    "--observables-every", "25", "-q"};
  };
  ASSERT_EQ(run(relax(d / "whole.h5", "-1e-4")), 0);
  const io::Checkpoint ck = io::read_checkpoint(d / "whole.h5.ckpt");
  EXPECT_EQ(ck.options.at("fixed_cell").get<bool>(), true);
  EXPECT_EQ(ck.options.at("step_strain_xx").get<double>(), -1e-4);
  EXPECT_EQ(ck.options.at("sigma_ext").get<double>(), 0.0);
  const auto edges = dataset(d / "whole.h5", "/particles/grains/box/edges/value");
  ASSERT_GT(edges.size(), 9u * 5);
  for (std::size_t k = 9; k < edges.size(); ++k) EXPECT_EQ(edges[k], edges[k % 9]) << k;
  auto first = relax(d / "parts.h5", "-1e-4");
  first.insert(first.end(), {"--stop-at-step", "217", "--threads", "2"});
  ASSERT_EQ(run(first), 3);
  auto other = relax(d / "parts.h5", "-2e-4");
  other.push_back("--resume");
  EXPECT_EQ(run(other), 1);  // changed step strain: refused
  auto again = relax(d / "parts.h5", "-1e-4");
  again.push_back("--resume");
  ASSERT_EQ(run(again), 0);
  expect_same_state(d / "whole.h5.ckpt", d / "parts.h5.ckpt");
  for (const char* name : {"/particles/grains/position/value", "/particles/grains/orientation/value", "/creepkit/series/energy/value",
                           "/creepkit/series/sigma_int/value", "/observables/sigma_int/value", "/creepkit/contacts/force"})
    EXPECT_EQ(dataset(d / "whole.h5", name), dataset(d / "parts.h5", name)) << name;
}

// With --fixed-cell the applied stress has no way to act: a non-zero --sigma-ext is a usage error; without
// --fixed-cell --sigma-ext stays required.
TEST(CreepApp, FixedCellRefusesAnAppliedStressAndCreepStillNeedsOne) {
  const fs::path d = creepkit::test::scratch_dir("creep");
  EXPECT_EQ(run({kBin, creepkit::test::kSmallPacking, "-o", (d / "a.h5").string(), "--fixed-cell", "--sigma-ext", "1e-5",
                 "--duration", "10", "-q"}),
            2);
  EXPECT_FALSE(fs::exists(d / "a.h5"));
  EXPECT_EQ(run({kBin, creepkit::test::kSmallPacking, "-o", (d / "b.h5").string(), "--duration", "10", "-q"}), 2);
  EXPECT_EQ(run({kBin, creepkit::test::kSmallPacking, "-o", (d / "c.h5").string(), "--fixed-cell", "--sigma-ext", "0",
                 "--duration", "10", "-q"}),
            0);
}
