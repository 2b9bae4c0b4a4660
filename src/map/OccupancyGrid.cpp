#include "hitmap/map/OccupancyGrid.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hitmap/common/Error.h"

namespace hitmap::map {

namespace {

constexpr double kEps = kSupercoverTolerance;

std::string cellsText(std::size_t n) { return std::to_string(n) + " cells"; }

// Free cells of classes with NonTraversable-only inflation: (class != NonTraversable) && d2 > blocked_d2, from
// an Inflation that did not inflate Unknown. For Traversable cells that is the exact free mask; for the
// others the squared distance comes back from the float clearance, compared half a cell^2 away from the
// integer threshold (the float error there is below 1e-3 for any threshold under 1e5 cells^2).
void fillOptimistic(const std::vector<CellClass>& classes, const Inflation& inflation, std::vector<std::uint8_t>& out) {
  const std::size_t n = classes.size();
  out.resize(n);
  const std::vector<std::uint8_t>& free = inflation.freeMask();
  const std::vector<float>& clearance = inflation.clearance_m();
  const double inv_res = 1.0 / inflation.grid().resolution_m;
  const double threshold = static_cast<double>(inflation.blockedSquaredCells()) + 0.5;
  for (std::size_t i = 0; i < n; ++i) {
    switch (classes[i]) {
      case CellClass::Traversable:
        out[i] = free[i];
        break;
      case CellClass::NonTraversable:
        out[i] = 0;
        break;
      case CellClass::Unknown: {
        const double c = static_cast<double>(clearance[i]) * inv_res;
        out[i] = c * c > threshold ? 1 : 0;  // true for kNoObstacle (infinity) too
        break;
      }
    }
  }
}

// One axis of the supercover walk, mirrored so that the coordinate grows (d >= 0): cell k of the walk is
// window cell k (sign > 0) or -k - 1 (sign < 0). Cells lo..hi (at most two) are those whose widened span
// [k - eps, k + 1 + eps] holds the current coordinate; cell hi + 1 joins when the coordinate reaches
// hi + 1 - eps, cell lo leaves when it passes lo + 1 + eps.
struct Axis {
  double a = 0.0, inv_d = 0.0;
  int sign = 1, lo = 0, hi = 0, last = 0;

