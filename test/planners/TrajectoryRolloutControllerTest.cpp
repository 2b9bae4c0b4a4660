#include "hitmap/planners/controller/TrajectoryRolloutController.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "hitmap/common/Error.h"
#include "support/ControllerDrive.h"

using hitmap::Pose2;
using hitmap::Vec2;
using hitmap::map::CellClass;
using hitmap::planners::PurePursuitController;
using hitmap::planners::TrajectoryRolloutController;
using Status = TrajectoryRolloutController::Status;

namespace {

constexpr double kFrameS = 0.5;  // the episode's frame period (DESIGN 5.2)

using hitmap::test::controllerWindow;

TrajectoryRolloutController defaultController() {
  return TrajectoryRolloutController(PurePursuitController::Params{}, TrajectoryRolloutController::Params{});
}

using Drive = hitmap::test::ControllerDrive;

Drive drive(const TrajectoryRolloutController& c, Pose2 pose, const std::vector<Vec2>& path,
            const hitmap::map::OccupancyGrid& map, int max_frames) {
  const PurePursuitController::Params limits;
  return hitmap::test::drive(c, pose, path, map, max_frames, limits.max_linear_mps, limits.max_angular_rps, kFrameS);
}

const auto kOpen = [](int, int) { return CellClass::Traversable; };
// A wall across x = 1 m (global cells gx = 10, centres at 1.05 m).
const auto kWallAtOneMetre = [](int gx, int) { return gx == 10 ? CellClass::NonTraversable : CellClass::Traversable; };

}  // namespace

TEST(TrajectoryRolloutController, DrivesAStraightPathStraightAtFullSpeed) {
  const auto map = controllerWindow(kOpen);
  const auto c = defaultController();
  const auto first = c.compute(Pose2(0.0, 0.0, 0.0), {{0.0, 0.0}, {3.0, 0.0}}, map);
  EXPECT_EQ(first.status, Status::Following);
  // The fastest straight rollout ends nearest the local goal, on the path: no other sample costs less.
  EXPECT_DOUBLE_EQ(first.v_mps, 0.26);
  EXPECT_EQ(first.w_rps, 0.0);
  const Drive r = drive(c, Pose2(0.0, 0.0, 0.0), {{0.0, 0.0}, {3.0, 0.0}}, map, 100);
  ASSERT_EQ(r.last, Status::Reached);
  EXPECT_LT((r.poses.back().translation() - Vec2(3.0, 0.0)).norm(), PurePursuitController::Params{}.goal_tolerance_m);
  EXPECT_LE(r.frames, 26);  // 3 m at 0.26 m/s in 0.5 s frames: 23 frames, then the slow samples close in
  for (const Pose2& p : r.poses) EXPECT_LT(std::abs(p.y), 1e-9);
}

TEST(TrajectoryRolloutController, TurnsOnTheSpotTowardsAPathBehindAndThenFollowsIt) {
  const auto map = controllerWindow(kOpen);
  const auto c = defaultController();
  // The path leads west: every forward rollout ends farther from the path or the local goal than the robot stands,
  // so it turns on the spot, the same way every frame (towards the headings whose rollouts close in), until it
  // faces west; then it drives.
  const std::vector<Vec2> path{{0.0, 0.0}, {-2.0, 0.0}};
  const auto cmd = c.compute(Pose2(0.0, 0.0, 0.0), path, map);
  EXPECT_EQ(cmd.status, Status::Following);
  EXPECT_EQ(cmd.v_mps, 0.0);
  EXPECT_GT(std::abs(cmd.w_rps), 0.0);
  const Drive r = drive(c, Pose2(0.0, 0.0, 0.0), path, map, 100);
  EXPECT_EQ(r.last, Status::Reached) << "after " << r.frames << " frames";
  int turning = 0;
  for (std::size_t i = 1; i < r.poses.size() && r.poses[i].translation() == r.poses[0].translation(); ++i) ++turning;
  EXPECT_GT(turning, 0);
  EXPECT_LE(turning, 3);  // pi at up to 1.8 rad/s in 0.5 s frames: 4 frames at most, no rocking
  for (std::size_t i = 2; i <= static_cast<std::size_t>(turning); ++i)
    EXPECT_GT(hitmap::wrapAngle(r.poses[i].yaw - r.poses[i - 1].yaw) * cmd.w_rps, 0.0) << "frame " << i;
}

