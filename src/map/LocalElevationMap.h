#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "hitmap/common/Types.h"
#include "hitmap/map/HeightFusion.h"
#include "hitmap/map/WindowGrid.h"

namespace hitmap::map {

// --- Index math of the circular buffer (tested on their own) ------------------------------------------------
// The window covers the n x n cells whose global indices (floor(x / res), floor(y / res) in O) run from its
// origin cell (ox, oy) to (ox + n - 1, oy + n - 1). Global cell g lives in storage slot floorMod(g, n), so
// a cell keeps its slot for as long as it stays in the window, whichever way the window scrolls.

// a mod n in [0, n) for either sign of a (n > 0).
inline int floorMod(std::int64_t a, int n) {
  const std::int64_t r = a % n;
  return static_cast<int>(r < 0 ? r + n : r);
}
// Storage slot of window cell i (0 <= i < n) when window cell 0 sits in slot start (0 <= start < n).
inline int circularIndex(int i, int start, int n) {
  const int s = i + start;
  return s < n ? s : s - n;
}
// The window cell holding the robot, on each axis: n / 2. For odd n the robot cell is the centre cell
// (n / 2 cells on either side); for even n there are n / 2 cells below it and n / 2 - 1 above it.
inline int robotCellIndex(int n) { return n / 2; }

// What one integrate() call did with its points; every point lands in exactly one counter, so
// points_in == non_finite + outside_window + outside_band + initialized + fused + replaced + rejected.
struct IntegrationStats {
  std::size_t points_in = 0;
  std::size_t non_finite = 0;      // NaN or inf coordinate: dropped
  std::size_t outside_window = 0;  // (x, y) in O outside the window: dropped
  std::size_t outside_band = 0;    // z in O outside [base_z - band_below_m, base_z + band_above_m]: dropped
  std::size_t initialized = 0;     // an unknown cell took the point
  std::size_t fused = 0;           // Kalman update
  std::size_t replaced = 0;        // high outlier: replaced the cell's estimate
  std::size_t rejected = 0;        // low outlier: ignored
  std::size_t raised_cells = 0;    // cells (not points) raised to a vertical surface's top (vertical_span_m)

