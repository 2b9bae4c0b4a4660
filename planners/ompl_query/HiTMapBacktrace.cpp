#include "hitmap/planners/ompl_query/HiTMapBacktrace.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Time.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include "hitmap/common/Dijkstra.h"
#include "hitmap/common/Error.h"
#include "hitmap/state_spaces/LocalMapSpace.h"

namespace hitmap::planners {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kDefaultLandmarks = 8;
constexpr double kMaxIndexCellsPerSide = 1024.0;  // a wider graph gets coarser cells, not a huge index
// The footprint (shortenPath's free check that costs no motion check): the cells, one lattice spacing wide, that
// hold a node of degree 8 or more - a lattice node with all eight neighbours, a lattice step or more inside the
// free space the roadmap covers. With every node's cell (1.5 spacings wide, so that a rotated lattice leaves no hole)
// more than one shortcut in two that it let through crossed the robot's margin at a wall (bug trap, grid and FCL
// checkers): each such try costs a motion check, and with FCL a long motion's check costs about as much as the path's
// edges'.
constexpr double kFootprintCellsPerSpacing = 1.0;
constexpr double kMaxFootprintCellsPerSide = 2048.0;  // 4 MB at most
constexpr std::uint32_t kFootprintMinDegree = 8;

using HeapItem = std::pair<double, std::uint32_t>;

// A*'s open list (a binary heap of Open items, least first).
template <class Item>
void openPush(std::vector<Item>& open, const Item& item) {
  open.push_back(item);
  std::push_heap(open.begin(), open.end(), std::greater<Item>());
}
template <class Item>
std::uint32_t openPop(std::vector<Item>& open) {
  std::pop_heap(open.begin(), open.end(), std::greater<Item>());
  const std::uint32_t v = open.back().v;
  open.pop_back();
  return v;
}

}  // namespace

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
  declareParam<bool>("keep_edge_checks", this, &HiTMapBacktrace::setKeepEdgeChecks, &HiTMapBacktrace::getKeepEdgeChecks,
                     "0,1");
  declareParam<int>("landmarks", this, &HiTMapBacktrace::setLandmarks, &HiTMapBacktrace::getLandmarks, "0:64");
  declareParam<bool>("shorten", this, &HiTMapBacktrace::setShorten, &HiTMapBacktrace::getShorten, "0,1");
  declareParam<int>("active_landmarks", this, &HiTMapBacktrace::setActiveLandmarks,
                    &HiTMapBacktrace::getActiveLandmarks, "0:64");

  // Adjacency (CSR, both directions of every edge) and one state per node, owned for the planner's life.
  offsets_.assign(n + 1, 0);
  for (const auto& e : graph_.edges) {
    ++offsets_[e.a + 1];
    ++offsets_[e.b + 1];
  }
  for (std::uint32_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
  arcs_.resize(offsets_[n]);
  std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (std::uint32_t k = 0; k < graph_.edges.size(); ++k) {
    const auto& e = graph_.edges[k];
    arcs_[fill[e.a]++] = {e.b, k, e.length_m};
    arcs_[fill[e.b]++] = {e.a, k, e.length_m};
  }
  states_.reserve(n);
  for (const Vec2& p : graph_.nodes) {
    ob::State* s = si_->allocState();
    state_spaces::setPosition(s, p);
    states_.push_back(s);
  }
  edge_state_.assign(graph_.edges.size(), 0);
  search_.assign(n + 1, SearchNode{});
  buildIndex(connection_radius_m_);
  buildFootprint();
  setLandmarks(kDefaultLandmarks);
}

HiTMapBacktrace::~HiTMapBacktrace() {
  for (ob::State* s : states_) si_->freeState(s);
}

