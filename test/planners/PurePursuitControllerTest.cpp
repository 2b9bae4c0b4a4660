#include "hitmap/planners/controller/PurePursuitController.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "hitmap/common/Error.h"
#include "support/ControllerDrive.h"
#include "support/OccupancyMaps.h"

using hitmap::Pose2;
using hitmap::Vec2;
using hitmap::Vec2i;
using hitmap::map::CellClass;
using hitmap::planners::PurePursuitController;
using Status = PurePursuitController::Status;

namespace {

constexpr double kRes = 0.1, kFrameS = 0.5;  // the episode's frame period (DESIGN 5.2)

using hitmap::test::controllerWindow;

// The controller driven frame by frame, its limits checked on every command.
hitmap::test::ControllerDrive drive(const PurePursuitController& c, Pose2 pose, const std::vector<Vec2>& path,
                                    const hitmap::map::OccupancyGrid& map, int max_frames) {
  return hitmap::test::drive(c, pose, path, map, max_frames, c.params().max_linear_mps, c.params().max_angular_rps,
                             kFrameS);
}

}  // namespace

TEST(PurePursuitController, FollowsAStraightPathToItsEndAtFullSpeed) {
  const auto map = controllerWindow([](int, int) { return CellClass::Traversable; });
  const PurePursuitController c(PurePursuitController::Params{});
  const hitmap::test::ControllerDrive e = drive(c, Pose2(0.0, 0.0, 0.0), {{0.0, 0.0}, {3.0, 0.0}}, map, 100);
  ASSERT_EQ(e.last, Status::Reached);
  EXPECT_LT((e.poses.back().translation() - Vec2(3.0, 0.0)).norm(), c.params().goal_tolerance_m + 1e-9);
  // 3 m at 0.26 m/s in 0.5 s frames: 23 frames, plus a few to slow down for the goal.
  EXPECT_LE(e.frames, 30);
  for (const Pose2& p : e.poses) EXPECT_LT(std::abs(p.y), 1e-9);
}

TEST(PurePursuitController, TakesACorridorCornerWithoutLeavingFreeSpace) {
  // An L-shaped corridor 1.2 m wide: east along y = 0, then north along x = 2.5; walls everywhere else.
  const auto map = controllerWindow([](int gx, int gy) {
    const bool east = gy >= -6 && gy < 6 && gx >= -20 && gx < 31;
    const bool north = gx >= 19 && gx < 31 && gy >= -6 && gy < 40;
    return east || north ? CellClass::Traversable : CellClass::NonTraversable;
  });
  const PurePursuitController c(PurePursuitController::Params{});
  const hitmap::test::ControllerDrive e =
      drive(c, Pose2(0.0, 0.0, 0.0), {{0.0, 0.0}, {2.5, 0.0}, {2.5, 3.0}}, map, 200);
  ASSERT_EQ(e.last, Status::Reached) << "after " << e.frames << " frames";
  for (const Pose2& p : e.poses) {
    // Every frame's pose keeps the robot's centre on free cells (the arcs between were checked by the controller).
    EXPECT_TRUE(map.isFree(p.translation())) << p.x << ", " << p.y;
  }
  EXPECT_LE(e.frames, 60);
}

