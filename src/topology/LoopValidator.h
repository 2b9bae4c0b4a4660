#pragma once

#include <string>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/map/OccupancyGrid.h"
#include "hitmap/roadmap/Roadmap.h"
#include "hitmap/topology/Submap.h"
#include "hitmap/topology/Topology.h"

namespace hitmap::topology {

// Connectivity check of a loop candidate (DESIGN 5.5): place the candidate submap's vertices in the current
// frame with the measured relative pose, and connect them to live roadmap vertices that the robot can reach
// through the live roadmap, with the edge validator on the current local map. Accept when at least
// min_connections distinct submap vertices connect.
//
// Reachability is what tells a true revisit from recognition through a low or thin wall: there the placed
// vertices land on the far side, and the live vertices they connect to there (seen over the wall) are not
// connected to the robot's vertex, so they do not count.
//
// Life cycle: stateless apart from Params; validate() per candidate.
class LoopValidator {
 public:
  struct Params {
    int min_connections = 2;       // DESIGN: at least 2
    double connect_radius_m = 0.0; // how far a placed vertex may be from a live one; 0: one lattice diagonal
    double robot_radius_m = 0.0;   // how far the robot's vertex may be; 0: one lattice diagonal
  };

  struct Result {
    bool accepted = false;
    int placed = 0;        // candidate vertices that fall inside the window
    int on_free = 0;       // ... on free cells of the local map
    int connections = 0;   // distinct candidate vertices connected to a reachable live vertex
    std::vector<CrossEdge> links;  // (candidate vertex, live vertex) pairs, for the topology
    std::string reason;    // why not, when rejected
  };

  explicit LoopValidator(const Params& params);

  // T_O_M: where the measurement puts the candidate's anchor in the odometry frame; robot_O: the robot's
  // position (its nearest reachable live vertex is the start of the reachability search).
  Result validate(const Submap& candidate, const Pose2& T_O_M, const Vec2& robot_O, const roadmap::Roadmap& live,
                  const map::OccupancyGrid& map, const roadmap::EdgeValidator& validator) const;

  const Params& params() const { return params_; }

 private:
  Params params_;
};

}  // namespace hitmap::topology