TEST(TrajectoryRolloutController, TakesACorridorCornerWithoutLeavingFreeSpace) {
  // An L-shaped corridor 1.2 m wide: east along y = 0, then north along x = 2.5; walls everywhere else.
  const auto map = controllerWindow([](int gx, int gy) {
    const bool east = gy >= -6 && gy < 6 && gx >= -20 && gx < 31;
    const bool north = gx >= 19 && gx < 31 && gy >= -6 && gy < 40;
    return east || north ? CellClass::Traversable : CellClass::NonTraversable;
  });
  const auto c = defaultController();
  const Drive r = drive(c, Pose2(0.0, 0.0, 0.0), {{0.0, 0.0}, {2.5, 0.0}, {2.5, 3.0}}, map, 200);
  ASSERT_EQ(r.last, Status::Reached) << "after " << r.frames << " frames";
  for (const Pose2& p : r.poses) EXPECT_TRUE(map.isFree(p.translation())) << p.x << ", " << p.y;
}

TEST(TrajectoryRolloutController, TurnsBackThroughADoorWithoutRocking) {
  // A wall along y in [0, 0.3) m with a 0.8 m door (x in [-0.4, 0.4)); the robot stands just north of it facing
  // north-east, and the path leads back south through the door (gem_costmap in `rooms` asked this). The turn keeps
  // one sense until the robot faces a heading whose rollouts close in, then it drives through.
  const auto map = controllerWindow([](int gx, int gy) {
    return gy >= 0 && gy < 3 && (gx < -4 || gx >= 4) ? CellClass::NonTraversable : CellClass::Traversable;
  });
  const auto c = defaultController();
  const Pose2 start(0.0, 0.45, 1.0);
  ASSERT_TRUE(map.isFree(start.translation()));
  const std::vector<Vec2> path{{0.0, 0.45}, {0.0, -1.0}, {1.5, -1.5}};
  const Drive r = drive(c, start, path, map, 100);
  ASSERT_EQ(r.last, Status::Reached) << "after " << r.frames << " frames";
  for (const Pose2& p : r.poses) EXPECT_TRUE(map.isFree(p.translation())) << p.x << ", " << p.y;
  double sense = 0.0;  // of the turn on the spot, until the robot first moves
  for (std::size_t i = 1; i < r.poses.size() && r.poses[i].translation() == start.translation(); ++i) {
    const double turn = hitmap::wrapAngle(r.poses[i].yaw - r.poses[i - 1].yaw);
    if (sense == 0.0) sense = turn;
    EXPECT_GT(turn * sense, 0.0) << "the turn changed its sense at frame " << i;
  }
  EXPECT_NE(sense, 0.0);  // it did turn on the spot first
}

TEST(TrajectoryRolloutController, CutsAPathThroughAnObstacleAndStopsShortOfIt) {
  const auto map = controllerWindow(kWallAtOneMetre);
  const auto c = defaultController();
  const Drive r = drive(c, Pose2(0.0, 0.0, 0.0), {{0.0, 0.0}, {3.0, 0.0}}, map, 40);
  EXPECT_EQ(r.last, Status::Reached);
  EXPECT_TRUE(r.cut);
  EXPECT_LT(r.cut_at.x(), 1.0 - 0.2 + 1e-9);  // before the wall's inflated margin
  EXPECT_GT(r.cut_at.x(), 0.5);
  for (const Pose2& p : r.poses) EXPECT_TRUE(map.isFree(p.translation())) << p.x;
}

