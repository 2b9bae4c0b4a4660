#include "hitmap/planners/common/GridSearch.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

namespace hitmap::planners {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

// The straight line a-b passes a NonTraversable cell (sampled at a quarter cell): a free cell behind a wall or a
// blocked spot is no way out of an inflated margin.
bool crossesObstacle(const map::OccupancyGrid& map, const Vec2& a, const Vec2& b) {
  if (map.classes.size() != map.grid.cellCount()) return false;  // a mask without classes: nothing to cross
  const double step = 0.25 * map.grid.resolution_m;
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  for (int k = 0; k <= n; ++k) {
    int ix = 0, iy = 0;
    if (map.grid.cellOf(a + (b - a) * (static_cast<double>(k) / n), ix, iy) &&
        map.classes[map.grid.index(ix, iy)] == map::CellClass::NonTraversable)
      return true;
  }
  return false;
}

}  // namespace

std::int64_t GridSearch::nearestFreeCell(const map::OccupancyGrid& map, map::FreeMask mask, const Vec2& p_O,
                                         double radius_m) {
  const map::WindowGrid& g = map.grid;
  const std::vector<std::uint8_t>& free = map.mask(mask);
  if (g.size <= 0 || free.size() != g.cellCount()) return -1;
  const double res = g.resolution_m;
  const int cx = static_cast<int>(std::floor((p_O.x() - g.origin_O.x()) / res));
  const int cy = static_cast<int>(std::floor((p_O.y() - g.origin_O.y()) / res));
  const int reach = static_cast<int>(std::ceil(radius_m / res)) + 1;
  std::int64_t best = -1;
  double best_d = radius_m;
  for (int iy = std::max(0, cy - reach); iy <= std::min(g.size - 1, cy + reach); ++iy)
    for (int ix = std::max(0, cx - reach); ix <= std::min(g.size - 1, cx + reach); ++ix) {
      const std::size_t i = g.index(ix, iy);
      if (!free[i]) continue;
      const double d = (g.cellCenter(ix, iy) - p_O).norm();
      if (d <= best_d && (best < 0 || d < best_d) && !crossesObstacle(map, p_O, g.cellCenter(ix, iy))) {
        best_d = d;
        best = static_cast<std::int64_t>(i);
      }
    }
  return best;
}

std::int64_t GridSearch::cellOrNearestFree(const map::OccupancyGrid& map, map::FreeMask mask, const Vec2& p_O,
                                           double radius_m) {
  int ix = 0, iy = 0;
  if (map.grid.cellOf(p_O, ix, iy) && map.isFree(p_O, mask)) return static_cast<std::int64_t>(map.grid.index(ix, iy));
  return nearestFreeCell(map, mask, p_O, radius_m);
}