void HiTMapBacktrace::setup() {
  Planner::setup();
  if (connection_k_ < 1)
    throw Error("HiTMapBacktrace: connection_k must be >= 1, got " + std::to_string(connection_k_));
  if (!(connection_radius_m_ > 0.0) || !std::isfinite(connection_radius_m_))
    throw Error("HiTMapBacktrace: connection_radius must be finite and > 0, got " + formatNumber(connection_radius_m_));
  // Any cell size gives the same neighbours; the connection radius makes a query visit about 9 cells.
  if (index_cell_m_ != connection_radius_m_) buildIndex(connection_radius_m_);
}

void HiTMapBacktrace::clear() {
  Planner::clear();
  if (!keep_edge_checks_) std::fill(edge_state_.begin(), edge_state_.end(), 0);
  motions_checked_ = 0;
  edges_refused_ = 0;
  nodes_expanded_ = 0;
}

void HiTMapBacktrace::buildIndex(double cell_m) {
  const auto n = static_cast<std::uint32_t>(graph_.nodes.size());
  cell_offsets_.clear();
  cell_nodes_.clear();
  index_nx_ = index_ny_ = 0;
  index_cell_m_ = cell_m;
  if (n == 0) return;
  Vec2 lo = graph_.nodes[0], hi = graph_.nodes[0];
  for (const Vec2& p : graph_.nodes) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const double cell = std::max(cell_m, extent / kMaxIndexCellsPerSide);
  index_origin_ = lo;
  index_nx_ = static_cast<int>((hi.x() - lo.x()) / cell) + 1;
  index_ny_ = static_cast<int>((hi.y() - lo.y()) / cell) + 1;
  auto cellOf = [&](const Vec2& p) {
    const int ix = std::min(index_nx_ - 1, static_cast<int>((p.x() - lo.x()) / cell));
    const int iy = std::min(index_ny_ - 1, static_cast<int>((p.y() - lo.y()) / cell));
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(index_nx_) + static_cast<std::size_t>(ix);
  };
  const std::size_t cells = static_cast<std::size_t>(index_nx_) * static_cast<std::size_t>(index_ny_);
  cell_offsets_.assign(cells + 1, 0);
  for (const Vec2& p : graph_.nodes) ++cell_offsets_[cellOf(p) + 1];
  for (std::size_t c = 0; c < cells; ++c) cell_offsets_[c + 1] += cell_offsets_[c];
  cell_nodes_.resize(n);
  std::vector<std::uint32_t> fill(cell_offsets_.begin(), cell_offsets_.end() - 1);
  for (std::uint32_t i = 0; i < n; ++i) cell_nodes_[fill[cellOf(graph_.nodes[i])]++] = i;
  index_cell_used_m_ = cell;
}

void HiTMapBacktrace::visitNear(const Vec2& p, double radius_m,
                                std::vector<std::pair<double, std::uint32_t>>& out) const {
  out.clear();
  if (index_nx_ == 0 || !(radius_m >= 0.0)) return;
  const double cell = index_cell_used_m_;
  // Cell ranges in double first: a far-away p must not overflow the int conversion.
  auto range = [&](double lo_m, double hi_m, int count, int& first, int& last) {
    const double a = std::floor((lo_m) / cell), b = std::floor((hi_m) / cell);
    if (b < 0.0 || a > count - 1) return false;
    first = static_cast<int>(std::max(0.0, a));
    last = static_cast<int>(std::min(static_cast<double>(count - 1), b));
    return true;
  };
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  if (!range(p.x() - radius_m - index_origin_.x(), p.x() + radius_m - index_origin_.x(), index_nx_, x0, x1) ||
      !range(p.y() - radius_m - index_origin_.y(), p.y() + radius_m - index_origin_.y(), index_ny_, y0, y1))
    return;
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const std::size_t c =
          static_cast<std::size_t>(iy) * static_cast<std::size_t>(index_nx_) + static_cast<std::size_t>(ix);
      for (std::uint32_t k = cell_offsets_[c]; k < cell_offsets_[c + 1]; ++k) {
        const std::uint32_t i = cell_nodes_[k];
        const double d = (graph_.nodes[i] - p).norm();
        if (d <= radius_m) out.emplace_back(d, i);
      }
    }
  std::sort(out.begin(), out.end());
}