  Axis(double a_cells, double b_cells) {
    double b = b_cells;
    a = a_cells;
    if (b < a) {
      sign = -1;
      a = -a;
      b = -b;
    }
    const double d = b - a;
    inv_d = d > 0.0 ? 1.0 / d : 0.0;
    lo = static_cast<int>(std::ceil(a - kEps)) - 1;
    hi = static_cast<int>(std::floor(a + kEps));
    last = d > 0.0 ? static_cast<int>(std::floor(b + kEps)) : hi;
  }
  bool hasAdd() const { return hi < last; }
  double addTime() const { return (hi + 1 - kEps - a) * inv_d; }
  double removeTime() const { return (lo + 1 + kEps - a) * inv_d; }
  // Drops the cells the coordinate has left before time t (ties stay: touching at an instant counts).
  void dropBefore(double t) {
    while (lo < hi && inv_d > 0.0 && removeTime() < t) ++lo;
  }
  int cell(int k) const { return sign > 0 ? k : -k - 1; }
};

// Visits every cell of the (widened) supercover of a -> b, given in cell units, in the order the segment
// meets them: visit(ix, iy, t) with t the parameter of the first contact. Stops when visit returns false and
// returns false then; cells are visited once, except that a cell can come again after a tie.
template <typename Visit>
bool walkSupercover(double ax, double ay, double bx, double by, Visit&& visit) {
  Axis x(ax, bx), y(ay, by);
  for (int i = x.lo; i <= x.hi; ++i)
    for (int j = y.lo; j <= y.hi; ++j)
      if (!visit(x.cell(i), y.cell(j), 0.0)) return false;
  while (x.hasAdd() || y.hasAdd()) {
    // At equal times x goes first; y's cell then still meets x's previous cell (a corner: all four cells).
    const bool step_x = x.hasAdd() && (!y.hasAdd() || x.addTime() <= y.addTime());
    const double t = step_x ? x.addTime() : y.addTime();
    x.dropBefore(t);
    y.dropBefore(t);
    if (step_x) {
      ++x.hi;
      for (int j = y.lo; j <= y.hi; ++j)
        if (!visit(x.cell(x.hi), y.cell(j), t)) return false;
    } else {
      ++y.hi;
      for (int i = x.lo; i <= x.hi; ++i)
        if (!visit(x.cell(i), y.cell(y.hi), t)) return false;
    }
  }
  return true;
}

// Cell-unit coordinates with the arithmetic of WindowGrid::cellOf, so that "inside" agrees with it exactly.
struct CellCoords {
  double x, y;
};
CellCoords toCells(const WindowGrid& g, const Vec2& p_O) {
  return {(p_O.x() - g.origin_O.x()) / g.resolution_m, (p_O.y() - g.origin_O.y()) / g.resolution_m};
}
bool insideCells(const WindowGrid& g, const CellCoords& c) {
  return std::floor(c.x) >= 0.0 && std::floor(c.y) >= 0.0 && std::floor(c.x) < g.size && std::floor(c.y) < g.size;
}

const std::uint8_t* maskOf(const OccupancyGrid& map, FreeMask which) {
  const std::vector<std::uint8_t>& m = map.mask(which);
  return m.size() == map.grid.cellCount() && !m.empty() ? m.data() : nullptr;
}

FreeMask maskFor(bool optimistic) { return optimistic ? FreeMask::Optimistic : FreeMask::Strict; }

}  // namespace

const char* freeMaskName(FreeMask m) {
  switch (m) {
    case FreeMask::Strict: return "strict";
    case FreeMask::Optimistic: return "optimistic";
    case FreeMask::Cautious: return "cautious";
  }
  return "unknown";
}

const std::vector<std::uint8_t>& OccupancyGrid::mask(FreeMask m) const {
  switch (m) {
    case FreeMask::Optimistic: return free_optimistic;
    case FreeMask::Cautious: return free_cautious;
    case FreeMask::Strict: break;
  }
  return free;
}

bool OccupancyGrid::isFree(const Vec2& p_O, bool optimistic) const { return isFree(p_O, maskFor(optimistic)); }

bool OccupancyGrid::isFree(const Vec2& p_O, FreeMask which) const {
  const std::uint8_t* mask = maskOf(*this, which);
  int ix = 0, iy = 0;
  if (mask == nullptr || !grid.cellOf(p_O, ix, iy)) return false;
  return mask[grid.index(ix, iy)] != 0;
}

std::size_t OccupancyGrid::memoryBytes() const {
  return sizeof(*this) + classes.capacity() * sizeof(CellClass) + free.capacity() + free_optimistic.capacity() +
         free_cautious.capacity();
}

void checkOccupancyGrid(const OccupancyGrid& map, const std::string& who) {
  const WindowGrid& g = map.grid;
  if (g.size <= 0)
    throw Error(who + ": the occupancy grid's window has " + std::to_string(g.size) + " cells per side (empty map)");
  if (!(std::isfinite(g.resolution_m) && g.resolution_m > 0.0))
    throw Error(who + ": the occupancy grid's resolution_m must be finite and positive, got " +
                std::to_string(g.resolution_m));
  if (!(std::isfinite(g.origin_O.x()) && std::isfinite(g.origin_O.y())))
    throw Error(who + ": the occupancy grid's origin is not finite");
  const std::size_t n = g.cellCount();
  const auto layer = [&](const char* name, std::size_t size) {
    if (size != n)
      throw Error(who + ": the occupancy grid's " + name + " has " + cellsText(size) + ", its window " + cellsText(n) +
                  " (" + std::to_string(g.size) + " x " + std::to_string(g.size) + ")");
  };
  layer("classes", map.classes.size());
  layer("free", map.free.size());
  layer("free_optimistic", map.free_optimistic.size());
}

void makeOccupancyGrid(const std::vector<CellClass>& classes, const Inflation& inflation, OccupancyGrid& out,
                       const std::vector<std::uint8_t>* looked_over, bool hide_unknown_beside_obstacles) {
  const WindowGrid& grid = inflation.grid();
  const std::size_t n = grid.cellCount();
  const std::string window = " (" + std::to_string(grid.size) + " x " + std::to_string(grid.size) + ")";
  if (classes.size() != n)
    throw Error("makeOccupancyGrid: classes has " + cellsText(classes.size()) + ", the Inflation's window " +
                cellsText(n) + window);
  if (inflation.freeMask().size() != n || inflation.clearance_m().size() != n)
    throw Error("makeOccupancyGrid: the Inflation's layers have " + cellsText(inflation.freeMask().size()) +
                ", its window " + cellsText(n) + window + " (was update() called?)");
  const std::vector<std::uint8_t>& free = inflation.freeMask();
  for (std::size_t i = 0; i < n; ++i)
    if (free[i] != 0 && classes[i] != CellClass::Traversable)
      throw Error("makeOccupancyGrid: cell " + std::to_string(i) + " (ix " + std::to_string(i % grid.size) + ", iy " +
                  std::to_string(i / grid.size) +
                  ") is free in the Inflation but not Traversable in classes: the Inflation was computed from "
                  "another classification");

  out.grid = grid;
  out.classes.assign(classes.begin(), classes.end());
  out.free.assign(free.begin(), free.end());
  out.robot_radius_m = inflation.params().robot_radius_m;
  out.unknown_inflated = inflation.params().unknown_is_obstacle;
  if (!out.unknown_inflated) {
    fillOptimistic(classes, inflation, out.free_optimistic);
  } else {
    Inflation::Params p = inflation.params();
    p.unknown_is_obstacle = false;
    Inflation obstacles_only(p);
    obstacles_only.update(grid, classes);
    fillOptimistic(classes, obstacles_only, out.free_optimistic);
  }
  // Cautious: the hidden cells alone, inflated by one cell more (the known cell next to them may hold the edge).
  if (looked_over != nullptr && looked_over->size() != n)
    throw Error("makeOccupancyGrid: looked_over has " + cellsText(looked_over->size()) + ", the window " + cellsText(n) +
                window);
  const int s = grid.size;
  auto besideObstacle = [&](std::size_t i) {
    const int ix = static_cast<int>(i % s), iy = static_cast<int>(i / s);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int jx = ix + dx, jy = iy + dy;
        if ((dx != 0 || dy != 0) && jx >= 0 && jy >= 0 && jx < s && jy < s &&
            classes[grid.index(jx, jy)] == CellClass::NonTraversable)
          return true;
      }
    return false;
  };
  std::vector<CellClass> unknown_only(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool hidden = classes[i] == CellClass::Unknown &&
                        (looked_over == nullptr || (*looked_over)[i] != 0 ||
                         (hide_unknown_beside_obstacles && besideObstacle(i)));
    unknown_only[i] = hidden ? CellClass::NonTraversable : CellClass::Traversable;
  }
  Inflation::Params cautious = inflation.params();
  cautious.unknown_is_obstacle = false;
  cautious.robot_radius_m += grid.resolution_m;
  Inflation clear_of_unknown(cautious);
  clear_of_unknown.update(grid, unknown_only);
  out.free_cautious.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.free_cautious[i] = out.free[i] & clear_of_unknown.freeMask()[i];
}