bool GridSearch::search(const map::OccupancyGrid& map, map::FreeMask mask, const Vec2& start_O, double start_radius_m,
                        std::int64_t goal) {
  const map::WindowGrid& g = map.grid;
  const std::size_t n = g.cellCount();
  dist_.assign(n, kInf);
  parent_.assign(n, -1);
  closed_.assign(n, 0);
  const std::vector<std::uint8_t>& free = map.mask(mask);
  if (free.size() != n || n == 0) return false;
  const std::int64_t start = cellOrNearestFree(map, mask, start_O, start_radius_m);
  if (start < 0) return false;
  start_O_ = start_O;
  start_cell_ = static_cast<std::uint32_t>(start);

  const double res = g.resolution_m;
  const int s = g.size;
  const int gx = goal >= 0 ? static_cast<int>(goal % s) : 0, gy = goal >= 0 ? static_cast<int>(goal / s) : 0;
  // Octile distance in cells: admissible and consistent for 8-connected unit/sqrt(2) steps.
  auto heuristic = [&](int ix, int iy) -> float {
    if (goal < 0) return 0.0f;
    const int dx = std::abs(ix - gx), dy = std::abs(iy - gy);
    return static_cast<float>(std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
  };
  using Item = std::pair<float, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist_[start] = 0.0f;
  open.emplace(heuristic(static_cast<int>(start % s), static_cast<int>(start / s)), static_cast<std::uint32_t>(start));
  while (!open.empty()) {
    const std::uint32_t c = open.top().second;
    open.pop();
    if (closed_[c]) continue;
    closed_[c] = 1;
    if (static_cast<std::int64_t>(c) == goal) break;
    const int cx = static_cast<int>(c % s), cy = static_cast<int>(c / s);
    for (int k = 0; k < 8; ++k) {
      const int nx = cx + kDx[k], ny = cy + kDy[k];
      if (nx < 0 || ny < 0 || nx >= s || ny >= s) continue;
      const std::size_t ni = g.index(nx, ny);
      if (!free[ni] || closed_[ni]) continue;
      if (k >= 4 && (!free[g.index(nx, cy)] || !free[g.index(cx, ny)])) continue;
      const float nd = dist_[c] + (k < 4 ? 1.0f : static_cast<float>(std::sqrt(2.0)));
      if (nd < dist_[ni]) {
        dist_[ni] = nd;
        parent_[ni] = static_cast<std::int32_t>(c);
        open.emplace(nd + heuristic(nx, ny), static_cast<std::uint32_t>(ni));
      }
    }
  }
  // Cells to metres (the search ran in cells).
  for (float& d : dist_)
    if (d < kInf) d = static_cast<float>(d * res);
  return true;
}

std::vector<Vec2> GridSearch::trace(const map::OccupancyGrid& map, map::FreeMask mask, std::uint32_t target) const {
  std::vector<Vec2> cells;
  if (target >= dist_.size() || !(dist_[target] < kInf)) return cells;
  const map::WindowGrid& g = map.grid;
  for (std::int64_t c = target; c >= 0; c = parent_[static_cast<std::size_t>(c)])
    cells.push_back(g.cellCenter(static_cast<int>(c % g.size), static_cast<int>(c / g.size)));
  std::reverse(cells.begin(), cells.end());  // start cell .. target
  // String pulling: from an anchor, go on while the straight segment to the next cell stays free; where it
  // stops being free, the previous cell becomes a waypoint and the next anchor.
  std::vector<Vec2> out{start_O_};
  std::size_t anchor = 0;
  out.push_back(cells[0]);
  for (std::size_t k = 2; k < cells.size(); ++k) {
    if (!map::segmentIsFree(map, cells[anchor], cells[k], mask)) {
      anchor = k - 1;
      out.push_back(cells[anchor]);
    }
  }
  if (cells.size() > 1) out.push_back(cells.back());
  return out;
}

std::vector<Vec2> GridSearch::shortestPath(const map::OccupancyGrid& map, map::FreeMask mask, const Vec2& start_O,
                                           const Vec2& goal_O, double start_radius_m, double* length_m) {
  if (length_m) *length_m = std::numeric_limits<double>::infinity();
  int gx = 0, gy = 0;
  if (!map.grid.cellOf(goal_O, gx, gy)) return {};
  const std::int64_t goal = static_cast<std::int64_t>(map.grid.index(gx, gy));
  if (!search(map, mask, start_O, start_radius_m, goal)) return {};
  std::vector<Vec2> path = trace(map, mask, static_cast<std::uint32_t>(goal));
  if (length_m && !path.empty()) {
    double l = 0.0;
    for (std::size_t k = 1; k < path.size(); ++k) l += (path[k] - path[k - 1]).norm();
    *length_m = l;
  }
  return path;
}

bool GridSearch::distances(const map::OccupancyGrid& map, map::FreeMask mask, const Vec2& start_O, double start_radius_m) {
  return search(map, mask, start_O, start_radius_m, -1);
}

std::vector<Vec2> GridSearch::pathTo(const map::OccupancyGrid& map, map::FreeMask mask, std::uint32_t target) const {
  return trace(map, mask, target);
}

}  // namespace hitmap::planners
