#include "hitmap/state_spaces/LocalMapSpace.h"

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <cmath>
#include <utility>

#include "hitmap/common/Error.h"
#include "hitmap/state_spaces/FclMotionValidator.h"
#include "hitmap/state_spaces/FclValidityChecker.h"
#include "hitmap/state_spaces/GridMotionValidator.h"
#include "hitmap/state_spaces/GridValidityChecker.h"
#include "hitmap/state_spaces/TraversableStateSampler.h"

namespace hitmap::state_spaces {

namespace ob = ompl::base;

LocalMapSpaceOptions::Checker checkerFromName(const std::string& name) {
  if (name == "grid") return LocalMapSpaceOptions::Checker::Grid;
  if (name == "fcl") return LocalMapSpaceOptions::Checker::Fcl;
  throw Error("checker: unknown validity checker '" + name + "' (expected grid or fcl)");
}

const char* checkerName(LocalMapSpaceOptions::Checker checker) {
  return checker == LocalMapSpaceOptions::Checker::Fcl ? "fcl" : "grid";
}

ob::SpaceInformationPtr makeLocalMapSpaceInformation(std::shared_ptr<const map::OccupancyGrid> map,
                                                     const LocalMapSpaceOptions& options) {
  const std::string who = "makeLocalMapSpaceInformation";
  if (!map) throw Error(who + ": no occupancy grid (null pointer)");
  map::checkOccupancyGrid(*map, who);
  if (std::isnan(options.motion_resolution_m) || std::isinf(options.motion_resolution_m))
    throw Error(who + ": motion_resolution_m must be finite, got " + std::to_string(options.motion_resolution_m));
  if (options.checker != LocalMapSpaceOptions::Checker::Grid && options.checker != LocalMapSpaceOptions::Checker::Fcl)
    throw Error(who + ": checker has an unknown value " + std::to_string(static_cast<int>(options.checker)));

  const map::WindowGrid& g = map->grid;
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  const double side_m = g.size * g.resolution_m;
  bounds.setLow(0, g.origin_O.x());
  bounds.setHigh(0, g.origin_O.x() + side_m);
  bounds.setLow(1, g.origin_O.y());
  bounds.setHigh(1, g.origin_O.y() + side_m);
  space->setBounds(bounds);

  auto si = std::make_shared<ob::SpaceInformation>(space);
  const bool optimistic = options.optimistic;
  if (options.checker == LocalMapSpaceOptions::Checker::Fcl) {
    auto checker = std::make_shared<FclValidityChecker>(si, map, optimistic);
    si->setStateValidityChecker(checker);
    if (options.exact_motion) si->setMotionValidator(std::make_shared<FclMotionValidator>(si, checker));
  } else {
    si->setStateValidityChecker(std::make_shared<GridValidityChecker>(si, map, optimistic));
    if (options.exact_motion) si->setMotionValidator(std::make_shared<GridMotionValidator>(si, map, optimistic));
  }
  if (!options.exact_motion) si->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si));

  const double step_m = options.motion_resolution_m > 0.0 ? options.motion_resolution_m : 0.5 * g.resolution_m;
  // OMPL takes the resolution as a fraction of the space's extent, and refuses fractions above 1.
  si->setStateValidityCheckingResolution(std::min(1.0, step_m / space->getMaximumExtent()));
  si->setValidStateSamplerAllocator([map, optimistic](const ob::SpaceInformation* s) -> ob::ValidStateSamplerPtr {
    return std::make_shared<TraversableStateSampler>(s, map, optimistic);
  });
  si->setup();
  return si;
}

Vec2 positionOf(const ob::State* state) {
  const double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  return Vec2(v[0], v[1]);
}

void setPosition(ob::State* state, const Vec2& p_O) {
  double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  v[0] = p_O.x();
  v[1] = p_O.y();
}

}  // namespace hitmap::state_spaces
