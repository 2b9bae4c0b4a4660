// controller.look_before_unknown (PurePursuitController): Unknown cells that the robot's disc would cover along the
// next part of its path, lying beside the camera's field of view, make the robot turn on the spot towards them
// before it drives over them. The run below is the W_d / W_l ablation's one collision (stop 28): backtracing into
// the bug trap's goal box, the robot turned into the door past the east jamb, a wall end that was beside the camera's
// view all along (Unknown and never looked over, so the cautious mask let the disc over it). Ground truth: the
// simulator's collision check against the scene's walls.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "hitmap/navigation/NavigationAgent.h"
#include "hitmap/navigation/RunConfig.h"
#include "hitmap/planners/hitmap/HiTMapPlanner.h"
#include "hitmap/sim/Episode.h"
#include "hitmap/world/WorldLoader.h"
#include "support/NavigationConfig.h"

namespace {

using hitmap::planners::HiTMapPlanner;
using hitmap::sim::Termination;

constexpr int kMaxFrames = 1500;
constexpr std::uint64_t kSeed = 1;

hitmap::sim::EpisodeResult run(bool look) {
  const auto world = hitmap::world::loadWorld("scene:bugtrap");
  auto config = hitmap::navigation::runProfile("sim").agent;  // the camera's view, as `hitmap navigate` has it
  config.controller.look_before_unknown = look;
  HiTMapPlanner::Params p;
  p.w_d = 0.4;
  p.w_l = 0.6;
  return hitmap::test::runQuery(world, config, std::make_unique<HiTMapPlanner>(p), kSeed, kMaxFrames);
}

}  // namespace

TEST(LookBeforeUnknown, TheControllersViewIsTheSensors) {
  const auto sim = hitmap::navigation::runProfile("sim");
  EXPECT_DOUBLE_EQ(sim.agent.controller.view_half_angle_rad, 0.5 * sim.episode.camera.hfov_rad);
  EXPECT_DOUBLE_EQ(sim.agent.controller.view_min_range_m, sim.episode.camera.min_range_m);
  const auto real = hitmap::navigation::runProfile("real");  // the lidar sees all round
  EXPECT_DOUBLE_EQ(real.agent.controller.view_half_angle_rad, M_PI);
  EXPECT_DOUBLE_EQ(real.agent.controller.view_min_range_m, 0.0);
}

TEST(LookBeforeUnknown, TheBugTrapRunThatClippedTheGoalBoxsUnseenJambReachesTheGoal) {
  const auto without = run(false);
  ASSERT_EQ(without.termination, Termination::Collision)
      << "seed " << kSeed << ": the run no longer meets the unseen jamb ("
      << hitmap::sim::terminationName(without.termination) << " after " << without.frames
      << " frames); find another that does";
  const auto with = run(true);
  EXPECT_EQ(with.termination, Termination::Goal)
      << "seed " << kSeed << ": " << hitmap::sim::terminationName(with.termination) << " after " << with.frames
      << " frames";
}
