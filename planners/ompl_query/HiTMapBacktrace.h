#pragma once

#include <ompl/base/Planner.h>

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
// (LazyPRM's rule), so every returned path passes PathGeometric::check. Status:
//   EXACT_SOLUTION        start ... goal through the graph;
//   APPROXIMATE_SOLUTION  the goal joins no node reachable from the start: the path to the reachable node
//                         nearest to the goal (difference = its distance to the goal);
//   INVALID_START / INVALID_GOAL  no valid start / goal state (OMPL's PlannerInputStates rule);
//   TIMEOUT               the start joins no node (nothing to approximate with), or ptc fired first.
// It does not improve with time: it returns as soon as the search ends.
//
// Speed (none of it changes which path is returned, up to ties between equally long ones): the nodes near a
// start or goal come from a uniform grid over the nodes (cell = the connection radius), not a scan of all of
// them; A*'s heuristic is the larger of the Euclidean distance and the ALT bound (landmark distances computed
// once at construction, on the graph alone: edges refused later only lengthen paths, so the bound stays
// admissible and consistent); the search's buffers live across solves.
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
  void setKeepEdgeChecks(bool v) { keep_edge_checks_ = v; }
  bool getKeepEdgeChecks() const { return keep_edge_checks_; }
  // Landmarks of the ALT heuristic (0: Euclidean only). Changing it recomputes their distances.
  void setLandmarks(int count);
  int getLandmarks() const { return static_cast<int>(landmarks_.size()); }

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
  void buildIndex(double cell_m);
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
  // ALT: graph distances from each landmark to every node (node-major: [node * landmarks + landmark];
  // infinity: another component).
  std::vector<std::uint32_t> landmarks_;
  std::vector<double> landmark_dist_;
  // Search buffers, valid where stamp_ == search_stamp_.
  std::vector<double> g_, h_, alt_a_, alt_b_;
  std::vector<std::uint32_t> parent_, parent_edge_, stamp_;
  std::vector<std::uint8_t> closed_;
  std::vector<std::pair<double, std::uint32_t>> heap_, near_;
  std::uint32_t search_stamp_ = 0;
  std::vector<Link> from_, to_;
  std::vector<std::uint32_t> ids_, edge_ids_;
  int connection_k_ = 5;
  double connection_radius_m_ = 1.0;
  bool validate_edges_ = true;
  bool keep_edge_checks_ = false;
  std::uint64_t motions_checked_ = 0, edges_refused_ = 0, nodes_expanded_ = 0;
  double solve_s_ = 0.0, connect_s_ = 0.0, search_s_ = 0.0, edges_s_ = 0.0;  // the last solve(), seconds
};

}  // namespace hitmap::planners
