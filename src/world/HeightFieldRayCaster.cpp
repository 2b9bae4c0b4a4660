#include "hitmap/world/HeightFieldRayCaster.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hitmap/common/Error.h"

namespace hitmap::world {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A block is skipped only when the ray clears its maximum by this much, so that rounding in the block's
// exit distance can never skip a cell the exact level-0 test would hit (descending more is always safe).
constexpr double kSkipMarginM = 1e-9;

// A ray's walk over a cell ends for good once it entered at or beyond its limit (World::castRay tests the
// first cell even for a zero range, and stops after the cell whose exit reaches the limit).
inline bool beyondLimit(double u_enter, double limit) {
  return u_enter > limit || (u_enter >= limit && u_enter > 0.0);
}

// One ray; u is the distance along the (unit) 3D ray.
struct SingleRayProbe {
  double oz, dz, max_u;
  double hit_u = -1.0;

  double limit() const { return max_u; }
  bool rising() const { return dz > 0.0; }
  // How far the walk can go: a ray that has come down below the lowest top in the world has hit.
  double reach(double lowest_top) const {
    return dz < 0.0 ? std::min(max_u, std::max(0.0, (lowest_top - oz) / dz)) : max_u;
  }
  // True when the ray stays above block_max over [u0, u1].
  bool pass(double u0, double u1, float block_max) const {
    const double z = dz >= 0.0 ? oz + dz * u0 : oz + dz * u1;
    return z > static_cast<double>(block_max) + kSkipMarginM;
  }
  // The exact test of World::castRay on one cell (or block of equal tops) entered at u0 and left at
  // u_out. True ends the walk.
  bool cell(double u0, double u_out, float top) {
    const double h = top;
    double u_hit = -1.0;
    if (oz + dz * u0 <= h) {
      u_hit = u0;  // the side of the column (or the ray starts below its top)
    } else if (dz < 0.0) {
      const double u_surface = (h - oz) / dz;
      if (u_surface <= std::min(u_out, max_u)) u_hit = u_surface;
    }
    // A void cell's NaN top fails both tests. An origin on a grid line (within rounding) may enter its
    // first cell at u0 = -1e-17; like World::castRay, a hit behind the origin does not count.
    if (!(u_hit >= 0.0)) return false;
    hit_u = u_hit;
    return true;
  }
};

// Rays sharing one vertical plane (a prepared Fan); u is the horizontal distance.
struct FanProbe {
  double oz;
  const double* slope;
  const double* limit_u;
  const double* suffix_max;
  const double* to_range;
  double* range_m;
  std::size_t count;
  double rising_limit_u, falling_limit_u, flattest_fall;
  std::size_t lo = 0;  // lowest ray still flying; all below it are finished

  double limit() const { return lo < count ? suffix_max[lo] : -kInf; }
  bool rising() const { return lo < count && slope[lo] > 0.0; }
  // An upper bound of the rays' reach: falling rays end below the lowest top, the flattest one last.
  double reach(double lowest_top) const {
    const double fall = flattest_fall < 0.0 ? std::max(0.0, (lowest_top - oz) / flattest_fall) : kInf;
    return std::max(rising_limit_u, std::min(falling_limit_u, fall));
  }
  void dropFinished(double u0) {
    while (lo < count && beyondLimit(u0, limit_u[lo])) ++lo;
  }
  // Rays are ordered by height at every u > 0, so the lowest one flying bounds them all.
  bool pass(double u0, double u1, float block_max) {
    dropFinished(u0);
    if (lo == count) return true;
    const double s = slope[lo];
    const double z = s >= 0.0 ? oz + s * u0 : oz + s * u1;
    return z > static_cast<double>(block_max) + kSkipMarginM;
  }
  // A cell that does not stop the lowest flying ray (which flies over the whole cell) stops none above it.
  bool cell(double u0, double u_out, float top) {
    const double h = top;
    while (lo < count) {
      const double lim = limit_u[lo];
      if (beyondLimit(u0, lim)) {
        ++lo;
        continue;
      }
      const double s = slope[lo];
      double hit_u = -1.0;
      if (oz + s * u0 <= h) {
        hit_u = u0;
      } else if (s < 0.0) {
        const double u_surface = (h - oz) / s;
        if (u_surface <= std::min(u_out, lim)) hit_u = u_surface;
      }
      if (hit_u >= 0.0) {  // (a hit behind the origin does not count, see SingleRayProbe)
        range_m[lo] = hit_u * to_range[lo];
        ++lo;
        continue;
      }
      if (u_out >= lim) {  // flew over this cell, its last one
        ++lo;
        continue;
      }
      return false;
    }
    return true;
  }
};

}  // namespace

