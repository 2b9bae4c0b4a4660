#include "hitmap/common/Pose2.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hitmap/common/Rng.h"

namespace {

using hitmap::PointTransform2;
using hitmap::Pose2;
using hitmap::Vec2;

TEST(Pose2, ComposesInvertsAndMapsPointsAsARigidTransform) {
  const Pose2 T_A_B(1.0, 2.0, M_PI / 2.0);
  const Vec2 p_A = T_A_B * Vec2(1.0, 0.0);  // B's x axis is A's y axis
  EXPECT_NEAR(p_A.x(), 1.0, 1e-12);
  EXPECT_NEAR(p_A.y(), 3.0, 1e-12);
  const Pose2 I = T_A_B * T_A_B.inverse();
  EXPECT_NEAR(I.x, 0.0, 1e-12);
  EXPECT_NEAR(I.y, 0.0, 1e-12);
  EXPECT_NEAR(I.yaw, 0.0, 1e-12);
  // Yaw stays in [-pi, pi).
  EXPECT_NEAR((Pose2(0.0, 0.0, 3.0) * Pose2(0.0, 0.0, 3.0)).yaw, 6.0 - 2.0 * M_PI, 1e-12);
}

// Pose2 * p is PointTransform2's formula, so the check is against the rotation written out here: the same arithmetic
// as Pose2's before PointTransform2, hence the same trajectories.
TEST(PointTransform2, GivesTheRotationAndTranslationBitForBit) {
  const std::uint64_t seed = 11;
  SCOPED_TRACE("seed " + std::to_string(seed));
  hitmap::Rng rng(seed);
  for (int trial = 0; trial < 1000; ++trial) {
    const Pose2 T(rng.uniform(-100.0, 100.0), rng.uniform(-100.0, 100.0), rng.uniform(-M_PI, M_PI));
    const PointTransform2 apply(T);
    const Vec2 p(rng.uniform(-50.0, 50.0), rng.uniform(-50.0, 50.0));
    const double c = std::cos(T.yaw), s = std::sin(T.yaw);
    const Vec2 expected(T.x + c * p.x() - s * p.y(), T.y + s * p.x() + c * p.y()), got = apply(p), via_pose = T * p;
    ASSERT_EQ(got.x(), expected.x()) << "trial " << trial;  // exact: the same arithmetic
    ASSERT_EQ(got.y(), expected.y()) << "trial " << trial;
    ASSERT_EQ(via_pose.x(), expected.x()) << "trial " << trial;
    ASSERT_EQ(via_pose.y(), expected.y()) << "trial " << trial;
    // And a rigid motion: distances from the origin kept.
    ASSERT_NEAR((got - T.translation()).norm(), p.norm(), 1e-9) << "trial " << trial;
  }
}

}  // namespace