TEST(PurePursuitController, FollowsAPathThatBendsWithinTheLookaheadInsteadOfTurningIntoTheCorner) {
  // A block west of and below the robot (cells x < -0.2, y < 0.1; inflated by 0.2 m); the path goes 0.3 m north,
  // then west along y = 0.35 over the block. The full lookahead point lies on the west leg, 0.93 rad off the
  // heading: turning to it faces the block's corner, where every arc clips the margin (seen in a TurtleBot3
  // arena, the robot rocking there for good). The nearer lookahead points lie ahead, up the first leg.
  const auto map = controllerWindow([](int gx, int gy) {
    return gx >= -15 && gx <= -3 && gy >= -10 && gy <= 0 ? CellClass::NonTraversable : CellClass::Traversable;
  });
  const PurePursuitController c(PurePursuitController::Params{});
  const std::vector<Vec2> path{{0.05, 0.05}, {0.05, 0.35}, {-1.50, 0.35}};
  ASSERT_TRUE(map.isFree(path[0]));
  const auto first = c.compute(Pose2(0.05, 0.05, M_PI / 2), path, map);
  EXPECT_EQ(first.status, Status::Following);
  EXPECT_GT(first.v_mps, 0.0);  // drives to the bend rather than turning on the spot
  const hitmap::test::ControllerDrive e = drive(c, Pose2(0.05, 0.05, M_PI / 2), path, map, 60);
  ASSERT_EQ(e.last, Status::Reached) << "after " << e.frames << " frames";
  EXPECT_FALSE(e.cut);
  for (const Pose2& p : e.poses) EXPECT_TRUE(map.isFree(p.translation())) << p.x << ", " << p.y;
}

TEST(PurePursuitController, TurnsOnTheSpotWhenThePathIsBehind) {
  const auto map = controllerWindow([](int, int) { return CellClass::Traversable; });
  const PurePursuitController c(PurePursuitController::Params{});
  const auto cmd = c.compute(Pose2(0.0, 0.0, 0.0), {{0.0, 0.0}, {-2.0, 0.1}}, map);
  EXPECT_EQ(cmd.status, Status::Following);
  EXPECT_EQ(cmd.v_mps, 0.0);
  EXPECT_DOUBLE_EQ(std::abs(cmd.w_rps), c.params().max_angular_rps);
  const hitmap::test::ControllerDrive e = drive(c, Pose2(0.0, 0.0, 0.0), {{0.0, 0.0}, {-2.0, 0.1}}, map, 100);
  EXPECT_EQ(e.last, Status::Reached);
}

TEST(PurePursuitController, CutsAPathThroughAnObstacleAndStopsShortOfIt) {
  // A wall across x = 1 m: the path runs straight through it. The cautious controller cuts the path where it
  // leaves free space (the inflated wall), drives to the cut and reports Reached with `cut` set.
  const auto map =
      controllerWindow([](int gx, int) { return gx == 10 ? CellClass::NonTraversable : CellClass::Traversable; });
  const PurePursuitController c(PurePursuitController::Params{});
  const hitmap::test::ControllerDrive e = drive(c, Pose2(0.0, 0.0, 0.0), {{0.0, 0.0}, {3.0, 0.0}}, map, 40);
  EXPECT_EQ(e.last, Status::Reached);
  EXPECT_TRUE(e.cut);
  // The cut lies before the wall's inflated margin (the wall cell starts at 1.0 m, the robot radius is 0.2 m).
  EXPECT_LT(e.cut_at.x(), 1.0 - 0.2 + 1e-9);
  EXPECT_GT(e.cut_at.x(), 0.5);
  for (const Pose2& p : e.poses) EXPECT_TRUE(map.isFree(p.translation())) << p.x;
  EXPECT_LT(e.poses.back().x, 1.0 - 0.2);
  EXPECT_GT(e.poses.back().x, 0.3);
}

TEST(PurePursuitController, RefusesToDriveIntoAnObstacleAndSaysBlockedWithoutCutting) {
  // The same wall with the cut off (strict mask everywhere): the clearance check alone stops the robot.
  const auto map =
      controllerWindow([](int gx, int) { return gx == 10 ? CellClass::NonTraversable : CellClass::Traversable; });
  PurePursuitController::Params params;
  params.cautious = false;
  const PurePursuitController c(params);
  const hitmap::test::ControllerDrive e = drive(c, Pose2(0.0, 0.0, 0.0), {{0.0, 0.0}, {3.0, 0.0}}, map, 40);
  EXPECT_EQ(e.last, Status::Blocked);
  for (const Pose2& p : e.poses) EXPECT_TRUE(map.isFree(p.translation())) << p.x;
  // It stops short of the inflated wall (0.2 m radius + the checked horizon), not in it.
  EXPECT_LT(e.poses.back().x, 1.0 - 0.2);
  EXPECT_GT(e.poses.back().x, 0.3);
}