void HiTMapBacktrace::buildFootprint() {
  footprint_.clear();
  footprint_nx_ = footprint_ny_ = 0;
  const auto n = static_cast<std::uint32_t>(graph_.nodes.size());
  if (n == 0) return;
  // The lattice spacing: the median over nodes of their shortest edge (a lattice's straight edges).
  std::vector<double> shortest(n, kInf);
  for (const auto& e : graph_.edges) {
    shortest[e.a] = std::min(shortest[e.a], e.length_m);
    shortest[e.b] = std::min(shortest[e.b], e.length_m);
  }
  shortest.erase(
      std::remove_if(shortest.begin(), shortest.end(), [](double d) { return !(d > 0.0) || !std::isfinite(d); }),
      shortest.end());
  double spacing = 1.0;
  if (!shortest.empty()) {
    std::nth_element(shortest.begin(), shortest.begin() + shortest.size() / 2, shortest.end());
    spacing = shortest[shortest.size() / 2];
  }
  Vec2 lo = graph_.nodes[0], hi = graph_.nodes[0];
  for (const Vec2& p : graph_.nodes) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  footprint_cell_m_ = std::max(kFootprintCellsPerSpacing * spacing, extent / kMaxFootprintCellsPerSide);
  footprint_origin_ = lo - Vec2(footprint_cell_m_, footprint_cell_m_);
  footprint_nx_ = static_cast<int>((hi.x() - footprint_origin_.x()) / footprint_cell_m_) + 2;
  footprint_ny_ = static_cast<int>((hi.y() - footprint_origin_.y()) / footprint_cell_m_) + 2;
  footprint_.assign(static_cast<std::size_t>(footprint_nx_) * static_cast<std::size_t>(footprint_ny_), 0);
  for (std::uint32_t v = 0; v < n; ++v) {
    if (offsets_[v + 1] - offsets_[v] < kFootprintMinDegree) continue;
    const Vec2& p = graph_.nodes[v];
    const int ix = static_cast<int>((p.x() - footprint_origin_.x()) / footprint_cell_m_);
    const int iy = static_cast<int>((p.y() - footprint_origin_.y()) / footprint_cell_m_);
    footprint_[footprintCell(ix, iy)] = 1;
  }
}

bool HiTMapBacktrace::inFootprint(const Vec2& a, const Vec2& b) const {
  if (footprint_nx_ == 0) return false;
  const double length = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(2.0 * length / footprint_cell_m_)));
  for (int k = 0; k <= steps; ++k) {
    const Vec2 p = a + (b - a) * (static_cast<double>(k) / steps);
    const double fx = std::floor((p.x() - footprint_origin_.x()) / footprint_cell_m_);
    const double fy = std::floor((p.y() - footprint_origin_.y()) / footprint_cell_m_);
    if (fx < 0.0 || fy < 0.0 || fx >= footprint_nx_ || fy >= footprint_ny_) return false;
    if (!footprint_[footprintCell(static_cast<int>(fx), static_cast<int>(fy))]) return false;
  }
  return true;
}

std::vector<std::pair<double, std::uint32_t>> HiTMapBacktrace::nodesWithin(const Vec2& p, double radius_m) const {
  std::vector<std::pair<double, std::uint32_t>> out;
  visitNear(p, radius_m, out);
  return out;
}

