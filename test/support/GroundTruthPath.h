#pragma once

// Scripted driving for tests: a collision-free route through the ground truth (A* over the world's cells for
// a disc robot) and the poses along it, so that a test can move the simulated robot without a planner.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/world/World.h"

namespace hitmap::test {

// A* over the world's 8-connected cells whose centre keeps the disc of radius_m clear of blocked cells
// (diagonal steps need both side cells clear). Throws std::runtime_error when a waypoint is not clear or
// no route exists. Returns cell centres from the first waypoint to the last, through every waypoint.
inline std::vector<Vec2> groundTruthRoute(const world::World& world, const std::vector<Vec2>& waypoints,
                                          double radius_m) {
  const int nx = world.sizeX(), ny = world.sizeY();
  std::vector<std::uint8_t> clear(static_cast<std::size_t>(nx) * ny, 0);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix)
      clear[static_cast<std::size_t>(iy) * nx + ix] = world.collidesDisc(world.cellCenter(ix, iy), radius_m) ? 0 : 1;
  auto cellOf = [&](const Vec2& p) {
    int ix = 0, iy = 0;
    if (!world.cellOf(p.x(), p.y(), ix, iy) || !clear[static_cast<std::size_t>(iy) * nx + ix])
      throw std::runtime_error("groundTruthRoute: waypoint (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
                               ") is not clear for a disc of " + std::to_string(radius_m) + " m");
    return iy * nx + ix;
  };
  std::vector<Vec2> route;
  for (std::size_t w = 0; w + 1 < waypoints.size(); ++w) {
    const int start = cellOf(waypoints[w]), goal = cellOf(waypoints[w + 1]);
    std::vector<double> g(clear.size(), std::numeric_limits<double>::infinity());
    std::vector<int> parent(clear.size(), -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    auto h = [&](int c) { return std::hypot(c % nx - goal % nx, c / nx - goal / nx); };
    g[start] = 0.0;
    open.push({h(start), start});
    while (!open.empty()) {
      const int c = open.top().second;
      open.pop();
      if (c == goal) break;
      const int cx = c % nx, cy = c / nx;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const int x = cx + dx, y = cy + dy;
          if (x < 0 || y < 0 || x >= nx || y >= ny || !clear[static_cast<std::size_t>(y) * nx + x]) continue;
          if (dx != 0 && dy != 0 && (!clear[static_cast<std::size_t>(cy) * nx + x] || !clear[static_cast<std::size_t>(y) * nx + cx]))
            continue;
          const int n = y * nx + x;
          const double cost = g[c] + ((dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0);
          if (cost < g[n]) {
            g[n] = cost;
            parent[n] = c;
            open.push({cost + h(n), n});
          }
        }
    }
    if (parent[goal] < 0 && goal != start) throw std::runtime_error("groundTruthRoute: no route between waypoints");
    std::vector<Vec2> leg;
    for (int c = goal; c != start; c = parent[c]) leg.push_back(world.cellCenter(c % nx, c / nx));
    if (route.empty()) leg.push_back(world.cellCenter(start % nx, start / nx));
    route.insert(route.end(), leg.rbegin(), leg.rend());
  }
  return route;
}

// Poses every step_m along a polyline, heading along it (the last pose keeps the last heading).
inline std::vector<Pose2> posesAlong(const std::vector<Vec2>& route, double step_m) {
  std::vector<Pose2> poses;
  if (route.empty()) return poses;
  double carry = 0.0;  // distance along the current segment where the next pose falls
  double yaw = 0.0;
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    const Vec2 a = route[i], d = route[i + 1] - route[i];
    const double len = d.norm();
    if (len <= 0.0) continue;
    yaw = std::atan2(d.y(), d.x());
    for (; carry < len; carry += step_m) {
      const Vec2 p = a + d * (carry / len);
      poses.emplace_back(p.x(), p.y(), yaw);
    }
    carry -= len;
  }
  poses.emplace_back(route.back().x(), route.back().y(), yaw);
  // Headings from a smoothed direction (over about a metre), so the camera does not jitter on the cell path.
  const std::size_t w = static_cast<std::size_t>(std::max(1.0, 0.5 / step_m));
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Pose2& a = poses[i >= w ? i - w : 0];
    const Pose2& b = poses[std::min(poses.size() - 1, i + w)];
    if ((b.translation() - a.translation()).norm() > 1e-9) poses[i].yaw = std::atan2(b.y - a.y, b.x - a.x);
  }
  return poses;
}

// True when the segment a-b crosses a cell the world blocks (sampled every 1 cm, end points included).
inline bool crossesBlockedCell(const world::World& world, const Vec2& a, const Vec2& b) {
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / 0.01)));
  for (int s = 0; s <= n; ++s) {
    const Vec2 p = a + (b - a) * (static_cast<double>(s) / n);
    int ix = 0, iy = 0;
    if (!world.cellOf(p.x(), p.y(), ix, iy) || world.isBlocked(ix, iy)) return true;
  }
  return false;
}

// The first blocked cell on a-b, for failure messages.
inline std::string describeBlocked(const world::World& world, const Vec2& a, const Vec2& b) {
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / 0.01)));
  for (int s = 0; s <= n; ++s) {
    const Vec2 p = a + (b - a) * (static_cast<double>(s) / n);
    int ix = 0, iy = 0;
    if (!world.cellOf(p.x(), p.y(), ix, iy)) return "leaves the world at " + std::to_string(p.x()) + "," + std::to_string(p.y());
    if (world.isBlocked(ix, iy)) {
      const Vec2 c = world.cellCenter(ix, iy);
      return "blocked cell at " + std::to_string(c.x()) + "," + std::to_string(c.y()) + " ground " +
             std::to_string(world.groundHeight(c.x(), c.y())) + " surface " + std::to_string(world.surfaceHeight(c.x(), c.y()));
    }
  }
  return "none";
}

}  // namespace hitmap::test
