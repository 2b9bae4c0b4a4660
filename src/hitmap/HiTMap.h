#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/hitmap/LocalMapper.h"
#include "hitmap/map/OccupancyGrid.h"
#include "hitmap/roadmap/Roadmap.h"
#include "hitmap/topology/ComponentGraph.h"
#include "hitmap/topology/LocalArea.h"
#include "hitmap/topology/LoopValidator.h"
#include "hitmap/topology/Topology.h"

namespace hitmap {

// A place recognition result as the robot gets it: the candidate submap and the robot's measured pose in
// that submap's anchor frame.
struct LoopCandidate {
  int submap_id = -1;
  Pose2 T_M_B;
};

// Bytes per layer. active: what a frame touches (the rolling layers, the live roadmap and the local area);
// stored: what grows with the explored area (submaps, topology, pose graph; the seen mask, 1 bit per cell ever known).
struct HiTMapMemory {
  std::size_t elevation = 0, traversability = 0, inflation = 0, frontiers = 0, occupancy = 0, roadmap = 0,
              local_area = 0, topology = 0, seen = 0;
  std::size_t active() const {
    return elevation + traversability + inflation + frontiers + occupancy + roadmap + local_area;
  }
  std::size_t total() const { return active() + topology + seen; }
};

// What one HiTMap::update() did, with its per-stage wall times (milliseconds).
struct HiTMapFrame {
  std::uint32_t frame = 0;
  LocalMappingTimes local;
  double occupancy_ms = 0.0, roadmap_ms = 0.0, topology_ms = 0.0, loop_ms = 0.0, correction_ms = 0.0;
  double total_ms = 0.0;
  int submap_id = -1;
  bool new_submap = false;
  std::optional<topology::LoopRecord> loop;       // the candidate handled this frame, if any
  std::optional<topology::PoseGraph::Summary> correction;
  std::size_t live_vertices = 0, live_edges = 0, frozen_vertices = 0;
};

// The HiTMap representation (DESIGN 3, 5.5): runs the local mapping layers, the roadmap, the submaps and the
// topology once per frame from a point cloud, an odometry pose and an optional loop candidate.
//
// Loops: a candidate (from place recognition) is handled once per pair (candidate submap, current submap):
// the LoopValidator checks it on the current local map, the Topology records it, the pose graph gets its
// constraint (accepted or not) and is solved; only anchors move. Params::loops_per_submap bounds the accepted
// loops a submap gets: a place driven over on every lap of a patrol would otherwise get one more constraint, and
// one more pose graph solve, per lap (each new submap meets every older lap there).
//
// Life cycle: built once from Params (each part validates its own); update() once per frame; the layers are
// read between updates. localArea() builds the planning graph on demand.
class HiTMap {
 public:
  struct Params {
    LocalMapper::Params mapper;
    roadmap::Roadmap::Params roadmap;
    topology::Topology::Params topology;
    topology::LocalArea::Params local_area;
    topology::LoopValidator::Params loops;
    bool correct_on_loop = true;  // solve the pose graph after each loop candidate
    // The paper's connectivity check of loop candidates; off (an ablation): every candidate is accepted, as a
    // place recognizer alone would (the check still runs, so its count and reason are recorded).
    bool check_loops = true;
    // At most this many accepted loops per current submap (0: no limit, the paper's rule): once reached, further
    // candidates in that submap are skipped (not checked, recorded or solved; counted by skippedLoops()). Rejected
    // candidates do not count, so a false candidate never uses up a place's budget. 2: the 22-run sweep is as with
    // no limit (one campus run 6 frames longer); the soak's corrections 2067 -> 907.
    int loops_per_submap = 2;
    // A submap the local area leaves out as covered by a later pass (local_area.skip_covered, so 0 there retires
    // nothing) whose covering submaps are all frozen and older than the current one
    // (LocalArea::submapsCoveredForGood) is retired for good (Topology::retire): its roadmap, topology edges, links
    // and loop records leave the stored layer and the component graph, its anchor is held fixed in the pose graph where
    // the last correction put it (the edges to anchors still solved stay, PoseGraph::removeAnchor). A patrol then keeps
    // about one lap of roadmap, not one per lap. Loop candidates in a retired submap are skipped (counted by
    // skippedLoops()); a place recognizer should forget its keyframes (retiredThisFrame()).
    bool retire_covered = true;
  };

  explicit HiTMap(const Params& params);
  HiTMap(const HiTMap&) = delete;
  HiTMap& operator=(const HiTMap&) = delete;

  // cloud_S taken at T_O_S by a robot at T_O_B whose base is at base_z_O; candidate: this frame's loop
  // candidate, if any.
  const HiTMapFrame& update(const pcl::PointCloud<pcl::PointXYZ>& cloud_S, const Iso3& T_O_S, const Pose2& T_O_B,
                            double base_z_O, const std::optional<LoopCandidate>& candidate = std::nullopt);

  const Params& params() const { return params_; }
  const LocalMapper& mapper() const { return mapper_; }
  const map::OccupancyGrid& occupancy() const { return occupancy_; }
  const roadmap::Roadmap& roadmap() const { return roadmap_; }
  const topology::Topology& topology() const { return topology_; }
  // The frozen submaps' roadmap components and their joins (the global planning level).
  const topology::ComponentGraph& components() const { return components_; }
  const roadmap::EdgeValidator& edgeValidator() const { return edge_validator_; }
  const HiTMapFrame& lastFrame() const { return frame_; }
  // The current submap's id (-1 before the first update).
  int currentSubmap() const { return topology_.currentId(); }

  // Builds and returns the planning graph (live roadmap + current submap + neighbours + submaps in the window).
  const topology::LocalArea& localArea();
  // Submaps every localArea() merges in place of its last ones when its cap is reached, until set again
  // (LocalArea::build's pinned): a planner whose route leads beyond the local area pins the submap the route
  // continues into.
  void setPinnedSubmaps(const std::vector<int>& ids) { pinned_submaps_ = ids; }

  // Loop candidates skipped so far: under Params::loops_per_submap, or in a retired submap.
  std::size_t skippedLoops() const { return skipped_loops_; }
  // Submaps retired (Params::retire_covered) by the localArea() calls since the last update().
  const std::vector<int>& retiredThisFrame() const { return retired_this_frame_; }

  HiTMapMemory memory() const;

 private:
  Params params_;
  LocalMapper mapper_;
  map::OccupancyGrid occupancy_;
  roadmap::GridEdgeValidator edge_validator_;
  roadmap::Roadmap roadmap_;
  topology::Topology topology_;
  std::vector<int> pinned_submaps_;
  topology::ComponentGraph components_;
  topology::LocalArea local_area_;
  topology::LoopValidator loop_validator_;
  std::set<std::pair<int, int>> loops_seen_;
  std::size_t skipped_loops_ = 0;
  std::vector<int> retired_this_frame_;
  HiTMapFrame frame_;
  std::uint32_t frame_count_ = 0;
};

}  // namespace hitmap