HeightFieldRayCaster::HeightFieldRayCaster(const World& world)
    : world_(world),
      min_x_(world.bounds().min_x),
      min_y_(world.bounds().min_y),
      resolution_(world.resolution()) {
  // Level 0 is the World's own top array (read in place: a void cell's NaN fails every hit test, so rays
  // pass); levels 1.. hold the spans, with void counted as -inf.
  constexpr float kVoid = -std::numeric_limits<float>::infinity();
  Level base;
  base.size_x = world.sizeX();
  base.size_y = world.sizeY();
  levels_.push_back(std::move(base));
  while (levels_.back().size_x > 1 || levels_.back().size_y > 1) {
    const std::size_t fine_level = levels_.size() - 1;
    const Level& fine = levels_.back();
    Level coarse;
    coarse.size_x = (fine.size_x + 1) / 2;
    coarse.size_y = (fine.size_y + 1) / 2;
    coarse.spans.assign(static_cast<std::size_t>(coarse.size_x) * coarse.size_y,
                        {kVoid, std::numeric_limits<float>::infinity()});
    for (int fy = 0; fy < fine.size_y; ++fy)
      for (int fx = 0; fx < fine.size_x; ++fx) {
        Span f;
        if (fine_level == 0) {
          const float t = world.top(fx, fy);
          f.max_top = f.min_top = std::isnan(t) ? kVoid : t;
        } else {
          f = fine.spans[static_cast<std::size_t>(fy) * fine.size_x + fx];
        }
        Span& c = coarse.spans[static_cast<std::size_t>(fy / 2) * coarse.size_x + fx / 2];
        c.max_top = std::max(c.max_top, f.max_top);
        c.min_top = std::min(c.min_top, f.min_top);
      }
    levels_.push_back(std::move(coarse));
  }
}

HeightFieldRayCaster::Span HeightFieldRayCaster::span(int level, int bx, int by) const {
  if (level < 0 || level >= levels())
    throw Error("HeightFieldRayCaster: level " + std::to_string(level) + " does not exist");
  const Level& l = levels_[static_cast<std::size_t>(level)];
  if (bx < 0 || by < 0 || bx >= l.size_x || by >= l.size_y)
    throw Error("HeightFieldRayCaster: block (" + std::to_string(bx) + ", " + std::to_string(by) +
                ") is outside level " + std::to_string(level));
  if (level > 0) return l.spans[static_cast<std::size_t>(by) * l.size_x + bx];
  const float t = world_.top(bx, by);
  const float h = std::isnan(t) ? -std::numeric_limits<float>::infinity() : t;
  return {h, h};
}

float HeightFieldRayCaster::blockMax(int level, int bx, int by) const { return span(level, bx, by).max_top; }
float HeightFieldRayCaster::blockMin(int level, int bx, int by) const { return span(level, bx, by).min_top; }

std::size_t HeightFieldRayCaster::memoryBytes() const {
  std::size_t bytes = sizeof(*this);
  for (const Level& l : levels_) bytes += sizeof(Level) + l.spans.capacity() * sizeof(Span);
  return bytes;
}

