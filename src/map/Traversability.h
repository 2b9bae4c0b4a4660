#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "hitmap/map/WindowGrid.h"

namespace hitmap::map {

// Per-cell traversability of a window-ordered elevation layer (DESIGN 5.3; GEM's feature pass, with the
// fixes the reference notes recommend: geometric coordinates, sparse cells Unknown, an explicit step test).
//
// A cell is valid when its height is finite and, if variances are given, its variance is finite, >= 0 and
// <= max_variance_m2. For every valid cell, over the (2k+1) x (2k+1) window around it (k =
// window_radius_cells, authors 2: 5 x 5 cells; clipped at the window border, never wrapped), using the
// valid cells only:
//   slope_rad    least-squares plane z = c + a x + b y through the valid cells' centres and heights
//                (vertical residuals, not PCA: it is exact for any plane, needs only running sums, and
//                steep ramps stay below 90 deg here). slope = angle between the plane normal (-a, -b, 1)
//                and vertical = atan(hypot(a, b)), to within 1.2e-5 rad (a polynomial atan).
//   roughness_m  |h_centre - the fitted plane at the centre|. Where the valid cells are symmetric about the
//                centre (any full window inside the map) this is GEM's |h_centre - mean of the window| (not a
//                stddev: near a wall it is large on the floor too, a built-in dilation of obstacles). Where
//                they are not (the window clipped at the border, unknown cells on one side), GEM's mean
//                would charge a ramp's slope as roughness (up to 0.08 m at a 15 deg ramp's corner at 0.2 m,
//                enough to refuse it); the plane value does not.
//   step_m       the largest slope-compensated jump to one of the 8 neighbours:
//                max_j |(h_j - h_c) - (a dx_j + b dy_j)|, (a, b) the cell's fitted plane gradient.
//   score        slope_weight (1 - slope / slope_crit_rad) + roughness_weight (1 - rough / roughness_crit_m)
//                (unclamped, as GEM; max slope_weight + roughness_weight).
// Class: Traversable iff score >= score_threshold AND step_m <= step_max_m; otherwise NonTraversable.
//
// Why this step: GEM's "max - min over the 5 x 5 window" is 0.35 m on a 10 deg ramp at 0.1 m (and a plain
// neighbour difference is 0.054 m on a 15 deg ramp at 0.2 m), so either would refuse gentle ramps. Jumps
// measured against the fitted plane are 0 on a plane of any slope and direction; at a ramp's foot or head
// (a kink) they are a fraction of res * tan(slope) (0.027 m for 15 deg at 0.2 m). A single-cell bump or a
// one-cell wall of height H measures H. A long straight step is partly absorbed by the plane fit, so it
// measures between about 0.7 H and H depending on where the window sits (a 0.09 m wall: >= 0.063 m on the
// cells on both sides of its edge): steps up to about step_max_m / 0.7 can pass; lower step_max_m if that
// matters.
// Noise: the jump of two independent cells has stddev sqrt(2) sigma, so per-cell height noise up to about
// sigma = 0.7 cm leaves flat floor clean with the 0.05 m limit; at sigma = 1 cm about 0.3 % of floor cells
// exceed it (no single-cell test can separate a 5 cm step from 1 cm iid noise without averaging, which
// would miss small obstacles). Fused heights average several points, so their noise is lower than the
// sensor's.
//
// Something tall in a cell's window: the plain fit takes a wall's cells into the plane of the floor beside
// it, so floor within k cells of a wall reads as sloped and rough (0.4 m at 0.2 m: in a 5 m room with the
// real profile most of the floor) - GEM's behaviour - and a low wall seen face-on, which the fusion reads as a
// short ramp (the face's points averaged below its top: 0.06 m for a 0.09 m wall), tilts the plane it is
// measured against until its step passes. So when a window cell lies more than fit_exclude_above_m above the
// centre, the cell is judged by the fit without those cells (if at least min_valid remain; else the plain
// fit stands). Left-out cells are obstacles taller than a step next to the cell's surface, which the step
// test then refuses at their foot and inflation grows. A plane without its upper part is the same plane, so
// a ramp keeps its slope; the automatic threshold, max(step_max_m, resolution / 2), keeps a ramp's next cell
// in the fit up to a grade of 1/2 (27 deg), so the foot of a traversable ramp is not taken for a step.
// Lower cells are never left out: a wall's top still sees the floor below it.
//
// Cells: Unknown when the height is not valid, and also when fewer than min_valid cells of its window are
// valid (authors: 8, centre included) or the valid cells are collinear: such a cell was seen but its
// surface cannot be judged, and Unknown (not NonTraversable) lets frontier detection treat it as still to
// observe instead of walling the robot in behind a sparse fringe; it is never free, so it is never planned
// through (HiTMap's original marked these traversable, an optimistic bug). Features are NaN where not
// computed.
//
// Life cycle: built once with its Params (validated); update() recomputes every layer from a window-ordered
// height/variance pair each frame, reusing its buffers (sized on the first update and when the window size
// changes, never in steady state); the layers stay valid until the next update().
class Traversability {
 public:
  struct Params {
    int window_radius_cells = 2;       // k: the window is (2k+1)^2 cells (authors: 5 x 5)
    int min_valid = 8;                 // valid cells in the window, centre included (authors: 8)
    double slope_weight = 0.5;
    double slope_crit_rad = 0.6;
    double roughness_weight = 0.5;
    double roughness_crit_m = 0.2;
    double score_threshold = 0.7;      // traversable when score >= this (HiTMap binarises at 0.7)
    double step_max_m = 0.05;          // robot step limit (the simulator's World::kDefaultStepMaxM)
    double max_variance_m2 = std::numeric_limits<double>::infinity();  // cells above count as unknown
    // A cell is fitted again without the window cells more than this above it (see the class comment);
    // 0: max(step_max_m, resolution / 2); infinity: the plain fit only, as GEM.
    double fit_exclude_above_m = 0.0;
  };

