#pragma once

#include <memory>
#include <string>
#include <utility>

#include "hitmap/navigation/NavigationAgent.h"
#include "hitmap/planners/Registry.h"
#include "hitmap/sim/Episode.h"
#include "hitmap/world/World.h"

namespace hitmap::test {

// The paper's simulation configuration (Table I) for episode tests: 5 m window at 0.1 m, roadmap every 0.3 m,
// submaps every 5 m, the local area of DESIGN 5.5 (one hop, plus the submaps in the window).
inline navigation::NavigationAgent::Params simAgentConfig() {
  navigation::NavigationAgent::Params p;
  p.map.mapper.elevation.size_m = 5.0;
  p.map.mapper.elevation.resolution_m = 0.1;
  p.map.roadmap.sample_interval_m = 0.3;
  p.map.topology.submap_interval_m = 5.0;
  // Obstacles are inflated from cell centres: half a cell more keeps the 0.2 m disc off their edges.
  p.map.mapper.inflation.robot_radius_m = 0.2 + 0.05 + 0.02;
  // The controller's body for its square tests, as navigate sets it (the 0.2 m disc and a 0.02 m margin; they are
  // off by default).
  p.controller.body_radius_m = 0.2 + 0.02;
  // The camera's view for controller.look_before_unknown (off by default), as navigate sets it.
  const sim::DepthCamera::Params camera = sim::EpisodeParams{}.camera;
  p.controller.view_half_angle_rad = 0.5 * camera.hfov_rad;
  p.controller.view_min_range_m = camera.min_range_m;
  return p;
}

// One episode of `agent` from the world's first query with `seed`.
inline sim::EpisodeResult runQuery(const world::World& world, sim::Agent& agent, std::uint64_t seed, int max_frames) {
  const auto& q = world.queries().front();
  sim::EpisodeParams p;
  p.seed = seed;
  p.max_frames = max_frames;
  return sim::runEpisode(world, Pose2(q.start.x(), q.start.y(), q.start_yaw), q.goal, agent, p);
}

// One episode of `planner` from the world's first query, with the agent's `config` and `seed`.
inline sim::EpisodeResult runQuery(const world::World& world, const navigation::NavigationAgent::Params& config,
                                   std::unique_ptr<planners::ExplorationPlanner> planner, std::uint64_t seed,
                                   int max_frames, std::unique_ptr<navigation::NavigationAgent>* agent_out = nullptr) {
  auto agent = std::make_unique<navigation::NavigationAgent>(config, std::move(planner));
  const auto r = runQuery(world, *agent, seed, max_frames);
  if (agent_out) *agent_out = std::move(agent);
  return r;
}

// The same with the simulation defaults (simAgentConfig).
inline sim::EpisodeResult runQuery(const world::World& world, std::unique_ptr<planners::ExplorationPlanner> planner,
                                   std::uint64_t seed, int max_frames,
                                   std::unique_ptr<navigation::NavigationAgent>* agent_out = nullptr) {
  return runQuery(world, simAgentConfig(), std::move(planner), seed, max_frames, agent_out);
}

// The same with the registry's planner `planner`, its default parameters.
inline sim::EpisodeResult runQuery(const world::World& world, const std::string& planner, std::uint64_t seed,
                                   int max_frames, std::unique_ptr<navigation::NavigationAgent>* agent_out = nullptr) {
  return runQuery(world, planners::makePlanner(planner), seed, max_frames, agent_out);
}

}  // namespace hitmap::test