// The walk keeps the current level-0 cell (ix, iy) and the distance u at which the ray entered it. At
// level k it looks at the block holding that cell: a block of equal tops (every cell at level 0) gets the
// probe's exact cell test; another block is jumped over when the probe passes it, else looked at again
// one level finer. After a jump the walk climbs a level if that level's block is new to it (or the ray
// rises). Block exits use World::castRay's grid-line distances from integer edges, never accumulated
// steps, and the cell entered after a jump is the one a cell-by-cell walk would be in, so both visit the
// same cells even where a ray passes exactly through a cell corner.
template <typename Probe>
void HeightFieldRayCaster::walk(double ox, double oy, double dx, double dy, Probe& probe) const {
  int ix, iy;
  if (!world_.cellOf(ox, oy, ix, iy)) return;
  const int ix0 = ix, iy0 = iy;
  const int size_x = levels_[0].size_x;
  const int size_y = levels_[0].size_y;
  const int top_level = levels() - 1;
  const bool pos_x = dx > 0.0, pos_y = dy > 0.0;
  const double inv_res = 1.0 / resolution_;
  // Distance at which the ray crosses grid line i (x = min_x + i * res), written as World::castRay's
  // cell walk would compute it, so that the walk picks the same cells where the ray grazes a corner.
  auto edgeX = [&](int i) { return (min_x_ + i * resolution_ - ox) / dx; };
  auto edgeY = [&](int i) { return (min_y_ + i * resolution_ - oy) / dy; };
  double u = 0.0;
  // Start at the finest level whose blocks are as long as the ray's whole ground track.
  int k = top_level;
  const double lowest_top = levels_.back().spans.empty() ? -kInf : levels_.back().spans[0].min_top;
  const double reach_cells = probe.reach(lowest_top) * std::max(std::abs(dx), std::abs(dy)) * inv_res + 2.0;
  if (reach_cells < static_cast<double>(1 << top_level)) {
    k = 0;
    while ((1 << k) < reach_cells) ++k;
  }
  // Highest level whose block around the current cell was entered after its last test. A failed block
  // stays failed for a ray that does not rise (its lowest point over the rest of the block is the same
  // exit), so the walk climbs back only into blocks it has not tested yet, or when the ray rises.
  int pending = 0;
  for (;;) {
    const double limit = probe.limit();
    if (u > limit) return;
    const int bx = ix >> k, by = iy >> k;
    // Blocks on the far edges reach past the grid: their exit is the grid's edge.
    const double ux = dx != 0.0 ? edgeX(pos_x ? std::min((bx + 1) << k, size_x) : bx << k) : kInf;
    const double uy = dy != 0.0 ? edgeY(pos_y ? std::min((by + 1) << k, size_y) : by << k) : kInf;
    const double u_out = std::min(ux, uy);
    if (k == 0) {
      if (probe.cell(u, u_out, world_.top(ix, iy))) return;
    } else {
      const Level& level = levels_[static_cast<std::size_t>(k)];
      const Span block = level.spans[static_cast<std::size_t>(by) * level.size_x + bx];
      if (block.min_top == block.max_top) {  // a block of equal tops is one big cell: exact test
        if (probe.cell(u, u_out, block.max_top)) return;
      } else if (!probe.pass(u, std::min(u_out, limit), block.max_top)) {
        --k;
        pending = std::min(pending, k);
        continue;
      }
    }
    if (u_out >= probe.limit()) return;
    const int old_ix = ix, old_iy = iy;
    if (ux < uy) {  // ties step in y, as World::castRay does
      ix = pos_x ? std::min((bx + 1) << k, size_x) : (bx << k) - 1;
      if (ix < 0 || ix >= size_x) return;
      if (k > 0 && dy != 0.0) {
        // The row a cell walk would be in: it has crossed the y lines reached at or before u_out, and
        // never lies behind the origin's row (the walk starts there, whatever the line distances say).
        const int lo = pos_y ? std::max(by << k, iy0) : by << k;
        const int hi = pos_y ? std::min(((by + 1) << k) - 1, size_y - 1) : std::min(((by + 1) << k) - 1, iy0);
        const double fy = std::floor((oy + u_out * dy - min_y_) * inv_res);
        iy = fy <= lo ? lo : (fy >= hi ? hi : static_cast<int>(fy));
        if (pos_y) {
          while (iy < hi && edgeY(iy + 1) <= u_out) ++iy;
          while (iy > lo && edgeY(iy) > u_out) --iy;
        } else {
          while (iy > lo && edgeY(iy) <= u_out) --iy;
          while (iy < hi && edgeY(iy + 1) > u_out) ++iy;
        }
      }
    } else {
      iy = pos_y ? std::min((by + 1) << k, size_y) : (by << k) - 1;
      if (iy < 0 || iy >= size_y) return;
      if (k > 0 && dx != 0.0) {
        // The column a cell walk would be in: x lines reached strictly before u_out (ties step y first).
        const int lo = pos_x ? std::max(bx << k, ix0) : bx << k;
        const int hi = pos_x ? std::min(((bx + 1) << k) - 1, size_x - 1) : std::min(((bx + 1) << k) - 1, ix0);
        const double fx = std::floor((ox + u_out * dx - min_x_) * inv_res);
        ix = fx <= lo ? lo : (fx >= hi ? hi : static_cast<int>(fx));
        if (pos_x) {
          while (ix < hi && edgeX(ix + 1) < u_out) ++ix;
          while (ix > lo && edgeX(ix) >= u_out) --ix;
        } else {
          while (ix > lo && edgeX(ix) < u_out) --ix;
          while (ix < hi && edgeX(ix + 1) >= u_out) ++ix;
        }
      }
    }
    u = u_out;
    const unsigned changed = static_cast<unsigned>(old_ix ^ ix) | static_cast<unsigned>(old_iy ^ iy);
    pending = std::max(pending, 31 - __builtin_clz(changed));  // highest level whose block changed
    if (u_out < 0.0) {
      // The origin lies on a grid line (within rounding) and the cell behind it is entered at u < 0.
      // World::castRay ignores a hit there but not in the cells after it: test that cell on its own.
      k = 0;
      pending = top_level;
    } else if (k < top_level && (k < pending || probe.rising())) {
      ++k;
    }
  }
}

