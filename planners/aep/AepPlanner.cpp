#include "hitmap/planners/aep/AepPlanner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hitmap/common/Error.h"
#include "hitmap/common/Timer.h"
#include "hitmap/planners/nbv/NbvPlanner.h"

namespace hitmap::planners {

AepPlanner::AepPlanner(const Params& p)
    : params_(p), view_(viewGainParams(p.range_m, p.min_range_m, p.hfov_deg)), rng_(p.seed) {
  auto bad = [](const char* what) { throw Error(std::string("AepPlanner: ") + what); };
  if (p.min_nodes < 1 || p.max_nodes < p.min_nodes) bad("min_nodes must be >= 1 and max_nodes >= min_nodes");
  if (p.max_samples < 1) bad("max_samples must be >= 1");
  if (!(p.extension_m > 0.0) || !std::isfinite(p.extension_m)) bad("extension_m must be finite and > 0");
  if (!(p.overshoot_m >= 0.0) || !std::isfinite(p.overshoot_m)) bad("overshoot_m must be finite and >= 0");
  if (!(p.sample_radius_m > 0.0) || !std::isfinite(p.sample_radius_m)) bad("sample_radius_m must be finite and > 0");
  if (!(p.lambda >= 0.0) || !std::isfinite(p.lambda) || !(p.global_lambda >= 0.0) || !std::isfinite(p.global_lambda))
    bad("lambda and global_lambda must be finite and >= 0");
  if (!std::isfinite(p.zero_gain) || !std::isfinite(p.frontier_gain)) bad("zero_gain and frontier_gain must be finite");
  if (!(p.cache_cell_m > 0.0) || !std::isfinite(p.cache_cell_m)) bad("cache_cell_m must be finite and > 0");
  if (p.max_reevaluations < 0) bad("max_reevaluations must be >= 0");
  if (p.azimuth_bins < 4 || p.azimuth_bins > 3600) bad("azimuth_bins must be in 4..3600");
  if (!(p.reach_tolerance_m > 0.0) || !(p.start_radius_m > 0.0)) bad("reach_tolerance_m and start_radius_m must be > 0");
  if (p.stall_frames < 1) bad("stall_frames must be >= 1");
  if (p.goal_check_frames < 1) bad("goal_check_frames must be >= 1");
  if (p.max_edge_frames < 1 || p.max_global_frames < 1) bad("max_edge_frames and max_global_frames must be >= 1");
  checkViewGainParams(view_, "AepPlanner");
  window_ = std::max(1, static_cast<int>(std::lround(view_.hfov_rad / (2.0 * M_PI / p.azimuth_bins))));
}

void bindParams(io::ParamTable& t, const std::string& prefix, AepPlanner::Params& p) {
  HITMAP_PARAM(t, prefix, p, seed, "seed of the planner's own random numbers (the tree's samples; navigate: --seed unless set)");
  HITMAP_PARAM(t, prefix, p, min_nodes, "the tree grows to at least this many nodes (AEP init_iterations)");
  HITMAP_PARAM(t, prefix, p, max_nodes, "and at most this many while the score is below zero_gain (AEP cutoff_iterations)");
  HITMAP_PARAM(t, prefix, p, max_samples, "sampling attempts per planning step");
  HITMAP_PARAM(t, prefix, p, extension_m, "longest tree edge (AEP extension_range)");
  HITMAP_PARAM(t, prefix, p, overshoot_m, "an edge must be free this far past its end");
  HITMAP_PARAM(t, prefix, p, sample_radius_m, "samples are drawn in a disc of this radius around the robot");
  HITMAP_PARAM(t, prefix, p, lambda, "score = score(parent) + gain * exp(-lambda * edge length)");
  HITMAP_PARAM(t, prefix, p, zero_gain, "a local score above this many cells is worth driving to; below: global step");
  HITMAP_PARAM(t, prefix, p, frontier_gain, "cached nodes with more gain (cells) are global frontiers");
  HITMAP_PARAM(t, prefix, p, global_lambda, "a frontier's value = gain * exp(-global_lambda * path length)");
  HITMAP_PARAM(t, prefix, p, cache_cell_m, "one cached node per square of this side");
  HITMAP_PARAM(t, prefix, p, max_reevaluations, "cached nodes re-evaluated per global step (nearest first)");
  HITMAP_PARAM(t, prefix, p, azimuth_bins, "sectors of the gain's fan (the best yaw window is searched over them)");
  HITMAP_PARAM(t, prefix, p, range_m, "view gain: sensor range");
  HITMAP_PARAM(t, prefix, p, min_range_m, "view gain: sensor minimum range");
  HITMAP_PARAM(t, prefix, p, hfov_deg, "view gain: horizontal field of view (degrees), the yaw window");
  HITMAP_PARAM(t, prefix, p, reach_tolerance_m, "a path's end counts as reached this near");
  HITMAP_PARAM(t, prefix, p, max_edge_frames, "re-plan after this many frames on one local edge");
  HITMAP_PARAM(t, prefix, p, max_global_frames, "re-plan after this many frames on one global path");
  HITMAP_PARAM(t, prefix, p, start_radius_m, "how far the root's free cell may be from the robot");
  HITMAP_PARAM(t, prefix, p, stall_frames, "a path is given up when the robot stays within 0.3 m this many frames");
  HITMAP_PARAM(t, prefix, p, goal_check_frames, "check the goal's reachability every this many frames while following a path");
}

void AepPlanner::clear() {
  rng_ = Rng(params_.seed);
  costmap_.reset();
  tree_ = ViewTree();
  cache_.clear();
  kept_.clear();
  path_.clear();
  path_frames_ = 0;
  goal_check_.reset();
  times_ = {};
}

std::size_t AepPlanner::memoryBytes() const {
  // A std::map node: the value plus about four pointers of bookkeeping.
  return (costmap_ ? costmap_->memoryBytes() : 0) + tree_.memoryBytes() +
         cache_.size() * (sizeof(CachedNode) + sizeof(std::pair<std::int64_t, std::int64_t>) + 4 * sizeof(void*)) +
         (kept_.capacity() + path_.capacity()) * sizeof(Vec2);
}

std::vector<AepPlanner::CachedNode> AepPlanner::cache() const {
  std::vector<CachedNode> out;
  out.reserve(cache_.size());
  for (const auto& kv : cache_) out.push_back(kv.second);
  return out;
}

BestYaw AepPlanner::gainAt(const map::OccupancyGrid& m, const Vec2& p) {
  azimuthGains(m, p, params_.azimuth_bins, view_, sectors_);
  return bestYawWindow(sectors_, window_);
}

std::pair<std::int64_t, std::int64_t> AepPlanner::cacheKey(const Vec2& p) const {
  return std::make_pair(static_cast<std::int64_t>(std::floor(p.x() / params_.cache_cell_m)),
                        static_cast<std::int64_t>(std::floor(p.y() / params_.cache_cell_m)));
}

void AepPlanner::cacheNode(const Vec2& p, const BestYaw& g) { cache_[cacheKey(p)] = CachedNode{p, g.gain, g.yaw_rad}; }

Plan AepPlanner::step(const PlannerInput& in) {
  updateGlobalCostmap(costmap_, in, "AepPlanner", times_);
  const Timer t;
  Plan plan = decide(costmap_->occupancy(), in.T_O_B, in.goal_O, in.last_control);
  times_.plan_ms = t.elapsedMs();
  return plan;
}

Plan AepPlanner::decide(const map::OccupancyGrid& m, const Pose2& T_O_B, const Vec2& goal, const ControlFeedback& last) {
  const Vec2 robot = T_O_B.translation();
  auto to_goal = goal_check_.pathToGoal(search_, m, robot, goal, params_.start_radius_m, !path_.empty(),
                                        params_.goal_check_frames);
  if (!to_goal.empty()) {
    path_.clear();
    kept_.clear();
    return Plan{std::move(to_goal), "goal"};
  }
  if (!path_.empty()) {
    ++path_frames_;
    const int max_frames = path_mode_ == "global" ? params_.max_global_frames : params_.max_edge_frames;
    const bool stalled = watch_.stalled(robot, 0.3, params_.stall_frames);
    if (!stalled &&
        !executionDone(m, map::FreeMask::Strict, robot, path_, last, path_frames_, max_frames, params_.reach_tolerance_m)) {
      path_.front() = robot;
      return Plan{path_, path_mode_};
    }
    // A cached node the robot could not get to is no frontier any more.
    if (stalled && path_mode_ == "global") cache_.erase(global_key_);
    path_.clear();
  }
  return replan(m, robot);
}

Plan AepPlanner::replan(const map::OccupancyGrid& m, const Vec2& robot) {
  Vec2 check;
  if (!rootCheckPoint(m, map::FreeMask::Strict, robot, params_.start_radius_m, check)) return Plan{{}, "none"};
  tree_.reset(robot, check);
  // RRT* parent choice: the cheapest node near p whose edge to p is free.
  auto addNode = [&](int nearest, const Vec2& p) {
    tree_.near(p, params_.extension_m + 0.5, near_);
    int parent = -1;
    double cost = std::numeric_limits<double>::infinity();
    for (int c : near_) {
      const double cc = tree_[static_cast<std::size_t>(c)].cost_m + (p - tree_[static_cast<std::size_t>(c)].p_O).norm();
      if (cc < cost && tree_.edgeFree(m, map::FreeMask::Strict, c, p, params_.overshoot_m)) {
        cost = cc;
        parent = c;
      }
    }
    if (parent < 0 && tree_.edgeFree(m, map::FreeMask::Strict, nearest, p, params_.overshoot_m)) parent = nearest;
    if (parent < 0) return -1;
    const ViewTree::Node& par = tree_[static_cast<std::size_t>(parent)];
    const BestYaw g = gainAt(m, p);
    cacheNode(p, g);
    ViewTree::Node n;
    n.p_O = p;
    n.parent = parent;
    n.yaw_rad = g.yaw_rad;
    const double len = (p - par.p_O).norm();
    n.cost_m = par.cost_m + len;
    n.gain = g.gain;
    n.score = par.score + g.gain * std::exp(-params_.lambda * len);
    return tree_.add(n);
  };
  const int best = growTree(tree_, rng_, m, robot, kept_, growth(), addNode);

  if (best < 0 || tree_[static_cast<std::size_t>(best)].score <= params_.zero_gain) {
    // No frontier left in the cache (where AEP declares exploration complete): take what local gain there is.
    Plan g = global(m, robot);
    if (!g.waypoints_O.empty() || best < 0 || !(tree_[static_cast<std::size_t>(best)].score > 0.0)) return g;
  }
  path_ = takeFirstEdge(tree_, best, robot, kept_);
  path_mode_ = "explore";
  path_frames_ = 0;
  watch_.reset(robot);
  return Plan{path_, path_mode_};
}

Plan AepPlanner::global(const map::OccupancyGrid& m, const Vec2& robot) {
  Plan none{{}, "none"};
  if (!search_.distances(m, map::FreeMask::Strict, robot, params_.start_radius_m)) return none;
  const std::vector<float>& dist = search_.distanceField();
  // The reachable frontiers, nearest first; re-evaluated on the current map.
  struct Candidate {
    double d;
    std::pair<std::int64_t, std::int64_t> key;
    std::uint32_t cell;
  };
  std::vector<Candidate> cand;
  int ix = 0, iy = 0;
  for (const auto& kv : cache_) {
    if (kv.second.gain <= params_.frontier_gain || !m.grid.cellOf(kv.second.p_O, ix, iy)) continue;
    const std::size_t c = m.grid.index(ix, iy);
    if (!std::isfinite(dist[c]) || (kv.second.p_O - robot).norm() <= params_.reach_tolerance_m) continue;
    cand.push_back({dist[c], kv.first, static_cast<std::uint32_t>(c)});
  }
  std::sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) {
    return a.d < b.d || (a.d == b.d && a.key < b.key);
  });
  if (static_cast<int>(cand.size()) > params_.max_reevaluations) cand.resize(static_cast<std::size_t>(params_.max_reevaluations));
  int chosen = -1;
  double best = -1.0;
  for (std::size_t k = 0; k < cand.size(); ++k) {
    CachedNode& node = cache_[cand[k].key];
    const BestYaw g = gainAt(m, node.p_O);
    node.gain = g.gain;
    node.yaw_rad = g.yaw_rad;
    if (g.gain <= params_.frontier_gain) continue;
    const double v = g.gain * std::exp(-params_.global_lambda * cand[k].d);
    if (v > best) {
      best = v;
      chosen = static_cast<int>(k);
    }
  }
  // Nodes that fell below the threshold no longer count; drop them to keep the cache small.
  for (auto it = cache_.begin(); it != cache_.end();)
    it = it->second.gain <= params_.frontier_gain ? cache_.erase(it) : std::next(it);
  if (chosen < 0) return none;
  std::vector<Vec2> path = search_.pathTo(m, map::FreeMask::Strict, cand[static_cast<std::size_t>(chosen)].cell);
  if (path.empty()) return none;
  path_ = std::move(path);
  path_.front() = robot;
  path_mode_ = "global";
  global_key_ = cand[static_cast<std::size_t>(chosen)].key;
  path_frames_ = 0;
  watch_.reset(robot);
  return Plan{path_, path_mode_};
}

}  // namespace hitmap::planners
