#include "hitmap/hitmap/HiTMap.h"

#include <cmath>

#include "hitmap/common/Error.h"
#include "hitmap/common/Timer.h"

namespace hitmap {

namespace {
// Accepted loops of the current submap: the records at the end of the list (each is recorded to the submap
// current when it was handled, and records are appended).
int acceptedLoopsOf(const topology::Topology& topology, int current) {
  int accepted = 0;
  const auto& loops = topology.loops();
  for (auto it = loops.rbegin(); it != loops.rend() && it->to == current; ++it) accepted += it->accepted;
  return accepted;
}
}  // namespace

HiTMap::HiTMap(const Params& params)
    : params_(params),
      mapper_(params.mapper),
      roadmap_(params.roadmap, edge_validator_),
      topology_(params.topology),
      local_area_(params.local_area),
      loop_validator_(params.loops) {
  if (params.loops_per_submap < 0)
    throw Error("HiTMap: loops_per_submap must be >= 0 (0: no limit), got " + std::to_string(params.loops_per_submap));
}

const HiTMapFrame& HiTMap::update(const pcl::PointCloud<pcl::PointXYZ>& cloud_S, const Iso3& T_O_S,
                                  const Pose2& T_O_B, double base_z_O, const std::optional<LoopCandidate>& candidate) {
  Timer total;
  frame_ = HiTMapFrame();
  frame_.frame = ++frame_count_;
  retired_this_frame_.clear();
  frame_.local = mapper_.update(cloud_S, T_O_S, T_O_B, base_z_O);

  Timer stage;
  map::makeOccupancyGrid(mapper_.traversability().classes(), mapper_.inflation(), occupancy_, &mapper_.lookedOver(),
                         mapper_.params().hide_unknown_beside_obstacles);
  frame_.occupancy_ms = stage.elapsedMs();

  // The lattice as the roadmap will check it (it throws, naming the interval, when it is no whole number).
  const double res = occupancy_.grid.resolution_m;
  const int k = std::max(1, static_cast<int>(std::lround(params_.roadmap.sample_interval_m / res)));
  stage = Timer();
  frame_.new_submap = topology_.advance(T_O_B, frame_.frame, k, res);
  frame_.submap_id = topology_.currentId();
  const double advance_ms = stage.elapsedMs();

  stage = Timer();
  const roadmap::RoadmapUpdate& ru = roadmap_.update(occupancy_, &mapper_.frontiers(), frame_.frame, frame_.submap_id);
  frame_.roadmap_ms = stage.elapsedMs();

  stage = Timer();
  topology_.freeze(ru);
  components_.update(topology_);
  frame_.topology_ms = advance_ms + stage.elapsedMs();

  // A candidate is handled once per pair (candidate submap, current submap); under loops_per_submap, a pair
  // met after the current submap's budget is used up is skipped (and counted once), as is one in a retired
  // submap (no roadmap left to check it against).
  const bool handle = candidate && candidate->submap_id >= 0 && candidate->submap_id < frame_.submap_id &&
                      loops_seen_.insert({candidate->submap_id, frame_.submap_id}).second;
  const bool budget_left =
      (params_.loops_per_submap == 0 || acceptedLoopsOf(topology_, frame_.submap_id) < params_.loops_per_submap) &&
      !(handle && topology_.isRetired(candidate->submap_id));
  if (handle && !budget_left) ++skipped_loops_;
  if (handle && budget_left) {
    stage = Timer();
    const auto submap = topology_.submap(candidate->submap_id);
    // Where the measurement puts the candidate's anchor now, and the anchors' relative pose it implies.
    const Pose2 T_O_Mi = T_O_B * candidate->T_M_B.inverse();
    const Pose2 T_Mi_Mc = candidate->T_M_B * T_O_B.inverse() * topology_.submap(frame_.submap_id)->anchorOdometry();
    const topology::LoopValidator::Result check =
        loop_validator_.validate(*submap, T_O_Mi, T_O_B.translation(), roadmap_, occupancy_, edge_validator_);
    topology::LoopRecord record;
    record.from = candidate->submap_id;
    record.to = frame_.submap_id;
    record.frame = frame_.frame;
    record.accepted = check.accepted || !params_.check_loops;
    record.connections = check.connections;
    record.reason = check.accepted || params_.check_loops ? check.reason : "not checked (" + check.reason + ")";
    topology_.addLoop(record, T_Mi_Mc, check.links);
    frame_.loop = record;
    frame_.loop_ms = stage.elapsedMs();
    if (params_.correct_on_loop) {
      stage = Timer();
      frame_.correction = topology_.correct();
      frame_.correction_ms = stage.elapsedMs();
    }
  }

  frame_.live_vertices = roadmap_.vertexCount();
  frame_.live_edges = roadmap_.edgeCount();
  frame_.frozen_vertices = topology_.frozenVertexCount();
  frame_.total_ms = total.elapsedMs();
  return frame_;
}

const topology::LocalArea& HiTMap::localArea() {
  local_area_.build(topology_, roadmap_, &occupancy_, &components_, pinned_submaps_);
  if (params_.retire_covered)
    for (int id : local_area_.submapsCoveredForGood()) {
      topology_.retire(id);
      components_.retire(id);
      retired_this_frame_.push_back(id);
    }
  components_.pruneFrontiers(topology_, local_area_.submaps());
  return local_area_;
}

HiTMapMemory HiTMap::memory() const {
  HiTMapMemory m;
  m.elevation = mapper_.elevation().memoryBytes();
  m.traversability = mapper_.traversability().memoryBytes();
  m.inflation = mapper_.inflation().memoryBytes();
  m.frontiers = mapper_.frontiers().memoryBytes();
  m.occupancy = occupancy_.memoryBytes();
  m.roadmap = roadmap_.memoryBytes();
  m.local_area = local_area_.memoryBytes();
  m.topology = topology_.memoryBytes() + components_.memoryBytes();
  m.seen = mapper_.seen().memoryBytes();
  return m;
}

}  // namespace hitmap
