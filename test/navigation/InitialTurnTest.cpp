// HiTMapPlanner::Params::initial_turn_rad (not the paper's): before its first choice the robot turns on the spot
// until its heading has turned that much, so that the forward camera has seen the ground all round the start. In
// the bug trap's pocket that is the frontiers behind and beside the start, which the robot otherwise cleared one
// drive at a time (README, section Navigation, "The initial turn"). Ground truth: the simulator's pose (noise-free
// odometry), the agent's commands, and the start's surroundings, all floor within 1.5 m in scene:bugtrap.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/navigation/NavigationAgent.h"
#include "hitmap/navigation/RunConfig.h"
#include "hitmap/planners/hitmap/HiTMapPlanner.h"
#include "hitmap/sim/Episode.h"
#include "hitmap/world/WorldLoader.h"
#include "support/AgentTap.h"
#include "support/NavigationConfig.h"

namespace {

using hitmap::Pose2;
using hitmap::Vec2;
using hitmap::planners::HiTMapPlanner;

constexpr std::uint32_t kFrames = 40;

// Records, for the first kFrames frames, the pose, the command, whether the plan was a look (no waypoints) and F_last,
// and the known fraction of the ground 0.5-1.5 m around the robot; wheels may be held for the first held_frames.
class Recorder : public hitmap::test::AgentTap {
 public:
  struct Frame {
    Pose2 pose;
    double v = 0.0, w = 0.0;
    bool look = false;
    bool chosen = false;
    double known_fraction = 0.0;
  };
  Recorder(hitmap::navigation::NavigationAgent& agent, const HiTMapPlanner& planner, std::uint32_t held_frames)
      : AgentTap(agent), planner_(planner), held_frames_(held_frames) {}
  std::vector<Frame> frames;

 private:
  void afterStep(const hitmap::sim::AgentInput& in, hitmap::sim::AgentCommand& c) override {
    if (in.frame < held_frames_) c.v_mps = c.w_rps = 0.0;
    if (in.frame >= kFrames) return;
    Frame f;
    f.pose = in.T_O_B;
    f.v = c.v_mps;
    f.w = c.w_rps;
    f.look = agent().lastPlan().waypoints_O.empty();
    f.chosen = planner_.lastChosen().has_value();
    f.known_fraction = knownFraction(in.T_O_B.translation());
    frames.push_back(f);
  }
  double knownFraction(const Vec2& robot) const {
    const auto& occ = agent().map().occupancy();
    int known = 0, all = 0;
    for (int iy = 0; iy < occ.grid.size; ++iy)
      for (int ix = 0; ix < occ.grid.size; ++ix) {
        const double r = (occ.grid.cellCenter(ix, iy) - robot).norm();
        if (r < 0.5 || r > 1.5) continue;
        ++all;
        known += occ.classes[occ.grid.index(ix, iy)] != hitmap::map::CellClass::Unknown;
      }
    return all > 0 ? static_cast<double>(known) / all : 0.0;
  }
  const HiTMapPlanner& planner_;
  std::uint32_t held_frames_;
};

// The bug trap's own query, or from its start to `goal` when given; the depth camera, or the lidar.
struct TurnRun {
  double initial_turn_rad = 2.0 * M_PI;
  std::uint32_t held_frames = 0;
  std::optional<Vec2> goal;
  bool lidar = false;
};

std::vector<Recorder::Frame> firstFrames(const TurnRun& run, hitmap::sim::EpisodeResult* result = nullptr) {
  const auto world = hitmap::world::loadWorld("scene:bugtrap");
  HiTMapPlanner::Params params;
  params.initial_turn_rad = run.initial_turn_rad;
  auto planner = std::make_unique<HiTMapPlanner>(params);
  const HiTMapPlanner& p = *planner;
  // The lidar with the real profile's agent (its 15 m window, and the ground it assumes in the lidar's blind disc).
  hitmap::navigation::NavigationAgent agent(
      run.lidar ? hitmap::navigation::runProfile("real").agent : hitmap::test::simAgentConfig(), std::move(planner));
  Recorder recorder(agent, p, run.held_frames);
  const auto& q = world.queries().front();
  hitmap::sim::EpisodeParams ep;
  ep.seed = 1;
  ep.max_frames = static_cast<int>(kFrames);
  ep.lidar = run.lidar;
  const auto r = hitmap::sim::runEpisode(world, Pose2(q.start.x(), q.start.y(), q.start_yaw),
                                         run.goal ? *run.goal : q.goal, recorder, ep);
  if (result) *result = r;
  return recorder.frames;
}

std::vector<Recorder::Frame> firstFrames(double initial_turn_rad) {
  TurnRun run;
  run.initial_turn_rad = initial_turn_rad;
  return firstFrames(run);
}

// Frames from the first that look (no waypoints).
std::size_t lookFrames(const std::vector<Recorder::Frame>& frames) {
  std::size_t n = 0;
  while (n < frames.size() && frames[n].look) ++n;
  return n;
}

}  // namespace

