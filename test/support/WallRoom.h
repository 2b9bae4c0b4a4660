#pragma once

#include <ompl/base/SpaceInformation.h>

#include <memory>

#include "hitmap/state_spaces/LocalMapSpace.h"
#include "support/OccupancyMaps.h"

namespace hitmap::test {

// A 4 x 4 m room at 0.1 m cells with a wall at x 1.9-2.1 m from the floor up to y 3.0 m (the way round is over
// its top), as an OMPL SpaceInformation with the grid checker: the planner tests' known-answer map.
inline ompl::base::SpaceInformationPtr wallRoom() {
  auto map = std::make_shared<const map::OccupancyGrid>(makeMap(40, 0.1, Vec2i(0, 0), [](int gx, int gy) {
    const bool wall = gx >= 19 && gx <= 20 && gy <= 29;
    return wall ? map::CellClass::NonTraversable : map::CellClass::Traversable;
  }));
  return state_spaces::makeLocalMapSpaceInformation(map, {});
}

}  // namespace hitmap::test
