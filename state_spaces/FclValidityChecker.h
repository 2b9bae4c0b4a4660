#pragma once

#include <ompl/base/StateValidityChecker.h>

#include <cstddef>
#include <memory>

#include "hitmap/common/Types.h"
#include "hitmap/map/OccupancyGrid.h"

namespace hitmap::state_spaces {

// State validity on the local map with FCL (DESIGN 5.6): the robot as a cylinder of radius robot_radius_m
// against the map's cells as boxes, in an fcl::DynamicAABBTreeCollisionManager built once per map.
//
// Boxes: along each row, maximal runs of NonTraversable cells, and (unless optimistic) of Unknown cells, each
// merged into one box exactly covering the run's cell squares (one cell tall in y, 4 r + 1 m in z, centred on
// the robot's plane z = 0, so any part of the robot meets it).
//
// A state (x, y) in O is valid iff it lies in the window (WindowGrid::cellOf) and
//   - the robot's disc (the cylinder, radius robot_radius_m, at (x, y)) touches no NonTraversable box, and
//   - unless optimistic: the robot's centre lies in no Unknown box (closed squares), or, when the map's
//     unknown_inflated, the disc touches no Unknown box.
// Unknown is judged at the centre as GridValidityChecker does (the grid's free mask does not inflate Unknown
// cells unless unknown_inflated), so both checkers apply one rule and frontier cells next to unknown space stay
// reachable. The narrow phase is FCL's (libccd GJK; the Unknown point and segment tests are exact box tests).
//
// Against GridValidityChecker: FCL uses the true geometry of the disc and of the cells, the grid treats
// obstacles as points at cell centres and decides per cell. Let D be the distance from (x, y) to the nearest
// obstacle cell centre (NonTraversable, plus Unknown when unknown_inflated and not optimistic). Then both
// checkers say valid when D > r + res / sqrt(2), both say invalid when D <= r - res / sqrt(2), and they can
// differ only between (FCL is stricter: it refuses any D <= r + res / 2). The same holds for motions, with D the
// distance from the segment to the nearest obstacle cell centre. On the Unknown rule they agree exactly except
// on (within 1e-6 cell of) cell edges.
//
// Life cycle: built for one OccupancyGrid (the boxes and the tree are built in the constructor, about 0.1 ms for
// a 15 m / 0.2 m window with 270 boxes, bench_validity) and then only read; isValid and motionIsValid are const and thread-safe.
class FclValidityChecker : public ompl::base::StateValidityChecker {
 public:
  // Throws hitmap::Error when map is null or unusable (map::checkOccupancyGrid) or robot_radius_m <= 0.
  FclValidityChecker(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const map::OccupancyGrid> map,
                     bool optimistic = false);
  FclValidityChecker(ompl::base::SpaceInformation* si, std::shared_ptr<const map::OccupancyGrid> map,
                     bool optimistic = false);
  ~FclValidityChecker() override;
  FclValidityChecker(const FclValidityChecker&) = delete;
  FclValidityChecker& operator=(const FclValidityChecker&) = delete;

  bool isValid(const ompl::base::State* state) const override;
  bool isValid(const Vec2& p_O) const;
  // The robot's disc swept from a_O to b_O (an fcl::Capsule lying in the plane z = 0) against the same boxes;
  // the centre's path against Unknown boxes (segment vs closed box) unless unknown_inflated. Both ends in the
  // window (so all of the segment is). a_O == b_O is isValid(a_O).
  bool motionIsValid(const Vec2& a_O, const Vec2& b_O) const;

  const map::OccupancyGrid& map() const { return *map_; }
  const std::shared_ptr<const map::OccupancyGrid>& mapPtr() const { return map_; }
  bool optimistic() const { return optimistic_; }
  std::size_t obstacleBoxCount() const;
  std::size_t unknownBoxCount() const;

 private:
  struct Impl;
  std::shared_ptr<const map::OccupancyGrid> map_;
  bool optimistic_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hitmap::state_spaces
