#include "hitmap/planners/ompl_query/HiTMapBacktrace.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>
#include <string>
#include <utility>

#include "hitmap/common/Error.h"
#include "hitmap/state_spaces/LocalMapSpace.h"

namespace hitmap::planners {

namespace ob = ompl::base;
namespace og = ompl::geometric;

RoadmapGraph RoadmapGraph::fromLocalArea(const topology::LocalArea& area) {
  RoadmapGraph g;
  g.nodes.reserve(area.nodes().size());
  for (const auto& n : area.nodes()) g.nodes.push_back(n.position_O);
  g.edges.reserve(area.edges().size());
  for (const auto& e : area.edges()) g.edges.push_back({e.a, e.b, static_cast<double>(e.length_m)});
  return g;
}

HiTMapBacktrace::HiTMapBacktrace(const ob::SpaceInformationPtr& si, RoadmapGraph graph)
    : ob::Planner(si, "HiTMapBacktrace"), graph_(std::move(graph)) {
  if (si->getStateSpace()->getType() != ob::STATE_SPACE_REAL_VECTOR || si->getStateDimension() != 2)
    throw Error("HiTMapBacktrace: the SpaceInformation must be a RealVectorStateSpace(2)");
  const auto n = static_cast<std::uint32_t>(graph_.nodes.size());
  for (const auto& e : graph_.edges)
    if (e.a >= n || e.b >= n || !(e.length_m >= 0.0) || !std::isfinite(e.length_m))
      throw Error("HiTMapBacktrace: graph edge " + std::to_string(e.a) + "-" + std::to_string(e.b) +
                  " names a node beyond " + std::to_string(n) + " or has a bad length");
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.approximateSolutions = true;
  specs_.optimizingPaths = false;
  specs_.directed = false;
  specs_.multithreaded = false;
  declareParam<int>("connection_k", this, &HiTMapBacktrace::setConnectionK, &HiTMapBacktrace::getConnectionK, "1:100");
  declareParam<double>("connection_radius", this, &HiTMapBacktrace::setConnectionRadius,
                       &HiTMapBacktrace::getConnectionRadius, "0.1:0.1:10.0");
  declareParam<bool>("validate_edges", this, &HiTMapBacktrace::setValidateEdges, &HiTMapBacktrace::getValidateEdges,
                     "0,1");

  // Adjacency (CSR) and one state per node, owned for the planner's life.
  offsets_.assign(n + 1, 0);
  for (const auto& e : graph_.edges) {
    ++offsets_[e.a + 1];
    ++offsets_[e.b + 1];
  }
  for (std::uint32_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
  incident_.resize(offsets_[n]);
  std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (std::uint32_t k = 0; k < graph_.edges.size(); ++k) {
    incident_[fill[graph_.edges[k].a]++] = k;
    incident_[fill[graph_.edges[k].b]++] = k;
  }
  states_.reserve(n);
  for (const Vec2& p : graph_.nodes) {
    ob::State* s = si_->allocState();
    state_spaces::setPosition(s, p);
    states_.push_back(s);
  }
  edge_state_.assign(graph_.edges.size(), 0);
}

HiTMapBacktrace::~HiTMapBacktrace() {
  for (ob::State* s : states_) si_->freeState(s);
}

void HiTMapBacktrace::setup() {
  Planner::setup();
  if (connection_k_ < 1) throw Error("HiTMapBacktrace: connection_k must be >= 1, got " + std::to_string(connection_k_));
  if (!(connection_radius_m_ > 0.0) || !std::isfinite(connection_radius_m_))
    throw Error("HiTMapBacktrace: connection_radius must be finite and > 0, got " + formatNumber(connection_radius_m_));
}

void HiTMapBacktrace::clear() {
  Planner::clear();
  std::fill(edge_state_.begin(), edge_state_.end(), 0);
  motions_checked_ = 0;
  edges_refused_ = 0;
}

std::vector<HiTMapBacktrace::Link> HiTMapBacktrace::connect(const ob::State* s) {
  const Vec2 p = state_spaces::positionOf(s);
  std::vector<std::pair<double, std::uint32_t>> near;
  for (std::uint32_t i = 0; i < graph_.nodes.size(); ++i) {
    const double d = (graph_.nodes[i] - p).norm();
    if (d <= connection_radius_m_) near.emplace_back(d, i);
  }
  std::sort(near.begin(), near.end());
  std::vector<Link> links;
  for (const auto& [d, i] : near) {
    if (static_cast<int>(links.size()) >= connection_k_) break;
    ++motions_checked_;
    if (si_->checkMotion(s, states_[i])) links.push_back({i, d});
  }
  return links;
}

bool HiTMapBacktrace::edgeValid(std::uint32_t e) {
  if (!validate_edges_) return true;
  if (edge_state_[e] == 0) {
    ++motions_checked_;
    const bool ok = si_->checkMotion(states_[graph_.edges[e].a], states_[graph_.edges[e].b]);
    edge_state_[e] = ok ? 1 : 2;
    if (!ok) ++edges_refused_;
  }
  return edge_state_[e] == 1;
}

bool HiTMapBacktrace::search(const std::vector<Link>& from, const std::vector<Link>& to,
                             const ob::PlannerTerminationCondition& ptc, std::vector<std::uint32_t>& nodes_out,
                             const Vec2& goal_O) {
  // A* from a virtual start (the start's links) to a virtual goal (node n, entered through the goal's links).
  // Without goal links (approximation): Dijkstra over everything reachable, ending at the reached node nearest
  // to the goal.
  const auto n = static_cast<std::uint32_t>(graph_.nodes.size());
  const std::uint32_t goal = n;
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  const double inf = std::numeric_limits<double>::infinity();
  const bool exact = !to.empty();
  std::vector<double> g(n + 1, inf);
  std::vector<std::uint32_t> parent(n + 1, kNone);
  std::vector<std::uint8_t> closed(n + 1, 0);
  std::vector<double> goal_link(n, inf);
  for (const Link& l : to) goal_link[l.node] = std::min(goal_link[l.node], l.length_m);
  auto h = [&](std::uint32_t v) { return exact && v < n ? (graph_.nodes[v] - goal_O).norm() : 0.0; };
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  for (const Link& l : from)
    if (l.length_m < g[l.node]) {
      g[l.node] = l.length_m;
      open.emplace(g[l.node] + h(l.node), l.node);
    }
  std::uint32_t best = kNone;  // approximation: the closed node nearest to the goal
  double best_d = inf;
  std::size_t popped = 0;
  while (!open.empty()) {
    const auto [f, v] = open.top();
    open.pop();
    if (closed[v]) continue;
    closed[v] = 1;
    if (v == goal) break;
    if ((++popped & 255u) == 0 && ptc) return false;
    if (!exact) {
      const double d = (graph_.nodes[v] - goal_O).norm();
      if (d < best_d) {
        best_d = d;
        best = v;
      }
    }
    if (exact && goal_link[v] < inf && g[v] + goal_link[v] < g[goal]) {
      g[goal] = g[v] + goal_link[v];
      parent[goal] = v;
      open.emplace(g[goal], goal);
    }
    for (const std::uint32_t* it = incident_.data() + offsets_[v]; it != incident_.data() + offsets_[v + 1]; ++it) {
      if (edge_state_[*it] == 2) continue;
      const auto& e = graph_.edges[*it];
      const std::uint32_t w = e.a == v ? e.b : e.a;
      if (closed[w]) continue;
      const double gw = g[v] + e.length_m;
      if (gw < g[w]) {
        g[w] = gw;
        parent[w] = v;
        open.emplace(gw + h(w), w);
      }
    }
  }
  const std::uint32_t end = exact ? (closed[goal] ? parent[goal] : kNone) : best;
  nodes_out.clear();
  if (end == kNone) return false;
  for (std::uint32_t v = end; v != kNone; v = parent[v]) nodes_out.push_back(v);
  std::reverse(nodes_out.begin(), nodes_out.end());
  return true;
}

ob::PlannerStatus HiTMapBacktrace::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  auto* goal_region = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (goal_region == nullptr) {
    OMPL_ERROR("%s: unknown goal type (a sampleable goal region is needed)", getName().c_str());
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  motions_checked_ = 0;
  pis_.restart();  // a second solve() on the same problem reads its start and goal again
  const ob::State* start = pis_.nextStart();
  if (start == nullptr) {
    OMPL_ERROR("%s: no valid start state", getName().c_str());
    return ob::PlannerStatus::INVALID_START;
  }
  const ob::State* goal = pis_.nextGoal(ptc);
  if (goal == nullptr) {
    OMPL_ERROR("%s: no valid goal state", getName().c_str());
    return ob::PlannerStatus::INVALID_GOAL;
  }
  const Vec2 goal_O = state_spaces::positionOf(goal);

  const std::vector<Link> from = connect(start);
  const std::vector<Link> to = connect(goal);
  // The direct motion, when the two are as near as a connection may be.
  const double direct_m = si_->distance(start, goal);
  bool direct = false;
  if (direct_m <= connection_radius_m_) {
    ++motions_checked_;
    direct = si_->checkMotion(start, goal);
  }
  if (from.empty() && !direct) {
    OMPL_INFORM("%s: the start joins no roadmap node within %.2f m", getName().c_str(), connection_radius_m_);
    return ob::PlannerStatus::TIMEOUT;
  }

  auto pathOf = [&](const std::vector<std::uint32_t>& ids, bool to_goal) {
    auto path = std::make_shared<og::PathGeometric>(si_);
    path->append(start);
    for (std::uint32_t id : ids) path->append(states_[id]);
    if (to_goal) path->append(goal);
    return path;
  };
  auto firstRefused = [&](const std::vector<std::uint32_t>& ids) {
    // Edges between consecutive nodes: the shortest edge joining the pair (the search used it).
    bool all_ok = true;
    for (std::size_t k = 0; k + 1 < ids.size(); ++k) {
      std::uint32_t best_e = std::numeric_limits<std::uint32_t>::max();
      for (const std::uint32_t* it = incident_.data() + offsets_[ids[k]]; it != incident_.data() + offsets_[ids[k] + 1]; ++it) {
        const auto& e = graph_.edges[*it];
        if (edge_state_[*it] == 2) continue;
        if ((e.a == ids[k + 1] || e.b == ids[k + 1]) &&
            (best_e == std::numeric_limits<std::uint32_t>::max() || e.length_m < graph_.edges[best_e].length_m))
          best_e = *it;
      }
      if (best_e == std::numeric_limits<std::uint32_t>::max() || !edgeValid(best_e)) all_ok = false;
    }
    return !all_ok;
  };

  // Exact: the graph path, unless the direct motion is shorter.
  std::vector<std::uint32_t> ids;
  while (!to.empty() && !from.empty()) {
    if (ptc) return ob::PlannerStatus::TIMEOUT;
    if (!search(from, to, ptc, ids, goal_O)) break;
    if (!firstRefused(ids)) break;
    ids.clear();  // a refused edge: it is out of the graph now; search again
  }
  if (!ids.empty() || direct) {
    double graph_m = std::numeric_limits<double>::infinity();
    if (!ids.empty()) graph_m = pathOf(ids, true)->length();
    auto path = direct && direct_m <= graph_m ? pathOf({}, true) : pathOf(ids, true);
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
  }
  if (ptc) return ob::PlannerStatus::TIMEOUT;

  // Approximate: to the reachable node nearest to the goal.
  while (true) {
    if (!search(from, {}, ptc, ids, goal_O)) return ob::PlannerStatus::TIMEOUT;
    if (!firstRefused(ids)) break;
  }
  auto path = pathOf(ids, false);
  double difference = 0.0;
  pdef_->getGoal()->isSatisfied(path->getState(path->getStateCount() - 1), &difference);
  pdef_->addSolutionPath(path, true, difference, getName());
  return ob::PlannerStatus::APPROXIMATE_SOLUTION;
}

void HiTMapBacktrace::getPlannerData(ob::PlannerData& data) const {
  Planner::getPlannerData(data);
  for (std::uint32_t i = 0; i < states_.size(); ++i) data.addVertex(ob::PlannerDataVertex(states_[i], 0));
  for (const auto& e : graph_.edges) {
    data.addEdge(e.a, e.b, ob::PlannerDataEdge(), ob::Cost(e.length_m));
    data.addEdge(e.b, e.a, ob::PlannerDataEdge(), ob::Cost(e.length_m));
  }
  data.properties["graph nodes INTEGER"] = std::to_string(graph_.nodes.size());
  data.properties["motions checked INTEGER"] = std::to_string(motions_checked_);
  data.properties["edges refused INTEGER"] = std::to_string(edges_refused_);
}

}  // namespace hitmap::planners
