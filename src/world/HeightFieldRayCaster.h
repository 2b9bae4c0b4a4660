#pragma once

#include <cstddef>
#include <vector>

#include "hitmap/common/Types.h"
#include "hitmap/world/World.h"

namespace hitmap::world {

// Fast ray casting over a World's height field with a maximum-height pyramid ("maximum mipmap"):
// level 0 is the cells' tops, level k holds the highest (and lowest) top over each 2^k x 2^k block. A ray
// walks the grid at the coarsest level whose block it provably passes above (its height over the block
// stays above the block's maximum) and descends otherwise. A block whose tops are all equal (a cell, or a
// stretch of flat floor) is decided exactly as World::castRay decides a cell: its side when the ray enters
// it at or below the top, its top when the ray comes down onto it inside. Void cells: rays pass.
//
// castRay() has World::castRay's signature and results: same hit flag and range (checked to 1e-9 on
// random worlds; the walk computes grid-line distances as a cell-by-cell walk would, and is bit-identical
// to one that does not accumulate them, see the test). castFan() casts many rays that share an origin and
// a vertical plane in one walk (a lidar azimuth column, a level depth camera's pixel column), which is
// where a sensor frame spends its time.
//
// Life cycle: built once from a World, which must outlive the caster and no longer change (the pyramid
// is a snapshot). All queries are const and thread-safe.
class HeightFieldRayCaster {
 public:
  explicit HeightFieldRayCaster(const World& world);

  const World& world() const { return world_; }
  // Number of pyramid levels (level 0 = the cells; the last level is a single block).
  int levels() const { return static_cast<int>(levels_.size()); }
  // Highest / lowest top over the 2^level x 2^level block (bx, by); void cells count as -inf.
  float blockMax(int level, int bx, int by) const;
  float blockMin(int level, int bx, int by) const;
  std::size_t memoryBytes() const;

  // Same contract as World::castRay: first hit of origin + t * direction/|direction|, t in [0, max_range_m].
  RayHit castRay(const Vec3& origin_W, const Vec3& direction_W, double max_range_m) const;

  // The rays of a fan, prepared once (a lidar's beams, a camera column's pixel rows) and cast at any
  // origin and heading: ray i rises slopes[i] metres per horizontal metre and ends at max_ranges_m[i]
  // (along the ray). Slopes must be finite and non-decreasing (throws hitmap::Error otherwise).
  class Fan {
   public:
    Fan(const std::vector<double>& slopes, const std::vector<double>& max_ranges_m);
    std::size_t size() const { return slope_.size(); }
    double slope(std::size_t i) const { return slope_[i]; }

   private:
    friend class HeightFieldRayCaster;
    std::vector<double> slope_;
    std::vector<double> limit_u_;     // horizontal reach of each ray (-inf: never tests a cell)
    std::vector<double> suffix_max_;  // max of limit_u_ over [i, size)
    std::vector<double> to_range_;    // horizontal distance -> distance along the ray: sqrt(1 + slope^2)
    double rising_limit_u_;           // max limit_u_ over the rays with slope >= 0 (-inf if none)
    double falling_limit_u_;          // max limit_u_ over the rays with slope < 0 (-inf if none)
    double flattest_fall_;            // the largest negative slope (0 if none)
  };
  // Casts the fan from origin_W along the horizontal direction heading_W (finite, non-zero, need not be
  // unit). range_m[i] (fan.size() entries) receives ray i's distance to its first hit, or -1 for no hit;
  // each equals castRay(origin_W, (heading/|heading|, slope_i), max_range_i) up to rounding. The walk
  // follows the shared ground line once: rays are ordered by height at every distance, so a cell that
  // stops a ray stops all lower ones, and only the lowest ray still flying needs testing.
  void castFan(const Vec3& origin_W, const Vec2& heading_W, const Fan& fan, double* range_m) const;

 private:
  // Highest and lowest top over a block. A block whose tops are all equal (min == max: flat floor, at
  // any level) behaves exactly like one big cell, so the exact cell test decides it without descending:
  // a flat floor costs one block, however many rays land on it.
  struct Span {
    float max_top;
    float min_top;
  };
  // Level 0 is the World's top array itself (no copy); levels 1.. hold spans.
  struct Level {
    int size_x = 0;
    int size_y = 0;
    std::vector<Span> spans;  // row-major, index = by * size_x + bx; empty at level 0
  };
  Span span(int level, int bx, int by) const;  // checked access

  template <typename Probe>
  void walk(double ox, double oy, double dx, double dy, Probe& probe) const;

  const World& world_;
  double min_x_, min_y_, resolution_;
  std::vector<Level> levels_;
};

}  // namespace hitmap::world
