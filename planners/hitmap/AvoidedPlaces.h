#pragma once

#include <cstdint>
#include <vector>

#include "hitmap/common/Types.h"
#include "hitmap/topology/LocalArea.h"

namespace hitmap::planners {

// Places of the local-area graph a planner keeps its searches off for a while: where the robot stalled following a
// path (HiTMapPlanner::Params::avoid_frames). The nodes there are what a stall leaves unexplained - a corner the
// controller cannot turn, hidden cells nearer than the camera sees, a frozen vertex off the current map by the
// correction error, a route's exit into a submap not merged - and the next path found without them goes round.
// Places, not node indices: the local area is rebuilt every frame, and where laps overlap several submaps hold a
// node at the same spot, all of which are left out.
class AvoidedPlaces {
 public:
  struct Place {
    Vec2 position_O = Vec2::Zero();
    std::uint32_t until_frame = 0;  // active while frame < until_frame
  };

  // Adds the waypoints of `path_O` (from the robot on: the first is the robot) up to ahead_m along it, and at
  // least up to the first one farther than beyond_m from the robot, until frame + hold_frames; a waypoint within
  // radius_m of an active place renews that place.
  void addPath(std::uint32_t frame, const std::vector<Vec2>& path_O, double ahead_m, double beyond_m, double radius_m,
               int hold_frames);
  // Drops the places that expired at `frame`.
  void expire(std::uint32_t frame);
  // mask[n] = 1 for the nodes within radius_m of a place, else 0; false (mask cleared) when no node is.
  bool mask(const std::vector<topology::LocalAreaNode>& nodes, double radius_m, std::vector<std::uint8_t>& mask) const;
  const std::vector<Place>& places() const { return places_; }
  bool empty() const { return places_.empty(); }
  void clear() { places_.clear(); }

 private:
  std::vector<Place> places_;
};

}  // namespace hitmap::planners
