#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "hitmap/map/OccupancyGrid.h"
#include "hitmap/roadmap/Roadmap.h"
#include "hitmap/topology/ComponentGraph.h"
#include "hitmap/topology/Topology.h"

namespace hitmap::topology {

enum class LocalAreaEdgeKind : std::uint8_t {
  Live = 0,     // between live vertices
  Submap = 1,   // inside one frozen submap
  Cross = 2,    // between vertices of two frozen submaps
  Pending = 3,  // from a frozen vertex to a live one
  Stitch = 4,   // made by the merge: a frozen vertex in the live window to a live vertex beside it
};

struct LocalAreaNode {
  VertexRef ref;
  Vec2 position_O = Vec2::Zero();
  bool frontier = false;
};

struct LocalAreaEdge {
  std::uint32_t a = 0, b = 0;  // node indices
  float length_m = 0.0f;
  LocalAreaEdgeKind kind = LocalAreaEdgeKind::Live;
};

// The planning graph of HiTMap (DESIGN 5.5): the live roadmap, the current submap and its topological
// neighbours within `hops`, and (Params::window_submaps) the other submaps that reach into the local map's
// window, merged into one graph in the odometry frame O. Its size is bounded by Params::max_submaps and the
// submap size, not by the explored area or the laps driven: build() reads only the submaps it merges (and the
// edges the topology keeps between them). Beyond it HiTMap plans over the ComponentGraph.
//
// Frontiers: live vertices keep the roadmap's flags; a frozen frontier vertex is cleared (for good, in the
// Topology) when the merge shows it known - it lies in the live window on a cell whose whole lattice bin is
// known in the local map, or a non-frontier vertex of another submap or of the live roadmap lies within half
// a lattice diagonal of it.
//
// Stitches (Params::stitch_live): see there.
//
// Life cycle: a value rebuilt on demand (once per planning step); build() reuses its buffers.
class LocalArea {
 public:
  struct Params {
    int hops = 1;  // topological neighbours merged (DESIGN: 1)
    bool clear_known_frontiers = true;
    // Join each frozen vertex inside the live window to the live vertices within a lattice diagonal whose segment
    // is free on the local map. The roadmap's own joins between a submap and the live roadmap (pending edges)
    // are lost when the live end is re-placed (its bin's cells changed); without stitches the local area then
    // falls apart into a frozen and a live graph lying over each other.
    bool stitch_live = true;
    // Also merge the submaps whose vertices may lie in the local map's window (a component's box meets it),
    // however far in the topology: where the robot comes back to a place, what it sees there clears their
    // frontiers, and their roadmap joins the live one (the whole explored area is never merged).
    bool window_submaps = true;
    // At most this many submaps in all (0: no limit): the current one, its neighbours by hop count, newest first,
    // then the window's, newest first (pinned ones, see build(), in the last places). A place driven past on every
    // lap of a patrol lies in a submap of every lap, and each lap's loop closure makes it a neighbour: without a
    // cap the local area grows with the laps. The newest hold what the robot last saw there; the older ones were
    // merged, and their frontiers cleared, on the laps before, and the component graph still routes through them.
    int max_submaps = 12;
    // Leave out a submap when at least this fraction of its vertices have a vertex of a later pass within a lattice
    // cell (their cell or one beside it): of the live roadmap or of a submap chosen before it, newer by at least
    // skip_covered_after_m of travel (and by more than the window spans) (0: off). Neither the current submap, a
    // pinned one, nor one with a frontier vertex not so covered is left out; a left-out one does not count against
    // max_submaps. Where a patrol drives past a place on every lap, each lap's submap there covers the one before:
    // without this the local area fills up to its cap with them (the soak: 1.89x its first lap's bytes).
    double skip_covered = 0.9;
    // A shorter return (backtracking, exploring round a block) keeps the earlier submaps: in the exploration worlds
    // leaving those out cost frames (22-run sweep: at 30 m slopes 742 -> 748-755 frames, rooms seed 4
    // goal -> timeout; at 60 m one campus patrol 1983 -> 2017; at 120 m only a bug-trap run that times out either
    // way drives differently). The soak's lap is 400 m.
    double skip_covered_after_m = 120.0;
  };

  explicit LocalArea(const Params& params);