void HiTMapBacktrace::setLandmarks(int count) {
  if (count < 0) throw Error("HiTMapBacktrace: landmarks must be >= 0, got " + std::to_string(count));
  const auto n = static_cast<std::uint32_t>(graph_.nodes.size());
  const auto wanted = std::min<std::uint32_t>(static_cast<std::uint32_t>(count), n);
  landmarks_.clear();
  landmark_dist_.clear();
  if (wanted == 0) return;
  // Dijkstra over the whole graph (every edge, as made: refusals only lengthen paths later).
  std::vector<double> scratch;
  auto distancesFrom = [&](std::uint32_t source, double* d) {
    dijkstra(
        n, {{source, 0.0}},
        [&](std::uint32_t v, const auto& relax) {
          for (std::uint32_t k = offsets_[v]; k < offsets_[v + 1]; ++k) relax(arcs_[k].to, arcs_[k].length_m);
        },
        scratch);
    std::copy(scratch.begin(), scratch.end(), d);
  };
  // Farthest-point landmarks in the largest component (the others are told apart by infinite distances): the
  // first farthest from a node of it, each next farthest from those chosen.
  std::vector<std::uint32_t> component(n, kNone), stack;
  std::uint32_t root = 0, root_size = 0;
  for (std::uint32_t s = 0; s < n; ++s) {
    if (component[s] != kNone) continue;
    std::uint32_t size = 0;
    component[s] = s;
    stack.assign(1, s);
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      ++size;
      for (std::uint32_t k = offsets_[v]; k < offsets_[v + 1]; ++k)
        if (component[arcs_[k].to] == kNone) {
          component[arcs_[k].to] = s;
          stack.push_back(arcs_[k].to);
        }
    }
    if (size > root_size) {
      root = s;
      root_size = size;
    }
  }
  std::vector<double> from_root(n);
  distancesFrom(root, from_root.data());
  auto farthest = [&](const std::vector<double>& d) {
    std::uint32_t best = root;
    for (std::uint32_t v = 0; v < n; ++v)
      if (std::isfinite(d[v]) && d[v] > d[best]) best = v;
    return best;
  };
  std::vector<double> nearest(n, kInf);  // distance to the nearest chosen landmark
  std::uint32_t next = farthest(from_root);
  std::vector<double> by_landmark;  // landmark-major while choosing
  for (std::uint32_t l = 0; l < wanted; ++l) {
    landmarks_.push_back(next);
    by_landmark.resize(static_cast<std::size_t>(l + 1) * n);
    double* d = by_landmark.data() + static_cast<std::size_t>(l) * n;
    distancesFrom(next, d);
    for (std::uint32_t v = 0; v < n; ++v) nearest[v] = std::min(nearest[v], d[v]);
    next = farthest(nearest);
    if (!(nearest[next] > 0.0)) break;  // every node of the component is a landmark
  }
  // Node-major for the search: one node's distances side by side.
  const std::size_t L = landmarks_.size();
  landmark_dist_.resize(L * n);
  for (std::size_t l = 0; l < L; ++l)
    for (std::uint32_t v = 0; v < n; ++v) landmark_dist_[v * L + l] = by_landmark[l * n + v];
}

void HiTMapBacktrace::setActiveLandmarks(int count) {
  if (count < 0) throw Error("HiTMapBacktrace: active_landmarks must be >= 0, got " + std::to_string(count));
  active_landmarks_ = count;
}