TEST(PurePursuitController, LeavesTheInflatedMarginItStoppedIn) {
  // The same wall; the robot stands 0.15 m from it (inside the 0.2 m margin) facing away, the path leads away.
  const auto map =
      controllerWindow([](int gx, int) { return gx == 10 ? CellClass::NonTraversable : CellClass::Traversable; });
  const PurePursuitController c(PurePursuitController::Params{});
  const Pose2 start(0.85, 0.0, M_PI);
  ASSERT_FALSE(map.isFree(start.translation()));
  const auto cmd = c.compute(start, {{0.85, 0.0}, {-1.5, 0.0}}, map);
  EXPECT_EQ(cmd.status, Status::Following);
  EXPECT_GT(cmd.v_mps, 0.0);
  const hitmap::test::ControllerDrive e = drive(c, start, {{0.85, 0.0}, {-1.5, 0.0}}, map, 100);
  EXPECT_EQ(e.last, Status::Reached);
  // Towards the wall it would not move: the first step into the margin's far side is checked.
  const auto towards = c.compute(Pose2(0.7, 0.0, 0.0), {{0.7, 0.0}, {3.0, 0.0}}, map);
  EXPECT_LT(towards.v_mps * c.params().horizon_s, 0.1 + 1e-9);
}

TEST(PurePursuitController, SweepsUnknownCountsTheUnknownCellsTheDiscWouldNewlyCover) {
  // A 3 x 3 block of Unknown cells at x 1.0-1.3, y 0.0-0.3 and a lone Unknown cell (a gap in the floor hits) at
  // (-0.95, 0.05); the disc is the map's inflation radius, 0.27 m, over cell centres.
  const auto map = hitmap::test::makeMap(
      70, kRes, Vec2i(-25, -25),
      [](int gx, int gy) {
        const bool block = gx >= 10 && gx <= 12 && gy >= 0 && gy <= 2;
        return block || (gx == -10 && gy == 0) ? CellClass::Unknown : CellClass::Traversable;
      },
      0.27, /*unknown_hidden=*/false);
  using C = PurePursuitController;
  EXPECT_FALSE(C::sweepsUnknown(map, {0.5, 0.15}, {0.75, 0.15}));  // the nearest centre (1.05, 0.15) is 0.30 m away
  EXPECT_TRUE(C::sweepsUnknown(map, {0.5, 0.15}, {0.80, 0.15}));   // 0.25 m: the disc would cover it
  // Cells the disc covers where the robot stands do not count (the robot stands there without touching anything).
  EXPECT_FALSE(C::sweepsUnknown(map, {0.80, 0.15}, {0.80, 0.17}));
  EXPECT_TRUE(C::sweepsUnknown(map, {0.80, 0.15}, {0.90, 0.15}));    // but (1.15, 0.15) is new
  EXPECT_FALSE(C::sweepsUnknown(map, {-1.5, 0.05}, {-0.95, 0.05}));  // a lone gap does not stop the robot
  EXPECT_TRUE(C::sweepsUnknown(map, {4.0, 0.0}, {4.6, 0.0}));        // off the window
  // Diagonally off the block's corner cell (1.0-1.1, 0.0-0.1), 0.2703 m from its centre: the centres miss it, but a
  // 0.2 m body there reaches 0.1996 m from the corner (1.0, 0.0), into the cell's square.
  const Vec2 corner_near(1.05 - 0.2703 / std::sqrt(2.0), 0.05 - 0.2703 / std::sqrt(2.0));
  EXPECT_FALSE(C::sweepsUnknown(map, {0.5, -0.5}, corner_near));
  EXPECT_TRUE(C::sweepsUnknown(map, {0.5, -0.5}, corner_near, 0.2));
  EXPECT_FALSE(C::sweepsUnknown(map, {0.5, -0.5}, corner_near - Vec2(0.01, 0.01), 0.2));
}

