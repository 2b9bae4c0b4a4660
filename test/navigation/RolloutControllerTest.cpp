// The agent behind the TrajectoryPlannerROS-style local controller (controller.type rollout), the local planner the
// paper ran under both HiTMap and GEM. Ground truth: the simulator's termination (a collision ends the episode).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "hitmap/common/Error.h"
#include "hitmap/navigation/NavigationAgent.h"
#include "hitmap/planners/Registry.h"
#include "hitmap/sim/Episode.h"
#include "hitmap/world/WorldLoader.h"
#include "support/NavigationConfig.h"

namespace {

constexpr std::uint64_t kSeed = 1;

hitmap::navigation::NavigationAgent::Params rolloutConfig() {
  auto config = hitmap::test::simAgentConfig();
  config.controller_type = "rollout";
  return config;
}

}  // namespace

// The paper's baseline behind the paper's kind of local planner, in the paper's scene.
TEST(RolloutController, GemCostmapReachesTheGoalInTheBugTrap) {
  SCOPED_TRACE("gem_costmap, scene:bugtrap, seed 1, controller.type rollout");
  const auto world = hitmap::world::loadWorld("scene:bugtrap");
  const auto r =
      hitmap::test::runQuery(world, rolloutConfig(), hitmap::planners::makePlanner("gem_costmap"), kSeed, 800);
  EXPECT_EQ(r.termination, hitmap::sim::Termination::Goal)
      << hitmap::sim::terminationName(r.termination) << " after " << r.frames << " frames, " << r.final_distance_m
      << " m from the goal";
}

TEST(RolloutController, HiTMapReachesTheGoalInTheForest) {
  SCOPED_TRACE("hitmap, scene:forest, seed 1, controller.type rollout");
  const auto world = hitmap::world::loadWorld("scene:forest");
  const auto r = hitmap::test::runQuery(world, rolloutConfig(), hitmap::planners::makePlanner("hitmap"), kSeed, 600);
  EXPECT_EQ(r.termination, hitmap::sim::Termination::Goal)
      << hitmap::sim::terminationName(r.termination) << " after " << r.frames << " frames";
}

TEST(RolloutController, AnUnknownControllerTypeIsRefusedByName) {
  auto config = hitmap::test::simAgentConfig();
  config.controller_type = "dwa";
  try {
    hitmap::navigation::NavigationAgent agent(config, hitmap::planners::makePlanner("hitmap"));
    FAIL() << "controller type 'dwa' accepted";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("controller.type 'dwa'"), std::string::npos) << e.what();
  }
}
