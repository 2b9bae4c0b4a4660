// FrontierPlanner's stand rule (frontier.stand_radius_m, stop 25). In `slopes` layout 1 the robot reached a plateau's
// east edge between two frontiers at the drop, one to the north and one to the south. Turning towards one made the
// other the cheaper choice; each change of target restarted the per-target progress timeout, so neither was ever
// blacklisted, and the robot turned from one to the other until the episode ended `stuck` (frame 626). Standing
// within stand_radius_m of one point for progress_timeout_s now blacklists the target of the moment, and the robot
// goes on to the goal. Ground truth: the simulator's termination (a collision would end the episode too).
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>

#include "hitmap/planners/frontier/FrontierPlanner.h"
#include "hitmap/sim/Episode.h"
#include "hitmap/world/WorldLoader.h"
#include "support/NavigationConfig.h"

namespace {

using hitmap::planners::FrontierPlanner;

constexpr std::uint64_t kSeed = 1;
constexpr int kFrames = 1100;

hitmap::sim::EpisodeResult frontierInSlopesLayout1(double stand_radius_m) {
  const auto world = hitmap::world::loadWorld("scene:slopes?seed=1");
  FrontierPlanner::Params params;
  params.stand_radius_m = stand_radius_m;
  return hitmap::test::runQuery(world, std::make_unique<FrontierPlanner>(params), kSeed, kFrames);
}

TEST(FrontierStandRule, TargetsTheChoiceAlternatesBetweenAreGivenUp) {
  SCOPED_TRACE("frontier, scene:slopes?seed=1, seed 1");
  const auto with_rule = frontierInSlopesLayout1(FrontierPlanner::Params{}.stand_radius_m);
  EXPECT_GT(FrontierPlanner::Params{}.stand_radius_m, 0.0);
  EXPECT_EQ(with_rule.termination, hitmap::sim::Termination::Goal)
      << hitmap::sim::terminationName(with_rule.termination) << " after " << with_rule.frames << " frames, "
      << with_rule.final_distance_m << " m from the goal";
  // Without it the episode still ends at that edge (else the scene no longer tests the rule).
  const auto without = frontierInSlopesLayout1(0.0);
  EXPECT_EQ(without.termination, hitmap::sim::Termination::Stuck)
      << hitmap::sim::terminationName(without.termination) << " after " << without.frames << " frames";
}

}  // namespace