void HiTMapBacktrace::connect(const ob::State* s, std::vector<Link>& links) {
  links.clear();
  visitNear(state_spaces::positionOf(s), connection_radius_m_, near_);
  for (const auto& [d, i] : near_) {
    if (static_cast<int>(links.size()) >= connection_k_) break;
    ++motions_checked_;
    if (si_->checkMotion(s, states_[i])) links.push_back({i, d});
  }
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
                             const ob::PlannerTerminationCondition& ptc, const Vec2& goal_O,
                             std::vector<std::uint32_t>& nodes_out, std::vector<std::uint32_t>& edges_out) {
  // A* from a virtual start (the start's links) to a virtual goal (node n, entered through the goal's links).
  // Without goal links (approximation): Dijkstra over everything reachable, ending at the reached node nearest
  // to the goal.
  const auto n = static_cast<std::uint32_t>(graph_.nodes.size());
  const std::uint32_t goal = n;
  const bool exact = !to.empty();
  const std::size_t L = landmarks_.size();
  if (++search_stamp_ == 0) {  // wrapped: every stamp is stale
    for (SearchNode& sn : search_) sn.stamp = 0;
    search_stamp_ = 1;
  }
  // Lower bound on the way from v to the goal: the larger of the straight distance and, per landmark l, the
  // ALT bound against the goal's links j taken together: d(v, t_j) + link_j >= max(A_l - d_l(v), d_l(v) - B_l)
  // with A_l = min_j (d_l(t_j) + link_j), B_l = max_j (d_l(t_j) - link_j). Every term is consistent (d_l changes
  // along an edge by at most its length), so is their max. An infinite d_l(v) against finite ones: another
  // component, no way (inf); inf - inf is NaN, which std::max(h, NaN) ignores.
  alt_a_.assign(L, kInf);
  alt_b_.assign(L, -kInf);
  for (const Link& l : to) {
    const double* dt = landmark_dist_.data() + static_cast<std::size_t>(l.node) * L;
    for (std::size_t k = 0; k < L; ++k) {
      alt_a_[k] = std::min(alt_a_[k], dt[k] + l.length_m);
      alt_b_[k] = std::max(alt_b_[k], dt[k] - l.length_m);
    }
  }
  // The landmarks that bound the start's links best (ALT's per-query selection, Goldberg and Harrelson 2005):
  // the others seldom raise the bound on the way, and each costs two comparisons per node touched.
  active_.clear();
  if (exact && L > 0 && !from.empty()) {
    const double* ds = landmark_dist_.data() + static_cast<std::size_t>(from.front().node) * L;
    ranked_.clear();
    for (std::size_t k = 0; k < L; ++k) {
      const double b = std::max(alt_a_[k] - ds[k], ds[k] - alt_b_[k]);
      ranked_.emplace_back(std::isnan(b) ? -kInf : b, static_cast<std::uint32_t>(k));
    }
    const std::size_t keep = active_landmarks_ > 0 ? std::min<std::size_t>(L, active_landmarks_) : L;
    std::partial_sort(ranked_.begin(), ranked_.begin() + keep, ranked_.end(), std::greater<HeapItem>());
    for (std::size_t i = 0; i < keep; ++i) active_.push_back(ranked_[i].second);
  }
  auto heuristic = [&](std::uint32_t v) {
    if (!exact || v == goal) return 0.0;
    double h = (graph_.nodes[v] - goal_O).norm();
    const double* dv = landmark_dist_.data() + static_cast<std::size_t>(v) * L;
    for (const std::uint32_t k : active_) {
      h = std::max(h, alt_a_[k] - dv[k]);
      h = std::max(h, dv[k] - alt_b_[k]);
    }
    return h;
  };
  auto touch = [&](std::uint32_t v) -> SearchNode& {
    SearchNode& sn = search_[v];
    if (sn.stamp == search_stamp_) return sn;
    sn.stamp = search_stamp_;
    sn.g = kInf;
    sn.parent = kNone;
    sn.parent_edge = kNone;
    sn.closed = 0;
    sn.h = heuristic(v);
    return sn;
  };
  open_.clear();
  for (const Link& l : from) {
    SearchNode& sn = touch(l.node);
    if (l.length_m < sn.g && std::isfinite(sn.h)) {
      sn.g = l.length_m;
      openPush(open_, Open{sn.g + sn.h, sn.h, l.node});
    }
  }
  SearchNode& goal_node = touch(goal);
  std::uint32_t best = kNone;  // approximation: the closed node nearest to the goal
  double best_d = kInf;
  std::size_t popped = 0;
  while (!open_.empty()) {
    const std::uint32_t v = openPop(open_);
    SearchNode& sv = search_[v];
    if (sv.closed) continue;
    sv.closed = 1;
    if (v == goal) break;
    ++nodes_expanded_;
    if ((++popped & 255u) == 0 && ptc) return false;
    if (!exact) {
      const double d = (graph_.nodes[v] - goal_O).norm();
      if (d < best_d) {
        best_d = d;
        best = v;
      }
    } else {
      for (const Link& l : to)
        if (l.node == v && sv.g + l.length_m < goal_node.g) {
          goal_node.g = sv.g + l.length_m;
          goal_node.parent = v;
          openPush(open_, Open{goal_node.g, 0.0, goal});
        }
    }
    for (std::uint32_t k = offsets_[v]; k < offsets_[v + 1]; ++k) {
      const Arc& a = arcs_[k];
      if (edge_state_[a.edge] == 2) continue;
      SearchNode& sw = touch(a.to);
      if (sw.closed) continue;
      const double gw = sv.g + a.length_m;
      if (gw < sw.g && std::isfinite(sw.h)) {
        sw.g = gw;
        sw.parent = v;
        sw.parent_edge = a.edge;
        openPush(open_, Open{gw + sw.h, sw.h, a.to});
      }
    }
  }
  const std::uint32_t end = exact ? (goal_node.closed ? goal_node.parent : kNone) : best;
  nodes_out.clear();
  edges_out.clear();
  if (end == kNone) return false;
  for (std::uint32_t v = end; v != kNone; v = search_[v].parent) {
    nodes_out.push_back(v);
    if (search_[v].parent_edge != kNone) edges_out.push_back(search_[v].parent_edge);
  }
  std::reverse(nodes_out.begin(), nodes_out.end());
  std::reverse(edges_out.begin(), edges_out.end());
  return true;
}

