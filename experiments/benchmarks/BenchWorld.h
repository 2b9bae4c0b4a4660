#pragma once
// The frozen 60 x 70 m benchmark world shared by the micro-benchmarks (bench_raycast, bench_mapping_frame).
// Built from a fixed seed so that numbers stay comparable across commits; do not change it (add a new
// scene instead).

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Rng.h"
#include "hitmap/world/World.h"

namespace hitmap::bench {

constexpr std::uint64_t kBenchSeed = 1234567;

// Outer walls, about 200 boxes and pillars of 0.3-2 m and a few low walls, on a flat floor at z = 0.
inline world::World buildBenchWorld(const std::string& source) {
  world::World w("bench", source, 0.0, 0.0, 1200, 1400, 0.05);
  Rng rng(kBenchSeed);
  const double sx = 60.0, sy = 70.0;
  w.raiseRect(Vec2(sx / 2, 0.1), Vec2(sx, 0.2), 0.0, 2.0f);
  w.raiseRect(Vec2(sx / 2, sy - 0.1), Vec2(sx, 0.2), 0.0, 2.0f);
  w.raiseRect(Vec2(0.1, sy / 2), Vec2(0.2, sy), 0.0, 2.0f);
  w.raiseRect(Vec2(sx - 0.1, sy / 2), Vec2(0.2, sy), 0.0, 2.0f);
  for (int i = 0; i < 120; ++i) {
    const Vec2 c(rng.uniform(1.0, sx - 1.0), rng.uniform(1.0, sy - 1.0));
    w.raiseRect(c, Vec2(rng.uniform(0.3, 2.0), rng.uniform(0.3, 2.0)), rng.uniform(-M_PI, M_PI),
                static_cast<float>(rng.uniform(0.3, 2.0)));
  }
  for (int i = 0; i < 80; ++i) {
    const Vec2 c(rng.uniform(1.0, sx - 1.0), rng.uniform(1.0, sy - 1.0));
    w.raiseDisc(c, rng.uniform(0.1, 0.4), static_cast<float>(rng.uniform(0.3, 2.0)));
  }
  for (int i = 0; i < 12; ++i) {  // low walls, below the lidar and above the robot's step
    const Vec2 c(rng.uniform(3.0, sx - 3.0), rng.uniform(3.0, sy - 3.0));
    w.raiseRect(c, Vec2(rng.uniform(3.0, 8.0), 0.15), rng.uniform(-M_PI, M_PI), static_cast<float>(rng.uniform(0.2, 0.4)));
  }
  return w;
}

// Fixed robot spots in the bench world.
inline std::vector<Pose2> benchSpots() {
  return {{10.0, 10.0, 0.3}, {30.0, 35.0, 1.2}, {50.0, 60.0, -2.0}, {15.0, 55.0, 2.8},
          {45.0, 15.0, -0.7}, {30.0, 5.0, 1.6}, {5.0, 35.0, 0.0}, {55.0, 40.0, 3.1}};
}

// Clears a disc of radius_m around each spot to the floor (a robot stands on free floor).
inline void clearSpots(world::World& w, const std::vector<Pose2>& spots, double radius_m = 0.6) {
  for (const Pose2& p : spots)
    for (int iy = 0; iy < w.sizeY(); ++iy)
      for (int ix = 0; ix < w.sizeX(); ++ix)
        if ((w.cellCenter(ix, iy) - p.translation()).norm() < radius_m) w.setCell(ix, iy, 0.0f, 0.0f);
}

}  // namespace hitmap::bench
