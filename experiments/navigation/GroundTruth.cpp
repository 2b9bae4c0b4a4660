#include "hitmap/navigation/GroundTruth.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace hitmap::navigation {

GroundTruthPath shortestGroundTruthPath(const world::World& world, const Vec2& start_W, const Vec2& goal_W,
                                        double radius_m, double goal_tolerance_m) {
  GroundTruthPath out;
  out.length_m = std::numeric_limits<double>::infinity();
  const int nx = world.sizeX(), ny = world.sizeY();
  int sx = 0, sy = 0, gx = 0, gy = 0;
  if (!world.cellOf(start_W.x(), start_W.y(), sx, sy) || !world.cellOf(goal_W.x(), goal_W.y(), gx, gy)) return out;
  const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  // Clearance of each cell centre, computed lazily: A* usually touches a fraction of a large world.
  std::vector<std::int8_t> clear(n, -1);
  auto isClear = [&](int x, int y) {
    std::int8_t& c = clear[world.index(x, y)];
    if (c < 0) c = world.collidesDisc(world.cellCenter(x, y), radius_m) ? 0 : 1;
    return c == 1;
  };
  if (!isClear(sx, sy)) return out;
  const double res = world.resolution();
  const Vec2 goal_centre = world.cellCenter(gx, gy);
  auto reached = [&](int x, int y) {
    return goal_tolerance_m > 0.0 ? (world.cellCenter(x, y) - goal_W).norm() <= goal_tolerance_m
                                  : (x == gx && y == gy);
  };
  // Admissible: the distance to the goal region, in metres.
  auto h = [&](int x, int y) {
    const Vec2 target = goal_tolerance_m > 0.0 ? goal_W : goal_centre;
    return std::max(0.0, (world.cellCenter(x, y) - target).norm() - goal_tolerance_m);
  };
  std::vector<double> g(n, std::numeric_limits<double>::infinity());
  std::vector<std::int32_t> parent(n, -1);
  using Item = std::pair<double, std::int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const auto start = static_cast<std::int32_t>(world.index(sx, sy));
  g[static_cast<std::size_t>(start)] = 0.0;
  open.push({h(sx, sy), start});
  std::int32_t found = -1;
  while (!open.empty()) {
    const auto [f, c] = open.top();
    open.pop();
    const int cx = c % nx, cy = c / nx;
    if (f > g[static_cast<std::size_t>(c)] + h(cx, cy) + 1e-9) continue;  // stale entry
    if (reached(cx, cy)) {
      found = c;
      break;
    }
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int x = cx + dx, y = cy + dy;
        if (!world.isInside(x, y) || !isClear(x, y)) continue;
        if (dx != 0 && dy != 0 && (!isClear(x, cy) || !isClear(cx, y))) continue;
        const auto m = static_cast<std::int32_t>(world.index(x, y));
        const double cost = g[static_cast<std::size_t>(c)] + res * ((dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0);
        if (cost < g[static_cast<std::size_t>(m)]) {
          g[static_cast<std::size_t>(m)] = cost;
          parent[static_cast<std::size_t>(m)] = c;
          open.push({cost + h(x, y), m});
        }
      }
  }
  if (found < 0) return out;
  out.grid_length_m = g[static_cast<std::size_t>(found)];
  for (std::int32_t c = found; c >= 0; c = parent[static_cast<std::size_t>(c)])
    out.cells_W.push_back(world.cellCenter(c % nx, c / nx));
  std::reverse(out.cells_W.begin(), out.cells_W.end());

  auto visible = [&](const Vec2& a, const Vec2& b) {
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.25 * res))));
    for (int i = 1; i < steps; ++i) {
      const Vec2 p = a + (b - a) * (static_cast<double>(i) / steps);
      int x = 0, y = 0;
      if (!world.cellOf(p.x(), p.y(), x, y) || !isClear(x, y)) return false;
    }
    return true;
  };
  std::vector<Vec2> pts = out.cells_W;
  pts.front() = start_W;  // the robot starts here, inside the (clear) start cell
  out.route_W.push_back(pts.front());
  std::size_t i = 0;
  while (i + 1 < pts.size()) {
    std::size_t j = i + 1;
    while (j + 1 < pts.size() && visible(pts[i], pts[j + 1])) ++j;
    out.route_W.push_back(pts[j]);
    i = j;
  }
  out.length_m = 0.0;
  for (std::size_t k = 1; k < out.route_W.size(); ++k) out.length_m += (out.route_W[k] - out.route_W[k - 1]).norm();
  return out;
}

}  // namespace hitmap::navigation
