// Foreign H5MD files without an `image` dataset: the reader derives the image counters from consecutive
// stored frames, the same whichever order frames are read in; files with counters keep theirs; a frame
// that cannot be unwrapped is a one-line error naming the file, the frame and the grain.
#include "creepkit/io/trajectory_reader.hpp"
#include "io_test_util.hpp"
#include "support/foreign_h5md.hpp"
#include "support/random_draws.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <numeric>
#include <random>

namespace ck = creepkit;
using ck::test::temp_path;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::Vector3i;
using testing::HasSubstr;

namespace {

constexpr int kN = 60;
constexpr int kFrames = 7;

// True (unwrapped) lattice coordinates [k][i] of grains on a random walk (steps ≤ 0.04 per lattice axis,
// under 1 in Cartesian length, below w_min/4) in a cell that shears and rotates a little more each frame.
struct Walk {
  std::vector<Matrix3d> h;
  std::vector<std::vector<Vector3d>> s;
};

Walk make_walk(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0), step(-0.04, 0.04);
  Walk w;
  const Matrix3d h0 = ck::test::random_general_h(rng, 8.0);
  std::vector<Vector3d> s(kN);
  for (auto& x : s) x = ck::test::draw_vector3(u, rng);
  for (int k = 0; k < kFrames; ++k) {
    Matrix3d shear = Matrix3d::Identity();
    shear(0, 2) = 0.03 * k;
    w.h.push_back(Eigen::AngleAxisd(0.02 * k, Vector3d(1, 2, 3).normalized()).toRotationMatrix() * shear * h0);
    if (k > 0)
      for (auto& x : s) x += ck::test::draw_vector3(step, rng);
    w.s.push_back(s);
  }
  return w;
}

// Stored wrapped, each frame in its own random order of the ids 1000 + 7 i; with the true counters if asked.
std::vector<ck::test::ForeignFrame> walk_frames(const Walk& w, bool with_images) {
  std::mt19937_64 rng(99);
  std::vector<ck::test::ForeignFrame> frames;
  for (int k = 0; k < kFrames; ++k) {
    std::vector<int> order(kN);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    ck::test::ForeignFrame f;
    f.step = 10 * k;
    f.time = k;
    f.edge_rows = w.h[k].transpose();
    for (int i : order) {
      const Vector3d s = w.s[k][i], wrapped = ck::core::Cell::wrap(s);
      f.position.push_back(w.h[k] * wrapped);
      f.id.push_back(1000 + 7 * i);
      if (with_images) f.image.push_back((s - wrapped).array().round().cast<int>().matrix());
    }
    frames.push_back(f);
  }
  return frames;
}

std::filesystem::path write_frames(const std::string& name, const std::vector<ck::test::ForeignFrame>& frames) {
  const auto p = temp_path(name);
  ck::test::write_foreign_h5md(p, frames);
  return p;
}

std::filesystem::path write_walk(const std::string& name, const Walk& w, bool with_images) {
  return write_frames(name, walk_frames(w, with_images));
}

