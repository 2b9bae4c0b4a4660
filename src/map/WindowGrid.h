#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "hitmap/common/Types.h"

namespace hitmap::map {

// Geometry of one robot-centric window as the per-frame layers see it (DESIGN 5.3, 5.4).
//
// Window order: cell (ix, iy), 0 <= ix, iy < size, covers [origin.x + ix * res, origin.x + (ix + 1) * res) x
// [origin.y + iy * res, ...) in the odometry frame O; ix grows east, iy north; index = iy * size + ix.
// LocalElevationMap stores its cells in a circular buffer (storage order differs and scrolls); every
// derived layer (traversability, inflation, frontiers) is in window order, so those algorithms are plain
// row-major grid code.
struct WindowGrid {
  int size = 0;              // cells per side
  double resolution_m = 0.0;
  Vec2 origin_O = Vec2::Zero();  // lower-left corner of cell (0, 0)

  std::size_t cellCount() const { return static_cast<std::size_t>(size) * size; }
  std::size_t index(int ix, int iy) const { return static_cast<std::size_t>(iy) * size + ix; }
  bool isInside(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < size && iy < size; }
  Vec2 cellCenter(int ix, int iy) const {
    return origin_O + Vec2((ix + 0.5) * resolution_m, (iy + 0.5) * resolution_m);
  }
  // Cell holding p_O; false outside the window.
  bool cellOf(const Vec2& p_O, int& ix, int& iy) const {
    const double fx = std::floor((p_O.x() - origin_O.x()) / resolution_m);
    const double fy = std::floor((p_O.y() - origin_O.y()) / resolution_m);
    if (!(fx >= 0.0 && fy >= 0.0 && fx < size && fy < size)) return false;
    ix = static_cast<int>(fx);
    iy = static_cast<int>(fy);
    return true;
  }
};

// What the robot knows of a cell after traversability analysis.
enum class CellClass : std::uint8_t { Unknown = 0, Traversable = 1, NonTraversable = 2 };

}  // namespace hitmap::map
