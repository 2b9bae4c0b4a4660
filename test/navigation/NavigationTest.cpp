#include "hitmap/navigation/NavigationAgent.h"

#include <gtest/gtest.h>

#include <iostream>
#include <string>

#include "hitmap/common/Error.h"
#include "hitmap/planners/Registry.h"
#include "hitmap/world/WorldLoader.h"

using hitmap::navigation::NavigationAgent;

namespace {

NavigationAgent::Params simConfig() {
  NavigationAgent::Params p;
  p.map.mapper.elevation.size_m = 5.0;
  p.map.mapper.elevation.resolution_m = 0.1;
  p.map.roadmap.sample_interval_m = 0.3;
  p.map.topology.submap_interval_m = 5.0;
  p.map.local_area.hops = 1000;  // the whole topology (see HiTMapPlanner)
  // Obstacles are inflated from cell centres: half a cell more keeps the 0.2 m disc off their edges.
  p.map.mapper.inflation.robot_radius_m = 0.2 + 0.05 + 0.02;
  return p;
}

}  // namespace

TEST(Navigation, HiTMapPlannerReachesTheGoalWithoutCollision) {
  for (const char* uri : {"scene:rooms", "scene:forest", "scene:slopes", "scene:lowwall", "scene:bugtrap"}) {
  const std::uint64_t seed = 1;
  SCOPED_TRACE(std::string(uri) + ", seed " + std::to_string(seed));
  const auto world = hitmap::world::loadWorld(uri);
  const auto& q = world.queries().front();
  NavigationAgent agent(simConfig(), hitmap::planners::makePlanner("hitmap"));
  hitmap::sim::EpisodeParams p;
  p.seed = seed;
  p.max_frames = 1500;
  const auto r = hitmap::sim::runEpisode(world, hitmap::Pose2(q.start.x(), q.start.y(), q.start_yaw), q.goal, agent, p);
  std::cout << uri << " hitmap: " << hitmap::sim::terminationName(r.termination) << " in " << r.frames << " frames, "
            << r.path_length_m << " m, " << r.reversals << " reversals, final distance " << r.final_distance_m << " m\n";
  EXPECT_EQ(r.termination, hitmap::sim::Termination::Goal);
  EXPECT_NE(r.termination, hitmap::sim::Termination::Collision);
  }
}

TEST(Navigation, RegistryListsThePlannersAndRefusesAnUnknownName) {
  EXPECT_EQ(hitmap::planners::plannerNames().front(), "hitmap");
  try {
    hitmap::planners::makePlanner("teleport");
    FAIL() << "unknown planner accepted";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown planner 'teleport' (known: hitmap"), std::string::npos) << e.what();
  }
}
