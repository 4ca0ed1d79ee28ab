// Creep in a cell too small for the requested neighbour-list skin, on the committed N = 64 packing
// (tests/data/packings/oct_n64_p1e-3_s3.h5, w_min/2 ≈ 1.95 d_p against r_c ≈ 1.73 d_p): the backend
// shrinks the skin (fitted_skin, verlet_list.hpp) and produces bit for bit the stream of a run whose
// skin fits; the checkpoints record the skin that fits their state; a resume of such a run reproduces the
// uninterrupted one bit for bit.
#include "creepkit/core/dynamics/builtin_backend.hpp"
#include "creepkit/io/packing_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace creepkit;

// Named, not anonymous: the unity build compiles this file together with other test files.
namespace small_cell_backend_test {

const std::string kPacking64 = std::string(CREEPKIT_TEST_DATA_DIR) + "/packings/oct_n64_p1e-3_s3.h5";

// Records the frames, the smallest skin the progress reports, and every checkpoint's recorded skin.
class SkinWatch final : public core::Observer {
 public:
  std::vector<core::FrameSample> frames;
  std::vector<double> checkpoint_skins;
  std::vector<core::Cell> checkpoint_cells;
  double smallest_skin = std::numeric_limits<double>::infinity();
  std::uint64_t stop_at_step = 0;
  void on_frame(const core::FrameSample& f) override { frames.push_back(f); }
  void on_checkpoint(const core::CheckpointInfo& info) override {
    checkpoint_skins.push_back(info.skin);
    checkpoint_cells.push_back(info.point->state.cell);
  }
  core::Action on_progress(const core::Progress& p) override {
    smallest_skin = std::min(smallest_skin, p.skin.skin);
    return stop_at_step != 0 && p.step == stop_at_step ? core::Action::kCheckpointAndStop : core::Action::kContinue;
  }
};

struct Case {
  core::CreepProtocol protocol;
  core::CreepStart start;
};

Case creep_with_skin(double skin) {
  const io::Packing pk = io::read_packing(kPacking64);
  Case c;
  c.protocol.pressure = pk.pressure;
  c.protocol.sigma_ext = 0.1 * pk.pressure;
  c.protocol.duration = 15.0;
  c.protocol.frames_per_decade = 10;
  c.protocol.frames_every = 2.5;
  c.protocol.skin = skin;
  c.protocol = core::resolve_creep_protocol(c.protocol, pk.model, pk.state.cell);
  c.start.packing = pk.state;
  c.start.model = pk.model;
  return c;
}

void expect_same_frames(const std::vector<core::FrameSample>& a, const std::vector<core::FrameSample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].frame.time, b[k].frame.time) << k;
    EXPECT_EQ(a[k].frame.position, b[k].frame.position) << k;
    EXPECT_EQ(a[k].frame.cell.h(), b[k].frame.cell.h()) << k;
    for (std::size_t i = 0; i < a[k].frame.orientation.size(); ++i)
      EXPECT_EQ(a[k].frame.orientation[i].coeffs(), b[k].frame.orientation[i].coeffs()) << k << " " << i;
    EXPECT_EQ(a[k].macro.sigma_int, b[k].macro.sigma_int) << k;
    EXPECT_EQ(a[k].max_force, b[k].max_force) << k;
  }
}

TEST(SmallCellCreep, ASkinLargerThanTheCellAllowsGivesTheStreamOfOneThatFits) {
  const Case wide = creep_with_skin(1.0), fits = creep_with_skin(0.1);
  const double r_c = wide.start.model.interaction_range();
  const double half = 0.5 * wide.start.packing.cell.min_width();
  ASSERT_GT(r_c + 1.0, half);  // 1.0 does not fit this cell, 0.1 does
  ASSERT_LT(r_c + 0.1, half);
  core::OverdampedBackend backend;
  SkinWatch a, b;
  core::Observer* const oa[] = {&a};
  core::Observer* const ob[] = {&b};
  const core::CreepResult ra = backend.creep(wide.protocol, wide.start, oa);
  const core::CreepResult rb = backend.creep(fits.protocol, fits.start, ob);
  ASSERT_TRUE(ra.completed);
  EXPECT_TRUE(ra.end.state == rb.end.state);
  expect_same_frames(a.frames, b.frames);
  EXPECT_EQ(b.smallest_skin, 0.1);  // a skin that fits is used as it is
  EXPECT_LT(a.smallest_skin, 1.0);
  EXPECT_GT(a.smallest_skin, 0.0);
  ASSERT_FALSE(a.checkpoint_skins.empty());
  for (std::size_t k = 0; k < a.checkpoint_skins.size(); ++k)
    EXPECT_EQ(a.checkpoint_skins[k], core::fitted_skin(1.0, r_c, a.checkpoint_cells[k])) << k;
}

TEST(SmallCellCreep, AResumeWithAShrunkSkinReproducesTheUninterruptedRun) {
  const Case c = creep_with_skin(1.0);
  core::OverdampedBackend backend;
  SkinWatch whole, first, second;
  core::Observer* const ow[] = {&whole};
  core::Observer* const of[] = {&first};
  core::Observer* const os[] = {&second};
  const core::CreepResult rw = backend.creep(c.protocol, c.start, ow);
  first.stop_at_step = 20;
  const core::CreepResult rf = backend.creep(c.protocol, c.start, of);
  ASSERT_FALSE(rf.completed);
  core::CreepStart again = c.start;
  again.resume = rf.end;
  const core::CreepResult rs = backend.creep(c.protocol, again, os);
  ASSERT_TRUE(rs.completed);
  EXPECT_TRUE(rs.end.state == rw.end.state);
  EXPECT_EQ(rs.end.n_frames, rw.end.n_frames);
  std::vector<core::FrameSample> joined = first.frames;
  joined.insert(joined.end(), second.frames.begin(), second.frames.end());
  expect_same_frames(joined, whole.frames);
  EXPECT_EQ(second.checkpoint_skins.back(), whole.checkpoint_skins.back());  // the final checkpoint's record
}

}  // namespace small_cell_backend_test
