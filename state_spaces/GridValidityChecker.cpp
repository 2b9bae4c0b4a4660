#include "hitmap/state_spaces/GridValidityChecker.h"

#include <utility>

#include "hitmap/common/Error.h"
#include "hitmap/state_spaces/LocalMapSpace.h"

namespace hitmap::state_spaces {

namespace {

std::shared_ptr<const map::OccupancyGrid> checked(std::shared_ptr<const map::OccupancyGrid> map) {
  if (!map) throw Error("GridValidityChecker: no occupancy grid (null pointer)");
  map::checkOccupancyGrid(*map, "GridValidityChecker");
  return map;
}

}  // namespace

GridValidityChecker::GridValidityChecker(const ompl::base::SpaceInformationPtr& si,
                                         std::shared_ptr<const map::OccupancyGrid> map, bool optimistic)
    : GridValidityChecker(si.get(), std::move(map), optimistic) {}

GridValidityChecker::GridValidityChecker(ompl::base::SpaceInformation* si,
                                         std::shared_ptr<const map::OccupancyGrid> map, bool optimistic)
    : ompl::base::StateValidityChecker(si), map_(checked(std::move(map))), optimistic_(optimistic) {}

bool GridValidityChecker::isValid(const ompl::base::State* state) const { return isValid(positionOf(state)); }

}  // namespace hitmap::state_spaces
