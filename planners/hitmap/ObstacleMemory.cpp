#include "hitmap/planners/hitmap/ObstacleMemory.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hitmap/common/Error.h"

namespace hitmap::planners {

namespace {
constexpr std::uint8_t kBlocked = 1, kClosed = 2, kTarget = 4;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kSqrt2 = 1.4142135623730951;
// The 8 neighbours, the 4 straight ones first.
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

// Octile distance (cells) from (x, y) to the box [x0, x1] x [y0, y1]: a consistent A* heuristic towards any cell
// in the box.
float octileToBox(int x, int y, int x0, int y0, int x1, int y1) {
  const int dx = x < x0 ? x0 - x : (x > x1 ? x - x1 : 0);
  const int dy = y < y0 ? y0 - y : (y > y1 ? y - y1 : 0);
  const int lo = std::min(dx, dy), hi = std::max(dx, dy);
  return static_cast<float>(lo * kSqrt2 + (hi - lo));
}
}  // namespace

ObstacleMemory::ObstacleMemory(const Params& p) : params_(p) {
  if (!(p.cell_m > 0.0) || !std::isfinite(p.cell_m))
    throw Error("ObstacleMemory: known_walls_cell_m must be finite and > 0, got " + formatNumber(p.cell_m));
  if (!(p.min_fraction > 0.0) || !(p.min_fraction <= 1.0))
    throw Error("ObstacleMemory: known_walls_min_fraction must be in (0, 1], got " + formatNumber(p.min_fraction));
  if (!(p.margin_m >= 0.0) || !std::isfinite(p.margin_m))
    throw Error("ObstacleMemory: margin_m must be finite and >= 0, got " + formatNumber(p.margin_m));
}

std::pair<int, int> ObstacleMemory::cellOf(const Vec2& p_O) const {
  return {static_cast<int>(std::floor(p_O.x() / params_.cell_m)), static_cast<int>(std::floor(p_O.y() / params_.cell_m))};
}

bool ObstacleMemory::isBlocked(const Vec2& p_O) const {
  const auto c = cellOf(p_O);
  return blocked_.count(key(c.first, c.second)) != 0;
}

void ObstacleMemory::clear() {
  blocked_.clear();
  explored_ = false;
  search_valid_ = false;
}

std::size_t ObstacleMemory::memoryBytes() const {
  // The hash set: one node (key and next pointer, allocator-rounded to 16 bytes) per blocked cell plus the buckets.
  const std::size_t set = blocked_.size() * 16 + blocked_.bucket_count() * sizeof(void*);
  const std::size_t scratch = (obstacles_.capacity() + traversable_.capacity() + total_.capacity()) * sizeof(std::uint16_t) +
                              cost_.capacity() * sizeof(float) + flags_.capacity() + targets_.capacity() * sizeof(std::size_t) +
                              cells_.capacity() * sizeof(std::pair<int, int>) +
                              heap_.capacity() * sizeof(std::pair<float, int>);
  return sizeof(*this) + set + scratch;
}

void ObstacleMemory::update(const map::OccupancyGrid& m) {
  const map::WindowGrid& g = m.grid;
  if (g.size <= 0 || !(g.resolution_m > 0.0) || m.classes.size() != g.cellCount()) return;
  const double res = g.resolution_m;
  const Vec2 lo = g.origin_O + Vec2(0.5 * res, 0.5 * res);
  const Vec2 hi = g.origin_O + Vec2((g.size - 0.5) * res, (g.size - 0.5) * res);
  const auto c0 = cellOf(lo), c1 = cellOf(hi);
  const int nx = c1.first - c0.first + 1, ny = c1.second - c0.second + 1;
  const std::size_t n = static_cast<std::size_t>(nx) * ny;
  obstacles_.assign(n, 0);
  traversable_.assign(n, 0);
  total_.assign(n, 0);
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) {
      const auto c = cellOf(g.cellCenter(ix, iy));
      const std::size_t k = static_cast<std::size_t>(c.second - c0.second) * nx + (c.first - c0.first);
      const map::CellClass cls = m.classes[g.index(ix, iy)];
      ++total_[k];
      if (cls == map::CellClass::NonTraversable) ++obstacles_[k];
      if (cls == map::CellClass::Traversable) ++traversable_[k];
    }
  const int min_count = std::max(1, static_cast<int>(std::ceil(params_.min_fraction * params_.cell_m / res - 1e-9)));
  const double x_end = g.origin_O.x() + g.size * res, y_end = g.origin_O.y() + g.size * res;
  for (int cy = c0.second; cy <= c1.second; ++cy)
    for (int cx = c0.first; cx <= c1.first; ++cx) {
      const std::size_t k = static_cast<std::size_t>(cy - c0.second) * nx + (cx - c0.first);
      if (obstacles_[k] >= min_count) {
        if (blocked_.insert(key(cx, cy)).second) ++version_;
      } else if (obstacles_[k] == 0 && 2 * traversable_[k] >= total_[k]) {
        // Seen whole (the coarse cell lies inside the window) and clear: forget an obstacle recorded there.
        const bool whole = cx * params_.cell_m >= g.origin_O.x() && cy * params_.cell_m >= g.origin_O.y() &&
                           (cx + 1) * params_.cell_m <= x_end && (cy + 1) * params_.cell_m <= y_end;
        if (whole && blocked_.erase(key(cx, cy)) != 0) ++version_;
      }
    }
  if (!explored_) {
    min_cx_ = c0.first, min_cy_ = c0.second, max_cx_ = c1.first, max_cy_ = c1.second;
    explored_ = true;
  } else {
    min_cx_ = std::min(min_cx_, c0.first), min_cy_ = std::min(min_cy_, c0.second);
    max_cx_ = std::max(max_cx_, c1.first), max_cy_ = std::max(max_cy_, c1.second);
  }
}

