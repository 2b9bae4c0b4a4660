// Two rules of stop 25, the controller's leave_hidden_margin (default on) and BlockedSpots keeping only the robot's
// own cell (blocked.robot_keep_m, default 0; 0.15 m before). `frontier` in `rooms` layout 2 drove into a door whose
// jambs the camera had looked past: their Unknown cells beside the wall turned hidden, and the robot, strictly free
// in the door, stood inside their cautious margin. With neither rule the controller cut every path at the robot
// and reported Reached where it stood; the spot BlockedSpots made kept the cell beside the robot free, the planner
// planned the same path again, and the episode ended `stuck` at frame 1098 in the door, 4.3 m from the goal. The
// controller's rule alone (or the spot's alone) gets the robot out of the margin: the episode runs to its frame
// limit (`frontier` explores every room before it knows the goal). Ground truth: the simulator's termination (a
// collision ends it too) and the metres driven.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>

#include "hitmap/planners/frontier/FrontierPlanner.h"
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

// (leave_hidden_margin, blocked.robot_keep_m) of a run, and whether it ends `stuck` in the door.
struct Case {
  bool leave_hidden_margin;
  double robot_keep_m;
  bool stands;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << "leave_hidden_margin " << c.leave_hidden_margin << ", robot_keep_m " << c.robot_keep_m;
}

class HiddenMargin : public ::testing::TestWithParam<Case> {};

TEST_P(HiddenMargin, FrontierLeavesTheDoorWhoseJambsTurnedHidden) {
  const Case c = GetParam();
  SCOPED_TRACE(::testing::Message() << "frontier, scene:rooms?seed=2, seed " << kSeed << ", leave_hidden_margin "
                                    << c.leave_hidden_margin << ", blocked.robot_keep_m " << c.robot_keep_m);
  const auto world = hitmap::world::loadWorld("scene:rooms?seed=2");
  auto config = hitmap::test::simAgentConfig();
  config.controller.leave_hidden_margin = c.leave_hidden_margin;
  // The controller of stop 25: since stop 27 its blocked robot turns to a free heading, which changes this episode
  // long before the door (frame 198), and the robot never comes to stand there.
  config.controller.seek_free_heading = false;
  hitmap::planners::FrontierPlanner::Params fp;
  fp.blocked.robot_keep_m = c.robot_keep_m;
  const auto r =
      hitmap::test::runQuery(world, config, std::make_unique<hitmap::planners::FrontierPlanner>(fp), kSeed, kFrames);
  if (c.stands) {
    // The deadlock the rules guard against still happens without them (else the scene no longer tests them).
    EXPECT_EQ(r.termination, hitmap::sim::Termination::Stuck)
        << hitmap::sim::terminationName(r.termination) << " after " << r.frames << " frames";
    EXPECT_LT(drivenFrom(r, kDoorFrame), 0.2);
  } else {
    EXPECT_EQ(r.termination, hitmap::sim::Termination::Timeout)  // not stuck, no collision
        << hitmap::sim::terminationName(r.termination) << " after " << r.frames << " frames";
    EXPECT_GT(drivenFrom(r, kDoorFrame), 5.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Rules, HiddenMargin,
                         ::testing::Values(Case{true, 0.0, false},    // the defaults
                                           Case{true, 0.15, false},   // the controller's rule alone
                                           Case{false, 0.0, false},   // the spot's rule alone
                                           Case{false, 0.15, true}),  // neither: the behaviour before stop 25
                         [](const ::testing::TestParamInfo<Case>& param) {
                           return std::string(param.param.leave_hidden_margin ? "Leave" : "Stay") +
                                  (param.param.robot_keep_m > 0.0 ? "KeepNextCell" : "KeepOwnCell");
                         });

}  // namespace
