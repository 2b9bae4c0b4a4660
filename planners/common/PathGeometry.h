#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

#include "hitmap/common/Types.h"

namespace hitmap::planners {

// The point of a polyline nearest to p: on segment `segment` (path[segment] -> path[segment + 1]) at parameter t
// in [0, 1]; the first such point on ties. A path of fewer than two points gives segment 0, t 0, distance +inf.
struct PathPoint {
  std::size_t segment = 0;
  double t = 0.0;
  double distance_m = std::numeric_limits<double>::infinity();
};

inline PathPoint nearestOnPath(const std::vector<Vec2>& path, const Vec2& p) {
  PathPoint best;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec2 d = path[i + 1] - path[i];
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - path[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (path[i] + t * d - p).norm();
    if (dist < best.distance_m) best = {i, t, dist};
  }
  return best;
}

}  // namespace hitmap::planners