TEST(InitialTurn, TurnsOnTheSpotUntilTheHeadingHasTurnedThatMuchThenChooses) {
  const double look_rps = hitmap::test::simAgentConfig().look_around_rps;
  const double per_frame = look_rps * 0.5;  // the episode's 0.5 s frames
  for (const double turn : {2.0 * M_PI, M_PI}) {
    SCOPED_TRACE("scene:bugtrap, seed 1, initial_turn_rad " + std::to_string(turn));
    const auto frames = firstFrames(turn);
    ASSERT_EQ(frames.size(), kFrames);
    const std::size_t looks = lookFrames(frames);
    // The frames' turns add up: the last look is the first frame whose turn so far reaches `turn`.
    EXPECT_EQ(looks, static_cast<std::size_t>(std::ceil(turn / per_frame - 1e-9)));
    double turned = 0.0;
    for (std::size_t f = 0; f < looks; ++f) {
      EXPECT_EQ(frames[f].v, 0.0) << "frame " << f;
      EXPECT_DOUBLE_EQ(frames[f].w, look_rps) << "frame " << f;
      EXPECT_FALSE(frames[f].chosen) << "frame " << f;
      EXPECT_NEAR((frames[f].pose.translation() - frames[0].pose.translation()).norm(), 0.0, 1e-9) << "frame " << f;
      if (f > 0) turned += std::abs(hitmap::wrapAngle(frames[f].pose.yaw - frames[f - 1].pose.yaw));
    }
    EXPECT_LT(turned, turn);
    turned += std::abs(hitmap::wrapAngle(frames[looks].pose.yaw - frames[looks - 1].pose.yaw));
    EXPECT_GE(turned, turn);
    // Then the planner chooses a frontier and the robot drives.
    EXPECT_TRUE(frames[looks].chosen);
    EXPECT_FALSE(frames[looks].look);
    EXPECT_GT(frames[looks + 2].v, 0.0);
  }
}

TEST(InitialTurn, HasSeenTheGroundAllRoundTheStartBeforeTheFirstChoice) {
  SCOPED_TRACE("scene:bugtrap, seed 1: floor all round the start within 1.5 m");
  const auto turned = firstFrames(2.0 * M_PI);
  const auto straight = firstFrames(0.0);
  const std::size_t first = lookFrames(turned);
  ASSERT_LT(first, turned.size());
  ASSERT_EQ(lookFrames(straight), 0u);
  ASSERT_TRUE(straight[0].chosen);
  // At the first choice: after the turn the camera has seen nearly all the annulus (its floor rows are denser
  // than the 0.1 m cells within 1.3 m); without it, its field of view (77 of 360 degrees) and the assumed ground.
  EXPECT_GT(turned[first].known_fraction, 0.9);
  EXPECT_LT(straight[0].known_fraction, 0.35);
}

TEST(InitialTurn, EndsAfterAFrameInWhichTheRobotDidNotTurn) {
  SCOPED_TRACE("scene:bugtrap, seed 1, wheels held for 5 frames");
  TurnRun run;
  run.held_frames = 5;
  const auto frames = firstFrames(run);
  // Frame 0 looks; in frame 1 the heading has not changed, so the planner chooses a frontier.
  EXPECT_EQ(lookFrames(frames), 1u);
  EXPECT_TRUE(frames[1].chosen);
}

TEST(InitialTurn, OffChoosesInTheFirstFrame) {
  const auto frames = firstFrames(0.0);
  EXPECT_EQ(lookFrames(frames), 0u);
  EXPECT_TRUE(frames[0].chosen);
}

TEST(InitialTurn, AGoalKnownFromTheStartEndsIt) {
  SCOPED_TRACE("scene:bugtrap, seed 1, the goal 1.2 m ahead of the start (7.5, 4.5), facing it");
  hitmap::sim::EpisodeResult r;
  TurnRun run;
  run.goal = Vec2(7.5, 5.7);
  const auto frames = firstFrames(run, &r);
  ASSERT_EQ(r.termination, hitmap::sim::Termination::Goal) << hitmap::sim::terminationName(r.termination);
  // The first frame's map holds a roadmap node near the goal: the planner backtraces at once, and the whole run
  // takes fewer frames than the turn alone would (14).
  EXPECT_EQ(lookFrames(frames), 0u);
  EXPECT_LT(frames.size(), 14u);
}

TEST(InitialTurn, ALidarThatSeesAllRoundSkipsIt) {
  SCOPED_TRACE("scene:bugtrap, seed 1, the lidar (360 deg) and the real profile's agent");
  TurnRun run;
  run.lidar = true;
  const auto frames = firstFrames(run);
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(lookFrames(frames), 0u);
  EXPECT_TRUE(frames[0].chosen);
  // Its first frame has already seen the ground all round the start, as the camera has only after the turn.
  EXPECT_GT(frames[0].known_fraction, 0.9);
}

TEST(InitialTurn, RefusesANegativeOrNonFiniteTurn) {
  for (const double bad : {-1.0, std::nan(""), HUGE_VAL}) {
    HiTMapPlanner::Params p;
    p.initial_turn_rad = bad;
    try {
      HiTMapPlanner planner(p);
      ADD_FAILURE() << "accepted initial_turn_rad " << bad;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("HiTMapPlanner: initial_turn_rad must be finite and >= 0"),
                std::string::npos)
          << e.what();
    }
  }
}
