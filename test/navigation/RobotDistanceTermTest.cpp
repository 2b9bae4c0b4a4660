// HiTMapPlanner's optional third utility term, W_r * (path length from the robot to F) (not the paper's; issue 5):
// with goal_distance = known_walls, W_d = W_r = 1 and W_l = 0.2 the utility estimates the whole way to the goal
// through F, and in the low-wall scene (seed 1) the robot drives straight round the wall instead of clearing the
// frontiers nearest the goal first. Checked against the ground-truth shortest route: the paper's utility drives
// more than twice its length, the three terms within 1.3x; both reach the goal without collision.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "hitmap/navigation/GroundTruth.h"
#include "hitmap/planners/hitmap/HiTMapPlanner.h"
#include "hitmap/world/WorldLoader.h"
#include "support/NavigationConfig.h"

TEST(RobotDistanceTerm, TakesTheLowWallRunWithinAThirdOfTheShortestRoute) {
  SCOPED_TRACE("scene:lowwall, seed 1");
  const auto world = hitmap::world::loadWorld("scene:lowwall");
  const auto& q = world.queries().front();
  const hitmap::sim::EpisodeParams defaults;
  const double optimal = hitmap::navigation::shortestGroundTruthPath(
                             world, q.start, q.goal, hitmap::test::simAgentConfig().map.mapper.inflation.robot_radius_m,
                             defaults.goal_tolerance_m)
                             .length_m;
  ASSERT_TRUE(std::isfinite(optimal));

  using hitmap::planners::HiTMapPlanner;
  const HiTMapPlanner::Params paper;
  HiTMapPlanner::Params three = paper;
  three.goal_distance = "known_walls";
  three.w_d = 1.0;
  three.w_r = 1.0;
  three.w_l = 0.2;
  const auto a = hitmap::test::runQuery(world, std::make_unique<HiTMapPlanner>(paper), 1, 1500);
  const auto b = hitmap::test::runQuery(world, std::make_unique<HiTMapPlanner>(three), 1, 1500);
  std::cout << "optimal " << optimal << " m; paper's utility " << a.frames << " frames, " << a.path_length_m
            << " m; with W_r " << b.frames << " frames, " << b.path_length_m << " m\n";
  ASSERT_EQ(a.termination, hitmap::sim::Termination::Goal) << hitmap::sim::terminationName(a.termination);
  ASSERT_EQ(b.termination, hitmap::sim::Termination::Goal) << hitmap::sim::terminationName(b.termination);
  EXPECT_GT(a.path_length_m, 2.0 * optimal);
  EXPECT_LE(b.path_length_m, 1.3 * optimal);
  EXPECT_GE(b.path_length_m, optimal - 0.3);  // the route bounds any drive from below
  EXPECT_LT(b.frames, a.frames / 2);
}