std::string error_reading(ck::io::TrajectoryReader& r, std::int64_t k) {
  try {
    r.read_frame(k);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(H5mdUnwrap, CountersFollowTheGrainsInAnyReadingOrder) {
  const Walk w = make_walk(3);
  const auto p = write_walk("walk.h5md", w, false);
  auto seq = ck::io::open_trajectory(p);
  ASSERT_TRUE(seq->unwrapped_by_minimum_image());
  std::vector<std::vector<Vector3i>> images;
  int crossings = 0;
  for (int k = 0; k < kFrames; ++k) {
    const auto f = seq->read_frame(k);
    ASSERT_TRUE(f.has_image());
    const auto su = f.unwrapped_lattice();
    for (int i = 0; i < kN; ++i) {
      ASSERT_EQ(f.id[i], 1000 + 7 * i);
      // Unwrapped = true coordinates less frame 0's whole cells.
      const Vector3d expect = w.s[k][i] - w.s[0][i].array().floor().matrix();
      EXPECT_LT((su[i] - expect).cwiseAbs().maxCoeff(), 1e-12) << "frame " << k << " grain " << i;
      crossings += k > 0 && f.image[i] != images.back()[i];
    }
    images.push_back(f.image);
  }
  EXPECT_GT(crossings, 10) << "the walk crosses the boundary";
  for (const std::vector<int>& order : {std::vector<int>{4, 1, 6, 0, 3, 2, 4}, std::vector<int>{6, 6, 5}}) {
    auto r = ck::io::open_trajectory(p);
    for (int k : order) EXPECT_EQ(r->read_frame(k).image, images[k]) << "frame " << k;
  }
}

TEST(H5mdUnwrap, StoredCountersAreKeptAsStored) {
  Walk w = make_walk(4);
  for (int k = 3; k < kFrames; ++k) w.s[k][5] += Vector3d(0.4, -0.45, 0.0);  // a jump only counters can tell
  const auto p = write_walk("walk_images.h5md", w, true);
  auto r = ck::io::open_trajectory(p);
  EXPECT_FALSE(r->unwrapped_by_minimum_image());
  for (const auto& m : r->warnings()) EXPECT_THAT(m, testing::Not(HasSubstr("unwrapped")));
  for (int k : {6, 0, 3}) {
    const auto su = r->read_frame(k).unwrapped_lattice();
    for (int i = 0; i < kN; ++i) EXPECT_LT((su[i] - w.s[k][i]).cwiseAbs().maxCoeff(), 1e-12) << k << " " << i;
  }
  // Without the counters the same jump cannot be unwrapped.
  auto bare = ck::io::open_trajectory(write_walk("walk_jump.h5md", w, false));
  for (int k = 0; k < 3; ++k) EXPECT_EQ(error_reading(*bare, k), "");
  const std::string m = error_reading(*bare, 5);
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  EXPECT_THAT(m, HasSubstr("walk_jump.h5md: /particles/trajectory/position/value: frame 3, grain id 1035 moved"));
  EXPECT_THAT(m, HasSubstr("more than w_min/4"));
  EXPECT_EQ(error_reading(*bare, 3), m) << "the same error every time";
  EXPECT_EQ(error_reading(*bare, 2), "") << "frames before it still read";
}

TEST(H5mdUnwrap, HugeCoordinatesAndChangingIdsAreOneLineErrors) {
  const Walk w = make_walk(5);
  std::vector<ck::test::ForeignFrame> huge = walk_frames(w, false);
  const auto row = std::find(huge[2].id.begin(), huge[2].id.end(), 1063) - huge[2].id.begin();
  huge[2].position[row] = w.h[2] * Vector3d(0.5, 1e300, 0.5);  // finite, but no image counter can hold it
  auto r = ck::io::open_trajectory(write_frames("walk_huge.h5md", huge));
  EXPECT_EQ(error_reading(*r, 1), "");
  const std::string m = error_reading(*r, 2);
  EXPECT_THAT(m, HasSubstr("frame 2, grain id 1063 moved"));
  EXPECT_THAT(m, HasSubstr("lattice vectors"));
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;

  const Walk v = make_walk(6);
  std::vector<ck::test::ForeignFrame> frames(2);
  for (int k = 0; k < 2; ++k) {
    frames[k].step = k;
    frames[k].edge_rows = v.h[k].transpose();
    for (int i = 0; i < kN; ++i) {
      frames[k].position.push_back(v.h[k] * ck::core::Cell::wrap(v.s[k][i]));
      frames[k].id.push_back(i + (k == 1 && i == kN - 1 ? 100 : 0));  // one grain replaced in frame 1
    }
  }
  auto q = ck::io::open_trajectory(write_frames("ids.h5md", frames));
  EXPECT_THAT(error_reading(*q, 1), HasSubstr("frame 1: the grain ids differ from frame 0's"));
}
