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

// The hitmap planner in the five procedural scenes of the paper's kind (seed 1): it never touches the ground truth
// (the cautious mask, hidden cells inflated, keeps it off the slopes scene's cliff edges) and reaches every goal.
// One ctest entry per scene. Frames and path are printed (numbers in the README).
class HiTMapEpisode : public testing::TestWithParam<const char*> {};

TEST_P(HiTMapEpisode, ReachesTheGoalWithoutCollision) {
  const std::string scene = GetParam();
  const std::uint64_t seed = 1;
  SCOPED_TRACE("scene:" + scene + ", seed " + std::to_string(seed));
  const auto world = hitmap::world::loadWorld("scene:" + scene);
  std::unique_ptr<hitmap::navigation::NavigationAgent> agent;
  const auto r = hitmap::test::runQuery(world, "hitmap", seed, 1500, &agent);
  std::cout << scene << " hitmap: " << hitmap::sim::terminationName(r.termination) << " in " << r.frames << " frames, "
            << r.path_length_m << " m, " << r.heading_reversals << " heading reversals, final distance "
            << r.final_distance_m << " m\n";
  maybeWritePicture(world, *agent, r, scene);
  EXPECT_EQ(r.termination, hitmap::sim::Termination::Goal) << hitmap::sim::terminationName(r.termination);
  EXPECT_LE(r.final_distance_m, 0.3);
  const auto& q = world.queries().front();
  EXPECT_GT(r.path_length_m, (q.goal - q.start).norm() - 0.3);  // no shortcut through walls
  if (scene == "forest") {
    EXPECT_LT(r.path_length_m, 1.5 * (q.goal - q.start).norm());  // open: not far off straight
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, HiTMapEpisode, testing::Values("rooms", "forest", "slopes", "lowwall", "bugtrap"),
                         [](const testing::TestParamInfo<const char*>& p) { return std::string(p.param); });

TEST(Navigation, RegistryListsThePlannersAndRefusesAnUnknownName) {
  EXPECT_EQ(hitmap::planners::plannerNames().front(), "hitmap");
  try {
    hitmap::planners::makePlanner("teleport");
    FAIL() << "unknown planner accepted";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown planner 'teleport' (known: hitmap"), std::string::npos) << e.what();
  }
}
