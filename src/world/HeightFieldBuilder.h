#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "hitmap/common/Options.h"
#include "hitmap/common/Types.h"
#include "hitmap/world/World.h"

namespace hitmap::world {

// Turns 3D data (points, or occupied voxel boxes) into the 2.5D World height field (DESIGN.md 5.1). The
// shared algorithm of loadPcdWorld() and loadOctomapWorld().
//
// Bounds: the data's x/y min..max. The grid's origin is the min corner; it has enough cells of
// `resolution_m` that the max point falls inside (a box's max edge is exclusive, so a box ending exactly on
// a cell edge adds no cell).
//
// Samples: a point is one sample in the cell holding it. A box [min, max) is sampled on the lattice of
// `step` (the voxel size) from its min corner: each sample (a finest-voxel centre) lands in the cell holding
// it, and every cell whose centre lies inside the box's footprint gets the box's samples too (once), so a
// coarse octree leaf covers its full footprint and voxels larger than the cells leave no holes.
//
// Per cell, with the samples' heights sorted z_0 <= z_1 <= ...:
// - ground: the band [z_i, z_i + ground_band_m] of the lowest z_i that holds at least `min_points`
//   samples is the lowest dense surface, so isolated low outliers (multipath, a stray point under the floor)
//   do not define it when min_points > 1; the ground is the highest sample in that band, the surface's top,
//   since a floor two voxels thick or a noisy scan of a floor is something to stand on, not a step. Steps
//   lower than the band inside one cell are absorbed. The ground comes from the data, never an assumed z = 0.
// - top: the highest sample with ground <= z < ground + ceiling_m. Samples at or above the ceiling cut
//   (ceilings, overhangs above the robot) are ignored, so corridors stay passable.
// - a cell with no samples, or none dense enough, is void (World::setVoid): unseen is not free.
// - overhead-only cells: a column where only a ceiling or overhang was seen (the floor below was never hit)
//   would get the ceiling as its ground and look like free floor 2-3 m up, a cliff the 2.5D collision
//   cannot see. A cell whose ground lies more than ceiling_m above the lowest ground within
//   overhead_window_m (default 1 m) is made void instead.
// Optional hole filling (fill_holes = K, off by default): a void cell with at least K non-void cells among
// its 8 neighbours (in the unfilled map) takes the lowest neighbouring ground and the highest neighbouring
// top, so a filled cell is never more passable than its surroundings.
//
// Life cycle: a loader creates the builder with Params, adds its points/boxes, calls build() once.
class HeightFieldBuilder {
 public:
  struct Params {
    double resolution_m = 0.1;   // world cell size
    double ceiling_m = 1.0;      // above the local ground, samples stop counting as obstacles
    int min_points = 1;          // samples a ground band needs
    double ground_band_m = 0.1;  // thickness of the band that supports the ground
    int fill_holes = 0;          // min non-void 8-neighbours for filling a void cell; 0 = off
    double overhead_window_m = 1.0;  // see "overhead-only cells" above; 0 = off
    // The grid over the points' extent may hold at most this many cells (8 bytes each): one stray point far from
    // the rest (a driver's junk value, a wrong unit) would otherwise ask for gigabytes and minutes of filling.
    double max_cells = 5.0e7;
  };

  // What build() saw, for warnings and tests.
  struct Stats {
    std::size_t samples = 0;         // samples placed in cells
    std::size_t cells_with_data = 0;
    std::size_t cells_void = 0;      // after filling
    std::size_t cells_filled = 0;
    std::size_t samples_below_ground = 0;  // rejected as sparse low outliers
    std::size_t samples_above_ceiling = 0;
    std::size_t cells_overhead = 0;  // made void as overhead-only
  };

  // Reads resolution, ceiling, min_points, ground_band and fill_holes from `options`, checks their ranges
  // and throws hitmap::Error naming `path` and the key otherwise.
  static Params paramsFromOptions(const Options& options, const std::string& path, int default_min_points);

  explicit HeightFieldBuilder(const Params& params);

  // Adds a point; returns false (and adds nothing) when a coordinate is NaN or infinite.
  bool addPoint(double x, double y, double z);
  // Adds the box [min_corner, max_corner) sampled every step_m (> 0) from its min corner.
  void addBox(const Vec3& min_corner, const Vec3& max_corner, double step_m);

  bool empty() const { return points_.empty() && boxes_.empty(); }
  std::size_t pointCount() const { return points_.size(); }
  std::size_t boxCount() const { return boxes_.size(); }

  // Builds the world; throws hitmap::Error (naming `source`) when nothing was added or the grid is too large.
  World build(const std::string& name, const std::string& source);
  const Stats& stats() const { return stats_; }

 private:
  struct Box {
    Vec3 min, max;
    double step;
  };

  // Voids the overhead-only cells of a freshly built world; returns how many.
  std::size_t voidOverheadOnlyCells(World& world) const;

  Params params_;
  std::vector<Vec3> points_;
  std::vector<Box> boxes_;
  Stats stats_;
};

}  // namespace hitmap::world
