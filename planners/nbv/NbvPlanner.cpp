#include "hitmap/planners/nbv/NbvPlanner.h"

#include <cmath>

#include "hitmap/common/Error.h"
#include "hitmap/common/Timer.h"

namespace hitmap::planners {

ViewGainParams viewGainParams(double range_m, double min_range_m, double hfov_deg) {
  ViewGainParams v;
  v.range_m = range_m;
  v.min_range_m = min_range_m;
  v.hfov_rad = hfov_deg * M_PI / 180.0;
  return v;
}

NbvPlanner::NbvPlanner(const Params& p)
    : params_(p), view_(viewGainParams(p.range_m, p.min_range_m, p.hfov_deg)), rng_(p.seed) {
  auto bad = [](const char* what) { throw Error(std::string("NbvPlanner: ") + what); };
  if (p.min_nodes < 1 || p.max_nodes < p.min_nodes) bad("min_nodes must be >= 1 and max_nodes >= min_nodes");
  if (p.max_samples < 1) bad("max_samples must be >= 1");
  if (!(p.extension_m > 0.0) || !std::isfinite(p.extension_m)) bad("extension_m must be finite and > 0");
  if (!(p.overshoot_m >= 0.0) || !std::isfinite(p.overshoot_m)) bad("overshoot_m must be finite and >= 0");
  if (!(p.sample_radius_m > 0.0) || !std::isfinite(p.sample_radius_m)) bad("sample_radius_m must be finite and > 0");
  if (!(p.lambda >= 0.0) || !std::isfinite(p.lambda)) bad("lambda must be finite and >= 0");
  if (!std::isfinite(p.zero_gain)) bad("zero_gain must be finite");
  if (!(p.reach_tolerance_m > 0.0) || !(p.start_radius_m > 0.0)) bad("reach_tolerance_m and start_radius_m must be > 0");
  if (p.stall_frames < 1) bad("stall_frames must be >= 1");
  if (p.goal_check_frames < 1) bad("goal_check_frames must be >= 1");
  if (p.max_edge_frames < 1) bad("max_edge_frames must be >= 1");
  checkViewGainParams(view_, "NbvPlanner");
}

void bindParams(io::ParamTable& t, const std::string& prefix, NbvPlanner::Params& p) {
  HITMAP_PARAM(t, prefix, p, seed, "seed of the planner's own random numbers (the tree's samples; navigate: --seed unless set)");
  HITMAP_PARAM(t, prefix, p, min_nodes, "the tree grows to at least this many nodes (NBVP initial_iterations)");
  HITMAP_PARAM(t, prefix, p, max_nodes, "and at most this many while no gain is found (NBVP cutoff_iterations)");
  HITMAP_PARAM(t, prefix, p, max_samples, "sampling attempts per planning step");
  HITMAP_PARAM(t, prefix, p, extension_m, "longest tree edge (NBVP extension_range)");
  HITMAP_PARAM(t, prefix, p, overshoot_m, "an edge must be free this far past its end");
  HITMAP_PARAM(t, prefix, p, sample_radius_m, "samples are drawn in a disc of this radius around the robot");
  HITMAP_PARAM(t, prefix, p, lambda, "score = sum of gain * exp(-lambda * path length) (NBVP degressive_coeff)");
  HITMAP_PARAM(t, prefix, p, zero_gain, "a branch score above this many cells is a gain found");
  HITMAP_PARAM(t, prefix, p, range_m, "view gain: sensor range");
  HITMAP_PARAM(t, prefix, p, min_range_m, "view gain: sensor minimum range");
  HITMAP_PARAM(t, prefix, p, hfov_deg, "view gain: horizontal field of view (degrees)");
  HITMAP_PARAM(t, prefix, p, reach_tolerance_m, "an executed edge's end counts as reached this near");
  HITMAP_PARAM(t, prefix, p, max_edge_frames, "re-plan after this many frames on one edge");
  HITMAP_PARAM(t, prefix, p, start_radius_m, "how far the root's free cell may be from the robot");
  HITMAP_PARAM(t, prefix, p, stall_frames, "a path is given up when the robot stays within 0.3 m this many frames");
  HITMAP_PARAM(t, prefix, p, goal_check_frames, "check the goal's reachability every this many frames while following a path");
  HITMAP_PARAM(t, prefix, p, history, "previous roots kept for going back when no gain is found");
}

void NbvPlanner::clear() {
  rng_ = Rng(params_.seed);
  costmap_.reset();
  tree_ = ViewTree();
  kept_.clear();
  history_.clear();
  path_.clear();
  edge_frames_ = 0;
  goal_check_.reset();
  times_ = {};
}

std::size_t NbvPlanner::memoryBytes() const {
  return (costmap_ ? costmap_->memoryBytes() : 0) + tree_.memoryBytes() +
         (kept_.capacity() + history_.capacity()) * sizeof(Vec2);
}

Plan NbvPlanner::step(const PlannerInput& in) {
  updateGlobalCostmap(costmap_, in, "NbvPlanner", times_);
  const Timer t;
  Plan plan = decide(costmap_->occupancy(), in.T_O_B, in.goal_O, in.last_control);
  times_.plan_ms = t.elapsedMs();
  return plan;
}

Plan NbvPlanner::decide(const map::OccupancyGrid& m, const Pose2& T_O_B, const Vec2& goal, const ControlFeedback& last) {
  const Vec2 robot = T_O_B.translation();
  auto to_goal = goal_check_.pathToGoal(search_, m, robot, goal, params_.start_radius_m, !path_.empty(),
                                        params_.goal_check_frames);
  if (!to_goal.empty()) {
    path_.clear();
    kept_.clear();
    return Plan{std::move(to_goal), "goal"};
  }
  if (!path_.empty()) {
    ++edge_frames_;
    const bool stalled = watch_.stalled(robot, 0.3, params_.stall_frames);
    if (!stalled && !executionDone(m, map::FreeMask::Strict, robot, path_, last, edge_frames_, params_.max_edge_frames,
                                   params_.reach_tolerance_m)) {
      path_.front() = robot;
      return Plan{path_, target_mode_};
    }
    path_.clear();
  }
  return replan(m, robot);
}

Plan NbvPlanner::replan(const map::OccupancyGrid& m, const Vec2& robot) {
  Plan none{{}, "none"};
  Vec2 check;
  if (!rootCheckPoint(m, map::FreeMask::Strict, robot, params_.start_radius_m, check)) return none;
  tree_.reset(robot, check);
  auto addNode = [&](int parent, const Vec2& p) {
    if (!tree_.edgeFree(m, map::FreeMask::Strict, parent, p, params_.overshoot_m)) return -1;
    const ViewTree::Node& par = tree_[static_cast<std::size_t>(parent)];
    ViewTree::Node n;
    n.p_O = p;
    n.parent = parent;
    const Vec2 d = p - par.p_O;
    n.yaw_rad = std::atan2(d.y(), d.x());
    n.cost_m = par.cost_m + d.norm();
    n.gain = viewGain(m, p, n.yaw_rad, view_);
    n.score = par.score + n.gain * std::exp(-params_.lambda * n.cost_m);
    return tree_.add(n);
  };
  const int best = growTree(tree_, rng_, m, robot, kept_, growth(), addNode);

  if (best < 0 || tree_[static_cast<std::size_t>(best)].score <= params_.zero_gain) {
    // No gain: back to a previous root (NBVP's history), else turn on the spot.
    while (!history_.empty()) {
      const Vec2 h = history_.back();
      history_.pop_back();
      if ((h - robot).norm() <= params_.reach_tolerance_m) continue;
      auto path = search_.shortestPath(m, map::FreeMask::Strict, robot, h, params_.start_radius_m);
      if (path.empty()) continue;
      path_ = std::move(path);
      path_.front() = robot;
      target_mode_ = "back";
      edge_frames_ = 0;
      watch_.reset(robot);
      return Plan{path_, "back"};
    }
    return none;
  }
  path_ = takeFirstEdge(tree_, best, robot, kept_);
  if (history_.empty() || (history_.back() - robot).norm() > params_.reach_tolerance_m) {
    history_.push_back(robot);
    if (history_.size() > params_.history) history_.erase(history_.begin());
  }
  target_mode_ = "explore";
  edge_frames_ = 0;
  watch_.reset(robot);
  return Plan{path_, "explore"};
}

}  // namespace hitmap::planners