void ObstacleMemory::goalDistances(const Vec2& goal_O, const std::vector<Vec2>& points_O, std::vector<double>& out) {
  out.assign(points_O.size(), std::numeric_limits<double>::infinity());
  if (points_O.empty()) return;
  // The box the search needs: explored area, goal and points, plus the margin.
  const auto gc = cellOf(goal_O);
  int x0 = gc.first, y0 = gc.second, x1 = gc.first, y1 = gc.second;
  if (explored_) x0 = std::min(x0, min_cx_), y0 = std::min(y0, min_cy_), x1 = std::max(x1, max_cx_), y1 = std::max(y1, max_cy_);
  int tx0 = std::numeric_limits<int>::max(), ty0 = tx0, tx1 = std::numeric_limits<int>::min(), ty1 = tx1;
  cells_.resize(points_O.size());
  for (std::size_t i = 0; i < points_O.size(); ++i) {
    cells_[i] = cellOf(points_O[i]);
    tx0 = std::min(tx0, cells_[i].first), ty0 = std::min(ty0, cells_[i].second);
    tx1 = std::max(tx1, cells_[i].first), ty1 = std::max(ty1, cells_[i].second);
  }
  x0 = std::min(x0, tx0), y0 = std::min(y0, ty0), x1 = std::max(x1, tx1), y1 = std::max(y1, ty1);
  const int margin = static_cast<int>(std::ceil(params_.margin_m / params_.cell_m));
  x0 -= margin, y0 -= margin, x1 += margin, y1 += margin;

  // The last search goes on while the blocked cells, the goal's cell and the box stay (the robot's frontiers move
  // from frame to frame, the walls change in fewer frames): costs settled stay exact, the open cells are re-keyed
  // for the new points. Otherwise a new search, in a box with as much again of margin, so that it lasts.
  const bool same = search_valid_ && search_version_ == version_ && search_goal_ == gc && x0 >= bx0_ && y0 >= by0_ &&
                    x1 <= bx1_ && y1 <= by1_;
  if (!same) {
    bx0_ = x0 - margin, by0_ = y0 - margin, bx1_ = x1 + margin, by1_ = y1 + margin;
    search_valid_ = true;
    search_version_ = version_;
    search_goal_ = gc;
  }
  const int nx = bx1_ - bx0_ + 1;
  auto index = [&](int cx, int cy) { return static_cast<std::size_t>(cy - by0_) * nx + (cx - bx0_); };
  const std::size_t start = index(gc.first, gc.second);
  if (!same) {
    const std::size_t n = static_cast<std::size_t>(nx) * (by1_ - by0_ + 1);
    cost_.assign(n, kInf);
    flags_.assign(n, 0);
    for (const std::int64_t k : blocked_) {
      const int cx = static_cast<int>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(k) >> 32));
      const int cy = static_cast<int>(static_cast<std::uint32_t>(k));
      if (cx >= bx0_ && cx <= bx1_ && cy >= by0_ && cy <= by1_) flags_[index(cx, cy)] |= kBlocked;
    }
    heap_.clear();
    cost_[start] = 0.0f;
    heap_.emplace_back(0.0f, static_cast<int>(start));
  }
  for (const std::size_t t : targets_) flags_[t] &= static_cast<std::uint8_t>(~kTarget);
  targets_.clear();
  std::size_t targets_left = 0;
  for (const auto& c : cells_) {
    const std::size_t t = index(c.first, c.second);
    if (flags_[t] & kTarget) continue;
    flags_[t] |= kTarget;
    targets_.push_back(t);
    if (flags_[t] & kClosed) continue;
    ++targets_left;
    // A blocked cell that becomes a point's was never entered: the kept search's settled neighbours enter it now.
    if (same && (flags_[t] & kBlocked)) {
      const int cx = c.first, cy = c.second;
      for (int d = 0; d < 8; ++d) {
        const int ax = cx + kDx[d], ay = cy + kDy[d];
        if (ax < bx0_ || ay < by0_ || ax > bx1_ || ay > by1_) continue;
        const std::size_t a = index(ax, ay);
        if (!(flags_[a] & kClosed) || ((flags_[a] & kBlocked) && a != start)) continue;
        if (d >= 4 && ((flags_[index(cx, ay)] & kBlocked) || (flags_[index(ax, cy)] & kBlocked))) continue;
        const float cost = cost_[a] + static_cast<float>(d >= 4 ? kSqrt2 : 1.0);
        if (cost < cost_[t]) {
          cost_[t] = cost;
          heap_.emplace_back(cost, static_cast<int>(t));  // re-keyed below
        }
      }
    }
  }

  // A* from the goal's cell towards the points' box (re-keyed for this frame's box); stops once every point's
  // cell is settled.
  const auto cmp = [](const std::pair<float, int>& a, const std::pair<float, int>& b) { return a.first > b.first; };
  auto keyOf = [&](std::size_t i) {
    return cost_[i] + octileToBox(bx0_ + static_cast<int>(i % nx), by0_ + static_cast<int>(i / nx), tx0, ty0, tx1, ty1);
  };
  if (targets_left > 0) {
    for (auto& e : heap_) e.first = keyOf(static_cast<std::size_t>(e.second));
    std::make_heap(heap_.begin(), heap_.end(), cmp);
  }
  while (!heap_.empty() && targets_left > 0) {
    std::pop_heap(heap_.begin(), heap_.end(), cmp);
    const std::size_t cur = static_cast<std::size_t>(heap_.back().second);
    heap_.pop_back();
    if (flags_[cur] & kClosed) continue;
    flags_[cur] |= kClosed;
    if (flags_[cur] & kTarget) --targets_left;
    // A blocked cell is a path's end only (a point in it); the goal's own cell is left even when blocked. A
    // blocked cell that is not a point's is not entered - but may have been as an earlier frame's point.
    if ((flags_[cur] & kBlocked) && cur != start) continue;
    const int cx = bx0_ + static_cast<int>(cur % nx), cy = by0_ + static_cast<int>(cur / nx);
    for (int d = 0; d < 8; ++d) {
      const int ax = cx + kDx[d], ay = cy + kDy[d];
      if (ax < bx0_ || ay < by0_ || ax > bx1_ || ay > by1_) continue;
      const std::size_t a = index(ax, ay);
      if (flags_[a] & kClosed) continue;
      if ((flags_[a] & kBlocked) && !(flags_[a] & kTarget)) continue;
      if (d >= 4 && ((flags_[index(ax, cy)] & kBlocked) || (flags_[index(cx, ay)] & kBlocked))) continue;  // corner
      const float c = cost_[cur] + static_cast<float>(d >= 4 ? kSqrt2 : 1.0);
      if (c < cost_[a]) {
        cost_[a] = c;
        heap_.emplace_back(c + octileToBox(ax, ay, tx0, ty0, tx1, ty1), static_cast<int>(a));
        std::push_heap(heap_.begin(), heap_.end(), cmp);
      }
    }
  }
  const double goal_offset = (goal_O - cellCenter(gc.first, gc.second)).norm();
  for (std::size_t i = 0; i < points_O.size(); ++i) {
    const std::size_t t = index(cells_[i].first, cells_[i].second);
    if (flags_[t] & kClosed)
      out[i] = goal_offset + cost_[t] * params_.cell_m + (points_O[i] - cellCenter(cells_[i].first, cells_[i].second)).norm();
  }
}

}  // namespace hitmap::planners