ob::PlannerStatus HiTMapBacktrace::solve(const ob::PlannerTerminationCondition& ptc) {
  const auto t_in = ompl::time::now();
  checkValidity();
  auto* goal_region = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (goal_region == nullptr) {
    OMPL_ERROR("%s: unknown goal type (a sampleable goal region is needed)", getName().c_str());
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  motions_checked_ = 0;
  nodes_expanded_ = 0;
  connect_s_ = search_s_ = edges_s_ = 0.0;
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
  auto t = ompl::time::now();
  auto lap = [&t](double& acc) {
    const auto now = ompl::time::now();
    acc += ompl::time::seconds(now - t);
    t = now;
  };

  connect(start, from_);
  connect(goal, to_);
  // The direct motion, when the two are as near as a connection may be.
  const double direct_m = si_->distance(start, goal);
  bool direct = false;
  if (direct_m <= connection_radius_m_) {
    ++motions_checked_;
    direct = si_->checkMotion(start, goal);
  }
  lap(connect_s_);
  auto finish = [&](ob::PlannerStatus status) {
    solve_s_ = ompl::time::seconds(ompl::time::now() - t_in);
    return status;
  };
  if (from_.empty() && !direct) {
    OMPL_INFORM("%s: the start joins no roadmap node within %.2f m", getName().c_str(), connection_radius_m_);
    return finish(ob::PlannerStatus::TIMEOUT);
  }

  // The path's states: start, the graph path's nodes, the goal (to_goal) - or, shortened, the states kept.
  auto pathOf = [&](const std::vector<std::uint32_t>& ids, bool to_goal) {
    auto path = std::make_shared<og::PathGeometric>(si_);
    if (shorten_ && !ids.empty()) {
      for (const ob::State* s : kept_) path->append(s);
      return path;
    }
    path->append(start);
    for (std::uint32_t id : ids) path->append(states_[id]);
    if (to_goal) path->append(goal);
    return path;
  };
  // The found path's edges checked (lazily) or the path shortened: true when an edge it needs is refused (it is
  // out of the graph now).
  auto refusedOnPath = [&](bool to_goal) {
    bool refused = false;
    if (shorten_)
      refused = !shortenPath(start, to_goal ? goal : nullptr);
    else
      for (const std::uint32_t e : edge_ids_)
        if (!edgeValid(e)) refused = true;
    lap(edges_s_);
    return refused;
  };

  // Exact: the graph path, unless the direct motion is shorter.
  ids_.clear();
  while (!to_.empty() && !from_.empty()) {
    if (ptc) return finish(ob::PlannerStatus::TIMEOUT);
    const bool found = search(from_, to_, ptc, goal_O, ids_, edge_ids_);
    lap(search_s_);
    if (!found) break;
    if (!refusedOnPath(true)) break;
    ids_.clear();  // search again without the refused edge
  }
  if (!ids_.empty() || direct) {
    std::shared_ptr<og::PathGeometric> path;
    if (!ids_.empty()) path = pathOf(ids_, true);
    if (direct && (!path || direct_m <= path->length())) path = pathOf({}, true);
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return finish(ob::PlannerStatus::EXACT_SOLUTION);
  }
  if (ptc) return finish(ob::PlannerStatus::TIMEOUT);

  // Approximate: to the reachable node nearest to the goal.
  while (true) {
    const bool found = search(from_, {}, ptc, goal_O, ids_, edge_ids_);
    lap(search_s_);
    if (!found) return finish(ob::PlannerStatus::TIMEOUT);
    if (!refusedOnPath(false)) break;
  }
  auto path = pathOf(ids_, false);
  double difference = 0.0;
  pdef_->getGoal()->isSatisfied(path->getState(path->getStateCount() - 1), &difference);
  pdef_->addSolutionPath(path, true, difference, getName());
  return finish(ob::PlannerStatus::APPROXIMATE_SOLUTION);
}

bool HiTMapBacktrace::shortenPath(const ob::State* start, const ob::State* goal) {
  // seq_: start, the path's nodes, the goal. seq_[0] -> seq_[1] is a start link and the last step a goal link
  // (both checked when made); seq_[k] -> seq_[k + 1] in between is edge_ids_[k - 1].
  seq_.clear();
  seq_.push_back(start);
  for (const std::uint32_t id : ids_) seq_.push_back(states_[id]);
  if (goal != nullptr) seq_.push_back(goal);
  const std::size_t last = seq_.size() - 1;
  auto stepValid = [&](std::size_t a) {
    if (a == 0 || (goal != nullptr && a + 1 == last)) return true;
    return edgeValid(edge_ids_[a - 1]);
  };
  auto reaches = [&](std::size_t a, std::size_t j) {
    ++motions_checked_;
    return si_->checkMotion(seq_[a], seq_[j]);
  };
  // A motion worth checking: it stays in the roadmap's footprint (free space the roadmap covers; no check).
  auto covered = [&](std::size_t a, std::size_t j) {
    return inFootprint(state_spaces::positionOf(seq_[a]), state_spaces::positionOf(seq_[j]));
  };
  kept_.assign(1, start);
  std::size_t a = 0;
  while (a < last) {
    // lo: covered from a (a + 1: by its link or edge, checked below); hi: not covered (last + 1: none found).
    // Strides 2, 4, 8, ... then halving between.
    std::size_t lo = a + 1, hi = last + 1;
    for (std::size_t stride = 2; lo < last; stride *= 2) {
      const std::size_t j = std::min(a + stride, last);
      if (!covered(a, j)) {
        hi = j;
        break;
      }
      lo = j;
    }
    while (hi <= last && hi - lo > 1) {
      const std::size_t mid = lo + (hi - lo) / 2;
      (covered(a, mid) ? lo : hi) = mid;
    }
    // Confirmed on the SpaceInformation, halving the way back to a + 1 where it is not valid.
    while (lo > a + 1 && !reaches(a, lo)) lo = a + 1 + (lo - a - 1) / 2;
    if (lo == a + 1 && !stepValid(a)) return false;
    kept_.push_back(seq_[lo]);
    a = lo;
  }
  return true;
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
  data.properties["nodes expanded INTEGER"] = std::to_string(nodes_expanded_);
  // Where the last solve() spent its time (seconds), inside solve() itself: Benchmark's "time REAL" also holds
  // its termination-condition thread's start and join.
  data.properties["solve time REAL"] = std::to_string(solve_s_);
  data.properties["connect time REAL"] = std::to_string(connect_s_);
  data.properties["search time REAL"] = std::to_string(search_s_);
  data.properties["edge check time REAL"] = std::to_string(edges_s_);
}

}  // namespace hitmap::planners
