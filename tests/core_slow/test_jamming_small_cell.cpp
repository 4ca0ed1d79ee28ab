// Jamming N = 64 octahedra at P = 1e-3 with the default skin 0.3 d_p, which the final cell cannot hold
// (its w_min/2 ends ≈ 0.26 d_p above r_c): the neighbour list shrinks its skin as the cell shrinks, the run
// converges, reports the skin that fits the final cell, and gives the same packing on 1 and 2 threads and
// after a stop and resume (whose checkpoint records the skin that fits its own cell).
#include "creepkit/core/dynamics/builtin_backend.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <optional>

using namespace creepkit::core;

// Named, not anonymous: the unity build compiles this file together with other test files.
namespace jamming_small_cell_test {

JamProtocol small_jam() {
  JamProtocol p;
  p.n = 64;
  p.seed = 5;
  p.jamming.pressure = 1e-3;  // skin left at its default
  return p;
}

// Asks for a checkpoint and stop at one iteration and keeps the checkpoint.
class StopAt final : public Observer {
 public:
  explicit StopAt(std::uint64_t iteration) : iteration_(iteration) {}
  std::optional<JammingCheckpoint> checkpoint;
  Action on_progress(const Progress& p) override {
    return p.step == iteration_ ? Action::kCheckpointAndStop : Action::kContinue;
  }
  void on_checkpoint(const CheckpointInfo& info) override { checkpoint = *info.jam; }

 private:
  std::uint64_t iteration_;
};

void expect_same_packing(const JamResult& a, const JamResult& b) {
  EXPECT_TRUE(a.state == b.state);
  EXPECT_EQ(a.state.cell.h(), b.state.cell.h());
  EXPECT_EQ(a.report.iterations, b.report.iterations);
  EXPECT_EQ(a.report.enthalpy_final, b.report.enthalpy_final);
  EXPECT_EQ(a.report.skin.skin, b.report.skin.skin);
}

TEST(JammingSmallCell, ShrinksTheSkinAndGivesOnePackingOnAnyThreadCountAndAfterAResume) {
  const JamProtocol p = small_jam();
  ASSERT_EQ(p.jamming.skin, kDefaultSkin);
  OverdampedBackend backend;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const JamResult one = backend.jam(p, {});
  omp_set_num_threads(2);
  const JamResult two = backend.jam(p, {});
  ASSERT_TRUE(one.completed);
  ASSERT_TRUE(one.report.converged);
  expect_same_packing(one, two);

  const double r_c = p.model.interaction_range();
  EXPECT_GT(r_c + kDefaultSkin, 0.5 * one.state.cell.min_width());  // the default does not fit the result
  EXPECT_EQ(one.report.skin.skin, fitted_skin(kDefaultSkin, r_c, one.state.cell));
  EXPECT_EQ(one.report.skin.half_width, 0.5 * one.state.cell.min_width());
  EXPECT_GT(one.report.skin.skin, 0.0);

  StopAt stop(static_cast<std::uint64_t>(one.report.iterations / 2));
  Observer* const observers[] = {&stop};
  const JamResult first = backend.jam(p, nullptr, observers);
  ASSERT_FALSE(first.completed);
  ASSERT_TRUE(stop.checkpoint.has_value());
  EXPECT_EQ(stop.checkpoint->skin, fitted_skin(kDefaultSkin, r_c, stop.checkpoint->state.cell));
  const JamResult resumed = backend.jam(p, &*stop.checkpoint, {});
  omp_set_num_threads(saved);
  ASSERT_TRUE(resumed.completed);
  expect_same_packing(one, resumed);
}

}  // namespace jamming_small_cell_test
