#include "hitmap/planners/frontier/FrontierPlanner.h"

#include <cmath>
#include <limits>

#include "hitmap/common/Error.h"
#include "hitmap/common/Timer.h"

namespace hitmap::planners {

namespace {

void requireFinite(double v, bool positive, const char* field) {
  if (!std::isfinite(v) || (positive ? !(v > 0.0) : !(v >= 0.0)))
    throw Error(std::string("FrontierPlanner: ") + field + " must be finite and " + (positive ? "> 0" : ">= 0"));
}

}  // namespace

FrontierPlanner::FrontierPlanner(const Params& p) : params_(p), spots_(p.blocked) {
  requireFinite(p.potential_scale, false, "potential_scale");
  requireFinite(p.gain_scale, false, "gain_scale");
  if (p.potential_scale + p.gain_scale <= 0.0) throw Error("FrontierPlanner: potential_scale and gain_scale are both 0");
  requireFinite(p.min_frontier_size_m, false, "min_frontier_size_m");
  if (std::isnan(p.progress_timeout_s) || !(p.progress_timeout_s > 0.0))
    throw Error("FrontierPlanner: progress_timeout_s must be > 0 (inf: never)");
  requireFinite(p.blacklist_radius_m, false, "blacklist_radius_m");
  requireFinite(p.near_target_m, false, "near_target_m");
  requireFinite(p.stand_radius_m, false, "stand_radius_m");
  requireFinite(p.min_frontier_distance_m, false, "min_frontier_distance_m");
  requireFinite(p.start_radius_m, true, "start_radius_m");
  requireFinite(p.margin_m, false, "margin_m");
  if (p.grow_cells < 1 || p.grow_cells > 4096) throw Error("FrontierPlanner: grow_cells must be in 1..4096");
  if (p.clearance_cells < 0 || p.clearance_cells > 10) throw Error("FrontierPlanner: clearance_cells must be in 0..10");
  requireFinite(p.goal_radius_m, false, "goal_radius_m");
}

void bindParams(io::ParamTable& t, const std::string& prefix, FrontierPlanner::Params& p) {
  HITMAP_PARAM(t, prefix, p, potential_scale, "weight of the path distance to a frontier (explore_lite 3.0)");
  HITMAP_PARAM(t, prefix, p, gain_scale, "weight of a frontier's size in metres (explore_lite 1.0)");
  HITMAP_PARAM(t, prefix, p, min_frontier_size_m, "smaller frontiers (cells * resolution) are skipped");
  HITMAP_PARAM(t, prefix, p, progress_timeout_s, "blacklist a frontier after this long without progress (inf: never)",
               io::ParamTable::NonFinite::AllowInfinity);
  HITMAP_PARAM(t, prefix, p, blacklist_radius_m, "frontier cells this near a blacklisted target are skipped");
  HITMAP_PARAM(t, prefix, p, near_target_m, "the controller stopping this near the target blacklists it");
  HITMAP_PARAM(t, prefix, p, stand_radius_m,
               "the robot standing this near one point for progress_timeout_s blacklists its target (0: off)");
  HITMAP_PARAM(t, prefix, p, min_frontier_distance_m, "frontier cells nearer (path distance) are not candidates");
  HITMAP_PARAM(t, prefix, p, start_radius_m, "a start cell this near when the robot's own cell is not known free");
  HITMAP_PARAM(t, prefix, p, margin_m, "costmap window margin around the known area, the robot and the goal");
  HITMAP_PARAM(t, prefix, p, grow_cells, "the costmap window grows in steps of this many cells");
  HITMAP_PARAM(t, prefix, p, follow_corrections, "re-fuse the global map after loop corrections");
  HITMAP_PARAM(t, prefix, p, clearance_cells, "cells a path keeps off the inflated obstacles when it can (0: none)");
  HITMAP_PARAM(t, prefix, p, goal_radius_m, "a goal cell this near when the goal's own cell is not free");
  bindParams(t, prefix + ".blocked", p.blocked);
}

void FrontierPlanner::clear() {
  costmap_.reset();
  clear_ = {};
  recovery_.clear();
  spots_.clear();
  times_ = {};
  blacklist_.clear();
  target_.reset();
  stand_at_.reset();
  best_distance_m_ = last_progress_s_ = stand_since_s_ = 0.0;
}

std::size_t FrontierPlanner::memoryBytes() const {
  return (costmap_ ? costmap_->memoryBytes() : 0) + blacklist_.capacity() * sizeof(Vec2);
}

FrontierPlanner::Choice FrontierPlanner::chooseFrontier(const map::OccupancyGrid& map,
                                                        const frontier::FrontierResult& frontiers,
                                                        const std::vector<float>& dist_m,
                                                        const std::vector<Vec2>& blacklist, const Params& p) {
  Choice best;
  const map::WindowGrid& g = map.grid;
  if (dist_m.size() != g.cellCount()) return best;
  const double res = g.resolution_m;
  const double r2 = p.blacklist_radius_m * p.blacklist_radius_m;
  for (std::size_t c = 0; c < frontiers.clusters.size(); ++c) {
    const frontier::FrontierCluster& cl = frontiers.clusters[c];
    std::size_t count = 0;
    std::uint32_t nearest = 0;
    double nearest_d = std::numeric_limits<double>::infinity();
    for (const std::uint32_t* it = frontiers.cellsBegin(cl); it != frontiers.cellsEnd(cl); ++it) {
      const std::uint32_t i = *it;
      if (i >= dist_m.size()) continue;
      const double d = dist_m[i];
      if (!std::isfinite(d) || d < p.min_frontier_distance_m) continue;
      const Vec2 q = g.cellCenter(static_cast<int>(i % g.size), static_cast<int>(i / g.size));
      bool banned = false;
      for (const Vec2& b : blacklist)
        if ((q - b).squaredNorm() <= r2) {
          banned = true;
          break;
        }
      if (banned) continue;
      ++count;
      if (d < nearest_d) {
        nearest_d = d;
        nearest = i;
      }
    }
    const double size_m = static_cast<double>(count) * res;
    if (count == 0 || size_m < p.min_frontier_size_m) continue;
    const double cost = p.potential_scale * nearest_d - p.gain_scale * size_m;
    if (best.cluster < 0 || cost < best.cost) {
      best.cluster = static_cast<int>(c);
      best.cell = nearest;
      best.distance_m = nearest_d;
      best.size_m = size_m;
      best.cost = cost;
    }
  }
  return best;
}

Plan FrontierPlanner::step(const PlannerInput& in) {
  updateGlobalCostmap(costmap_, in, "FrontierPlanner", times_, [this](GlobalCostmap::Params& cp) {
    cp.margin_m = params_.margin_m;
    cp.grow_cells = params_.grow_cells;
    cp.follow_corrections = params_.follow_corrections;
    // The wave starts where the Dijkstra does: at the start the robot's cell is in the camera's blind zone.
    cp.frontiers.start_search_radius_m = params_.start_radius_m;
  });

  const Timer t;
  spots_.update(in.frame, in.last_control, in.map ? &in.map->occupancy() : nullptr);
  Plan plan = decide(in);
  if (!plan.waypoints_O.empty()) recovery_.apply(in, plan.waypoints_O);
  else recovery_.clear();
  spots_.remember(plan.waypoints_O);
  times_.plan_ms = t.elapsedMs();
  return plan;
}

Plan FrontierPlanner::decide(const PlannerInput& in) {
  Plan plan;
  plan.mode = "none";
  const Vec2 robot = in.T_O_B.translation();
  const map::OccupancyGrid& occ = spots_.applyTo(costmap_->occupancy(), robot);

  // The controller stopped near the last target (at a cut plan's end, or blocked): going there did not clear it.
  if (target_) {
    const ControlFeedback& fb = in.last_control;
    const bool stopped_near =
        (fb.status == ControlFeedback::Status::Reached &&
         ((fb.cut ? fb.cut_at_O : robot) - *target_).norm() <= params_.near_target_m) ||
        (fb.status == ControlFeedback::Status::Blocked && (robot - *target_).norm() <= params_.near_target_m);
    if (stopped_near && !recovery_.active()) {
      blacklist_.push_back(*target_);
      target_.reset();
    }
  }
  // Standing in one place, whichever targets the choice alternates between.
  if (params_.stand_radius_m > 0.0) {
    if (!stand_at_ || (robot - *stand_at_).norm() > params_.stand_radius_m) {
      stand_at_ = robot;
      stand_since_s_ = in.time_s;
    } else if (target_ && in.time_s - stand_since_s_ > params_.progress_timeout_s) {
      blacklist_.push_back(*target_);
      target_.reset();
      stand_since_s_ = in.time_s;
    }
  }

  // Paths clear of the inflated obstacles by clearance_cells first, on the costmap itself when there are none.
  const map::OccupancyGrid* maps[2] = {nullptr, &occ};
  if (params_.clearance_cells > 0) {
    keepClearOfObstacles(occ, params_.clearance_cells, clear_);
    maps[0] = &clear_;
  }
  const double res = occ.grid.resolution_m;
  for (const map::OccupancyGrid* m : maps) {
    if (m == nullptr || !search_.distances(*m, map::FreeMask::Strict, robot, params_.start_radius_m)) continue;
    const std::vector<float>& dist = search_.distanceField();

    // The goal through known free space (its cell, or the nearest free one within goal_radius_m).
    const std::int64_t goal_at =
        GridSearch::cellOrNearestFree(*m, map::FreeMask::Strict, in.goal_O, params_.goal_radius_m);
    if (goal_at >= 0) {
      const std::uint32_t goal_cell = static_cast<std::uint32_t>(goal_at);
      if (std::isfinite(dist[goal_cell])) {
        plan.waypoints_O = search_.pathTo(*m, map::FreeMask::Strict, goal_cell);
        if (!plan.waypoints_O.empty()) {
          plan.waypoints_O.push_back(in.goal_O);
          plan.mode = "goal";
          target_.reset();
          return plan;
        }
      }
    }

    // At most a few rounds: a progress timeout blacklists the choice, an empty choice forgets the blacklist once
    // (on the costmap itself).
    Choice choice;
    bool forgot = false;
    for (int round = 0; round < 4; ++round) {
      choice = chooseFrontier(*m, costmap_->frontiers(), dist, blacklist_, params_);
      if (choice.cluster < 0) {
        if (m != &occ || blacklist_.empty() || forgot) break;
        blacklist_.clear();
        forgot = true;
        continue;
      }
      const Vec2 q = m->grid.cellCenter(static_cast<int>(choice.cell % m->grid.size),
                                        static_cast<int>(choice.cell / m->grid.size));
      if (!target_ || (q - *target_).norm() > params_.blacklist_radius_m) {
        // A new target: progress is measured from here.
        best_distance_m_ = choice.distance_m;
        last_progress_s_ = in.time_s;
      } else if (choice.distance_m < best_distance_m_ - 0.5 * res) {
        best_distance_m_ = choice.distance_m;
        last_progress_s_ = in.time_s;
      } else if (in.time_s - last_progress_s_ > params_.progress_timeout_s) {
        blacklist_.push_back(q);
        target_.reset();
        choice = Choice{};
        continue;
      }
      target_ = q;
      break;
    }
    if (choice.cluster < 0) continue;
    plan.waypoints_O = search_.pathTo(*m, map::FreeMask::Strict, choice.cell);
    if (plan.waypoints_O.empty()) continue;
    plan.mode = "explore";
    return plan;
  }
  target_.reset();
  return plan;
}

}  // namespace hitmap::planners