  struct Counts {
    std::size_t unknown = 0;        // all Unknown cells (unobserved + sparse)
    std::size_t sparse = 0;         // valid height but too few valid cells around (Unknown)
    std::size_t traversable = 0;
    std::size_t non_traversable = 0;
    std::size_t step_refused = 0;   // NonTraversable with score >= threshold, refused by the step only
    std::size_t refit = 0;          // cells judged by the fit without the cells far above them
    std::size_t vertical = 0;       // NonTraversable because they held a vertical surface
  };

  // Throws hitmap::Error naming the first invalid parameter.
  explicit Traversability(const Params& params);

  const Params& params() const { return params_; }

  // heights_m: window order, NaN = unknown, size grid.cellCount(). variances_m2: the same size, or empty
  // (no variance gate). Throws hitmap::Error on a size mismatch or a bad grid (size <= 0, resolution <= 0).
  void update(const WindowGrid& grid, const std::vector<float>& heights_m, const std::vector<float>& variances_m2);
  // The same, with the cells that held a vertical surface (LocalElevationMap::unrollVertical; 1: vertical, same
  // size, or empty) refused whatever their features say: a wall's face or a drop's edge is no standing room.
  void update(const WindowGrid& grid, const std::vector<float>& heights_m, const std::vector<float>& variances_m2,
              const std::vector<std::uint8_t>& vertical);

  const WindowGrid& grid() const { return grid_; }
  const std::vector<float>& slope_rad() const { return slope_rad_; }
  const std::vector<float>& roughness_m() const { return roughness_m_; }
  const std::vector<float>& step_m() const { return step_m_; }
  const std::vector<float>& score() const { return score_; }
  const std::vector<CellClass>& classes() const { return classes_; }
  CellClass classAt(int ix, int iy) const { return classes_[grid_.index(ix, iy)]; }
  const Counts& counts() const { return counts_; }

  std::size_t memoryBytes() const;

 private:
  void resize(std::size_t cells, int size);

  Params params_;
  WindowGrid grid_;
  Counts counts_;
  std::vector<float> slope_rad_, roughness_m_, step_m_, score_;
  std::vector<CellClass> classes_;
  // Scratch: validity mask, heights with a one-cell border (NaN where not valid), row-window sums of
  // (1, x, x^2, z, x z) per cell for the 2k + 2 rows in use, and the running column sums of the nine
  // plane-fit moments along one row.
  std::vector<unsigned char> valid_;
  std::vector<float> padded_;
  std::vector<float> row_max_, window_max_;  // the highest valid height over each cell's window (rows, then all)
  std::vector<double> row_sums_;  // 5 per cell, interleaved, ring of 2k + 2 rows
  std::vector<double> col_sums_;  // 9 per column, interleaved
};

}  // namespace hitmap::map