bool segmentIsFree(const OccupancyGrid& map, const Vec2& a_O, const Vec2& b_O, bool optimistic) {
  return segmentIsFree(map, a_O, b_O, maskFor(optimistic));
}

bool segmentIsFree(const OccupancyGrid& map, const Vec2& a_O, const Vec2& b_O, FreeMask which) {
  const std::uint8_t* mask = maskOf(map, which);
  if (mask == nullptr) return false;
  const WindowGrid& g = map.grid;
  const CellCoords a = toCells(g, a_O), b = toCells(g, b_O);
  if (!insideCells(g, a) || !insideCells(g, b)) return false;
  if (a.x == b.x && a.y == b.y) return map.isFree(a_O, which);
  const int s = g.size;
  return walkSupercover(a.x, a.y, b.x, b.y, [mask, s](int ix, int iy, double) {
    if (ix < 0 || iy < 0 || ix >= s || iy >= s) return true;  // touched only within the tolerance of the edge
    return mask[static_cast<std::size_t>(iy) * s + ix] != 0;
  });
}

bool segmentFreeUntil(const OccupancyGrid& map, const Vec2& a_O, const Vec2& b_O, bool optimistic,
                      double& t_contact) {
  t_contact = 0.0;
  const std::uint8_t* mask = maskOf(map, maskFor(optimistic));
  const WindowGrid& g = map.grid;
  if (mask == nullptr || !map.isFree(a_O, optimistic)) return false;
  const CellCoords a = toCells(g, a_O), b = toCells(g, b_O);
  if (!std::isfinite(b.x) || !std::isfinite(b.y)) return false;
  const int s = g.size;
  if (insideCells(g, b)) {
    if (a.x == b.x && a.y == b.y) return true;
    double t_hit = 1.0;
    const bool free = walkSupercover(a.x, a.y, b.x, b.y, [mask, s, &t_hit](int ix, int iy, double t) {
      if (ix < 0 || iy < 0 || ix >= s || iy >= s) return true;
      if (mask[static_cast<std::size_t>(iy) * s + ix] != 0) return true;
      t_hit = t;
      return false;
    });
    if (!free) t_contact = std::clamp(t_hit, 0.0, 1.0);
    return free;
  }
  // b lies outside: walk up to where the segment meets the window's border, the cells beyond counting as
  // blocked (the widened segment reaches them just before the border).
  const double dx = b.x - a.x, dy = b.y - a.y;
  double t_clip = 1.0;
  if (dx > 0.0) t_clip = std::min(t_clip, (s - a.x) / dx);
  if (dx < 0.0) t_clip = std::min(t_clip, -a.x / dx);
  if (dy > 0.0) t_clip = std::min(t_clip, (s - a.y) / dy);
  if (dy < 0.0) t_clip = std::min(t_clip, -a.y / dy);
  t_clip = std::clamp(t_clip, 0.0, 1.0);
  double t_hit = 1.0;
  walkSupercover(a.x, a.y, a.x + t_clip * dx, a.y + t_clip * dy, [mask, s, &t_hit](int ix, int iy, double t) {
    if (ix >= 0 && iy >= 0 && ix < s && iy < s && mask[static_cast<std::size_t>(iy) * s + ix] != 0) return true;
    t_hit = t;
    return false;
  });
  t_contact = std::clamp(t_hit * t_clip, 0.0, 1.0);
  return false;
}

}  // namespace hitmap::map
