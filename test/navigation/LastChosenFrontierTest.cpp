// F_last of HiTMap's utility U(F) = W_d dist(F, goal) + W_l dist(F_last, F) is "the last chosen position" (the
// paper's eq. 3): it stays where the robot last headed when that frontier is given up - reached, blocked, stalled
// or cut - so that the next choice, made right there, weighs the distance from it. Until stop 27 it was cleared
// with the frontier, and every choice after a give-up ranked by the goal distance alone: in the bug trap's U the
// robot crossed from one inner corner to the other (8 reversals, 2.51x the optimal path; now 6 and 2.39x, README).
// Ground truth: the episode (goal, no collision) and the planner's own record of what it drove to.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "hitmap/navigation/NavigationAgent.h"
#include "hitmap/planners/hitmap/HiTMapPlanner.h"
#include "hitmap/sim/Episode.h"
#include "hitmap/world/WorldLoader.h"
#include "support/AgentTap.h"
#include "support/NavigationConfig.h"

namespace {

using hitmap::Vec2;
using hitmap::planners::HiTMapPlanner;

// The navigation agent, recording after each frame what the planner drives to and its F_last.
class Recorder : public hitmap::test::AgentTap {
 public:
  struct Frame {
    std::optional<Vec2> driving_to, last_chosen;
  };
  Recorder(hitmap::navigation::NavigationAgent& agent, const HiTMapPlanner& planner)
      : AgentTap(agent), planner_(planner) {}
  std::vector<Frame> frames;

 private:
  void afterStep(const hitmap::sim::AgentInput&, hitmap::sim::AgentCommand&) override {
    frames.push_back({planner_.drivingTo(), planner_.lastChosen()});
  }
  const HiTMapPlanner& planner_;
};

}  // namespace

TEST(LastChosenFrontier, OutlivesTheFrontierGivenUpAndIsTheOneDrivenTo) {
  SCOPED_TRACE("scene:bugtrap, seed 1, the paper's weights");
  const auto world = hitmap::world::loadWorld("scene:bugtrap");
  auto planner = std::make_unique<HiTMapPlanner>(HiTMapPlanner::Params{});
  const HiTMapPlanner& p = *planner;
  hitmap::navigation::NavigationAgent agent(hitmap::test::simAgentConfig(), std::move(planner));
  Recorder recorder(agent, p);
  const auto r = hitmap::test::runQuery(world, recorder, 1, 1500);
  ASSERT_EQ(r.termination, hitmap::sim::Termination::Goal) << hitmap::sim::terminationName(r.termination);

  std::size_t first = 0;
  while (first < recorder.frames.size() && !recorder.frames[first].last_chosen) ++first;
  ASSERT_LT(first, recorder.frames.size()) << "no frontier was chosen";
  int given_up = 0;  // frames that begin with no frontier to drive to, after one was chosen
  std::optional<Vec2> previous;
  for (std::size_t f = first; f < recorder.frames.size(); ++f) {
    const auto& fr = recorder.frames[f];
    ASSERT_TRUE(fr.last_chosen.has_value()) << "frame " << f;  // never cleared again
    if (fr.driving_to) {
      EXPECT_EQ(*fr.driving_to, *fr.last_chosen) << "frame " << f;
    } else {
      ++given_up;
      // Nothing chosen this frame: F_last is still the frontier chosen last.
      if (previous) {
        EXPECT_EQ(*fr.last_chosen, *previous) << "frame " << f;
      }
    }
    previous = fr.last_chosen;
  }
  // The episode gives frontiers up (backtracing to the goal at the end, among others): the rule is exercised.
  EXPECT_GE(given_up, 5);
}
