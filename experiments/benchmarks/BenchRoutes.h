#pragma once

// Scripted routes for the benchmarks: straight legs along street centre lines of scene:campus (seed 0), which
// are obstacle-free, so no planner is needed to drive them.

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "hitmap/common/Pose2.h"

namespace hitmap::bench {

// Round the south-west block (78 m), from the start in the south-west corner.
inline std::vector<Vec2> campusBlockLoop() { return {{2.0, 2.3}, {20.6, 2.3}, {20.6, 22.6}, {2.0, 22.6}, {2.0, 2.3}}; }

// Poses every step_m along the legs, heading along each leg; at most max_poses.
inline std::vector<Pose2> posesAlongLegs(const std::vector<Vec2>& corners, double step_m,
                                         std::size_t max_poses = std::numeric_limits<std::size_t>::max()) {
  std::vector<Pose2> out;
  for (std::size_t c = 0; c + 1 < corners.size(); ++c) {
    const Vec2 d = corners[c + 1] - corners[c];
    const double yaw = std::atan2(d.y(), d.x());
    for (double s = 0.0; s < d.norm() && out.size() < max_poses; s += step_m) {
      const Vec2 p = corners[c] + d * (s / d.norm());
      out.emplace_back(p.x(), p.y(), yaw);
    }
  }
  return out;
}

}  // namespace hitmap::bench