  // map: the current local occupancy (for clearing frontiers and the window); may be nullptr. components: the
  // frozen submaps' extents, for window_submaps; may be nullptr (topological neighbours only).
  // pinned: submaps a planner's route beyond the local area continues into: when the cap is reached, one left out
  // takes the place of the last submap chosen (never the current one). Where the cap leaves room, or the rules
  // above merge them anyway, pinning changes nothing; unknown ids are ignored.
  void build(Topology& topology, const roadmap::Roadmap& live, const map::OccupancyGrid* map,
             const ComponentGraph* components = nullptr, const std::vector<int>& pinned = {});

  const std::vector<LocalAreaNode>& nodes() const { return nodes_; }
  const std::vector<LocalAreaEdge>& edges() const { return edges_; }
  const std::vector<int>& submaps() const { return submaps_; }  // merged, the current one first
  // Left out by Params::skip_covered in the last build (retired submaps are left out silently).
  const std::vector<int>& submapsLeftOut() const { return left_out_; }
  std::size_t submapsSkipped() const { return left_out_.size(); }
  // Those of them covered by frozen submaps alone, older than the current one (not by the live roadmap or the
  // current submap): the pass that covers them is behind the robot, and any loop candidate at their place has been
  // met (HiTMap::Params::retire_covered retires these). Covered by the live roadmap, the robot is still driving
  // there: its place recognition has yet to close the loop with them.
  const std::vector<int>& submapsCoveredForGood() const { return for_good_; }
  bool hasSubmap(int id) const;
  std::size_t frontiersCleared() const { return cleared_; }
  // Edges of node n: edges()[incident(n)[m]] for m in [0, degree).
  const std::uint32_t* incidentBegin(std::uint32_t n) const { return incident_.data() + offsets_[n]; }
  const std::uint32_t* incidentEnd(std::uint32_t n) const { return incident_.data() + offsets_[n + 1]; }

  // The node of vertex `index` of a merged submap (-1 when the submap is not merged).
  std::int64_t nodeOf(int submap, std::uint32_t index) const;
  // The node nearest to p_O (-1 when empty).
  int nearestNode(const Vec2& p_O) const;
  // A* over the graph (Euclidean heuristic): node indices from start to goal, empty when unreachable.
  std::vector<std::uint32_t> shortestPath(std::uint32_t start, std::uint32_t goal, double* length_m = nullptr) const;
  // The same from the best of several starts, each with the cost already paid to get to it (the nodes around the
  // robot with their distances from it): the path begins at the start that makes it shortest in total.
  struct Start {
    std::uint32_t node = 0;
    double cost_m = 0.0;
  };
  // avoid (when given, one flag per node): nodes the searches do not enter, starts included.
  std::vector<std::uint32_t> shortestPath(const std::vector<Start>& starts, std::uint32_t goal,
                                          double* length_m = nullptr,
                                          const std::vector<std::uint8_t>* avoid = nullptr) const;
  // Nodes reachable from start (from any of starts).
  std::vector<std::uint8_t> reachableFrom(std::uint32_t start) const;
  std::vector<std::uint8_t> reachableFrom(const std::vector<Start>& starts) const;
  // Dijkstra from starts to every node: the cost of the cheapest path (infinity where unreachable).
  void costsFrom(const std::vector<Start>& starts, std::vector<double>& cost,
                 const std::vector<std::uint8_t>* avoid = nullptr) const;
  static constexpr std::uint32_t kNoNode = 0xffffffffu;  // "no node of this graph" (a target beyond it)

  std::size_t memoryBytes() const;

 private:
  void stitch(const Topology& topology, const map::OccupancyGrid& map);

  Params params_;
  std::vector<LocalAreaNode> nodes_;
  std::vector<LocalAreaEdge> edges_;
  std::vector<int> submaps_;
  // merged_'s states (kLeftOut: by skip_covered, or retired).
  enum : std::uint8_t { kNotMerged = 0, kMerged = 1, kLeftOut = 2 };
  std::vector<std::uint8_t> merged_;                                  // per submap id
  std::vector<std::uint32_t> base_;   // per submap id: node index of its vertex 0 (when merged)
  std::vector<std::uint32_t> offsets_, incident_;
  std::size_t cleared_ = 0;
  std::vector<int> left_out_, for_good_;  // by skip_covered, this build
  struct Cover {
    int newest = -1, newest_frozen = -1;  // the newest submap with a vertex in the cell; the newest before the current
  };
  std::unordered_map<std::uint64_t, Cover> covered_;  // skip_covered's lattice cells, reused
};

}  // namespace hitmap::topology
