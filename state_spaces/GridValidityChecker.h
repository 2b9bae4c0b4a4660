#pragma once

#include <ompl/base/StateValidityChecker.h>

#include <memory>

#include "hitmap/common/Types.h"
#include "hitmap/map/OccupancyGrid.h"

namespace hitmap::state_spaces {

// State validity on the local map by grid lookup: the fast default checker (DESIGN 5.6).
//
// States: RealVectorStateSpace(2), (x, y) in the odometry frame O. A state is valid iff (x, y) lies in the
// map's window (WindowGrid::cellOf: half-open cells, so the window's upper and right edges are outside) and
// the cell holding it is free: OccupancyGrid::free, or free_optimistic when optimistic. That is: the cell is
// Traversable (when optimistic: not NonTraversable, so Unknown cells count as standing room), and its centre
// lies farther than robot_radius_m from every NonTraversable cell centre (and, when the map's unknown_inflated,
// from every Unknown cell centre too, unless optimistic).
//
// Obstacles are points at their cell centres and the decision is per cell, whatever point of the cell the state
// is: the robot's disc may overlap an obstacle cell's square by up to sqrt(2) * resolution_m (a state at the
// corner of a free cell, diagonally next to the obstacle); FclValidityChecker uses the true geometry. Both agree on every state whose distance D to the
// nearest obstacle cell centre satisfies |D - robot_radius_m| > resolution_m / sqrt(2).
//
// Life cycle: built for one OccupancyGrid, shared read-only; thread-safe (isValid only reads).
class GridValidityChecker : public ompl::base::StateValidityChecker {
 public:
  // Throws hitmap::Error when map is null or unusable (map::checkOccupancyGrid).
  GridValidityChecker(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const map::OccupancyGrid> map,
                      bool optimistic = false);
  GridValidityChecker(ompl::base::SpaceInformation* si, std::shared_ptr<const map::OccupancyGrid> map,
                      bool optimistic = false);

  bool isValid(const ompl::base::State* state) const override;
  bool isValid(const Vec2& p_O) const { return map_->isFree(p_O, optimistic_); }

  const map::OccupancyGrid& map() const { return *map_; }
  const std::shared_ptr<const map::OccupancyGrid>& mapPtr() const { return map_; }
  bool optimistic() const { return optimistic_; }

 private:
  std::shared_ptr<const map::OccupancyGrid> map_;
  bool optimistic_;
};

}  // namespace hitmap::state_spaces
