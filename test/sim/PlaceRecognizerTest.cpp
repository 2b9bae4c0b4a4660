#include "hitmap/sim/PlaceRecognizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hitmap/common/Error.h"

using hitmap::Pose2;
using hitmap::sim::PlaceRecognizer;

namespace {

// Keyframes of submaps 0..9, one every 3 m along x, heading alternating.
PlaceRecognizer lineOfKeyframes(const PlaceRecognizer::Params& params, std::uint64_t seed = 1) {
  PlaceRecognizer pr(params, seed);
  for (int i = 0; i < 10; ++i) pr.addKeyframe(i, Pose2(3.0 * i, 0.0, i % 2 ? 0.5 : -0.5));
  return pr;
}

}  // namespace

TEST(PlaceRecognizer, NearestEligibleKeyframeWithExactRelativePose) {
  PlaceRecognizer pr = lineOfKeyframes({});
  const Pose2 robot(10.0, 1.0, 2.0);  // nearest keyframe: submap 3 at (9, 0)
  const auto c = pr.query(12, robot);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->submap_id, 3);
  EXPECT_NEAR(c->distance_m, std::sqrt(2.0), 1e-12);
  const Pose2 expected = Pose2(9.0, 0.0, 0.5).inverse() * robot;
  EXPECT_NEAR(c->T_K_B.x, expected.x, 1e-12);
  EXPECT_NEAR(c->T_K_B.y, expected.y, 1e-12);
  EXPECT_NEAR(c->T_K_B.yaw, expected.yaw, 1e-12);
  // Composing back gives the robot's true pose.
  const Pose2 back = Pose2(9.0, 0.0, 0.5) * c->T_K_B;
  EXPECT_NEAR(back.x, robot.x, 1e-12);
  EXPECT_NEAR(back.y, robot.y, 1e-12);
}

TEST(PlaceRecognizer, ForgetsTheKeyframesOfARemovedSubmap) {
  PlaceRecognizer pr = lineOfKeyframes({});
  pr.addKeyframe(3, Pose2(10.0, 2.0, 0.0));  // submap 3's second keyframe
  ASSERT_EQ(pr.keyframeCount(), 11u);
  pr.removeKeyframes(3);   // both go
  pr.removeKeyframes(42);  // unknown: ignored
  EXPECT_EQ(pr.keyframeCount(), 9u);
  // At (10, 1) submap 3's keyframes were nearest; now submap 4's at (12, 0) is.
  const auto c = pr.query(12, Pose2(10.0, 1.0, 2.0));
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->submap_id, 4);
  EXPECT_NEAR(c->distance_m, std::sqrt(5.0), 1e-12);
}

TEST(PlaceRecognizer, RecentSubmapsAreNeverCandidates) {
  PlaceRecognizer pr = lineOfKeyframes({});  // exclude_recent = 2
  // Standing on submap 9's keyframe while building submap 10: ids 10 and 9 are the last two, so the
  // nearest eligible keyframe is submap 8's, 3 m away.
  auto c = pr.query(10, Pose2(27.0, 0.0, 0.0));
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->submap_id, 8);
  EXPECT_NEAR(c->distance_m, 3.0, 1e-12);
  // While building submap 9 (and 8 the previous one), the nearest eligible is 7, 6 m away: out of radius.
  EXPECT_FALSE(pr.query(9, Pose2(27.0, 0.0, 0.0)).has_value());
  // With no exclusion the current submap's own keyframe is a candidate.
  PlaceRecognizer::Params all;
  all.exclude_recent = 0;
  PlaceRecognizer pr0 = lineOfKeyframes(all);
  c = pr0.query(9, Pose2(27.0, 0.0, 0.0));
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->submap_id, 9);
  EXPECT_EQ(c->distance_m, 0.0);
}