TEST(PurePursuitController, DiscOverlapsObstacleMeasuresToTheCellSquaresNotTheirCentres) {
  // One NonTraversable cell, x 1.0-1.1, y 0.0-0.1 (its corner nearest the origin: (1.0, 0.0)), inflated by 0.27 m
  // over cell centres as `hitmap navigate` does for its 0.2 m robot.
  const auto map = hitmap::test::makeMap(
      70, kRes, Vec2i(-25, -25),
      [](int gx, int gy) { return gx == 10 && gy == 0 ? CellClass::NonTraversable : CellClass::Traversable; }, 0.27);
  using C = PurePursuitController;
  EXPECT_FALSE(C::discOverlapsObstacle(map, {0.79, 0.05}, 0.2));  // 0.21 m from its west face
  EXPECT_TRUE(C::discOverlapsObstacle(map, {0.81, 0.05}, 0.2));   // 0.19 m
  // The cell diagonal to it two cells off, x 0.8-0.9, y -0.2..-0.1: its centre is 0.283 m from the obstacle's, so
  // the mask calls it free, yet a disc at its corner (0.9, -0.1) comes 0.141 m from the obstacle's corner.
  EXPECT_TRUE(map.isFree({0.9 - 1e-6, -0.1 - 1e-6}));
  EXPECT_TRUE(C::discOverlapsObstacle(map, {0.9 - 1e-6, -0.1 - 1e-6}, 0.2));
  EXPECT_FALSE(C::discOverlapsObstacle(map, {0.85, -0.15}, 0.2));  // its centre: 0.212 m from the corner
  EXPECT_FALSE(C::discOverlapsObstacle(map, {9.0, 9.0}, 0.2));     // far off the window: nothing there
}

TEST(PurePursuitController, KeepingTheBodyOffObstaclesRefusesTheArcThatCutsACornerTheMaskLetsThrough) {
  // The same cell. Driving north along x = 0.89 from y -0.6 to -0.11, the centre stays on cells the mask calls free
  // (column 0.8-0.9 up to the diagonal cell, y -0.2..-0.1), but the 0.2 m disc comes 0.156 m from the obstacle's
  // corner at the end: a collision if the obstacle fills its cell. Along x = 0.7 the disc keeps 0.3 m off it.
  const auto map = hitmap::test::makeMap(
      70, kRes, Vec2i(-25, -25),
      [](int gx, int gy) { return gx == 10 && gy == 0 ? CellClass::NonTraversable : CellClass::Traversable; }, 0.27);
  PurePursuitController::Params p;
  const PurePursuitController mask_only(p);
  p.body_radius_m = 0.2;  // alone: the square test for obstacles stays off
  const PurePursuitController body_known(p);
  p.keep_body_off_obstacles = true;
  const PurePursuitController with_body(p);
  const double v = 0.1, t = 4.9;  // 0.49 m
  const Pose2 east(0.89, -0.6, M_PI / 2.0), west(0.7, -0.6, M_PI / 2.0);
  EXPECT_TRUE(mask_only.arcIsFree(east, v, 0.0, t, map));
  EXPECT_TRUE(body_known.arcIsFree(east, v, 0.0, t, map));
  EXPECT_FALSE(with_body.arcIsFree(east, v, 0.0, t, map));
  EXPECT_TRUE(with_body.arcIsFree(east, v, 0.0, 3.0, map));  // to y -0.3: 0.316 m from the corner
  EXPECT_TRUE(with_body.arcIsFree(west, v, 0.0, t, map));
  // A robot whose disc already overlaps it (the map changed round it) may move out: its first start_free_radius_m
  // are not judged.
  const Pose2 stranded(0.86, -0.1, -M_PI / 2.0);
  ASSERT_TRUE(PurePursuitController::discOverlapsObstacle(map, stranded.translation(), 0.2));
  EXPECT_TRUE(with_body.arcIsFree(stranded, v, 0.0, 3.0, map));
  EXPECT_THROW(PurePursuitController([] {
                 PurePursuitController::Params bad;
                 bad.body_radius_m = -0.1;
                 return bad;
               }()),
               hitmap::Error);
}