TEST(TrajectoryRolloutController, BacksUpWhenNoRolloutEndsWhereTheGoalFieldReaches) {
  // The wall closes the window from side to side and the path runs through it (no cut: strict mask everywhere).
  // No cell on the robot's side is reachable from the local goal, so every rollout and the turn are refused: the
  // robot backs up slowly (base_local_planner's escape) and says Blocked; with escape_vel_mps 0 it turns on the spot.
  const auto map = controllerWindow(kWallAtOneMetre);
  PurePursuitController::Params checks;
  checks.cautious = false;
  TrajectoryRolloutController::Params params;
  const TrajectoryRolloutController c(checks, params);
  const Pose2 start(0.5, 0.0, 0.0);
  const auto back = c.compute(start, {{0.5, 0.0}, {3.0, 0.0}}, map);
  EXPECT_EQ(back.status, Status::Blocked);
  EXPECT_DOUBLE_EQ(back.v_mps, params.escape_vel_mps);
  EXPECT_EQ(back.w_rps, 0.0);
  params.escape_vel_mps = 0.0;
  const TrajectoryRolloutController no_escape(checks, params);
  const auto turn = no_escape.compute(start, {{0.5, 0.0}, {3.0, 0.0}}, map);
  EXPECT_EQ(turn.status, Status::Blocked);
  EXPECT_EQ(turn.v_mps, 0.0);
  EXPECT_DOUBLE_EQ(std::abs(turn.w_rps), std::max(params.min_in_place_vel_theta_rps, checks.blocked_turn_rps));
}

TEST(TrajectoryRolloutController, OccupancyCostIsCostmap2dsInflation) {
  // One obstacle cell centred at (1.05, 0.05); the map's robot radius is 0.2 m.
  const auto map = controllerWindow(
      [](int gx, int gy) { return gx == 10 && gy == 0 ? CellClass::NonTraversable : CellClass::Traversable; });
  const auto c = defaultController();
  EXPECT_EQ(c.occupancyCost(map, Vec2(0.0, 0.05)), 0.0);                              // 1.05 m: beyond 0.55 m
  EXPECT_EQ(c.occupancyCost(map, Vec2(0.95, 0.05)), 253.0);                           // 0.1 m: inscribed
  EXPECT_NEAR(c.occupancyCost(map, Vec2(0.75, 0.05)), 252.0 * std::exp(-1.0), 1e-9);  // 0.3 m: 252 e^-(10 * 0.1)
}

TEST(TrajectoryRolloutController, ReportsNoPathAndReachedAndRefusesBadParams) {
  const auto map = controllerWindow(kOpen);
  const auto c = defaultController();
  EXPECT_EQ(c.compute(Pose2(), {}, map).status, Status::NoPath);
  const auto at = c.compute(Pose2(1.0, 1.0, 0.0), {{0.0, 0.0}, {1.05, 1.0}}, map);
  EXPECT_EQ(at.status, Status::Reached);
  EXPECT_EQ(at.v_mps, 0.0);
  EXPECT_EQ(at.w_rps, 0.0);
  const auto refused = [](TrajectoryRolloutController::Params p, const std::string& key) {
    try {
      TrajectoryRolloutController x(PurePursuitController::Params{}, p);
      ADD_FAILURE() << key << " accepted";
    } catch (const hitmap::Error& err) {
      EXPECT_NE(std::string(err.what()).find(key), std::string::npos) << err.what();
    }
  };
  TrajectoryRolloutController::Params bad;
  bad.vtheta_samples = 1;
  refused(bad, "vtheta_samples");
  bad = {};
  bad.min_vel_x_mps = 0.5;  // above the speed limit, 0.26 m/s
  refused(bad, "min_vel_x_mps");
  bad = {};
  bad.escape_vel_mps = 0.1;  // forward
  refused(bad, "escape_vel_mps");
  bad = {};
  bad.sim_time_s = std::nan("");
  refused(bad, "sim_time_s");
}
