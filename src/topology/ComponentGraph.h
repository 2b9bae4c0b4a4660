#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hitmap/common/Dijkstra.h"
#include "hitmap/common/Pose2.h"
#include "hitmap/topology/Topology.h"

namespace hitmap::topology {

// The global layer at the resolution reachability needs (DESIGN 5.5, 5.7): each frozen submap's roadmap split
// into its connected components, and an edge between two components wherever a roadmap edge joins them (the
// topology's links). HiTMap plans over this graph first - which far submap holds the target, and through which
// submaps the robot gets there - and over the bounded local area second, as the paper's two levels do. A
// component, not a submap, is the unit, because one submap may hold vertices the robot never connected (seen
// across a gap): a route through the submap alone would promise what the roadmap cannot drive.
//
// Each component keeps its centroid, radius and bounding box in its submap's anchor frame (so a correction moves
// it with its anchor) and the indices of its frontier vertices (Topology::isFrontier filters those cleared since).
//
// Life cycle: owned by the HiTMap facade; update() after Topology::freeze() every frame takes in the submaps
// frozen since the last call (every id below the current one) and the links whose two ends are frozen;
// pruneFrontiers() after each local area build; retire() for each submap the Topology retires. The current submap,
// still filling, is not in the graph: the local area covers it.
class ComponentGraph {
 public:
  struct Component {
    int submap = -1;
    std::uint32_t vertex_count = 0;
    Vec2 centroid_M = Vec2::Zero();  // in the submap's anchor frame
    double radius_m = 0.0;           // the farthest vertex from the centroid
    Vec2 lo_M = Vec2::Zero(), hi_M = Vec2::Zero();  // the vertices' bounding box in the anchor frame
    std::vector<std::uint32_t> frontiers;  // vertex indices flagged frontier when frozen (pruned once cleared)
  };

  void update(const Topology& topology);
  // Takes out a submap the Topology retired (Topology::retire): its components and every edge to them go; the
  // components after them are renumbered (component indices are only valid until the next update() or retire()).
  // Must follow every Topology::retire before the next update() (which throws hitmap::Error otherwise: the links
  // it has taken in are no longer the topology's).
  void retire(int submap);
  // Drops the frontier vertices of these submaps' components that the Topology has cleared since (the local area
  // clears them, so these are the submaps it merged).
  void pruneFrontiers(const Topology& topology, const std::vector<int>& submaps);

  std::size_t componentCount() const { return components_.size(); }
  const Component& component(std::uint32_t c) const { return components_[c]; }
  const std::vector<std::uint32_t>& neighbours(std::uint32_t c) const { return adjacency_[c]; }
  // How many components a frozen submap has (0 when it is not in the graph yet).
  std::uint32_t componentsOf(int submap) const;
  // Component of vertex `index` of `submap`, or -1 when the submap is not in the graph yet.
  std::int64_t componentOf(int submap, std::uint32_t index) const;
  bool hasSubmap(int submap) const { return submap >= 0 && static_cast<std::size_t>(submap) < first_.size(); }

  // Where each component's centroid lies in O now (Topology::anchorInOdometry of its submap).
  void centroidsInOdometry(const Topology& topology, std::vector<Vec2>& out) const;

  // Multi-source Dijkstra over the components from starts (component, cost already paid), edge costs the
  // distances between centroids (positions_O from centroidsInOdometry). cost: infinity where unreachable;
  // parent: the previous component on the cheapest route (kNone at a start). With `local` given (the components of a
  // planner's local area, local[c] != 0, whose starts are those it reaches), an edge from a start to another local
  // component is not followed: the local area's own graph says which of them the start reaches (those are starts).
  // A route that leaves the local components may come back into them.
  static constexpr std::uint32_t kNone = kNoParent;
  struct Start {
    std::uint32_t component = 0;
    double cost_m = 0.0;
  };
  void search(const std::vector<Start>& starts, const std::vector<Vec2>& positions_O, std::vector<double>& cost,
              std::vector<std::uint32_t>& parent, const std::vector<std::uint8_t>* local = nullptr) const;

  std::size_t memoryBytes() const;

 private:
  void addSubmap(const Topology& topology, int id);
  void addEdge(std::uint32_t a, std::uint32_t b);

  std::vector<Component> components_;
  std::vector<std::vector<std::uint32_t>> adjacency_;  // per component, sorted
  std::vector<std::uint32_t> first_;                   // per frozen submap: its first component
  std::vector<std::uint16_t> vertex_component_;        // per frozen vertex, submap after submap: index in its submap
  std::vector<std::size_t> vertex_offset_;             // per frozen submap: its first entry in vertex_component_
  struct LinkProgress {
    int a = 0, b = 0;            // the link's submaps (to check the list is the topology's)
    std::size_t pairs_done = 0;  // its pairs taken in
  };
  std::vector<LinkProgress> link_progress_;  // per topology link, in the topology's order
};

}  // namespace hitmap::topology