TEST(PurePursuitController, KeepsItsDiscOffAnUnseenDoorJamb) {
  // A wall 0.2 m thick along y = 0 with a door at x -1.0..0.0. The wall west of the door was seen (NonTraversable);
  // east of it, never (Unknown, not looked over: beside the camera's field of view), though it stands there too.
  // The path turns into the door hugging its east jamb, as a backtrace through a bug trap's goal box did when the
  // robot hit the jamb (DESIGN 5.7). Ground truth: the robot's 0.2 m disc against both wall pieces.
  const auto unseen = hitmap::test::makeMap(
      70, kRes, Vec2i(-25, -25),
      [](int gx, int gy) {
        if (gy < 0 || gy > 1 || (gx >= -10 && gx <= -1)) return CellClass::Traversable;
        return gx >= 0 ? CellClass::Unknown : CellClass::NonTraversable;
      },
      0.27, /*unknown_hidden=*/false);
  auto hitsWall = [](const Vec2& p) {
    auto toBox = [&p](double x0, double x1) {
      const double dx = std::max({x0 - p.x(), 0.0, p.x() - x1}), dy = std::max({0.0 - p.y(), 0.0, p.y() - 0.2});
      return std::hypot(dx, dy);
    };
    return std::min(toBox(-2.5, -1.0), toBox(0.0, 4.5)) < 0.2;
  };
  const std::vector<Vec2> path{{0.35, 0.65}, {-0.12, 0.35}, {-0.12, -1.5}};
  const Pose2 start(0.35, 0.65, -2.6);
  // Every point of every executed arc, not just the frames' poses.
  auto touches = [&](const PurePursuitController& c) {
    Pose2 pose = start;
    for (int frame = 0; frame < 80; ++frame) {
      const auto cmd = c.compute(pose, path, unseen);
      if (cmd.status == Status::Reached) break;
      for (int k = 1; k <= 10; ++k)
        if (hitsWall(hitmap::planners::driveArc(pose, cmd.v_mps, cmd.w_rps, kFrameS * k / 10).translation()))
          return true;
      pose = hitmap::planners::driveArc(pose, cmd.v_mps, cmd.w_rps, kFrameS);
    }
    return false;
  };
  ASSERT_TRUE(touches(PurePursuitController(PurePursuitController::Params{})))
      << "the scene no longer tempts the default controller into the jamb";
  PurePursuitController::Params keep_off;
  keep_off.keep_disc_off_unknown = true;
  EXPECT_FALSE(touches(PurePursuitController(keep_off)));
}

