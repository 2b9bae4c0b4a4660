// HiTMapPlanner::Params::retreat_after_frames (not the paper's; a recovery as move_base has them): when the planner
// has had nothing to drive to for that many frames, the robot drives back retreat_m along its own trail and plans
// again from there. scene:rooms layout 5, seed 1: at frame 97 the robot stands in the first room's south-west corner
// with no frontier it can reach, and without the retreat it turns on the spot for 78 frames until one turns up.
// Ground truth: the simulator's poses (noise-free odometry, so the trail in O is the true path) and the episode's
// end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/navigation/NavigationAgent.h"
#include "hitmap/planners/hitmap/HiTMapPlanner.h"
#include "hitmap/sim/Episode.h"
#include "hitmap/world/WorldLoader.h"
#include "support/AgentTap.h"
#include "support/NavigationConfig.h"

namespace {

using hitmap::Vec2;
using hitmap::planners::HiTMapPlanner;
using hitmap::sim::Termination;

constexpr int kMaxFrames = 1500;
constexpr std::uint64_t kSeed = 1;

// Per frame: the true position, and the plan's mode and waypoints.
class PlanRecorder : public hitmap::test::AgentTap {
 public:
  using AgentTap::AgentTap;
  struct Frame {
    Vec2 position = Vec2::Zero();
    std::string mode;
    std::vector<Vec2> waypoints;
  };
  std::vector<Frame> frames;

 private:
  void afterStep(const hitmap::sim::AgentInput& in, hitmap::sim::AgentCommand&) override {
    frames.push_back({in.T_O_B.translation(), agent().lastPlan().mode, agent().lastPlan().waypoints_O});
  }
};

struct RetreatRun {
  hitmap::sim::EpisodeResult result;
  std::vector<PlanRecorder::Frame> frames;
};

RetreatRun run(int retreat_after_frames) {
  const auto world = hitmap::world::loadWorld("scene:rooms?seed=5");
  HiTMapPlanner::Params p;
  p.retreat_after_frames = retreat_after_frames;
  hitmap::navigation::NavigationAgent agent(hitmap::test::simAgentConfig(), std::make_unique<HiTMapPlanner>(p));
  PlanRecorder recorder(agent);
  RetreatRun r;
  r.result = hitmap::test::runQuery(world, recorder, kSeed, kMaxFrames);
  r.frames = std::move(recorder.frames);
  return r;
}

// The longest run of frames in a row whose plan was empty with mode "none".
int longestNothing(const std::vector<PlanRecorder::Frame>& frames) {
  int run = 0, longest = 0;
  for (const auto& f : frames) {
    run = f.mode == "none" && f.waypoints.empty() ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  return longest;
}

}  // namespace

TEST(Retreat, DrivesBackAlongItsTrailInsteadOfTurningOnTheSpotWithNothingToDriveTo) {
  const auto without = run(0);
  ASSERT_EQ(without.result.termination, Termination::Goal) << "seed " << kSeed;
  ASSERT_GE(longestNothing(without.frames), 60)
      << "seed " << kSeed << ": the run no longer stands with nothing to drive to; find another that does";

  const int after = HiTMapPlanner::Params{}.retreat_after_frames;
  const double retreat_m = HiTMapPlanner::Params{}.retreat_m;
  const auto with = run(after);
  EXPECT_EQ(with.result.termination, Termination::Goal) << "seed " << kSeed;
  EXPECT_LT(with.result.frames, without.result.frames) << "seed " << kSeed;
  EXPECT_EQ(longestNothing(with.frames), after) << "seed " << kSeed;
  // The first retreat: its waypoints after the robot are points the robot passed before, newest first, and they
  // reach retreat_m back along the trail (its spacing is 0.3 m: at most that much further).
  const auto first =
      std::find_if(with.frames.begin(), with.frames.end(), [](const auto& f) { return f.mode == "retreat"; });
  ASSERT_NE(first, with.frames.end()) << "seed " << kSeed;
  const std::size_t at = static_cast<std::size_t>(first - with.frames.begin());
  ASSERT_GE(first->waypoints.size(), 3u);
  EXPECT_NEAR((first->waypoints.front() - first->position).norm(), 0.0, 1e-9);
  double along = 0.0;
  std::size_t last_seen = at;
  for (std::size_t k = 1; k < first->waypoints.size(); ++k) {
    along += (first->waypoints[k] - first->waypoints[k - 1]).norm();
    // The frame the robot stood at this waypoint: before the last one's, going back in time.
    std::size_t f = last_seen;
    while (f > 0 && (with.frames[f - 1].position - first->waypoints[k]).norm() > 1e-9) --f;
    ASSERT_GT(f, 0u) << "waypoint " << k << " is not a position the robot passed";
    EXPECT_LT(f - 1, last_seen) << "waypoint " << k;
    last_seen = f - 1;
  }
  EXPECT_GE(along, retreat_m);
  EXPECT_LE(along, retreat_m + 0.6);
  // Once something is to be driven to again, the retreat ends.
  const auto after_retreat = std::find_if(first, with.frames.end(), [](const auto& f) { return f.mode == "explore"; });
  ASSERT_NE(after_retreat, with.frames.end());
  EXPECT_LT(after_retreat - first, 20) << "seed " << kSeed;
}

TEST(Retreat, BadValuesAreRefusedByName) {
  for (const auto& [after, metres, key] :
       {std::tuple{-1, 2.5, "retreat_after_frames"}, std::tuple{14, 0.0, "retreat_m"},
        std::tuple{14, std::nan(""), "retreat_m"}}) {
    HiTMapPlanner::Params p;
    p.retreat_after_frames = after;
    p.retreat_m = metres;
    try {
      HiTMapPlanner planner(p);
      ADD_FAILURE() << key << " accepted";
    } catch (const hitmap::Error& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}
