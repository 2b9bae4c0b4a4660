#include "hitmap/state_spaces/GridMotionValidator.h"

#include <ompl/base/SpaceInformation.h>

#include <algorithm>

#include "hitmap/common/Error.h"
#include "hitmap/state_spaces/LocalMapSpace.h"

namespace hitmap::state_spaces {

namespace {

std::shared_ptr<const map::OccupancyGrid> checked(std::shared_ptr<const map::OccupancyGrid> map) {
  if (!map) throw Error("GridMotionValidator: no occupancy grid (null pointer)");
  map::checkOccupancyGrid(*map, "GridMotionValidator");
  return map;
}

}  // namespace

GridMotionValidator::GridMotionValidator(const ompl::base::SpaceInformationPtr& si,
                                         std::shared_ptr<const map::OccupancyGrid> map, bool optimistic)
    : GridMotionValidator(si.get(), std::move(map), optimistic) {}

GridMotionValidator::GridMotionValidator(ompl::base::SpaceInformation* si,
                                         std::shared_ptr<const map::OccupancyGrid> map, bool optimistic)
    : ompl::base::MotionValidator(si), map_(checked(std::move(map))), optimistic_(optimistic) {}

bool GridMotionValidator::checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const {
  const bool ok = map::segmentIsFree(*map_, positionOf(s1), positionOf(s2), optimistic_);
  (ok ? valid_ : invalid_)++;
  return ok;
}

bool GridMotionValidator::checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                                      std::pair<ompl::base::State*, double>& lastValid) const {
  const Vec2 a = positionOf(s1), b = positionOf(s2);
  double t = 0.0;
  if (map::segmentFreeUntil(*map_, a, b, optimistic_, t)) {
    ++valid_;
    return true;
  }
  ++invalid_;
  // Every part of the motion shorter than t is free, but the one ending at t may touch the blocked cell
  // within rounding: back off until the motion to the last valid state is valid itself.
  for (double step = 1e-12; t > 0.0 && !map::segmentIsFree(*map_, a, a + t * (b - a), optimistic_); step *= 4.0)
    t = std::max(0.0, t - step);
  lastValid.second = t;
  if (lastValid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, t, lastValid.first);
  return false;
}

}  // namespace hitmap::state_spaces
