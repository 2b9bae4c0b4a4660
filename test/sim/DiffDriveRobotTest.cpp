#include "hitmap/sim/DiffDriveRobot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hitmap/common/Error.h"

using hitmap::Pose2;
using hitmap::Vec2;
using hitmap::sim::DiffDriveRobot;
using hitmap::world::World;

namespace {

World flatWorld() { return World("flat", "test", -10.0, -10.0, 400, 400, 0.05); }

void expectPose(const Pose2& actual, const Pose2& expected, double tol) {
  EXPECT_NEAR(actual.x, expected.x, tol);
  EXPECT_NEAR(actual.y, expected.y, tol);
  EXPECT_NEAR(hitmap::wrapAngle(actual.yaw - expected.yaw), 0.0, tol);
}

}  // namespace

TEST(DiffDriveRobot, StraightMotionEndsAtTheAnalyticPose) {
  const World w = flatWorld();
  DiffDriveRobot robot(w, Pose2(1.0, 2.0, 0.3), {});
  const auto r = robot.move(0.2, 0.0, 3.0);
  EXPECT_FALSE(r.collided);
  expectPose(robot.pose(), Pose2(1.0 + 0.6 * std::cos(0.3), 2.0 + 0.6 * std::sin(0.3), 0.3), 1e-12);
  expectPose(r.delta, Pose2(0.6, 0.0, 0.0), 1e-12);
  EXPECT_NEAR(r.distance_m, 0.6, 1e-12);
  // Backwards.
  robot.move(-0.1, 0.0, 2.0);
  expectPose(robot.pose(), Pose2(1.0 + 0.4 * std::cos(0.3), 2.0 + 0.4 * std::sin(0.3), 0.3), 1e-12);
}

TEST(DiffDriveRobot, ArcMotionEndsAtTheAnalyticPose) {
  const World w = flatWorld();
  DiffDriveRobot robot(w, Pose2(-1.0, 0.5, -0.4), {});
  const double v = 0.2, om = 0.5, dt = 2.0;  // radius 0.4 m, turning 1 rad
  const auto r = robot.move(v, om, dt);
  EXPECT_FALSE(r.collided);
  const Pose2 delta(0.4 * std::sin(1.0), 0.4 * (1.0 - std::cos(1.0)), 1.0);
  expectPose(r.delta, delta, 1e-9);
  expectPose(robot.pose(), Pose2(-1.0, 0.5, -0.4) * delta, 1e-9);
  EXPECT_NEAR(r.distance_m, v * dt, 1e-12);
  // A full circle in many short moves comes back to the start.
  DiffDriveRobot circle(w, Pose2(0.0, 0.0, 0.0), {});
  for (int i = 0; i < 100; ++i) circle.move(0.1, 0.5, 4.0 * M_PI / 100.0);
  expectPose(circle.pose(), Pose2(0.0, 0.0, 0.0), 1e-9);
  // Turning on the spot: the position stays.
  DiffDriveRobot spin(w, Pose2(3.0, -2.0, 0.0), {});
  const auto s = spin.move(0.0, -1.0, 1.5);
  expectPose(spin.pose(), Pose2(3.0, -2.0, -1.5), 1e-12);
  EXPECT_EQ(s.distance_m, 0.0);
}

TEST(DiffDriveRobot, VelocityLimitsClamp) {
  const World w = flatWorld();
  DiffDriveRobot robot(w, Pose2(0.0, 0.0, 0.0), {});
  robot.move(5.0, 0.0, 1.0);  // 0.26 m/s at most
  expectPose(robot.pose(), Pose2(0.26, 0.0, 0.0), 1e-12);
  robot.move(-5.0, 0.0, 1.0);
  expectPose(robot.pose(), Pose2(0.0, 0.0, 0.0), 1e-12);
  robot.move(0.0, 10.0, 0.5);  // 1.8 rad/s at most
  expectPose(robot.pose(), Pose2(0.0, 0.0, 0.9), 1e-12);
  robot.move(0.0, -10.0, 0.5);
  expectPose(robot.pose(), Pose2(0.0, 0.0, 0.0), 1e-12);
}

