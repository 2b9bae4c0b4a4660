#include "hitmap/planners/common/PathShaping.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/planners/common/PathGeometry.h"

namespace hitmap::planners {

void keepClearOfObstacles(const map::OccupancyGrid& in, int cells, map::OccupancyGrid& out) {
  if (cells < 0) throw Error("keepClearOfObstacles: cells must be >= 0");
  out = in;
  const map::WindowGrid& g = in.grid;
  const int s = g.size;
  if (cells == 0 || s <= 0 || in.free_optimistic.size() != g.cellCount()) return;
  // blocked: not free_optimistic, grown one 8-neighbourhood step per round.
  std::vector<std::uint8_t> blocked(g.cellCount()), grown;
  for (std::size_t i = 0; i < blocked.size(); ++i) blocked[i] = in.free_optimistic[i] ? 0 : 1;
  for (int round = 0; round < cells; ++round) {
    grown = blocked;
    for (int iy = 0; iy < s; ++iy)
      for (int ix = 0; ix < s; ++ix) {
        const std::size_t i = g.index(ix, iy);
        if (blocked[i]) continue;
        bool near = ix == 0 || iy == 0 || ix == s - 1 || iy == s - 1;
        for (int dy = -1; dy <= 1 && !near; ++dy)
          for (int dx = -1; dx <= 1 && !near; ++dx) near = blocked[g.index(ix + dx, iy + dy)] != 0;
        if (near) grown[i] = 1;
      }
    blocked.swap(grown);
  }
  for (std::size_t i = 0; i < blocked.size(); ++i)
    if (blocked[i]) out.free[i] = out.free_optimistic[i] = out.free_cautious[i] = 0;
}

void CornerRecovery::apply(const PlannerInput& in, std::vector<Vec2>& waypoints) {
  const Vec2 robot = in.T_O_B.translation();
  if (frames_left_ > 0) {
    if (in.last_control.status == ControlFeedback::Status::Reached || waypoints.empty()) {
      clear();
    } else {
      --frames_left_;
      leg_.front() = robot;
      waypoints = leg_;
      return;
    }
  }
  if (in.last_control.status != ControlFeedback::Status::Blocked || waypoints.size() < 3) return;
  for (std::size_t k = 1; k + 1 < waypoints.size(); ++k)
    if ((waypoints[k] - robot).norm() >= kMinLegM) {
      leg_.assign(waypoints.begin(), waypoints.begin() + static_cast<std::ptrdiff_t>(k) + 1);
      frames_left_ = kFrames;
      waypoints = leg_;
      return;
    }
}

BlockedSpots::BlockedSpots(const Params& p) : params_(p) {
  if (!std::isfinite(p.radius_m) || p.radius_m <= 0.0) throw Error("BlockedSpots: radius_m must be finite and > 0");
  if (p.hold_frames < 1) throw Error("BlockedSpots: hold_frames must be >= 1");
  if (!std::isfinite(p.robot_keep_m) || p.robot_keep_m < 0.0)
    throw Error("BlockedSpots: robot_keep_m must be finite and >= 0");
}

void bindParams(io::ParamTable& t, const std::string& prefix, BlockedSpots::Params& p) {
  HITMAP_PARAM(t, prefix, p, radius_m, "where the controller stopped the plan: the local map's cells this near that it "
               "does not show cautious-free become obstacles");
  HITMAP_PARAM(t, prefix, p, hold_frames, "frames such a spot lasts at most (it goes when the local map shows it free)");
  HITMAP_PARAM(t, prefix, p, robot_keep_m, "cells this near the robot are never blocked (its own cell never is)");
}

void BlockedSpots::update(std::uint32_t frame, const ControlFeedback& fb, const map::OccupancyGrid* local) {
  auto seenFree = [local](const Spot& s) {
    if (local == nullptr) return false;
    for (const Vec2& c : s.cells_O)
      if (!local->isFree(c, map::FreeMask::Cautious)) return false;
    return true;
  };
  spots_.erase(std::remove_if(spots_.begin(), spots_.end(),
                              [&](const Spot& s) { return frame >= s.until_frame || seenFree(s); }),
               spots_.end());

  if (fb.status != ControlFeedback::Status::Reached || !fb.cut || last_plan_.size() < 2 || local == nullptr) return;
  // The point radius_m / 2 on from the cut along the plan (from the plan's point nearest to the cut on).
  const PathPoint at = nearestOnPath(last_plan_, fb.cut_at_O);
  Vec2 p = fb.cut_at_O;
  double left = 0.5 * params_.radius_m;
  for (std::size_t i = at.segment; i + 1 < last_plan_.size() && left > 0.0; ++i) {
    const Vec2 d = last_plan_[i + 1] - p;
    const double l = d.norm();
    if (l <= left) {
      left -= l;
      p = last_plan_[i + 1];
    } else {
      p += d * (left / l);
      left = 0.0;
    }
  }
  if ((p - fb.cut_at_O).norm() < 0.25 * params_.radius_m) return;  // the plan ends at the cut: nothing to go round

  Spot spot;
  spot.center_O = p;
  spot.until_frame = frame + static_cast<std::uint32_t>(params_.hold_frames);
  const map::WindowGrid& g = local->grid;
  const double res = g.resolution_m, r2 = params_.radius_m * params_.radius_m;
  const int cx = static_cast<int>(std::floor((p.x() - g.origin_O.x()) / res));
  const int cy = static_cast<int>(std::floor((p.y() - g.origin_O.y()) / res));
  const int reach = static_cast<int>(std::ceil(params_.radius_m / res)) + 1;
  for (int iy = std::max(0, cy - reach); iy <= std::min(g.size - 1, cy + reach); ++iy)
    for (int ix = std::max(0, cx - reach); ix <= std::min(g.size - 1, cx + reach); ++ix) {
      const Vec2 c = g.cellCenter(ix, iy);
      if ((c - p).squaredNorm() <= r2 && !local->free_cautious[g.index(ix, iy)]) spot.cells_O.push_back(c);
    }
  if (spot.cells_O.empty()) return;
  for (Spot& s : spots_)
    if ((s.center_O - p).norm() < 0.5 * params_.radius_m) {  // the same place again
      s = std::move(spot);
      return;
    }
  spots_.push_back(std::move(spot));
}

void BlockedSpots::paint(map::OccupancyGrid& grid, const Vec2& robot_O) const {
  const map::WindowGrid& g = grid.grid;
  if (g.size <= 0 || grid.free.size() != g.cellCount() || grid.classes.size() != g.cellCount()) return;
  const double keep2 = params_.robot_keep_m * params_.robot_keep_m;
  int robot_ix = -1, robot_iy = -1;
  g.cellOf(robot_O, robot_ix, robot_iy);
  for (const Spot& s : spots_)
    for (const Vec2& c : s.cells_O) {
      int ix = 0, iy = 0;
      if ((c - robot_O).squaredNorm() <= keep2 || !g.cellOf(c, ix, iy) || (ix == robot_ix && iy == robot_iy)) continue;
      const std::size_t i = g.index(ix, iy);
      grid.free[i] = grid.free_optimistic[i] = grid.free_cautious[i] = 0;
      grid.classes[i] = map::CellClass::NonTraversable;
    }
}

const map::OccupancyGrid& BlockedSpots::applyTo(const map::OccupancyGrid& grid, const Vec2& robot_O) {
  if (spots_.empty()) return grid;
  painted_ = grid;
  paint(painted_, robot_O);
  return painted_;
}

}  // namespace hitmap::planners