TEST(PlaceRecognizer, FiresWithinRadiusOnly) {
  PlaceRecognizer::Params params;
  params.radius_m = 5.0;
  PlaceRecognizer pr(params, 1);
  pr.addKeyframe(0, Pose2(0.0, 0.0, 0.0));
  EXPECT_TRUE(pr.query(5, Pose2(3.0, 4.0, 0.0)).has_value());  // exactly 5 m: within
  EXPECT_FALSE(pr.query(5, Pose2(3.0, 4.0001, 0.0)).has_value());
  EXPECT_FALSE(PlaceRecognizer(params, 1).query(5, Pose2(0.0, 0.0, 0.0)).has_value());  // no keyframes
  // It knows nothing of walls: a keyframe on the far side of any wall 1 m away is found all the same.
  pr.addKeyframe(1, Pose2(0.0, 10.0, 0.0));
  const auto c = pr.query(5, Pose2(0.0, 9.0, 0.0));
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->submap_id, 1);
}

TEST(PlaceRecognizer, MeasuredRelativePoseNoiseMatchesParams) {
  PlaceRecognizer::Params params;
  params.xy_noise_m = 0.1;
  params.yaw_noise_rad = 0.05;
  const std::uint64_t seed = 31;
  SCOPED_TRACE("seed " + std::to_string(seed));
  PlaceRecognizer pr(params, seed);
  const Pose2 keyframe(2.0, -1.0, 0.7), robot(4.0, 0.5, -0.4);
  pr.addKeyframe(0, keyframe);
  const Pose2 truth = keyframe.inverse() * robot;
  const int n = 20000;
  double sx = 0, sx2 = 0, sy2 = 0, syaw2 = 0;
  for (int i = 0; i < n; ++i) {
    const auto c = pr.query(10, robot);
    ASSERT_TRUE(c.has_value());
    EXPECT_NEAR(c->distance_m, std::hypot(2.0, 1.5), 1e-12);  // the true distance, never noisy
    const double ex = c->T_K_B.x - truth.x, ey = c->T_K_B.y - truth.y;
    const double eyaw = hitmap::wrapAngle(c->T_K_B.yaw - truth.yaw);
    sx += ex;
    sx2 += ex * ex;
    sy2 += ey * ey;
    syaw2 += eyaw * eyaw;
  }
  EXPECT_NEAR(sx / n, 0.0, 4.0 * 0.1 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sx2 / n), 0.1, 0.1 * 0.03);
  EXPECT_NEAR(std::sqrt(sy2 / n), 0.1, 0.1 * 0.03);
  EXPECT_NEAR(std::sqrt(syaw2 / n), 0.05, 0.05 * 0.03);
  // Seeded: the same seed repeats the same measurements.
  PlaceRecognizer a(params, 5), b(params, 5);
  a.addKeyframe(0, keyframe);
  b.addKeyframe(0, keyframe);
  EXPECT_EQ(a.query(10, robot)->T_K_B.x, b.query(10, robot)->T_K_B.x);
}

TEST(PlaceRecognizer, RejectsBadInputNamingIt) {
  auto messageOf = [](const PlaceRecognizer::Params& p) -> std::string {
    try {
      PlaceRecognizer pr(p, 1);
    } catch (const hitmap::Error& e) {
      return e.what();
    }
    return "";
  };
  PlaceRecognizer::Params p;
  p.radius_m = 0.0;
  EXPECT_NE(messageOf(p).find("PlaceRecognizer: radius_m"), std::string::npos) << messageOf(p);
  p = {};
  p.exclude_recent = -1;
  EXPECT_NE(messageOf(p).find("PlaceRecognizer: exclude_recent"), std::string::npos) << messageOf(p);
  p = {};
  p.xy_noise_m = -1.0;
  EXPECT_NE(messageOf(p).find("PlaceRecognizer: xy_noise_m"), std::string::npos) << messageOf(p);
  p = {};
  p.yaw_noise_rad = NAN;
  EXPECT_NE(messageOf(p).find("PlaceRecognizer: yaw_noise_rad"), std::string::npos) << messageOf(p);
  PlaceRecognizer pr({}, 1);
  try {
    pr.addKeyframe(4, Pose2(NAN, 0.0, 0.0));
    FAIL() << "NaN keyframe accepted";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("keyframe pose of submap 4"), std::string::npos) << e.what();
  }
}