TEST(DiffDriveRobot, DrivingIntoAWallStopsBeforeItAndReportsTheCollision) {
  World w = flatWorld();
  for (int iy = 0; iy < w.sizeY(); ++iy)
    for (int ix = 240; ix < 244; ++ix) w.setCell(ix, iy, 0.0f, 0.5f);  // face at x = 2.0
  const DiffDriveRobot::Params params;
  for (const double yaw : {0.0, 0.6}) {  // head-on and at an angle
    SCOPED_TRACE("yaw " + std::to_string(yaw));
    DiffDriveRobot robot(w, Pose2(0.0, 0.0, yaw), params);
    DiffDriveRobot::MoveResult r;
    int moves = 0;
    while (!r.collided && moves < 200) {
      r = robot.move(0.26, 0.0, 0.5);
      ++moves;
    }
    ASSERT_TRUE(r.collided);
    EXPECT_FALSE(robot.collidesAt(robot.pose()));  // never ends inside a blocked cell
    // The disc stops short of the face, within one collision sub-step of touching it.
    const double gap = 2.0 - (robot.pose().x + params.radius_m);
    EXPECT_GE(gap, 0.0);
    EXPECT_LE(gap, params.max_substep_m * std::cos(yaw) + 1e-9);
    // Further commands into the wall do not move it.
    const Pose2 stopped = robot.pose();
    const auto again = robot.move(0.26, 0.0, 1.0);
    EXPECT_TRUE(again.collided);
    EXPECT_EQ(again.distance_m, 0.0);
    expectPose(robot.pose(), stopped, 0.0);
    // Backing away is free.
    EXPECT_FALSE(robot.move(-0.2, 0.0, 1.0).collided);
  }
}

TEST(DiffDriveRobot, StepLowerThanTheLimitIsDrivenOver) {
  World w = flatWorld();
  for (int iy = 0; iy < w.sizeY(); ++iy)
    for (int ix = 240; ix < 244; ++ix) w.setCell(ix, iy, 0.0f, 0.04f);  // below the 0.05 m step
  DiffDriveRobot robot(w, Pose2(0.0, 0.0, 0.0), {});
  const auto r = robot.move(0.26, 0.0, 15.0);
  EXPECT_FALSE(r.collided);
  EXPECT_NEAR(robot.pose().x, 3.9, 1e-9);
}

TEST(DiffDriveRobot, RejectsBadInput) {
  const World w = flatWorld();
  DiffDriveRobot::Params p;
  p.radius_m = 0.0;
  EXPECT_THROW(DiffDriveRobot(w, Pose2(), p), hitmap::Error);
  EXPECT_THROW(DiffDriveRobot(w, Pose2(NAN, 0.0, 0.0), DiffDriveRobot::Params{}), hitmap::Error);
  DiffDriveRobot robot(w, Pose2(), {});
  try {
    robot.move(0.1, 0.0, -1.0);
    FAIL() << "negative dt accepted";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("dt"), std::string::npos) << e.what();
  }
  EXPECT_THROW(robot.move(NAN, 0.0, 1.0), hitmap::Error);
}

TEST(DiffDriveRobot, RefusesAStartInCollisionAndEndlessMoves) {
  World w = flatWorld();
  w.raiseDisc(Vec2(1.0, 1.0), 0.3, 1.0f);
  try {
    DiffDriveRobot robot(w, Pose2(1.0, 1.0, 0.0), {});
    FAIL() << "a start inside an obstacle was accepted";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("start pose (1.000000, 1.000000) is in collision with flat"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(DiffDriveRobot(w, Pose2(9.9, 0.0, 0.0), DiffDriveRobot::Params{}), hitmap::Error);  // off the map
  DiffDriveRobot robot(w, Pose2(), {});
  EXPECT_THROW(robot.move(0.2, 0.0, 1e12), hitmap::Error);  // sub-step count would overflow
}