TEST(PurePursuitController, LeavesTheHiddenCellsMarginItStandsIn) {
  // Hidden Unknown cells at x 1.0-1.3 (every Unknown cell is hidden here); the robot stands 0.3 m from their first
  // centre: strictly free, but inside their cautious margin (the radius 0.2 m plus a cell). It arrived on
  // cautious-free cells before they turned up. With leave_hidden_margin (the default since stop 25) a path leading
  // away is followed, not cut at the robot.
  const auto map =
      controllerWindow([](int gx, int) { return gx >= 10 && gx <= 12 ? CellClass::Unknown : CellClass::Traversable; });
  ASSERT_TRUE(PurePursuitController::Params{}.leave_hidden_margin);
  const PurePursuitController c(PurePursuitController::Params{});
  const Pose2 start(0.75, 0.05, M_PI);
  // Without the rule a robot whose own cell alone lies in the margin leaves it too: neither the cut nor the arcs judge
  // the robot's own cell on the cautious mask. One cell deeper in, the path is cut at the robot, which reports
  // Reached where it stands.
  PurePursuitController::Params off;
  off.leave_hidden_margin = false;
  const PurePursuitController plain(off);
  const auto own_cell = plain.compute(start, {{0.75, 0.05}, {-1.5, 0.05}}, map);
  EXPECT_EQ(own_cell.status, Status::Following);
  EXPECT_FALSE(own_cell.cut);
  EXPECT_GT(own_cell.v_mps, 0.0);
  const auto stays = plain.compute(Pose2(0.85, 0.05, M_PI), {{0.85, 0.05}, {-1.5, 0.05}}, map);
  EXPECT_EQ(stays.status, Status::Reached);
  EXPECT_TRUE(stays.cut);
  ASSERT_TRUE(map.isFree(start.translation(), hitmap::map::FreeMask::Strict));
  ASSERT_FALSE(map.isFree(start.translation(), hitmap::map::FreeMask::Cautious));
  const auto away = c.compute(start, {{0.75, 0.05}, {-1.5, 0.05}}, map);
  EXPECT_EQ(away.status, Status::Following);
  EXPECT_FALSE(away.cut);
  EXPECT_GT(away.v_mps, 0.0);
  // Re-planned from the robot each frame, as planners do (a path kept from the start would begin in the margin).
  Pose2 pose = start;
  PurePursuitController::Command cmd;
  for (int frame = 0; frame < 100 && cmd.status != Status::Reached; ++frame) {
    cmd = c.compute(pose, {pose.translation(), {-1.5, 0.05}}, map);
    EXPECT_FALSE(cmd.cut) << "frame " << frame << " at " << pose.x;
    pose = hitmap::planners::driveArc(pose, cmd.v_mps, cmd.w_rps, kFrameS);
  }
  EXPECT_EQ(cmd.status, Status::Reached);
  EXPECT_LT(pose.x, -1.5 + c.params().goal_tolerance_m + 1e-9);
  // Towards the hidden cells it does not creep: an arc must end out of the margin, and no arc brings the disc
  // (0.2 m over cell centres) over a hidden cell.
  const hitmap::test::ControllerDrive towards = drive(c, Pose2(0.75, 0.05, 0.0), {{0.75, 0.05}, {3.0, 0.05}}, map, 20);
  for (const Pose2& p : towards.poses) EXPECT_LT(p.x, 1.05 - 0.2) << p.x << ", " << p.y;
}

TEST(PurePursuitController, ReportsNoPathAndReachedAndRefusesBadParams) {
  const auto map = controllerWindow([](int, int) { return CellClass::Traversable; });
  const PurePursuitController c(PurePursuitController::Params{});
  EXPECT_EQ(c.compute(Pose2(), {}, map).status, Status::NoPath);
  const auto at = c.compute(Pose2(1.0, 1.0, 0.0), {{0.0, 0.0}, {1.05, 1.0}}, map);
  EXPECT_EQ(at.status, Status::Reached);
  EXPECT_EQ(at.v_mps, 0.0);
  EXPECT_EQ(at.w_rps, 0.0);
  PurePursuitController::Params bad;
  bad.lookahead_m = 0.0;
  try {
    PurePursuitController x(bad);
    FAIL() << "lookahead 0 accepted";
  } catch (const hitmap::Error& err) {
    EXPECT_NE(std::string(err.what()).find("lookahead_m"), std::string::npos) << err.what();
  }
  bad = PurePursuitController::Params{};
  bad.max_linear_mps = std::nan("");
  EXPECT_THROW(PurePursuitController{bad}, hitmap::Error);
}

