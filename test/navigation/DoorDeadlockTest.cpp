// HiTMap in `rooms` with W_d / W_l weights of the ablation (experiments/ablation_weights.yaml) whose episodes used
// to end `stuck` or time out at doors (README, Results: rooms 24 / 30). Each one met a way the planner and the
// controller deadlocked in a door two or three cells wide on the local map:
// - a hidden cell in the camera's blind zone beside the robot put the robot's own cell in the cautious margin, and
//   every path was cut at the robot: neither the controller's cut nor its arcs judge that cell now, and the start
//   nodes' hidden-cell penalty does not count it;
// - a frozen roadmap edge through the door clipped a jamb's margin as the current map draws it, so the controller
//   cut the plan beside the robot and the planner gave up one frontier per frame: the next plans detour over the
//   local map's cells (hitmap.detour_frames);
// - the frontier chosen lay beyond the local area through a component the local area does not reach, with no exit
//   to drive to, and the robot turned on the spot until the stall rule gave it up: candidates are now tried in
//   utility order until one has a way, and the component search trusts the local area for its own submaps;
// - with every frontier near the robot given up at such doors, nothing was left to drive to and the robot turned on
//   the spot for good: the frontiers given up are now tried again when none is left;
// - (W_d 1 / W_l 0.2) in a room it had explored, no roadmap edge led out through the door (though its cells were
//   free), so no frontier was reached and the robot turned on the spot for good: when the first search finds
//   nothing to drive to, a second starts from every node the robot reaches over the local map's free cells.
// Ground truth: the episode reaches the goal without touching a wall.
#include <gtest/gtest.h>

#include <memory>
#include <tuple>

#include "hitmap/planners/hitmap/HiTMapPlanner.h"
#include "hitmap/sim/Episode.h"
#include "hitmap/world/WorldLoader.h"
#include "support/NavigationConfig.h"

namespace {

using hitmap::planners::HiTMapPlanner;

class DoorDeadlock : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(DoorDeadlock, HiTMapReachesTheRoomsGoalWithoutTouchingAWall) {
  const auto [w_d, w_l] = GetParam();
  const auto world = hitmap::world::loadWorld("scene:rooms");
  HiTMapPlanner::Params params;
  params.w_d = w_d;
  params.w_l = w_l;
  constexpr std::uint64_t kSeed = 1;
  const auto r = hitmap::test::runQuery(world, std::make_unique<HiTMapPlanner>(params), kSeed, 1500);
  EXPECT_EQ(r.termination, hitmap::sim::Termination::Goal)
      << "seed " << kSeed << ", W_d " << w_d << ", W_l " << w_l << ": " << hitmap::sim::terminationName(r.termination)
      << " after " << r.frames << " frames, " << r.final_distance_m << " m from the goal";
  EXPECT_LT(r.final_distance_m, 0.5);
}

INSTANTIATE_TEST_SUITE_P(Weights, DoorDeadlock,
                         ::testing::Values(std::make_tuple(0.4, 0.6), std::make_tuple(1.0, 0.4),
                                           std::make_tuple(0.8, 0.6), std::make_tuple(1.0, 0.2)));

}  // namespace
