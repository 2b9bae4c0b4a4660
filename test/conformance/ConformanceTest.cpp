// The conformance run of issue 5 (README "Conformance"): every registered planner, on every procedural scene and
// on the SDF worlds of ../shared/data, over several seeds (a scene's layout, a file world's start and goal). Not
// part of the default suite (ctest label `conformance`, about an hour on two cores): scripts/conformance.sh runs
// it and tabulates the JSON lines each run appends to $HITMAP_CONFORMANCE_OUT.
//
// Every planner: no collision, ever. hitmap, gem_costmap and frontier: the goal whenever the true map connects
// it to the start (ground-truth A* for the agent's inflated disc); an unreachable goal must end in timeout or
// stuck. The others' success rates are reported, not required.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "hitmap/common/Rng.h"
#include "hitmap/common/Timer.h"
#include "hitmap/navigation/GroundTruth.h"
#include "hitmap/planners/Registry.h"
#include "hitmap/world/WorldLoader.h"
#include "support/NavigationConfig.h"
#include "support/SharedData.h"

namespace {

constexpr int kSeeds = 2;

std::vector<std::string> worlds() {
  std::vector<std::string> w;
  for (const char* s : {"bugtrap", "rooms", "forest", "lowwall", "slopes", "campus"})
    w.push_back(std::string("scene:") + s);
  for (int stage = 1; stage <= 4; ++stage)
    w.push_back("sdf/turtlebot3_dqn_stages/worlds/turtlebot3_dqn_stage" + std::to_string(stage) + ".world");
  w.push_back("scene:large");  // 200 x 200 m: the slowest by far
  return w;
}

bool required(const std::string& planner) {
  return planner == "hitmap" || planner == "gem_costmap" || planner == "frontier";
}

struct Query {
  hitmap::Pose2 start;
  hitmap::Vec2 goal = hitmap::Vec2::Zero();
  double optimal_m = 0.0;
};

// A scene's own query; for a world without one, a seeded pair of cells the robot's disc fits on, at least 2 m of
// true path apart (the SDF arenas are about 4 m across).
Query queryFor(const hitmap::world::World& world, std::uint64_t seed, double radius_m) {
  Query q;
  if (!world.queries().empty()) {
    const auto& wq = world.queries().front();
    q.start = hitmap::Pose2(wq.start.x(), wq.start.y(), wq.start_yaw);
    q.goal = wq.goal;
    q.optimal_m = hitmap::navigation::shortestGroundTruthPath(world, wq.start, wq.goal, radius_m, 0.3).length_m;
    return q;
  }
  hitmap::Rng rng(hitmap::Rng::derive(seed, 77));
  auto clearCell = [&]() {
    for (int k = 0; k < 10000; ++k) {
      const hitmap::Vec2 p = world.cellCenter(static_cast<int>(rng.uniformInt(0, world.sizeX() - 1)),
                                              static_cast<int>(rng.uniformInt(0, world.sizeY() - 1)));
      if (!world.collidesDisc(p, radius_m + 0.05)) return p;
    }
    throw std::runtime_error("no clear cell in " + world.name());
  };
  for (int attempt = 0; attempt < 200; ++attempt) {
    const hitmap::Vec2 s = clearCell(), g = clearCell();
    const double l = hitmap::navigation::shortestGroundTruthPath(world, s, g, radius_m, 0.3).length_m;
    if (std::isfinite(l) && l >= 2.0) {
      q.start = hitmap::Pose2(s.x(), s.y(), rng.uniform(-M_PI, M_PI));
      q.goal = g;
      q.optimal_m = l;
      return q;
    }
  }
  throw std::runtime_error("no start/goal pair 2 m apart in " + world.name());
}

using Param = std::tuple<std::string, std::string, int>;  // planner, world, seed

class Conformance : public testing::TestWithParam<Param> {};

TEST_P(Conformance, NeverCollidesAndTheRequiredPlannersReachEveryReachableGoal) {
  const auto& [planner, uri, seed_int] = GetParam();
  const std::uint64_t seed = static_cast<std::uint64_t>(seed_int);
  SCOPED_TRACE(planner + " on " + uri + ", seed " + std::to_string(seed));
  // The planners with a global map recompute it over the whole known area every frame (the cost the paper
  // measures): in the 200 m large scene about 0.3 s per frame, half an hour per run. Opt in.
  if (uri == "scene:large" && planner != "hitmap" && planner != "example_greedy" &&
      std::getenv("HITMAP_CONFORMANCE_LARGE") == nullptr)
    GTEST_SKIP() << planner << " on scene:large: about 30 min per run; set HITMAP_CONFORMANCE_LARGE=1 to run it";
  // A scene's layout changes with its own seed (seed - 1: the first run is the default layout of the episode
  // tests); a file world keeps its map and gets a start/goal pair from the seed.
  std::string path = uri + "?seed=" + std::to_string(seed - 1);
  if (uri.rfind("scene:", 0) != 0) {
    HITMAP_REQUIRE_SHARED_DATA(uri);
    path = hitmap::test::sharedData(uri);
  }
  const auto world = hitmap::world::loadWorld(path);
  auto config = hitmap::test::simAgentConfig();
  // HITMAP_CONFORMANCE_CONTROLLER=rollout runs the matrix behind the TrajectoryPlannerROS-style local controller.
  if (const char* controller = std::getenv("HITMAP_CONFORMANCE_CONTROLLER")) config.controller_type = controller;
  const double radius_m = config.map.mapper.inflation.robot_radius_m;
  const Query q = queryFor(world, seed, radius_m);
  // Budget: ten times the frames of a straight drive along the optimal route at full speed, at least 2500 (a
  // nearest-frontier explorer clears most of the open forest before it knows the goal).
  hitmap::sim::EpisodeParams ep;
  ep.seed = seed;
  const double straight_frames = std::isfinite(q.optimal_m) ? q.optimal_m / (ep.robot.max_linear_mps * ep.frame_period_s) : 0;
  ep.max_frames = std::max(2500, std::min(6000, static_cast<int>(10.0 * straight_frames)));

  hitmap::navigation::NavigationAgent agent(config, hitmap::planners::makePlanner(planner));
  const hitmap::Timer wall;
  const auto r = hitmap::sim::runEpisode(world, q.start, q.goal, agent, ep);
  const double wall_s = wall.elapsedMs() / 1000.0;
  char line[1280];
  std::snprintf(line, sizeof line,
                "{\"planner\": \"%s\", \"world\": \"%s\", \"seed\": %d, \"termination\": \"%s\", \"frames\": %d, "
                "\"max_frames\": %d, \"path_length_m\": %.3f, \"optimal_length_m\": %.3f, \"heading_reversals\": %d, "
                "\"final_distance_m\": %.3f, \"wall_s\": %.3f, \"start\": [%.4f, %.4f, %.4f], \"goal\": [%.4f, %.4f]}\n",
                planner.c_str(), uri.c_str(), seed_int, hitmap::sim::terminationName(r.termination), r.frames,
                ep.max_frames, r.path_length_m, std::isfinite(q.optimal_m) ? q.optimal_m : -1.0, r.heading_reversals,
                r.final_distance_m, wall_s, q.start.x, q.start.y, q.start.yaw, q.goal.x(), q.goal.y());
  std::cout << line;
  if (const char* out = std::getenv("HITMAP_CONFORMANCE_OUT")) {
    std::ofstream f(out, std::ios::app);  // one line per write: ctest's parallel runs interleave whole lines
    f << line << std::flush;
  }

  EXPECT_NE(r.termination, hitmap::sim::Termination::Collision);
  if (!std::isfinite(q.optimal_m)) {
    EXPECT_TRUE(r.termination == hitmap::sim::Termination::Timeout || r.termination == hitmap::sim::Termination::Stuck)
        << hitmap::sim::terminationName(r.termination);
  } else if (required(planner)) {
    EXPECT_EQ(r.termination, hitmap::sim::Termination::Goal) << hitmap::sim::terminationName(r.termination);
  }
}

std::vector<Param> params() {
  // Seed-major, the large scene last: ctest runs them in this order, so a partial run covers every planner.
  std::vector<Param> p;
  for (int seed = 1; seed <= kSeeds; ++seed)
    for (const std::string& w : worlds())
      for (const std::string& planner : hitmap::planners::plannerNames()) p.emplace_back(planner, w, seed);
  return p;
}

std::string paramName(const testing::TestParamInfo<Param>& info) {
  std::string s = std::get<0>(info.param) + "_" + std::get<1>(info.param) + "_" + std::to_string(std::get<2>(info.param));
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

}  // namespace

INSTANTIATE_TEST_SUITE_P(Matrix, Conformance, testing::ValuesIn(params()), paramName);
