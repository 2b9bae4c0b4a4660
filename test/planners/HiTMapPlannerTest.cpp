// HiTMapPlanner's goal distance (issue 5): ObstacleMemory's known_walls distance on hand-made local maps - a wall
// between goal and point (the hand-computed 8-connected detour), open space (the Euclidean distance within a
// coarse cell's diagonal), a wall seen clear again, a goal walled in, and the search kept between calls against a
// fresh one - the hitmap.goal_distance, hitmap.w_r and hitmap.avoid_* options (parsing, bad values naming the key),
// and AvoidedPlaces, the places a stalled path leaves out of the searches.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/io/ParamTable.h"
#include "hitmap/planners/hitmap/AvoidedPlaces.h"
#include "hitmap/planners/hitmap/HiTMapPlanner.h"
#include "hitmap/planners/hitmap/ObstacleMemory.h"
#include "support/OccupancyMaps.h"

using hitmap::Vec2;
using hitmap::map::CellClass;
using hitmap::planners::HiTMapPlanner;
using hitmap::planners::ObstacleMemory;

namespace {

constexpr double kCell = 0.3;  // ObstacleMemory's default; the local maps are 6 x 6 m at 0.1 m from (0, 0)

// A coarse cell's centre.
Vec2 centre(int cx, int cy) { return Vec2((cx + 0.5) * kCell, (cy + 0.5) * kCell); }

double distance(ObstacleMemory& memory, const Vec2& goal, const Vec2& point) {
  std::vector<double> d;
  memory.goalDistances(goal, {point}, d);
  return d.at(0);
}

// A wall 0.2 m thick at x 2.9-3.1 m from the bottom wall (row y 0-0.1 m, closing the way below) up to y = 3 m.
CellClass wallClass(int gx, int gy) {
  return ((gx == 29 || gx == 30) && gy <= 29) || gy == 0 ? CellClass::NonTraversable : CellClass::Traversable;
}

}  // namespace

TEST(ObstacleMemory, WallBetweenGoalAndPointGivesTheDetour) {
  ObstacleMemory memory({});
  memory.update(hitmap::test::makeMap(60, 0.1, hitmap::Vec2i(0, 0), wallClass));
  // Coarse columns 9 and 10 (x 2.7-3.3 m) hold the wall's two fine columns, rows 0-9 (y 0-3 m); row 0 everywhere.
  EXPECT_TRUE(memory.isBlocked(centre(9, 5)));
  EXPECT_TRUE(memory.isBlocked(centre(10, 9)));
  EXPECT_FALSE(memory.isBlocked(centre(9, 10)));
  EXPECT_FALSE(memory.isBlocked(centre(8, 5)));
  EXPECT_FALSE(memory.isBlocked(centre(11, 5)));
  EXPECT_TRUE(memory.isBlocked(centre(3, 0)));
  // Goal at coarse cell (5, 5), point at (15, 5): up to (8, 10) (3 diagonal, 2 straight steps), along row 10 over
  // the wall to (11, 10) (3 steps; a diagonal may not cut the blocked cells' corners), down to (15, 5) (4
  // diagonal, 1 straight): 7 sqrt(2) + 6 cells.
  const double expected = (7.0 * std::sqrt(2.0) + 6.0) * kCell;
  const double d = distance(memory, centre(5, 5), centre(15, 5));
  EXPECT_NEAR(d, expected, 1e-4);
  // Against the true geometry: no shorter than the taut string over the wall's end at (3, 3), no longer than it
  // plus the 8-connected excess (8.3%) and two cells of hugging the blocked cells.
  const double taut = (Vec2(3.0, 3.0) - centre(5, 5)).norm() + (Vec2(3.0, 3.0) - centre(15, 5)).norm();
  EXPECT_GE(d, taut);
  EXPECT_LE(d, 1.083 * taut + 2 * kCell);
  // Off the cell centres: the offsets to the centres are added.
  const Vec2 goal(1.6, 1.7), point(4.7, 1.55);
  EXPECT_NEAR(distance(memory, goal, point),
              expected + (goal - centre(5, 5)).norm() + (point - centre(15, 5)).norm(), 1e-4);
  // A point on the wall itself (a blocked cell) is reached, as the path's end.
  EXPECT_NEAR(distance(memory, centre(5, 5), centre(9, 5)), 4.0 * kCell, 1e-4);
}