  std::size_t written() const { return initialized + fused + replaced; }
};

// GEM-style robot-centric elevation map (DESIGN 5.3): a square window of n x n cells in the odometry frame
// O, per cell a height mean, its variance and a point count (HeightCell, fused by fuseHeight()).
// Geometry: n = size_m / resolution_m (a whole number, odd or even); the window's origin is a whole
// multiple of the resolution in O, and after moveTo(p) the robot's cell is window cell
// (robotCellIndex(n), robotCellIndex(n)) as grid().cellOf(p) computes it (a robot within rounding, about
// 1e-12 m, of a cell border may find itself in the neighbour across that border). Storage is a circular buffer
// (see floorMod/circularIndex above): scrolling clears the cells that leave and moves nothing else.
// All accessors take window indices (ix, iy) in WindowGrid order; unroll() copies the layers out in that
// order for the per-frame layers (traversability, inflation, frontiers).
//
// Life cycle: created once per run from Params (validated: hitmap::Error names the bad field), with the
// window centred on the O origin and every cell unknown. Each frame the owner calls moveTo(robot position
// in O) and then integrate(cloud, T_O_S, base height); both mutate the map, nothing else does (clear()
// forgets everything). Its memory is allocated in the constructor and never changes.
class LocalElevationMap {
 public:
  struct Params {
    double size_m = 5.0;        // window side; a whole number of cells, >= 1 m (paper: sim 5, real 15)
    double resolution_m = 0.1;  // cell side (paper: sim 0.1, real 0.2)
    // Height band around the robot's base: other points are dropped (authors' velodyne_VLP16.yaml:
    // ignore below -5.0 m, above +0.8 m).
    double band_below_m = 5.0;
    double band_above_m = 0.8;
    // Gate on the innovation's Mahalanobis distance: a point more sigmas above the cell replaces it, more
    // below is ignored (DESIGN: about 2.5-5; ANYbotics 2.5, GEM's kernel 5).
    double mahalanobis_threshold = 3.0;
    // Variance clamps of points and cells: the floor is GEM's kernel floor (1e-4, sigma 1 cm); the
    // ceiling is the authors' YAML max_variance (1e4).
    double min_variance_m2 = 1e-4;
    double max_variance_m2 = 1e4;
    // Point height sigma = noise_a_m + noise_b_per_m * range^2, range = distance from the sensor.
    // a: the authors' min_radius 0.018 m, the sigma every HiTMap point gets (their sensor frame is the
    // base, so the normal term alone remains); b: the authors' beam_angle 0.0006, their only range
    // coefficient, applied to range^2 as our DepthCamera's noise grows (sigma 3.3 cm at 5 m, 15 cm at 15 m).
    double noise_a_m = 0.018;
    double noise_b_per_m = 0.0006;
    // A cell whose points of one frame span more than this in height holds a vertical surface (a wall's face,
    // the edge of a drop): it takes the frame's highest point, as a wall keeps its top, and is flagged
    // vertical (isVertical(); Traversability refuses it) until it leaves the window. Without this the face's
    // points, each within the gate of the mean before it, averaged into a short ramp below the top (a 0.09 m
    // wall seen face-on read 0.06 m and passed the step test), and a cell holding a drop's edge took the top and
    // grew the plateau over the edge. 0: automatic, max(0.04, 0.4 resolution_m) - above what a 15 deg ramp
    // spans in one cell, diagonally (steeper ramps at coarse cells may be refused); infinity: off (GEM). With a noisy sensor the points of a
    // floor cell span about 4 sigma: raise it above that (or off), or floors read high and refused.
    double vertical_span_m = 0.0;
    // Cells that a ray passed over (in plan view, between the sensor and its hit) farther than
    // look_over_min_range_m from the sensor and more than look_over_min_height_m above its hit are flagged looked
    // over (isLookedOver()) until they leave the window. An Unknown cell looked over was hidden from a sensor
    // that looked over it at some height - by a drop's edge (the ray passes high above the band beyond the edge,
    // down to the lower floor) or an obstacle - so a robot should keep its disc off it. An Unknown cell never
    // looked over lies outside the field of view, in the camera's blind zone near the robot (its minimum range),
    // or between the sparse floor hits of a low sensor far away (the rays there run just above the floor), and is
    // merely unobserved. Rays are binned by azimuth (1 deg bins, the farthest point of each bin stands for it).
    // look_over_min_range_m infinity: off (nothing is flagged).
    double look_over_min_range_m = 0.5;
    double look_over_min_height_m = 0.15;
    // A point is binned this far beyond its hit, along its ray in plan view, so that it lands on the side of the
    // surface it hit (1e-6 is enough; more moves hits on a top near its edge over the edge). A wall face on a cell
    // boundary - the simulator's walls lie on whole 0.05 m, the local map's cells on 0.1 m - otherwise puts its
    // points in the floor cell in front as their rounding goes, and that cell becomes part of the wall: the rooms'
    // 1 m doors read 0.6 m, two free cells for the robot's centre (1e-6: four). 0 (the default): the hit itself.
    // Off by default: the default runs do worse on the truer map, and a gem_costmap run ends stuck (README "Wall
    // faces on cell boundaries"). The GlobalElevationMap of the baselines bins at the hit always.
    double surface_side_m = 0.0;
  };

  LocalElevationMap();  // default Params
  explicit LocalElevationMap(const Params& params);

  const Params& params() const { return params_; }
  int size() const { return n_; }
  // Current geometry (origin, size, resolution) in window order.
  WindowGrid grid() const { return grid_; }
  // Global index (floor(x / res), floor(y / res) in O) of window cell (0, 0).
  Vec2i originCell() const { return origin_cell_; }

  // Re-centres the window on p_O in whole cells (see the class comment); cells that leave the window are
  // cleared, cells that stay keep their values. Throws hitmap::Error for a non-finite p_O or one so far
  // out (|p / res| >= 2^30) that cell indices would overflow.
  void moveTo(const Vec2& p_O);

