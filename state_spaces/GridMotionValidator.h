#pragma once

#include <ompl/base/MotionValidator.h>

#include <memory>
#include <utility>

#include "hitmap/map/OccupancyGrid.h"

namespace hitmap::state_spaces {

// Motion validity on the local map by grid walk: the default, with GridValidityChecker (DESIGN 5.6).
//
// The straight motion s1 -> s2 (RealVectorStateSpace(2), x, y in O) is valid iff map::segmentIsFree: both ends
// lie in the window and every cell of the segment's supercover (each cell whose closed square the segment
// touches, ties at corners and along grid lines included, to 1e-6 cell) is free in the sense of
// GridValidityChecker (free, or free_optimistic when optimistic). So every state of a valid motion is valid
// under GridValidityChecker, with no resolution to choose. lastValid: the point where the segment first meets
// a cell that is not free (or leaves the window), backed off by rounding so that the motion from s1 to it is
// valid; fraction 0 when s1 is not valid.
//
// Life cycle: built for one OccupancyGrid, shared read-only; checkMotion only updates OMPL's motion counters.
class GridMotionValidator : public ompl::base::MotionValidator {
 public:
  // Throws hitmap::Error when map is null or unusable (map::checkOccupancyGrid).
  GridMotionValidator(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const map::OccupancyGrid> map,
                      bool optimistic = false);
  GridMotionValidator(ompl::base::SpaceInformation* si, std::shared_ptr<const map::OccupancyGrid> map,
                      bool optimistic = false);

  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& lastValid) const override;

  const map::OccupancyGrid& map() const { return *map_; }
  bool optimistic() const { return optimistic_; }

 private:
  std::shared_ptr<const map::OccupancyGrid> map_;
  bool optimistic_;
};

}  // namespace hitmap::state_spaces