RayHit HeightFieldRayCaster::castRay(const Vec3& origin_W, const Vec3& direction_W, double max_range_m) const {
  RayHit result;
  const double norm = direction_W.norm();
  if (!(norm > 0.0) || !std::isfinite(norm) || !origin_W.allFinite() || !(max_range_m >= 0.0)) return result;
  const Vec3 d = direction_W / norm;
  SingleRayProbe probe{origin_W.z(), d.z(), max_range_m};
  walk(origin_W.x(), origin_W.y(), d.x(), d.y(), probe);
  if (probe.hit_u >= 0.0) {
    result.hit = true;
    result.range_m = probe.hit_u;
    result.point_W = origin_W + probe.hit_u * d;
  }
  return result;
}

HeightFieldRayCaster::Fan::Fan(const std::vector<double>& slopes, const std::vector<double>& max_ranges_m)
    : slope_(slopes), rising_limit_u_(-kInf), falling_limit_u_(-kInf), flattest_fall_(0.0) {
  if (slopes.size() != max_ranges_m.size())
    throw Error("HeightFieldRayCaster::Fan: " + std::to_string(slopes.size()) + " slopes but " +
                std::to_string(max_ranges_m.size()) + " max ranges");
  const std::size_t n = slopes.size();
  limit_u_.resize(n);
  suffix_max_.resize(n);
  to_range_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = slopes[i];
    if (!std::isfinite(s)) throw Error("HeightFieldRayCaster::Fan: ray " + std::to_string(i) + " has a non-finite slope");
    if (i > 0 && s < slopes[i - 1])
      throw Error("HeightFieldRayCaster::Fan: slopes must be non-decreasing (ray " + std::to_string(i) + ")");
    to_range_[i] = std::sqrt(1.0 + s * s);
    // A negative or NaN range never tests a cell (World::castRay returns at once).
    limit_u_[i] = max_ranges_m[i] >= 0.0 ? max_ranges_m[i] / to_range_[i] : -kInf;
    if (s >= 0.0) {
      rising_limit_u_ = std::max(rising_limit_u_, limit_u_[i]);
    } else {
      falling_limit_u_ = std::max(falling_limit_u_, limit_u_[i]);
      flattest_fall_ = s;  // the last falling ray is the flattest
    }
  }
  double running = -kInf;
  for (std::size_t i = n; i-- > 0;) suffix_max_[i] = running = std::max(running, limit_u_[i]);
}

void HeightFieldRayCaster::castFan(const Vec3& origin_W, const Vec2& heading_W, const Fan& fan,
                                   double* range_m) const {
  const std::size_t count = fan.size();
  std::fill(range_m, range_m + count, -1.0);
  const double norm = heading_W.norm();
  if (!(norm > 0.0) || !std::isfinite(norm))
    throw Error("HeightFieldRayCaster::castFan: heading must be a finite non-zero horizontal vector");
  if (count == 0 || !origin_W.allFinite()) return;
  FanProbe probe{origin_W.z(),       fan.slope_.data(),    fan.limit_u_.data(),   fan.suffix_max_.data(),
                 fan.to_range_.data(), range_m,             count,                 fan.rising_limit_u_,
                 fan.falling_limit_u_, fan.flattest_fall_};
  walk(origin_W.x(), origin_W.y(), heading_W.x() / norm, heading_W.y() / norm, probe);
}

}  // namespace hitmap::world