TEST(ObstacleMemory, OpenSpaceGivesTheEuclideanDistanceWithinACellDiagonal) {
  ObstacleMemory memory({});
  memory.update(hitmap::test::makeMap(60, 0.1, hitmap::Vec2i(0, 0), [](int, int) { return CellClass::Traversable; }));
  EXPECT_EQ(memory.blockedCount(), 0u);
  const Vec2 goal = centre(3, 3);
  const double diagonal = std::sqrt(2.0) * kCell;
  // Straight and diagonal lines are exact; other directions within the 8-connected excess (< a diagonal here).
  EXPECT_NEAR(distance(memory, goal, centre(15, 3)), 12 * kCell, 1e-4);
  EXPECT_NEAR(distance(memory, goal, centre(13, 13)), 10 * std::sqrt(2.0) * kCell, 1e-4);
  std::vector<Vec2> points;
  for (int cx = 0; cx < 20; cx += 3)
    for (int cy = 0; cy < 20; cy += 4) points.push_back(centre(cx, cy));
  points.push_back(Vec2(5.9, 0.05));  // off centre
  points.push_back(Vec2(-2.0, 7.0));  // outside every map, in the box's margin (6.7 m away)
  std::vector<double> d;
  memory.goalDistances(goal, points, d);
  ASSERT_EQ(d.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    SCOPED_TRACE("point " + std::to_string(points[i].x()) + ", " + std::to_string(points[i].y()));
    const double e = (points[i] - goal).norm();
    EXPECT_GE(d[i], e - 1e-4);
    EXPECT_LE(d[i], 1.083 * e + diagonal);
    if (e <= 4.5) {
      EXPECT_LE(d[i], e + diagonal);  // an excess of 8.3% of 4.5 m is under a diagonal
    }
  }
}

TEST(ObstacleMemory, AWallSeenClearAgainIsForgotten) {
  ObstacleMemory memory({});
  memory.update(hitmap::test::makeMap(60, 0.1, hitmap::Vec2i(0, 0), wallClass));
  EXPECT_GT(memory.blockedCount(), 0u);
  const std::size_t bytes = memory.memoryBytes();
  EXPECT_GT(bytes, memory.blockedCount() * 8);
  memory.update(hitmap::test::makeMap(60, 0.1, hitmap::Vec2i(0, 0), [](int, int) { return CellClass::Traversable; }));
  EXPECT_EQ(memory.blockedCount(), 0u);
  EXPECT_NEAR(distance(memory, centre(5, 5), centre(15, 5)), 10 * kCell, 1e-4);
  // A window that sees the coarse cells only in part keeps them (the map from (1.05, ...) does not cover column 3
  // whole); one that sees them whole forgets them.
  memory.update(hitmap::test::makeMap(60, 0.1, hitmap::Vec2i(0, 0), wallClass));
  memory.update(hitmap::test::makeMap(60, 0.1, hitmap::Vec2i(31, 0), [](int, int) { return CellClass::Traversable; }));
  EXPECT_TRUE(memory.isBlocked(centre(9, 5)));   // x < 3.1 m: not in the second window
  EXPECT_TRUE(memory.isBlocked(centre(10, 5)));  // x 3.0-3.3 m: in part only
  EXPECT_FALSE(memory.isBlocked(centre(15, 0)));  // whole and clear
  memory.clear();
  EXPECT_EQ(memory.blockedCount(), 0u);
}

TEST(ObstacleMemory, AGoalWalledInIsUnreachable) {
  // A closed square of wall (x, y in 1.5-4.5 m) around the goal.
  auto ring = [](int gx, int gy) {
    const bool on = (gx >= 15 && gx <= 45 && (gy == 15 || gy == 45)) || (gy >= 15 && gy <= 45 && (gx == 15 || gx == 45));
    return on ? CellClass::NonTraversable : CellClass::Traversable;
  };
  ObstacleMemory memory({});
  memory.update(hitmap::test::makeMap(60, 0.1, hitmap::Vec2i(0, 0), ring));
  std::vector<double> d;
  memory.goalDistances(Vec2(3.0, 3.0), {Vec2(0.5, 0.5), Vec2(3.5, 3.5)}, d);
  EXPECT_TRUE(std::isinf(d[0]));
  EXPECT_NEAR(d[1], (Vec2(3.5, 3.5) - Vec2(3.0, 3.0)).norm(), 2 * kCell);
}

