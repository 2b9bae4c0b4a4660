// HiTMap's two planning levels (DESIGN 5.5, 5.7; issue 6): the bounded local area (one topological hop plus the
// submaps in the window) with the component graph beyond it drives the same episode, pose for pose, as planning over
// the whole topology merged into one graph, in the bug trap and the rooms - while holding a fraction of the nodes.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "hitmap/navigation/NavigationAgent.h"
#include "hitmap/planners/Registry.h"
#include "hitmap/sim/Episode.h"
#include "hitmap/world/WorldLoader.h"
#include "support/NavigationConfig.h"

namespace {

struct Drive {
  hitmap::sim::EpisodeResult result;
  std::unique_ptr<hitmap::navigation::NavigationAgent> agent;
};

// whole: every submap in the local area (no hop limit, no cap); else the default local area.
Drive drive(const hitmap::world::World& world, bool whole) {
  auto config = hitmap::test::simAgentConfig();
  if (whole) {
    config.map.local_area.hops = 1 << 20;
    config.map.local_area.max_submaps = 0;
  }
  Drive run;
  run.agent = std::make_unique<hitmap::navigation::NavigationAgent>(config, hitmap::planners::makePlanner("hitmap"));
  const auto& q = world.queries().front();
  hitmap::sim::EpisodeParams p;
  p.seed = 1;
  p.max_frames = 1500;
  run.result = hitmap::sim::runEpisode(world, hitmap::Pose2(q.start.x(), q.start.y(), q.start_yaw), q.goal, *run.agent, p);
  return run;
}

}  // namespace

class TwoLevelPlanning : public testing::TestWithParam<const char*> {};

TEST_P(TwoLevelPlanning, DrivesTheSameEpisodeAsTheWholeTopologyWithAFractionOfTheNodes) {
  const std::string world_name = GetParam();
  SCOPED_TRACE(world_name + ", seed 1");
  const auto world = hitmap::world::loadWorld(world_name);
  const Drive local = drive(world, false);
  const Drive whole = drive(world, true);
  ASSERT_EQ(local.result.termination, hitmap::sim::Termination::Goal);
  ASSERT_EQ(whole.result.termination, hitmap::sim::Termination::Goal);
  ASSERT_EQ(local.result.frames, whole.result.frames);
  ASSERT_EQ(local.result.trajectory.size(), whole.result.trajectory.size());
  for (std::size_t i = 0; i < local.result.trajectory.size(); ++i) {
    const auto& a = local.result.trajectory[i];
    const auto& b = whole.result.trajectory[i];
    ASSERT_TRUE(a.x == b.x && a.y == b.y && a.yaw == b.yaw) << "frame " << i;
  }
  // The whole topology merged every submap; the two levels merged a few (peak container sizes).
  auto& local_map = local.agent->map();
  auto& whole_map = whole.agent->map();
  ASSERT_GE(local_map.topology().submapCount(), 4u);
  EXPECT_EQ(whole_map.localArea().submaps().size(), whole_map.topology().submapCount());
  EXPECT_LT(local_map.localArea().submaps().size(), local_map.topology().submapCount());
  EXPECT_LT(local_map.memory().local_area, whole_map.memory().local_area);
}

INSTANTIATE_TEST_SUITE_P(Scenes, TwoLevelPlanning, testing::Values("scene:bugtrap", "scene:rooms"),
                         [](const testing::TestParamInfo<const char*>& p) { return std::string(p.param).substr(6); });