  // Fuses a cloud taken by a sensor at T_O_S (p_O = T_O_S * p_S) for a robot whose base is at height
  // base_z_O. Drops and counts points that are not finite, outside the window or outside the height band.
  // Throws hitmap::Error (and changes nothing) for a non-finite T_O_S or a base_z_O that is not finite or
  // beyond +-1e6 m. Allocates nothing.
  IntegrationStats integrate(const pcl::PointCloud<pcl::PointXYZ>& cloud_S, const Iso3& T_O_S, double base_z_O);

  // Sets every Unknown cell whose centre lies within radius_m of centre_O to height z_O with variance_m2 (count 1);
  // known cells keep their estimate. What a robot may assume of the ground it stands on, as elevation_mapping's
  // planar initialisation does: the depth camera never sees the cells nearer than its minimum range. Returns the
  // cells set. Throws hitmap::Error for a non-finite argument, a negative radius or a variance <= 0.
  std::size_t assumeGround(const Vec2& centre_O, double radius_m, double z_O, double variance_m2);

  // Forgets every cell (the geometry stays).
  void clear();

  // Window-order accessors; throw hitmap::Error outside the window. height/variance are NaN when unknown.
  bool isKnown(int ix, int iy) const { return cellAt(ix, iy).count > 0; }
  float height(int ix, int iy) const;
  float variance(int ix, int iy) const;
  std::uint32_t count(int ix, int iy) const { return cellAt(ix, iy).count; }
  // The cell held a vertical surface in some frame since it entered the window (see Params::vertical_span_m).
  bool isVertical(int ix, int iy) const;
  // A ray passed over the cell beyond look_over_min_range_m since it entered the window.
  bool isLookedOver(int ix, int iy) const;
  const HeightCell& cell(int ix, int iy) const { return cellAt(ix, iy); }

  // Window-ordered copies of the layers (NaN for unknown cells in both); resizes only when the sizes differ,
  // so a caller that keeps its vectors pays no allocation per frame.
  void unroll(std::vector<float>& height, std::vector<float>& variance) const;
  // The vertical flags in window order (1: vertical), resized like unroll's layers.
  void unrollVertical(std::vector<std::uint8_t>& vertical) const;
  // The looked-over flags (1 or 0) in window order, as unrollVertical().
  void unrollLookedOver(std::vector<std::uint8_t>& looked_over) const;

  // Bytes held (the cell buffer's capacity and the object): constant over a run.
  std::size_t memoryBytes() const;

 private:
  const HeightCell& cellAt(int ix, int iy) const;
  std::size_t slot(int ix, int iy) const {
    return static_cast<std::size_t>(circularIndex(iy, start_y_, n_)) * n_ + circularIndex(ix, start_x_, n_);
  }
  void clearColumn(int sx);
  void clearRow(int sy);

  Params params_;
  HeightFusionParams fusion_;
  int n_ = 0;
  WindowGrid grid_;
  Vec2i origin_cell_ = Vec2i::Zero();
  int start_x_ = 0, start_y_ = 0;  // storage slot of window cell 0 per axis: floorMod(origin_cell_, n_)
  std::vector<HeightCell> cells_;  // storage order: slot (sx, sy) at sy * n_ + sx
  std::vector<std::uint8_t> flags_;  // storage order, as cells_: kVerticalBit | kLookedOverBit
  static constexpr std::uint8_t kVerticalBit = 1, kLookedOverBit = 2;
  struct AzimuthBin {  // the farthest in-band point of a frame in one azimuth bin
    float range2 = -1.0f;  // plan-view range squared
    float x = 0.0f, y = 0.0f, z = 0.0f;
  };
  std::vector<AzimuthBin> azimuth_bins_;
  void markLookedOver(const Vec3& sensor_O);
  void unrollFlag(std::uint8_t bit, std::vector<std::uint8_t>& out) const;  // 1 where the bit is set, window order
  float span_threshold_ = 0.0f;         // the effective vertical_span_m
  // Scratch of integrate(): per slot the lowest and highest point of the frame (NaN: untouched), and the
  // slots touched.
  struct FrameSpan {  // interleaved: one cache line holds both
    float lo = std::numeric_limits<float>::quiet_NaN(), hi = std::numeric_limits<float>::quiet_NaN();
  };
  std::vector<FrameSpan> frame_span_;
  std::vector<std::uint32_t> touched_;
};

}  // namespace hitmap::map