TEST(PurePursuitController, TurnsToFaceAcrossANarrowDoorItStandsBesideAndGoesThrough) {
  // A wall (y in [-0.3, 0)) with a door 0.6 m wide: its free cells are the two at x in [0.2, 0.4). The robot
  // stopped above the door's left margin, a centimetre above the cell row where the margin begins, facing down
  // and right (scene:rooms layout 1 at frame 294, stuck there before: every arc from this heading, towards the
  // lookahead point or not, enters the margin cell below it, and the blocked turn towards that point rocked
  // about the heading that faces it). The path goes right, then down through the door.
  const auto map = controllerWindow([](int gx, int gy) {
    return gy >= -3 && gy <= -1 && (gx < 0 || gx > 5) ? CellClass::NonTraversable : CellClass::Traversable;
  });
  const PurePursuitController c(PurePursuitController::Params{});
  const Pose2 start(0.158, 0.009, -0.6);
  ASSERT_TRUE(map.isFree(start.translation()));
  ASSERT_FALSE(map.isFree(Vec2(0.15, -0.05)));  // the margin cell below
  const std::vector<Vec2> path = {{0.158, 0.009}, {0.15, 0.05}, {0.25, 0.05}, {0.25, -0.55}, {0.25, -1.2}};
  const auto first = c.compute(start, path, map);
  EXPECT_EQ(first.v_mps, 0.0);  // nothing free ahead: a turn on the spot, towards the door's axis (left)
  EXPECT_GT(first.w_rps, 0.0);
  const hitmap::test::ControllerDrive e = drive(c, start, path, map, 40);
  EXPECT_EQ(e.last, Status::Reached) << e.frames << " frames";
  EXPECT_LT(e.poses.back().y, -1.0);
  for (const Pose2& p : e.poses) EXPECT_TRUE(map.isFree(p.translation())) << p.x << ", " << p.y;
  // Standing, it turns one way until it drives (no rocking).
  int sense = 0;
  for (std::size_t i = 1; i < e.poses.size() && (e.poses[i].translation() - start.translation()).norm() < 1e-9; ++i) {
    const double turn = std::remainder(e.poses[i].yaw - e.poses[i - 1].yaw, 2.0 * M_PI);
    const int s = turn > 1e-9 ? 1 : turn < -1e-9 ? -1 : 0;
    if (sense != 0 && s != 0) {
      EXPECT_EQ(s, sense) << "frame " << i;
    }
    if (s != 0) sense = s;
  }
}

TEST(PurePursuitController, GoesThroughANarrowDoorFromEveryStartAroundIt) {
  // The door above, from starts on a 3 cm grid over the room's free cells within 0.5 m of it, 12 headings each,
  // the path through (0.25, 0.3) and the door's middle. Without seek_free_heading (the stop 26 controller) the
  // robot rocked for good from 527 of the 6264 starts, its blocked turn towards the lookahead point; with the free
  // heading but the turn back to face a path off the heading still first, from about 5 % of them (frontier, rooms
  // layout 5). Every start now gets through.
  const auto map = controllerWindow([](int gx, int gy) {
    return gy >= -3 && gy <= -1 && (gx < 0 || gx > 5) ? CellClass::NonTraversable : CellClass::Traversable;
  });
  const PurePursuitController c(PurePursuitController::Params{});
  int starts = 0;
  for (int ix = 0; ix <= 40; ++ix)
    for (int iy = 0; iy <= 16; ++iy)
      for (int k = 0; k < 12; ++k) {
        const Pose2 start(-0.4 + 0.03 * ix, 0.03 * iy, -M_PI + 2.0 * M_PI * k / 12);
        if (!map.isFree(start.translation())) continue;
        ++starts;
        const std::vector<Vec2> path = {start.translation(), {0.25, 0.3}, {0.25, -0.55}, {0.25, -1.2}};
        const hitmap::test::ControllerDrive e = drive(c, start, path, map, 150);
        EXPECT_EQ(e.last, Status::Reached) << "start " << start.x << ", " << start.y << ", " << start.yaw;
        // The masks judge cell centres, which lets the 0.2 m disc within about 0.15 m of a wall cell's square (see
        // keep_body_off_obstacles); never nearer than 0.1 m.
        for (const Pose2& p : e.poses)
          ASSERT_FALSE(PurePursuitController::discOverlapsObstacle(map, p.translation(), 0.1)) << p.x << ", " << p.y;
      }
  EXPECT_EQ(starts, 6264);
}

