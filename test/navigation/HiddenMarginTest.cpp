// The controller's leave_hidden_margin rule (default since stop 25). `frontier` in `rooms` layout 2 drove into a
// door whose jambs the camera had looked past: their Unknown cells beside the wall turned hidden, and the robot,
// strictly free in the door, stood inside their cautious margin. Without the rule the controller cut every path at
// the robot and reported Reached where it stood; the planner planned the same path again, and the episode ended
// `stuck` at frame 1098 in the door, 4.3 m from the goal. With it the robot drives on out of the margin: the
// episode runs to its frame limit (`frontier` explores every room before it knows the goal: 1500 frames are not
// enough in this layout). Ground truth: the simulator's termination and collision count.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <memory>

#include "hitmap/navigation/NavigationAgent.h"
#include "hitmap/planners/Registry.h"
#include "hitmap/sim/Episode.h"
#include "hitmap/world/WorldLoader.h"
#include "support/NavigationConfig.h"

namespace {

constexpr std::uint64_t kSeed = 1;
constexpr int kFrames = 1110;    // past the frame the old controller's episode ended `stuck`
constexpr int kDoorFrame = 985;  // from here on that robot stood in the door

// Metres driven from frame `from` on.
double drivenFrom(const hitmap::sim::EpisodeResult& r, int from) {
  double m = 0.0;
  for (std::size_t i = static_cast<std::size_t>(from); i < r.move_lengths_m.size(); ++i) m += r.move_lengths_m[i];
  return m;
}

hitmap::sim::EpisodeResult frontierInRoomsLayout2(bool leave_hidden_margin) {
  const auto world = hitmap::world::loadWorld("scene:rooms?seed=2");
  auto config = hitmap::test::simAgentConfig();
  config.controller.leave_hidden_margin = leave_hidden_margin;
  hitmap::navigation::NavigationAgent agent(config, hitmap::planners::makePlanner("frontier"));
  const auto& q = world.queries().front();
  hitmap::sim::EpisodeParams p;
  p.seed = kSeed;
  p.max_frames = kFrames;
  return hitmap::sim::runEpisode(world, hitmap::Pose2(q.start.x(), q.start.y(), q.start_yaw), q.goal, agent, p);
}

TEST(HiddenMargin, FrontierLeavesTheDoorWhoseJambsTurnedHidden) {
  SCOPED_TRACE("frontier, scene:rooms?seed=2, seed 1");
  ASSERT_TRUE(hitmap::test::simAgentConfig().controller.leave_hidden_margin);
  const auto with_rule = frontierInRoomsLayout2(true);
  EXPECT_EQ(with_rule.termination, hitmap::sim::Termination::Timeout)
      << hitmap::sim::terminationName(with_rule.termination) << " after " << with_rule.frames << " frames";
  EXPECT_EQ(with_rule.frames, kFrames);  // and no collision
  EXPECT_GT(drivenFrom(with_rule, kDoorFrame), 5.0);
  // The deadlock this guards against still happens without the rule (else the scene no longer tests it).
  const auto without = frontierInRoomsLayout2(false);
  EXPECT_EQ(without.termination, hitmap::sim::Termination::Stuck)
      << hitmap::sim::terminationName(without.termination) << " after " << without.frames << " frames";
  EXPECT_LT(without.frames, kFrames);
  EXPECT_LT(drivenFrom(without, kDoorFrame), 0.2);
}

}  // namespace
