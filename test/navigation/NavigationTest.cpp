#include "hitmap/navigation/NavigationAgent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "hitmap/common/Error.h"
#include "hitmap/navigation/EpisodeRenderer.h"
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
  if (std::getenv("HITMAP_NAV_DUMP")) {
    const auto& occ = agent.map().occupancy();
    const hitmap::Vec2 c = r.trajectory.back().translation();
    std::cout << "final pose " << c.transpose() << " yaw " << r.trajectory.back().yaw << " collides "
              << world.collidesDisc(c, 0.2) << "\n";
    for (int iy = 0; iy < world.sizeY(); ++iy)
      for (int ix = 0; ix < world.sizeX(); ++ix) {
        const double x0 = world.bounds().min_x + ix * world.resolution(), y0 = world.bounds().min_y + iy * world.resolution();
        if (std::abs(x0 - c.x()) < 0.3 && std::abs(y0 - c.y()) < 0.3 && world.isBlocked(ix, iy))
          std::cout << "blocked cell [" << x0 << ", " << y0 << "] ground " << world.ground(ix, iy) << " top " << world.top(ix, iy) << "\n";
      }
    for (int dy = 5; dy >= -5; --dy) {
      for (int dx = -5; dx <= 5; ++dx) {
        const hitmap::Vec2 q2 = c + hitmap::Vec2(dx * 0.1, dy * 0.1);
        int ix, iy;
        if (!occ.grid.cellOf(q2, ix, iy)) { std::cout << " ?? "; continue; }
        const auto i = occ.grid.index(ix, iy);
        const char cls = "UTN"[static_cast<int>(occ.classes[i])];
        std::cout << ' ' << cls << (occ.free_cautious[i] ? 'c' : occ.free[i] ? 'f' : '.') ;
        const float g = world.groundHeight(q2.x(), q2.y());
        std::printf("%4.0f", g * 100);
      }
      std::cout << "\n";
    }
  }
  if (const char* dir = std::getenv("HITMAP_NAV_PNG")) {
    hitmap::navigation::EpisodeDrawing d;
    d.trajectory_W = r.trajectory;
    d.start_W = q.start;
    d.goal_W = q.goal;
    d.plan_O = agent.lastPlan().waypoints_O;
    d.title = std::string(uri) + " hitmap: " + hitmap::sim::terminationName(r.termination);
    hitmap::navigation::writeEpisodePng(world, agent.map(), d, std::string(dir) + "/" + (uri + 6) + ".png");
  }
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
