#include "hitmap/sim/Episode.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/world/WorldLoader.h"

using hitmap::Pose2;
using hitmap::Vec2;
using hitmap::sim::AgentCommand;
using hitmap::sim::AgentInput;
using hitmap::sim::EpisodeParams;
using hitmap::sim::Termination;

namespace {

// A scripted agent: a function of the input.
class Scripted : public hitmap::sim::Agent {
 public:
  explicit Scripted(std::function<AgentCommand(const AgentInput&)> f) : f_(std::move(f)) {}
  AgentCommand step(const AgentInput& in) override {
    last = in;
    ++calls;
    return f_(in);
  }
  AgentInput last;
  int calls = 0;

 private:
  std::function<AgentCommand(const AgentInput&)> f_;
};

// Heads for the goal in O: turn towards it, then drive.
AgentCommand headFor(const AgentInput& in) {
  const Vec2 d = in.T_O_B.inverse() * in.goal_O;
  const double a = std::atan2(d.y(), d.x());
  return std::abs(a) > 0.2 ? AgentCommand{0.0, a > 0 ? 1.0 : -1.0, false} : AgentCommand{0.26, a, false};
}

const hitmap::world::World& bugtrap() {
  static const hitmap::world::World w = hitmap::world::loadWorld("scene:bugtrap");
  return w;
}

}  // namespace

TEST(Episode, ReachesANearGoalAndCountsFramesTimeAndPath) {
  Scripted agent(headFor);
  const Pose2 start(7.5, 4.5, M_PI / 2);
  const auto r = hitmap::sim::runEpisode(bugtrap(), start, Vec2(7.5, 6.0), agent, EpisodeParams{});
  EXPECT_EQ(r.termination, Termination::Goal);
  // 1.5 m less the 0.3 m tolerance at 0.13 m a frame: 10 frames.
  EXPECT_EQ(r.frames, 10);
  EXPECT_DOUBLE_EQ(r.time_s, 5.0);
  EXPECT_NEAR(r.path_length_m, 1.3, 1e-9);
  EXPECT_EQ(r.trajectory.size(), 11u);
  EXPECT_LE(r.final_distance_m, 0.3);
  EXPECT_EQ(agent.calls, 10);
  EXPECT_GT(agent.last.cloud_S->size(), 1000u);
  // No drift: the odometry is the truth, and O is W.
  EXPECT_NEAR(agent.last.T_O_B.y, r.trajectory[9].y, 1e-9);
  EXPECT_EQ(r.reversals, 0);
}

TEST(Episode, EndsOnACollisionWithTheGroundTruthWithTheRobotStoppedAtTheContact) {
  Scripted agent([](const AgentInput&) { return AgentCommand{0.26, 0.0, false}; });
  // North from the start is the trap's wall.
  const auto r = hitmap::sim::runEpisode(bugtrap(), Pose2(7.5, 4.5, M_PI / 2), Vec2(7.5, 14.0), agent, EpisodeParams{});
  EXPECT_EQ(r.termination, Termination::Collision);
  EXPECT_GT(r.frames, 3);
  EXPECT_LT(r.frames, 40);
  EXPECT_FALSE(bugtrap().collidesDisc(r.trajectory.back().translation(), 0.2 - 0.03));
}

TEST(Episode, TimeoutStuckAndGiveUpEndItCleanly) {
  EpisodeParams p;
  p.max_frames = 12;
  Scripted idle([](const AgentInput&) { return AgentCommand{}; });
  const auto timeout = hitmap::sim::runEpisode(bugtrap(), Pose2(7.5, 4.5, 0.0), Vec2(7.5, 14.0), idle, p);
  EXPECT_EQ(timeout.termination, Termination::Timeout);
  EXPECT_EQ(timeout.frames, 12);

  p.max_frames = 1000;
  p.stuck_window_s = 5.0;
  Scripted spin([](const AgentInput&) { return AgentCommand{0.0, 1.0, false}; });
  const auto stuck = hitmap::sim::runEpisode(bugtrap(), Pose2(7.5, 4.5, 0.0), Vec2(7.5, 14.0), spin, p);
  EXPECT_EQ(stuck.termination, Termination::Stuck);
  EXPECT_EQ(stuck.frames, 11);  // within 0.5 m of one spot for more than 5 s of 0.5 s frames

  Scripted quit([](const AgentInput& in) { return AgentCommand{0.0, 0.0, in.frame == 3}; });
  const auto gave_up = hitmap::sim::runEpisode(bugtrap(), Pose2(7.5, 4.5, 0.0), Vec2(7.5, 14.0), quit, p);
  EXPECT_EQ(gave_up.termination, Termination::GaveUp);
  EXPECT_EQ(gave_up.frames, 3);
  EXPECT_STREQ(hitmap::sim::terminationName(gave_up.termination), "gave_up");
}