TEST(ObstacleMemory, TheKeptSearchAgreesWithAFreshOne) {
  // Calls with other points (the robot's frontiers move) go on with the last search; the walls changing, the goal
  // moving or a point outside the box start a new one. Every answer must equal a fresh memory's.
  auto fresh = [](const Vec2& goal, const std::vector<Vec2>& points, bool wall) {
    ObstacleMemory m({});
    m.update(hitmap::test::makeMap(60, 0.1, hitmap::Vec2i(0, 0), wall ? wallClass : [](int, int) { return CellClass::Traversable; }));
    std::vector<double> d;
    m.goalDistances(goal, points, d);
    return d;
  };
  ObstacleMemory kept({});
  kept.update(hitmap::test::makeMap(60, 0.1, hitmap::Vec2i(0, 0), wallClass));
  const std::vector<std::vector<Vec2>> calls = {
      {Vec2(4.6, 1.7)}, {Vec2(1.0, 5.0), Vec2(5.5, 0.5)}, {Vec2(3.9, 2.2), Vec2(2.1, 0.4)}, {Vec2(25.0, 2.0)}};
  std::vector<double> d;
  for (std::size_t k = 0; k < calls.size(); ++k) {
    SCOPED_TRACE("call " + std::to_string(k));
    kept.goalDistances(Vec2(1.6, 1.7), calls[k], d);
    const auto want = fresh(Vec2(1.6, 1.7), calls[k], true);
    for (std::size_t i = 0; i < d.size(); ++i) EXPECT_NEAR(d[i], want[i], 1e-4);
  }
  kept.goalDistances(Vec2(5.0, 5.0), calls[1], d);  // another goal
  const auto want = fresh(Vec2(5.0, 5.0), calls[1], true);
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_NEAR(d[i], want[i], 1e-4);
  kept.update(hitmap::test::makeMap(60, 0.1, hitmap::Vec2i(0, 0), [](int, int) { return CellClass::Traversable; }));
  kept.goalDistances(Vec2(5.0, 5.0), calls[1], d);  // the walls changed
  const auto open = fresh(Vec2(5.0, 5.0), calls[1], false);
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_NEAR(d[i], open[i], 1e-4);
}

