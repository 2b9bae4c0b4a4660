#pragma once

#include <ompl/base/Planner.h>

#include <cstdint>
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
// SpaceInformation's motion validator; then A* (Euclidean heuristic) over the graph. The graph's own edges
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
// Life cycle: built with a graph snapshot it owns; setup() by the Benchmark or the caller; clear() forgets
// edge checks made on this SpaceInformation (Benchmark calls it before every run, so each run pays its own
// checks); getPlannerData() exports the graph (vertex i = node i; both directions of each edge, weight = length).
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

  const RoadmapGraph& graph() const { return graph_; }
  // Motions checked by the last solve() (start/goal connections and lazily validated graph edges).
  std::uint64_t motionsChecked() const { return motions_checked_; }
  std::uint64_t edgesRefused() const { return edges_refused_; }

 private:
  struct Link {
    std::uint32_t node;
    double length_m;
  };
  std::vector<Link> connect(const ompl::base::State* s);
  // A* from the start's links to the goal's links (goal_links empty: a Dijkstra-like search over everything
  // reachable). Returns the node sequence, empty when not reachable.
  bool search(const std::vector<Link>& from, const std::vector<Link>& to, const ompl::base::PlannerTerminationCondition& ptc,
              std::vector<std::uint32_t>& nodes_out, const Vec2& goal_O);
  bool edgeValid(std::uint32_t e);

  RoadmapGraph graph_;
  std::vector<std::uint32_t> offsets_, incident_;  // CSR adjacency: edge ids per node
  std::vector<ompl::base::State*> states_;         // one per node, allocated in setup()
  std::vector<std::uint8_t> edge_state_;           // 0 unchecked, 1 valid, 2 refused (this SpaceInformation)
  int connection_k_ = 5;
  double connection_radius_m_ = 1.0;
  bool validate_edges_ = true;
  std::uint64_t motions_checked_ = 0, edges_refused_ = 0;
};

}  // namespace hitmap::planners
