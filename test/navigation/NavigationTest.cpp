#include "hitmap/navigation/NavigationAgent.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <string>

#include "hitmap/common/Error.h"
#include "hitmap/navigation/EpisodeRenderer.h"
#include "hitmap/planners/Registry.h"
#include "hitmap/world/WorldLoader.h"
#include "support/NavigationConfig.h"

namespace {

// HITMAP_NAV_PNG=DIR writes each episode's picture there (for looking at a failure).
void maybeWritePicture(const hitmap::world::World& world, hitmap::navigation::NavigationAgent& agent,
                       const hitmap::sim::EpisodeResult& r, const std::string& name) {
  const char* dir = std::getenv("HITMAP_NAV_PNG");
  if (dir == nullptr) return;
  const auto& q = world.queries().front();
  hitmap::navigation::EpisodeDrawing d;
  d.trajectory_W = r.trajectory;
  d.start_W = q.start;
  d.goal_W = q.goal;
  d.plan_O = agent.lastPlan().waypoints_O;
  d.title = name + ": " + hitmap::sim::terminationName(r.termination);
  hitmap::navigation::writeEpisodePng(world, agent.map(), d, std::string(dir) + "/" + name + ".png");
}

}  // namespace

// The safety half of the conformance requirement for the hitmap planner: whatever the outcome, the robot never
// touches the ground truth. The cautious mask (hidden cells inflated) is what keeps it off the slopes scene's
// cliff edges.
TEST(Navigation, HiTMapPlannerNeverCollides) {
  for (const char* scene : {"rooms", "forest", "slopes", "lowwall", "bugtrap"}) {
    const std::uint64_t seed = 1;
    SCOPED_TRACE(std::string("scene:") + scene + ", seed " + std::to_string(seed));
    const auto world = hitmap::world::loadWorld(std::string("scene:") + scene);
    std::unique_ptr<hitmap::navigation::NavigationAgent> agent;
    const auto r = hitmap::test::runQuery(world, "hitmap", seed, 600, &agent);
    std::cout << scene << " hitmap: " << hitmap::sim::terminationName(r.termination) << " in " << r.frames
              << " frames, " << r.path_length_m << " m, final distance " << r.final_distance_m << " m\n";
    maybeWritePicture(world, *agent, r, scene);
    EXPECT_NE(r.termination, hitmap::sim::Termination::Collision);
    EXPECT_GT(r.path_length_m, 1.0);  // it explored
  }
}

// The forest's goal is reached (the other scenes are not yet: see the issue note).
TEST(Navigation, HiTMapPlannerReachesTheForestGoal) {
  const auto world = hitmap::world::loadWorld("scene:forest");
  std::unique_ptr<hitmap::navigation::NavigationAgent> agent;
  const auto r = hitmap::test::runQuery(world, "hitmap", 1, 600, &agent);
  maybeWritePicture(world, *agent, r, "forest");
  EXPECT_EQ(r.termination, hitmap::sim::Termination::Goal) << hitmap::sim::terminationName(r.termination);
  const auto& q = world.queries().front();
  // The straight line is 24 m; the trees make it longer, but not by half.
  EXPECT_LT(r.path_length_m, 1.5 * (q.goal - q.start).norm());
}

TEST(Navigation, RegistryListsThePlannersAndRefusesAnUnknownName) {
  EXPECT_EQ(hitmap::planners::plannerNames().front(), "hitmap");
  try {
    hitmap::planners::makePlanner("teleport");
    FAIL() << "unknown planner accepted";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown planner 'teleport' (known: hitmap"), std::string::npos) << e.what();
  }
}