TEST(Episode, CountsReversalsOfTheLinearVelocity) {
  EpisodeParams p;
  p.max_frames = 9;
  Scripted shuttle([](const AgentInput& in) {
    return AgentCommand{in.frame % 4 < 2 ? 0.2 : -0.2, 0.0, false};  // + + - - + + - - +
  });
  const auto r = hitmap::sim::runEpisode(bugtrap(), Pose2(7.5, 4.5, 0.0), Vec2(7.5, 14.0), shuttle, p);
  EXPECT_EQ(r.reversals, 4);
}

TEST(Episode, TheSameSeedGivesTheSameDriftedRun) {
  EpisodeParams p;
  p.max_frames = 30;
  p.drift.trans_noise_per_m = 0.05;
  p.drift.yaw_bias_per_m = 0.01;
  p.seed = 42;
  SCOPED_TRACE("seed 42");
  auto once = [&] {
    Scripted agent(headFor);
    hitmap::sim::runEpisode(bugtrap(), Pose2(7.5, 4.5, M_PI / 2), Vec2(6.0, 6.5), agent, p);
    return agent.last.T_O_B;
  };
  const Pose2 a = once(), b = once();
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.yaw, b.yaw);
}

TEST(Episode, RefusesAGoalOffTheMapAStartInAnObstacleAndBadParams) {
  Scripted agent(headFor);
  auto message = [&](const Pose2& s, const Vec2& g, const EpisodeParams& p) {
    try {
      hitmap::sim::runEpisode(bugtrap(), s, g, agent, p);
    } catch (const hitmap::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(Pose2(7.5, 4.5, 0.0), Vec2(50.0, 50.0), EpisodeParams{}).find("goal (50"), std::string::npos);
  EXPECT_NE(message(Pose2(0.0, 0.0, 0.0), Vec2(7.5, 6.0), EpisodeParams{}).find("collision"), std::string::npos);
  EpisodeParams bad;
  bad.frame_period_s = 0.0;
  EXPECT_NE(message(Pose2(7.5, 4.5, 0.0), Vec2(7.5, 6.0), bad).find("frame_period_s"), std::string::npos);
  EXPECT_EQ(agent.calls, 0);
}

namespace {

// Drives a script of (v, w, frames) legs, then stops.
struct Leg {
  double v_mps, w_rps;
  int frames;
};

class LegAgent : public hitmap::sim::Agent {
 public:
  explicit LegAgent(std::vector<Leg> legs) : legs_(std::move(legs)) {}
  AgentCommand step(const AgentInput&) override {
    while (leg_ < legs_.size() && done_ >= legs_[leg_].frames) {
      ++leg_;
      done_ = 0;
    }
    if (leg_ >= legs_.size()) return AgentCommand{};
    ++done_;
    return AgentCommand{legs_[leg_].v_mps, legs_[leg_].w_rps, false};
  }

 private:
  std::vector<Leg> legs_;
  std::size_t leg_ = 0;
  int done_ = 0;
};

// Flat open ground, 20 x 20 m around the origin.
const hitmap::world::World& flat() {
  static const hitmap::world::World w("flat", "test:flat", -10.0, -10.0, 400, 400, 0.05);
  return w;
}

// Runs the legs from the origin heading +x (0.5 s frames: 0.2 m/s is 0.1 m a frame), goal out of reach.
hitmap::sim::EpisodeResult drive(const std::vector<Leg>& legs) {
  int frames = 0;
  for (const Leg& l : legs) frames += l.frames;
  EpisodeParams p;
  p.max_frames = frames;
  LegAgent agent(legs);
  return hitmap::sim::runEpisode(flat(), Pose2(0.0, 0.0, 0.0), Vec2(9.0, 9.0), agent, p);
}

// 180 degrees on the spot in four frames (pi / 2 rad/s for 2 s).
const Leg kUTurn{0.0, M_PI / 2, 4};

}  // namespace

TEST(HeadingReversals, AStraightRunHasNone) {
  const auto r = drive({{0.2, 0.0, 60}});
  EXPECT_NEAR(r.path_length_m, 6.0, 1e-9);
  EXPECT_EQ(r.heading_reversals, 0);
  EXPECT_EQ(r.reversals, 0);
}

TEST(HeadingReversals, OneUTurnOnTheSpotCountsOnce) {
  // Out 3 m, turn on the spot (no samples), back 3 m. Samples every 0.1 m over 6 m; the chord direction at s
  // first differs by more than 120 deg from the one at s + 1 m at s = 1.8 m (chord 2.8 -> 3.3 m points back),
  // then 1 m is skipped: nothing more. v never changes sign, so the old count stays 0.
  const auto r = drive({{0.2, 0.0, 30}, kUTurn, {0.2, 0.0, 30}});
  EXPECT_NEAR(r.path_length_m, 6.0, 1e-9);
  EXPECT_NEAR(r.trajectory.back().x, 0.0, 1e-6);
  EXPECT_EQ(r.heading_reversals, 1);
  EXPECT_EQ(r.reversals, 0);
}

TEST(HeadingReversals, OutAndBackTwiceCountsThree) {
  // Out, back, out, back (3 m legs): the direction reverses at 3, 6 and 9 m of path, each counted once
  // (at s = 1.8, 4.8 and 7.8 m, each followed by a 1 m skip).
  const auto r = drive({{0.2, 0.0, 30}, kUTurn, {0.2, 0.0, 30}, kUTurn, {0.2, 0.0, 30}, kUTurn, {0.2, 0.0, 30}});
  EXPECT_NEAR(r.path_length_m, 12.0, 1e-9);
  EXPECT_EQ(r.heading_reversals, 3);
}

TEST(HeadingReversals, ACircleOfOneMetreIsNotAReversal) {
  // v = 0.2 m/s, w = 0.2 rad/s: radius 1 m; 63 frames = 6.3 m, one lap. Over 1 m of arc the chord direction
  // turns by 1 rad (57 deg) < 120 deg: no reversal anywhere on the circle.
  const auto r = drive({{0.2, 0.2, 63}});
  EXPECT_NEAR(r.path_length_m, 6.3, 1e-9);
  EXPECT_NEAR(r.trajectory[31].translation().norm(), 2.0, 0.01);  // half a lap: across the circle
  EXPECT_EQ(r.heading_reversals, 0);
}

TEST(HeadingReversals, TurningOnTheSpotAddsNothingAndATightCircleCounts) {
  EXPECT_EQ(drive({{0.0, 1.5, 20}}).heading_reversals, 0);
  EXPECT_EQ(hitmap::sim::headingReversals({}), 0);
  EXPECT_EQ(hitmap::sim::headingReversals({Pose2(1.0, 1.0, 0.0)}), 0);
  // A circle of radius 0.25 m (1.57 m a lap) turns 4 rad over 1 m: a reversal every skip (1 m) plus the
  // comparison window: on 5 laps (7.85 m, 79 samples) the counts fall at s = 0, 1.0, ..., 6.0 m (the last
  // start with a direction 1 m + 0.5 m ahead is 6.3 m): 7 reversals.
  std::vector<Pose2> circle;
  for (int i = 0; i <= 5 * 360; ++i) {
    const double a = i * M_PI / 180.0;
    circle.emplace_back(0.25 * std::sin(a), 0.25 - 0.25 * std::cos(a), a);
  }
  EXPECT_EQ(hitmap::sim::headingReversals(circle), 7);
}

// A patrol: the agent is given the first waypoint, then the next once it is within the tolerance, then the goal.
TEST(Episode, APatrolVisitsItsWaypointsInOrderBeforeTheGoal) {
  Scripted agent(headFor);
  std::vector<Vec2> goals_seen;
  Scripted recording([&](const AgentInput& in) {
    if (goals_seen.empty() || !goals_seen.back().isApprox(in.goal_O)) goals_seen.push_back(in.goal_O);
    return headFor(in);
  });
  const Pose2 start(7.5, 4.5, M_PI / 2);
  const std::vector<Vec2> patrol = {Vec2(7.5, 6.0), Vec2(7.5, 4.6), Vec2(7.5, 5.6)};
  const auto r = hitmap::sim::runEpisode(bugtrap(), start, patrol, recording, EpisodeParams{});
  EXPECT_EQ(r.termination, Termination::Goal);
  ASSERT_EQ(goals_seen.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(goals_seen[i].isApprox(patrol[i])) << i;
  // Up 1.2 m (10 frames), the turn, down 1.1 m, the turn, up 0.7 m: the first waypoint at frame 10.
  ASSERT_EQ(r.waypoint_frames.size(), 2u);
  EXPECT_EQ(r.waypoint_frames[0], 10);
  EXPECT_GT(r.waypoint_frames[1], r.waypoint_frames[0] + 8);
  EXPECT_LE((r.trajectory.back().translation() - patrol.back()).norm(), 0.3);
  EXPECT_GE(r.heading_reversals, 2);
  // A waypoint off the map is refused, named as a waypoint.
  try {
    hitmap::sim::runEpisode(bugtrap(), start, std::vector<Vec2>{Vec2(-5.0, 1.0), Vec2(7.5, 6.0)}, agent, EpisodeParams{});
    ADD_FAILURE() << "no error";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("waypoint (-5"), std::string::npos) << e.what();
  }
}
