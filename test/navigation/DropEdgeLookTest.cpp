// HiTMapPlanner::Params::look_frames at a drop's edge: a path cut at hidden cells beside the robot makes the robot
// turn on the spot to look, except where the cells were looked over (beyond a drop: the drop hides them, and turning
// does not show them). In scene:slopes the robot explores along the plateau's cliff edge, whose frontiers lie over
// the drop; looking there cost about 16 frames per frontier. Ground truth: the simulator's path length against the
// shortest route on the true map.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "hitmap/navigation/GroundTruth.h"
#include "hitmap/navigation/NavigationAgent.h"
#include "hitmap/planners/hitmap/HiTMapPlanner.h"
#include "hitmap/sim/Episode.h"
#include "hitmap/world/WorldLoader.h"
#include "support/AgentTap.h"
#include "support/NavigationConfig.h"

namespace {

using hitmap::planners::HiTMapPlanner;
using hitmap::sim::Termination;

constexpr std::uint64_t kSeed = 1;

// Counts the frames whose plan was a look (mode "look") from the first frontier choice on.
class LookCounter : public hitmap::test::AgentTap {
 public:
  LookCounter(hitmap::navigation::NavigationAgent& agent, const HiTMapPlanner& planner)
      : AgentTap(agent), planner_(planner) {}
  int looks = 0;

 private:
  void afterStep(const hitmap::sim::AgentInput&, hitmap::sim::AgentCommand&) override {
    if (planner_.lastChosen() && agent().lastPlan().mode == "look") ++looks;
  }
  const HiTMapPlanner& planner_;
};

struct SlopesRun {
  hitmap::sim::EpisodeResult result;
  int looks = 0;
};

SlopesRun run(const hitmap::world::World& world, bool look_at_drop_edges) {
  HiTMapPlanner::Params p;
  p.look_at_drop_edges = look_at_drop_edges;
  auto planner = std::make_unique<HiTMapPlanner>(p);
  const HiTMapPlanner& ref = *planner;
  hitmap::navigation::NavigationAgent agent(hitmap::test::simAgentConfig(), std::move(planner));
  LookCounter counter(agent, ref);
  SlopesRun r;
  r.result = hitmap::test::runQuery(world, counter, kSeed, 1500);
  r.looks = counter.looks;
  return r;
}

}  // namespace

TEST(DropEdgeLook, ExploringAlongTheCliffEdgeGivesItsFrontiersUpWithoutLooking) {
  SCOPED_TRACE("scene:slopes, seed " + std::to_string(kSeed));
  const auto world = hitmap::world::loadWorld("scene:slopes");
  const auto& q = world.queries().front();
  const double optimal = hitmap::navigation::shortestGroundTruthPath(
                             world, q.start, q.goal, hitmap::test::simAgentConfig().map.mapper.inflation.robot_radius_m,
                             hitmap::sim::EpisodeParams{}.goal_tolerance_m)
                             .length_m;
  ASSERT_TRUE(std::isfinite(optimal));

  const auto before = run(world, /*look_at_drop_edges=*/true);
  ASSERT_EQ(before.result.termination, Termination::Goal);
  ASSERT_GT(before.result.path_length_m, 2.5 * optimal) << "the slopes run no longer looks along the cliff edge";
  ASSERT_GE(before.looks, 50);

  const auto now = run(world, /*look_at_drop_edges=*/false);
  EXPECT_EQ(now.result.termination, Termination::Goal);
  EXPECT_LE(now.result.path_length_m, 2.1 * optimal);
  EXPECT_LT(now.result.frames, before.result.frames * 2 / 3);
  EXPECT_LT(now.looks, before.looks / 5);
}
