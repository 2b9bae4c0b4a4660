#pragma once

#include <ompl/base/Planner.h>

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "hitmap/common/Types.h"
#include "hitmap/topology/LocalArea.h"

namespace hitmap::planners {

// A copy of HiTMap's planning graph (topology::LocalArea: nodes at their positions in O, undirected edges with
// their lengths), owned by whoever holds it, so that a planner outlives the map it came from.
struct RoadmapGraph {
  struct Edge {
    std::uint32_t a = 0, b = 0;
    double length_m = 0.0;
  };
  std::vector<Vec2> nodes;
  std::vector<Edge> edges;

  static RoadmapGraph fromLocalArea(const topology::LocalArea& area);
};

// HiTMap's backtrace mode (DESIGN 5.6, 5.7) as an ompl::base::Planner, so that ompl::tools::Benchmark runs it
// beside PRM, RRT, ... on the same SpaceInformation (a RealVectorStateSpace(2) in the odometry frame O).
//
// solve(): the start and the goal state (the goal must be sampleable; a GoalState or GoalStates) each join the
// graph through straight motions to their nearest nodes (up to connection_k accepted, within
// connection_radius_m, in order of distance; and to each other when that near), each accepted by the
// SpaceInformation's motion validator; then A* (admissible heuristic, below) over the graph. The graph's own edges
// were checked on HiTMap's local map when they were made; they are checked again, lazily, on this
// SpaceInformation (validate_edges): an A* path with a refused edge drops that edge and searches again
// (LazyPRM's rule), so every returned path passes PathGeometric::check. The path is then shortened by line of
// sight (shorten, on by default): from each state kept, the farthest later state of the graph path whose straight
// segment stays in the roadmap's footprint - cells holding a node of degree 8 or more (a lattice node with all its
// neighbours), free space the roadmap covers with a step to spare - found with strides 2, 4, 8, ... states ahead, then
// halving between; that segment is then checked on this SpaceInformation (halving back towards the next state while it
// fails), and a graph edge is checked only where the path keeps it. So about one motion check per kept segment: with
// the FCL checker a long motion's check costs as much as many short edges', and probing on the SpaceInformation itself
// made the FCL solve 3x slower. The roadmap is a lattice (0.3 m, 8-connected): its paths are up to 8% longer than
// the straight line in open space, 1.06-1.09x RRTstar's after 1 s (issue 5 asks 1.1x); shortened about 1.04x. A
// graph that is no lattice (no node of degree 8) has no footprint and keeps its path. With validate_edges off the
// kept edges are not checked either. Status:
//   EXACT_SOLUTION        start ... goal through the graph;
//   APPROXIMATE_SOLUTION  the goal joins no node reachable from the start: the path to the reachable node
//                         nearest to the goal (difference = its distance to the goal);
//   INVALID_START / INVALID_GOAL  no valid start / goal state (OMPL's PlannerInputStates rule);
//   TIMEOUT               the start joins no node (nothing to approximate with), or ptc fired first.
// It does not improve with time: it returns as soon as the search ends.
//
// Speed (none of it changes which graph path is found, up to ties between equally long ones): the nodes near a
// start or goal come from a uniform grid over the nodes (cell = the connection radius), not a scan of all of
// them; A*'s heuristic is the larger of the Euclidean distance and the ALT bound (landmark distances computed
// once at construction, on the graph alone: edges refused later only lengthen paths, so the bound stays
// admissible and consistent) over the active_landmarks (4 of 8) that bound the start's links best, chosen per
// search; of equal f the deepest node is closed first; the search's buffers live across solves, a node's side by
// side.
//
// Life cycle: built with a graph snapshot it owns (and its landmark distances); setup() by the Benchmark or the
// caller; clear() forgets edge checks made on this SpaceInformation (Benchmark calls it before every run, so
// each run pays its own checks) unless keep_edge_checks is set (off by default): then edge checks made on this
// SpaceInformation survive clear(), as a multi-query roadmap keeps what it learnt about its edges; the planner's
// SpaceInformation never changes, so they stay true. getPlannerData() exports the graph (vertex i = node i; both
// directions of each edge, weight = length).
class HiTMapBacktrace : public ompl::base::Planner {
 public:
  HiTMapBacktrace(const ompl::base::SpaceInformationPtr& si, RoadmapGraph graph);
  ~HiTMapBacktrace() override;

  using ompl::base::Planner::solve;  // solve(double seconds) too
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

  void setConnectionK(int k) { connection_k_ = k; }
  int getConnectionK() const { return connection_k_; }
  void setConnectionRadius(double r_m) { connection_radius_m_ = r_m; }
  double getConnectionRadius() const { return connection_radius_m_; }
  void setValidateEdges(bool v) { validate_edges_ = v; }
  bool getValidateEdges() const { return validate_edges_; }
  void setShorten(bool v) { shorten_ = v; }
  bool getShorten() const { return shorten_; }
  void setKeepEdgeChecks(bool v) { keep_edge_checks_ = v; }
  bool getKeepEdgeChecks() const { return keep_edge_checks_; }
  // Landmarks of the ALT heuristic (0: Euclidean only). Changing it recomputes their distances.
  void setLandmarks(int count);
  int getLandmarks() const { return static_cast<int>(landmarks_.size()); }
  // How many of the landmarks each search uses: those with the largest bound at its start (0: all of them).
  void setActiveLandmarks(int count);
  int getActiveLandmarks() const { return active_landmarks_; }

