#pragma once

// Synthetic local maps for tests of the layers above the local mapper (roadmap, topology).

#include <cstdint>
#include <vector>

#include "hitmap/common/Types.h"
#include "hitmap/map/Inflation.h"
#include "hitmap/map/OccupancyGrid.h"

namespace hitmap::test {

// A window of size x size cells whose (0, 0) cell is global cell `origin`, classes from classOf(gx, gy) of the
// global cell, inflated for a robot of radius_m. Unknown cells count as hidden (free_cautious keeps the disc off
// them) unless unknown_hidden is false: then no cell was looked over, every Unknown cell is merely unobserved.
template <typename F>
map::OccupancyGrid makeMap(int size, double res, Vec2i origin, F classOf, double radius_m = 0.2,
                           bool unknown_hidden = true) {
  map::WindowGrid g;
  g.size = size;
  g.resolution_m = res;
  g.origin_O = Vec2(origin.x() * res, origin.y() * res);
  std::vector<map::CellClass> classes(g.cellCount());
  for (int iy = 0; iy < size; ++iy)
    for (int ix = 0; ix < size; ++ix) classes[g.index(ix, iy)] = classOf(origin.x() + ix, origin.y() + iy);
  map::Inflation::Params ip;
  ip.robot_radius_m = radius_m;
  map::Inflation inflation(ip);
  inflation.update(g, classes);
  map::OccupancyGrid out;
  const std::vector<std::uint8_t> nothing_looked_over(g.cellCount(), 0);
  map::makeOccupancyGrid(classes, inflation, out, unknown_hidden ? nullptr : &nothing_looked_over);
  return out;
}

}  // namespace hitmap::test
