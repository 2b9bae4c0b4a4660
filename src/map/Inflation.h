#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "hitmap/map/WindowGrid.h"

namespace hitmap::map {

// Obstacle inflation by the robot radius, with a clearance layer (DESIGN 5.4). Both outputs are in window
// order (WindowGrid).
//
// clearance_m[i]: Euclidean distance from the centre of cell i to the nearest obstacle cell centre inside
// the window (0 on an obstacle, kNoObstacle when the window holds none). Obstacles are the NonTraversable
// cells, plus the Unknown cells when unknown_is_obstacle. Computed exactly (squared distances in whole
// cells, an exact Euclidean distance transform in two separable passes), without OpenCV, threads or
// allocation: cv::distanceTransform allocates scratch on each call and may fan out over threads.
//
// freeMask()[i] (1 or 0): the robot's centre may stand on cell i, i.e. the cell is Traversable AND its clearance
// exceeds robot_radius_m. Boundary: a cell whose centre lies exactly robot_radius_m from an obstacle centre
// is NOT free (the radius is a closed disc). "Exactly" is decided on the integer squared distance d2 in
// cells: the cell is blocked iff d2 <= (robot_radius_m / resolution_m)^2 + 1e-9, so 0.2 m at 0.1 m is a tie
// at 2 cells despite rounding. Use freeMask(), not clearance_m > robot_radius_m (float rounding), for the decision.
//
// Obstacle cells are points at their centres: the robot may come within half a cell of an obstacle's edge;
// add that to robot_radius_m for a margin. Obstacles outside the window are not seen (only the cells at the
// window edge, far from the robot, are affected).
//
// unknown_is_obstacle (default false): Unknown cells are never free anyway (free needs Traversable), so
// false only means they are not inflated. That is what frontier detection needs - frontier cells are free
// cells next to Unknown ones, so inflating Unknown would leave no frontier within a radius of the unknown
// space - and what the start needs: the camera's minimum range leaves cells around the robot unseen, and
// inflating them would block the robot's own cell. true gives a costmap-style conservative layer.
//
// Life cycle: built once with its Params; update() recomputes both layers from a classification every
// frame, reusing its buffers (they are sized on the first update and when the window size changes, never in
// steady state); the layers stay valid until the next update().
class Inflation {
 public:
  struct Params {
    double robot_radius_m = 0.2;       // robot disc (DESIGN 5.2)
    bool unknown_is_obstacle = false;  // see above
  };

  static constexpr float kNoObstacle = std::numeric_limits<float>::infinity();

  // Throws hitmap::Error naming the first invalid parameter.
  explicit Inflation(const Params& params);

  const Params& params() const { return params_; }

  // classes in window order, classes.size() == grid.cellCount(). Throws hitmap::Error on a size mismatch, a
  // bad grid (size <= 0, resolution <= 0) or a window narrower than the robot's diameter.
  void update(const WindowGrid& grid, const std::vector<CellClass>& classes);

  const WindowGrid& grid() const { return grid_; }
  const std::vector<float>& clearance_m() const { return clearance_m_; }
  const std::vector<std::uint8_t>& freeMask() const { return free_; }
  bool isFree(int ix, int iy) const { return free_[grid_.index(ix, iy)] != 0; }
  std::size_t freeCount() const { return free_count_; }

  // The largest squared centre distance, in cells, that still blocks a cell (set by the last update).
  std::int32_t blockedSquaredCells() const { return blocked_d2_; }

  std::size_t memoryBytes() const;

 private:
  Params params_;
  WindowGrid grid_;
  std::int32_t blocked_d2_ = -1;
  std::size_t free_count_ = 0;
  std::vector<float> clearance_m_;
  std::vector<std::uint8_t> free_;
  // Scratch of the distance transform: per-cell vertical distance, per-row envelope.
  std::vector<std::int32_t> column_d_;
  std::vector<std::int32_t> env_site_, env_start_, row_d2_;
};

}  // namespace hitmap::map
