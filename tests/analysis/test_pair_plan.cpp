// Frame-pair planning of a trajectory analysis (creepkit-analyze, the Python analyze()).
#include "creepkit/analysis/pair_plan.hpp"

#include "creepkit/core/frame.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

using namespace creepkit::analysis;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

namespace {
const std::vector<double> kTimes{0.0, 0.5, 1.0, 1.5, 2.0, 10.0};
const std::vector<std::uint8_t> kKinds{creepkit::core::kFrameStart, creepkit::core::kFrameUniform | creepkit::core::kFrameLog,
                                       creepkit::core::kFrameUniform, creepkit::core::kFrameUniform,
                                       creepkit::core::kFrameUniform | creepkit::core::kFrameRequested,
                                       creepkit::core::kFrameLog};
}  // namespace

TEST(PairPlan, ConsecutiveOverAllFrames) {
  const auto p = plan_pairs({}, kTimes, kKinds);
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p[0].a, 0);
  EXPECT_EQ(p[0].b, 1);
  EXPECT_EQ(p[4].a, 4);
  EXPECT_EQ(p[4].b, 5);
  EXPECT_FALSE(uniformly_spaced(p, kTimes));  // the last interval is 8, not 0.5
}

TEST(PairPlan, UniformFramesIncludeTheStartAndAreUniformlySpaced) {
  PairPlanRequest rq;
  rq.frames = "uniform";
  const auto p = plan_pairs(rq, kTimes, kKinds);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].a, 0);
  EXPECT_EQ(p[3].b, 4);
  EXPECT_TRUE(uniformly_spaced(p, kTimes));
}

TEST(PairPlan, ReferencePairsEveryLaterFrameWithK) {
  PairPlanRequest rq;
  rq.pairs = "reference";
  rq.reference = 2;
  const auto p = plan_pairs(rq, kTimes, kKinds);
  ASSERT_EQ(p.size(), 3u);
  for (const auto& x : p) EXPECT_EQ(x.a, 2);
  EXPECT_EQ(p[0].b, 3);
  EXPECT_FALSE(uniformly_spaced(p, kTimes));
}

TEST(PairPlan, ExplicitTimesMatchNearestFrameWithinTolerance) {
  PairPlanRequest rq;
  rq.t_a = 1.0 * (1 + 1e-11);
  rq.t_b = {10.0, 2.0};
  const auto p = plan_pairs(rq, kTimes, kKinds);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].a, 2);
  EXPECT_EQ(p[0].b, 4);  // sorted by frame b
  EXPECT_EQ(p[1].b, 5);
  rq.t_b = {1.2};
  EXPECT_THAT([&] { plan_pairs(rq, kTimes, kKinds); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("no frame at time 1.2 (nearest: frame 2 at t = 1)")));
  rq.t_b = {0.5};
  EXPECT_THAT([&] { plan_pairs(rq, kTimes, kKinds); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("must be later than --t-a")));
}

TEST(PairPlan, RejectsBadRequests) {
  PairPlanRequest rq;
  rq.pairs = "reference";
  rq.reference = 6;
  EXPECT_THAT([&] { plan_pairs(rq, kTimes, kKinds); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("--reference 6: the trajectory has frames 0..5")));
  PairPlanRequest bad;
  bad.frames = "odd";
  EXPECT_THROW(plan_pairs(bad, kTimes, kKinds), std::invalid_argument);
  PairPlanRequest foreign;
  foreign.frames = "log";
  EXPECT_THAT([&] { plan_pairs(foreign, {0.0, 1.0}, {0, 0}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("use --frames all")));
  EXPECT_THAT([&] { plan_pairs({}, {0.0}, {0}); }, ThrowsMessage<std::invalid_argument>(HasSubstr("no frame pairs")));
}