  const RoadmapGraph& graph() const { return graph_; }
  // (distance, node) of the nodes within radius_m of p, nearest first (ties: lower node id first), from the
  // spatial index: the same list as a scan of all nodes.
  std::vector<std::pair<double, std::uint32_t>> nodesWithin(const Vec2& p, double radius_m) const;
  // Motions checked by the last solve() (start/goal connections and lazily validated graph edges).
  std::uint64_t motionsChecked() const { return motions_checked_; }
  // Graph edges refused since the last clear().
  std::uint64_t edgesRefused() const { return edges_refused_; }
  // Nodes A* closed in the last solve() (all its searches).
  std::uint64_t nodesExpanded() const { return nodes_expanded_; }

 private:
  struct Link {
    std::uint32_t node;
    double length_m;
  };
  struct Arc {
    std::uint32_t to, edge;
    double length_m;
  };
  void connect(const ompl::base::State* s, std::vector<Link>& links);
  // A* from the start's links to the goal's links (`to` empty: Dijkstra over everything reachable, ending at
  // the reached node nearest to goal_O). nodes_out/edges_out: the node sequence and the edges between them.
  bool search(const std::vector<Link>& from, const std::vector<Link>& to,
              const ompl::base::PlannerTerminationCondition& ptc, const Vec2& goal_O,
              std::vector<std::uint32_t>& nodes_out, std::vector<std::uint32_t>& edges_out);
  bool edgeValid(std::uint32_t e);
  // Line-of-sight shortening (in the roadmap's footprint, confirmed on the SpaceInformation) of start, ids_'s nodes,
  // goal (nullptr: none, an approximation) into kept_; false when a graph edge it falls back on is refused.
  bool shortenPath(const ompl::base::State* start, const ompl::base::State* goal);
  void buildIndex(double cell_m);
  void buildFootprint();
  // The segment a-b stays in cells of the footprint that hold a node (sampled every half cell).
  bool inFootprint(const Vec2& a, const Vec2& b) const;
  std::size_t footprintCell(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(footprint_nx_) + static_cast<std::size_t>(ix);
  }
  void visitNear(const Vec2& p, double radius_m, std::vector<std::pair<double, std::uint32_t>>& out) const;

  RoadmapGraph graph_;
  std::vector<std::uint32_t> offsets_;  // CSR adjacency: arcs_[offsets_[v], offsets_[v + 1]) leave node v
  std::vector<Arc> arcs_;
  std::vector<ompl::base::State*> states_;  // one per node, allocated at construction
  std::vector<std::uint8_t> edge_state_;    // 0 unchecked, 1 valid, 2 refused (this SpaceInformation)
  // Spatial index: node ids by cell of a uniform grid (CSR), cell side index_cell_m_ from index_origin_.
  Vec2 index_origin_ = Vec2::Zero();
  double index_cell_m_ = 0.0;       // the cell asked for (the connection radius it was built for)
  double index_cell_used_m_ = 1.0;  // the cell used (coarser for a very wide graph)
  int index_nx_ = 0, index_ny_ = 0;
  std::vector<std::uint32_t> cell_offsets_, cell_nodes_;
  // Footprint: cells of a uniform grid that hold a node of degree 8 or more (free space the roadmap covers with a
  // lattice step to spare), for shortening; at most 2048 cells a side (coarser for a very wide graph).
  Vec2 footprint_origin_ = Vec2::Zero();
  double footprint_cell_m_ = 1.0;
  int footprint_nx_ = 0, footprint_ny_ = 0;
  std::vector<std::uint8_t> footprint_;
  // ALT: graph distances from each landmark to every node (node-major: [node * landmarks + landmark];
  // infinity: another component).
  std::vector<std::uint32_t> landmarks_;
  std::vector<double> landmark_dist_;
  // Search buffers: per node (and one for the goal), valid where stamp == search_stamp_; side by side, so that a
  // node touched is one cache line.
  struct SearchNode {
    double g = 0.0, h = 0.0;
    std::uint32_t parent = 0, parent_edge = 0, stamp = 0;
    std::uint8_t closed = 0;
  };
  std::vector<SearchNode> search_;
  std::vector<double> alt_a_, alt_b_;
  // A*'s open list: least f first, and of equal f the least h (the deepest): on a lattice many paths tie, and
  // going deep first closes one of them instead of a band of all.
  struct Open {
    double f, h;
    std::uint32_t v;
    bool operator>(const Open& o) const { return f > o.f || (f == o.f && (h > o.h || (h == o.h && v > o.v))); }
  };
  std::vector<Open> open_;
  std::vector<std::pair<double, std::uint32_t>> near_, ranked_;
  std::vector<std::uint32_t> active_;  // the landmarks this search uses
  int active_landmarks_ = 4;
  std::uint32_t search_stamp_ = 0;
  std::vector<Link> from_, to_;
  std::vector<std::uint32_t> ids_, edge_ids_;
  std::vector<const ompl::base::State*> seq_, kept_;  // shortenPath()'s sequence and the states it kept
  int connection_k_ = 5;
  double connection_radius_m_ = 1.0;
  bool validate_edges_ = true;
  bool shorten_ = true;
  bool keep_edge_checks_ = false;
  std::uint64_t motions_checked_ = 0, edges_refused_ = 0, nodes_expanded_ = 0;
  double solve_s_ = 0.0, connect_s_ = 0.0, search_s_ = 0.0, edges_s_ = 0.0;  // the last solve(), seconds
};

}  // namespace hitmap::planners