TEST(PurePursuitController, LooksAtUnknownCellsOnItsWayThatLieOutOfViewBeforeDrivingOverThem) {
  // A robot at the origin facing +x; the path turns left into a door whose east jamb (x 0.3-0.5, y 0.5-0.7) is
  // Unknown: it lies beside a 77 deg camera's view (51-62 deg off the heading, 0.65-0.79 m away). With
  // look_before_unknown the robot first turns on the spot to the left, until those cells lie inside the view; once
  // they are seen (here: drawn known), or within the view, it drives. Cells nearer than the camera's 0.4 m cannot be
  // seen by turning and do not stop it.
  const auto jamb = [](bool seen) {
    return hitmap::test::makeMap(
        70, kRes, Vec2i(-25, -25),
        [seen](int gx, int gy) {
          const bool cell = gx >= 3 && gx <= 4 && gy >= 5 && gy <= 6;
          return cell && !seen ? CellClass::Unknown : CellClass::Traversable;
        },
        0.27, /*unknown_hidden=*/false);
  };
  const auto unseen = jamb(false), seen = jamb(true);
  const std::vector<Vec2> path{{0.0, 0.0}, {0.2, 0.1}, {0.2, 1.5}};
  PurePursuitController::Params look;
  look.look_before_unknown = true;
  look.view_half_angle_rad = 0.5 * 77.0 * M_PI / 180.0;
  look.view_min_range_m = 0.4;
  const PurePursuitController looking(look), plain{PurePursuitController::Params{}};

  const Pose2 start(0.0, 0.0, 0.0);
  const double bearing = look.view_half_angle_rad;
  ASSERT_GT(std::atan2(0.55, 0.35), bearing) << "the jamb's cells no longer lie out of view";
  const auto first = looking.compute(start, path, unseen);
  EXPECT_EQ(first.status, Status::Following);
  EXPECT_EQ(first.v_mps, 0.0);
  EXPECT_GT(first.w_rps, 0.0);  // to the left, where the cells are
  EXPECT_GT(looking.unseenAlongPath(start.translation(), start.yaw, path, unseen), bearing);
  // Without the rule, on the map with the cells seen, or facing them, the robot drives.
  EXPECT_GT(plain.compute(start, path, unseen).v_mps, 0.0);
  EXPECT_GT(looking.compute(start, path, seen).v_mps, 0.0);
  const Pose2 facing(0.0, 0.0, std::atan2(0.6, 0.4));
  EXPECT_EQ(looking.unseenAlongPath(facing.translation(), facing.yaw, path, unseen), 0.0);
  // Turning at the command's rate, the robot faces them within a few frames and then drives.
  Pose2 pose = start;
  int turned = 0;
  for (; turned < 10; ++turned) {
    const auto cmd = looking.compute(pose, path, unseen);
    if (cmd.v_mps > 0.0) break;
    pose = hitmap::planners::driveArc(pose, cmd.v_mps, cmd.w_rps, kFrameS);
  }
  EXPECT_GE(turned, 1);
  EXPECT_LE(turned, 2);
  // A sensor that sees all round (half angle pi) leaves nothing out of view.
  PurePursuitController::Params all_round = look;
  all_round.view_half_angle_rad = M_PI;
  EXPECT_GT(PurePursuitController(all_round).compute(start, path, unseen).v_mps, 0.0);
  // The blind zone: with a near limit beyond the jamb's cells, turning would not show them.
  PurePursuitController::Params blind = look;
  blind.view_min_range_m = 1.0;
  EXPECT_GT(PurePursuitController(blind).compute(start, path, unseen).v_mps, 0.0);
  // Bad views are refused by name.
  PurePursuitController::Params bad = look;
  bad.view_half_angle_rad = 0.0;
  EXPECT_THROW(PurePursuitController{bad}, hitmap::Error);
  bad = look;
  bad.look_path_m = -1.0;
  try {
    PurePursuitController x(bad);
    FAIL() << "look_path_m -1 accepted";
  } catch (const hitmap::Error& err) {
    EXPECT_NE(std::string(err.what()).find("look_path_m"), std::string::npos) << err.what();
  }
}
