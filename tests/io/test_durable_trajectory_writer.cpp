// DurableTrajectoryWriter: `path` always names a complete trajectory holding every committed frame. A
// writer SIGKILLed at random moments of its commits leaves a file that opens with every frame it had
// reported committed, each equal to what was appended; close() leaves one complete file; a stopped writer
// leaves its frames and no twin; open_append discards a stale twin and continues.
#include "creepkit/io/durable_trajectory_writer.hpp"
#include "creepkit/io/trajectory_reader.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <random>

namespace ck = creepkit;
using ck::test::temp_path;

namespace {

constexpr int kGrains = 16;

ck::core::Cell cell_of_frame(std::int64_t k) {
  Eigen::Matrix3d h = Eigen::Matrix3d::Identity() * 6.0;
  h(0, 1) = 0.01 * static_cast<double>(k % 5);
  return ck::core::Cell::from_h(h);
}

// Frame k of a deterministic sequence: the same k gives the same frame in every process.
ck::core::Frame frame_number(std::int64_t k) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(1000 + k));
  ck::core::Frame f = ck::test::random_frame(rng, cell_of_frame(k), kGrains, 10 * k, true);
  f.time = static_cast<double>(k);
  return f;
}

ck::io::H5mdLayout layout() { return {kGrains, true, true, true, {}}; }

void expect_frames(const std::filesystem::path& p, std::int64_t n, bool complete) {
  auto r = ck::io::open_trajectory(p);
  ASSERT_EQ(r->n_frames(), n) << p;
  EXPECT_EQ(*r->complete(), complete);
  for (std::int64_t k = 0; k < n; ++k) {
    const ck::core::Frame got = r->read_frame(k), want = frame_number(k);
    EXPECT_EQ(got.step, want.step) << "frame " << k;
    for (int i = 0; i < kGrains; ++i)
      EXPECT_LT((got.position[static_cast<std::size_t>(i)] - want.position[static_cast<std::size_t>(i)]).norm(), 1e-12)
          << "frame " << k << " grain " << i;
  }
}

}  // namespace

TEST(DurableTrajectoryWriter, PathHoldsEveryCommittedFrameAndCloseLeavesOneCompleteFile) {
  const auto p = temp_path("durable.h5");
  auto w = ck::io::DurableTrajectoryWriter::create(p, layout());
  expect_frames(p, 0, false);
  for (std::int64_t k = 0; k < 5; ++k) {
    w.append(frame_number(k));
    w.append_series("energy", "Y d_p^3", 10 * k + 1, static_cast<double>(k) + 0.5, static_cast<double>(k));
    expect_frames(p, k + 1, false);
    EXPECT_TRUE(std::filesystem::exists(ck::io::twin_path(p)));
  }
  w.close();
  expect_frames(p, 5, true);
  EXPECT_FALSE(std::filesystem::exists(ck::io::twin_path(p)));
}

TEST(DurableTrajectoryWriter, AStoppedWriterCommitsItsSeriesAndRemovesTheTwin) {
  const auto p = temp_path("stopped.h5");
  {
    auto w = ck::io::DurableTrajectoryWriter::create(p, layout());
    w.append(frame_number(0));
    w.append_series("energy", "Y d_p^3", 3, 0.5, 2.0);  // after the last frame: committed by the destructor
  }
  expect_frames(p, 1, false);
  EXPECT_FALSE(std::filesystem::exists(ck::io::twin_path(p)));
  auto r = ck::io::open_trajectory(p);
  EXPECT_EQ(r->n_frames(), 1);
}

TEST(DurableTrajectoryWriter, OpenAppendDiscardsAStaleTwinTruncatesAndContinues) {
  const auto p = temp_path("resumed.h5");
  {
    auto w = ck::io::DurableTrajectoryWriter::create(p, layout());
    for (std::int64_t k = 0; k < 4; ++k) w.append(frame_number(k));
  }
  for (const auto& junk : {ck::io::twin_path(p), std::filesystem::path(p.string() + ".old")}) {
    std::ofstream(junk) << "not an HDF5 file: left by a killed writer";
  }
  auto w = ck::io::DurableTrajectoryWriter::open_append(p);
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(p.string() + ".old")));
  w.truncate_to_frames(2);
  w.flush();
  expect_frames(p, 2, false);
  for (std::int64_t k = 2; k < 6; ++k) w.append(frame_number(k));
  w.close();
  expect_frames(p, 6, true);
}

// A child appends frames without end and reports each committed one on a pipe; the parent kills it after
// a random number of reports, wherever the child is by then, and opens the file: every reported frame must
// be there, intact. The kill follows an observed report, so nothing depends on the machine's speed.
TEST(DurableTrajectoryWriter, SigkilledDuringItsCommitsLeavesEveryCommittedFrame) {
  std::mt19937_64 rng(20261224);
  for (int trial = 0; trial < 24; ++trial) {
    const auto p = temp_path("killed" + std::to_string(trial) + ".h5");
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(fds[0]);
      try {
        ck::io::H5mdWriterOptions o;
        o.fsync = (trial % 4 == 0);  // the guarantee against kills does not rest on fsync
        auto w = ck::io::DurableTrajectoryWriter::create(p, layout(), nlohmann::json::object(), o);
        for (std::int64_t k = 0;; ++k) {
          w.append(frame_number(k));
          w.append_series("energy", "Y d_p^3", 10 * k + 1, static_cast<double>(k) + 0.5, 1.0);
          const char c = 'f';
          if (::write(fds[1], &c, 1) != 1) _exit(3);
        }
      } catch (...) {
        _exit(2);
      }
    }
    ::close(fds[1]);
    const int wait_for = std::uniform_int_distribution<int>(1, 12)(rng);
    int reported = 0;
    char c = 0;
    while (reported < wait_for && ::read(fds[0], &c, 1) == 1) ++reported;
    ::kill(pid, SIGKILL);  // lands wherever the writer is by then: inside a commit, or between two
    while (::read(fds[0], &c, 1) == 1) ++reported;  // commits that completed before the kill landed
    ::close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "trial " << trial << ": the writer ended by itself";
    ASSERT_EQ(reported >= wait_for, true) << "trial " << trial;
    auto r = ck::io::open_trajectory(p);
    EXPECT_FALSE(*r->complete());
    ASSERT_GE(r->n_frames(), reported) << "trial " << trial;
    ASSERT_LE(r->n_frames(), reported + 1) << "trial " << trial;
    expect_frames(p, r->n_frames(), false);
  }
}
