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
//
// Use: while the robot stands, note() each frame's path (a robot that turns from one path to another, each
// looking free while the camera faces the other, stalls on both); at the stall avoidNoted(); once it moves on,
// forgetNoted().
class AvoidedPlaces {
 public:
  struct Params {
    double ahead_m = 1.0;   // the waypoints this far along a path ...
    double beyond_m = 0.6;  // ... and at least up to the first one farther than this from the robot
    double radius_m = 0.2;  // the nodes this near a place are avoided; waypoints this near count as one place
  };
  struct Place {
    Vec2 position_O = Vec2::Zero();
    std::uint32_t until_frame = 0;  // active while frame < until_frame
  };

  AvoidedPlaces() = default;
  explicit AvoidedPlaces(const Params& params) : params_(params) {}

  // Notes the waypoints of `path_O` (from the robot on: the first is the robot) that Params name.
  void note(const std::vector<Vec2>& path_O);
  // The noted waypoints become places until frame + hold_frames (renewing a place they lie at); the note is cleared.
  void avoidNoted(std::uint32_t frame, int hold_frames);
  void forgetNoted() { noted_.clear(); }
  // Drops the places that expired at `frame`.
  void expire(std::uint32_t frame);
  // mask[n] = 1 for the nodes within radius_m of a place, else 0; false (mask all 0) when no node is.
  bool mask(const std::vector<topology::LocalAreaNode>& nodes, std::vector<std::uint8_t>& mask) const;
  // A place lies within radius_m of p (for targets that are no node of the local area: a route's vertex across).
  bool contains(const Vec2& p) const;
  // A waypoint of path_O farther than exempt_m from robot_O lies at a place (a path kept without a search - the
  // hold of HiTMapPlanner - must keep off them as the searches do; the robot's own spot is exempt, as the start
  // nodes are).
  bool blocks(const std::vector<Vec2>& path_O, const Vec2& robot_O, double exempt_m) const;
  const std::vector<Place>& places() const { return places_; }
  const std::vector<Vec2>& noted() const { return noted_; }
  bool empty() const { return places_.empty(); }
  void clear() {
    places_.clear();
    noted_.clear();
  }

 private:
  Params params_;
  std::vector<Place> places_;
  std::vector<Vec2> noted_;
};

}  // namespace hitmap::planners