TEST(HiTMapPlannerParams, GoalDistanceParsesAndBadValuesNameTheKey) {
  HiTMapPlanner::Params p;
  hitmap::io::ParamTable table;
  hitmap::planners::bindParams(table, "hitmap", p);
  EXPECT_EQ(p.goal_distance, "euclidean");  // the paper's
  table.set("hitmap.goal_distance=known_walls");
  EXPECT_EQ(p.goal_distance, "known_walls");
  table.set("hitmap.known_walls_cell_m=0.5");
  EXPECT_DOUBLE_EQ(p.known_walls_cell_m, 0.5);
  EXPECT_NO_THROW(HiTMapPlanner{p});
  try {
    table.set("hitmap.goal_distance=manhattan");
    FAIL() << "no error";
  } catch (const hitmap::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("hitmap.goal_distance"), std::string::npos) << what;
    EXPECT_NE(what.find("manhattan"), std::string::npos) << what;
  }
  EXPECT_EQ(p.goal_distance, "known_walls");  // a failed set changes nothing
  // The constructor refuses what the table would not give, naming the field.
  auto refused = [](HiTMapPlanner::Params q, const std::string& field) {
    try {
      HiTMapPlanner planner(q);
      ADD_FAILURE() << "no error for " << field;
    } catch (const hitmap::Error& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  HiTMapPlanner::Params bad = p;
  bad.goal_distance = "straight";
  refused(bad, "goal_distance");
  bad = p;
  bad.known_walls_cell_m = 0.0;
  refused(bad, "known_walls_cell_m");
  bad = p;
  bad.known_walls_min_fraction = 1.5;
  refused(bad, "known_walls_min_fraction");
  // The robot-distance term: 0 (the paper's two terms) unless set; negative or not finite refused.
  EXPECT_EQ(p.w_r, 0.0);
  table.set("hitmap.w_r=1.5");
  EXPECT_DOUBLE_EQ(p.w_r, 1.5);
  bad = p;
  bad.w_r = -1.0;
  refused(bad, "w_r");
  bad.w_r = std::numeric_limits<double>::quiet_NaN();
  refused(bad, "w_r");
  // Stalled places and route pins: on by default (100 and 20 frames), 0 turns them off; negative or not finite
  // refused.
  EXPECT_EQ(p.avoid_frames, 100);
  table.set("hitmap.avoid_frames=0");
  EXPECT_EQ(p.avoid_frames, 0);
  EXPECT_NO_THROW(HiTMapPlanner{p});
  EXPECT_EQ(p.pin_frames, 20);
  bad = p;
  bad.avoid_frames = -1;
  refused(bad, "avoid_frames");
  bad = p;
  bad.pin_frames = -1;
  refused(bad, "pin_frames");
  bad = p;
  bad.avoid_ahead_m = std::numeric_limits<double>::infinity();
  refused(bad, "avoid_ahead_m");
  bad = p;
  bad.avoid_radius_m = -0.1;
  refused(bad, "avoid_radius_m");
}

TEST(AvoidedPlaces, NoteThePathsAheadOfTheRobotThenAvoidRenewAndExpire) {
  using hitmap::planners::AvoidedPlaces;
  AvoidedPlaces places(AvoidedPlaces::Params{/*ahead_m=*/1.0, /*beyond_m=*/0.6, /*radius_m=*/0.2});
  // From the robot at the origin east along y = 0, waypoints every 0.3 m.
  std::vector<Vec2> east;
  for (int i = 0; i <= 10; ++i) east.emplace_back(0.3 * i, 0.0);
  places.note(east);
  // The waypoints within 1 m along it: 0.3, 0.6, 0.9 (the robot's own is not one); noted, not yet avoided.
  ASSERT_EQ(places.noted().size(), 3u);
  EXPECT_NEAR(places.noted().back().x(), 0.9, 1e-12);
  EXPECT_TRUE(places.empty());
  // The same path again adds nothing; a second path (the robot turning from one to the other) adds its own.
  places.note(east);
  places.note({Vec2(0.0, 0.0), Vec2(0.0, -0.3), Vec2(0.0, -0.6), Vec2(0.0, -0.9)});
  ASSERT_EQ(places.noted().size(), 6u);
  places.avoidNoted(/*frame=*/10, /*hold_frames=*/50);
  EXPECT_TRUE(places.noted().empty());
  ASSERT_EQ(places.places().size(), 6u);
  EXPECT_EQ(places.places().front().until_frame, 60u);
  EXPECT_TRUE(places.contains(Vec2(0.62, 0.1)));
  EXPECT_FALSE(places.contains(Vec2(1.5, 0.0)));
  // A path kept without a search (HiTMapPlanner's hold) through a place is blocked; not for the places within the
  // exempt radius of the robot (its own spot), nor a path that keeps 0.2 m off every place.
  EXPECT_TRUE(places.blocks(east, Vec2(0.0, 0.0), 0.6));   // 0.9 m along: a place 0.9 m from the robot
  EXPECT_FALSE(places.blocks(east, Vec2(0.0, 0.0), 1.0));  // the places are all within 1 m of it
  EXPECT_FALSE(places.blocks({Vec2(0.0, 0.0), Vec2(0.45, 0.5), Vec2(0.9, 0.5)}, Vec2(0.0, 0.0), 0.3));
  EXPECT_TRUE(places.blocks({Vec2(2.0, 0.0), Vec2(0.9, 0.1)}, Vec2(2.0, 0.0), 0.6));
  // A first waypoint 1.2 m away, beyond ahead_m: taken all the same (at least one farther than beyond_m).
  AvoidedPlaces far(AvoidedPlaces::Params{1.0, 0.6, 0.2});
  far.note({Vec2(0.0, 0.0), Vec2(0.1, 0.0), Vec2(1.3, 0.0), Vec2(2.5, 0.0)});
  ASSERT_EQ(far.noted().size(), 2u);
  EXPECT_NEAR(far.noted().back().x(), 1.3, 1e-12);
  far.forgetNoted();
  far.avoidNoted(0, 50);
  EXPECT_TRUE(far.empty());
  // The same places avoided later are renewed, not added again; they expire at their frame.
  places.note(east);
  places.avoidNoted(40, 50);
  ASSERT_EQ(places.places().size(), 6u);
  EXPECT_EQ(places.places().front().until_frame, 90u);
  EXPECT_EQ(places.places().back().until_frame, 60u);  // the southern path's, not renewed
  places.expire(60);
  EXPECT_EQ(places.places().size(), 3u);
  places.expire(90);
  EXPECT_TRUE(places.empty());
}

TEST(AvoidedPlaces, MaskEveryNodeNearAPlaceWhateverItsSubmap) {
  using hitmap::planners::AvoidedPlaces;
  AvoidedPlaces places(AvoidedPlaces::Params{1.0, 0.6, 0.2});
  places.note({Vec2(0.0, 0.0), Vec2(1.0, 0.0)});
  places.avoidNoted(0, 10);
  std::vector<hitmap::topology::LocalAreaNode> nodes(4);
  nodes[0].position_O = Vec2(1.0, 0.0);   // the waypoint itself (live)
  nodes[1].position_O = Vec2(1.1, 0.15);  // another lap's vertex at the same place (0.18 m)
  nodes[1].ref = {3, 7};
  nodes[2].position_O = Vec2(1.0, 0.3);  // the next lattice point
  nodes[3].position_O = Vec2(0.0, 0.0);  // the robot's
  std::vector<std::uint8_t> mask;
  ASSERT_TRUE(places.mask(nodes, mask));
  EXPECT_EQ(mask, (std::vector<std::uint8_t>{1, 1, 0, 0}));
  places.clear();
  EXPECT_FALSE(places.mask(nodes, mask));
  EXPECT_EQ(mask, (std::vector<std::uint8_t>(4, 0)));
}
