// HiTMapPlanner's stall rule (hitmap.avoid_frames; the soak's stalls, issue 7): the wheels stop for 40 frames in
// the middle of a rooms episode while the planner keeps planning. After stall_frames frames of standing the
// next metre of the paths it gave meanwhile becomes avoided places, held for avoid_frames frames; every plan
// while they last keeps its waypoints off them (but for the start node at the robot), they expire at their frame
// unless a later stall renews them, and the robot, its wheels turning again, still reaches the goal. With the
// rule off no place is made. (Here the frontier is given up at the same frame, so the plans that follow head
// elsewhere with or without the places; the route the rule changes is the soak's, `scripts/soak.sh`.)
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "hitmap/navigation/NavigationAgent.h"
#include "hitmap/planners/Registry.h"
#include "hitmap/planners/hitmap/HiTMapPlanner.h"
#include "hitmap/sim/Episode.h"
#include "hitmap/world/WorldLoader.h"
#include "support/AgentTap.h"
#include "support/NavigationConfig.h"

namespace {

using hitmap::Vec2;
using hitmap::planners::AvoidedPlaces;
using hitmap::planners::HiTMapPlanner;

constexpr std::uint32_t kStuckFrom = 120, kStuckTo = 160;

// The navigation agent with wheels that do not turn in [kStuckFrom, kStuckTo); records each frame's plan, the
// robot's estimate and the planner's avoided places.
class StuckWheels : public hitmap::test::AgentTap {
 public:
  struct Frame {
    Vec2 robot_O = Vec2::Zero();
    std::vector<Vec2> plan_O;
    std::vector<AvoidedPlaces::Place> places;
  };
  StuckWheels(hitmap::navigation::NavigationAgent& agent, const HiTMapPlanner& planner)
      : AgentTap(agent), planner_(planner) {}
  std::vector<Frame> frames;

 private:
  void afterStep(const hitmap::sim::AgentInput& in, hitmap::sim::AgentCommand& c) override {
    frames.push_back({in.T_O_B.translation(), agent().lastPlan().waypoints_O, planner_.avoided().places()});
    if (in.frame >= kStuckFrom && in.frame < kStuckTo) c.v_mps = c.w_rps = 0.0;
  }
  const HiTMapPlanner& planner_;
};

struct Drive {
  hitmap::sim::EpisodeResult result;
  std::vector<StuckWheels::Frame> frames;
  HiTMapPlanner::Params params;
};

Drive drive(int avoid_frames) {
  const auto world = hitmap::world::loadWorld("scene:rooms");
  Drive run;
  run.params.avoid_frames = avoid_frames;
  auto planner = std::make_unique<HiTMapPlanner>(run.params);
  const HiTMapPlanner& p = *planner;
  hitmap::navigation::NavigationAgent agent(hitmap::test::simAgentConfig(), std::move(planner));
  StuckWheels wheels(agent, p);
  run.result = hitmap::test::runQuery(world, wheels, 1, 1500);
  run.frames = std::move(wheels.frames);
  return run;
}

}  // namespace

TEST(StallRule, APathTheRobotStalledOnIsAvoidedUntilThePlacesExpire) {
  SCOPED_TRACE("scene:rooms, seed 1");
  const Drive run = drive(HiTMapPlanner::Params{}.avoid_frames);
  ASSERT_EQ(run.result.termination, hitmap::sim::Termination::Goal);  // not Collision either
  // The first frame with places: within the stuck frames, at most stall_frames + 1 after the wheels stopped (the
  // robot may have stood within 0.3 m of the spot a frame or two before).
  std::size_t first = 0;
  while (first < run.frames.size() && run.frames[first].places.empty()) ++first;
  ASSERT_LT(first, run.frames.size()) << "no place was avoided";
  EXPECT_GT(first, static_cast<std::size_t>(kStuckFrom));
  EXPECT_LE(first, kStuckFrom + static_cast<std::size_t>(run.params.stall_frames) + 1);
  const std::size_t made = run.frames[first].places.size();
  EXPECT_GE(made, 2u);  // at least the next metre of one path (waypoints 0.3-0.4 m apart)
  for (const auto& place : run.frames[first].places)
    EXPECT_EQ(place.until_frame, first + static_cast<std::size_t>(run.params.avoid_frames));
  // While they last, every plan keeps off them, but for the start nodes beside the robot.
  int checked = 0;
  for (std::size_t f = first; f < run.frames.size() && !run.frames[f].places.empty(); ++f) {
    const auto& fr = run.frames[f];
    for (std::size_t i = 1; i < fr.plan_O.size(); ++i) {
      // The path's start node (after a step out of a margin, its third point) may lie in a place.
      if (i <= 2 && (fr.plan_O[i] - fr.robot_O).norm() <= 2.0 * run.params.start_radius_m) continue;
      for (const auto& place : fr.places)
        EXPECT_GT((fr.plan_O[i] - place.position_O).norm(), run.params.avoid_radius_m)
            << "frame " << f << ", waypoint " << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
  // They expire at their frame, unless a later stall there renewed them.
  const std::size_t gone = first + static_cast<std::size_t>(run.params.avoid_frames);
  ASSERT_LT(gone, run.frames.size());
  for (const auto& place : run.frames[gone].places)
    for (const auto& old : run.frames[first].places)
      if ((place.position_O - old.position_O).norm() < 1e-9) {
        EXPECT_GT(place.until_frame, gone);
      }
}

TEST(StallRule, OffMakesNoPlace) {
  const Drive run = drive(0);
  for (const auto& f : run.frames) ASSERT_TRUE(f.places.empty());
  EXPECT_NE(run.result.termination, hitmap::sim::Termination::Collision);
}
