#pragma once

// The controller tests' map and their frame-by-frame drive of a local controller on exact arcs over it.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Types.h"
#include "hitmap/map/OccupancyGrid.h"
#include "hitmap/planners/controller/LocalController.h"
#include "hitmap/planners/controller/PurePursuitController.h"
#include "support/OccupancyMaps.h"

namespace hitmap::test {

// A window [-2.5, 4.5)^2 m in O at 0.1 m (robot radius 0.2 m, Unknown cells hidden); classOf(gx, gy) on global cells.
template <typename F>
map::OccupancyGrid controllerWindow(F classOf) {
  return makeMap(70, 0.1, Vec2i(-25, -25), classOf);
}

struct ControllerDrive {
  std::vector<Pose2> poses;  // the start, then the pose after each frame
  planners::LocalController::Status last = planners::LocalController::Status::NoPath;
  bool cut = false;  // the last command's path was cut before space the map cannot vouch for
  Vec2 cut_at = Vec2::Zero();
  int frames = 0;
};

// Runs `c` in frame_s frames until it reports Reached (or max_frames); every command within the speed limits.
inline ControllerDrive drive(const planners::LocalController& c, Pose2 pose, const std::vector<Vec2>& path,
                             const map::OccupancyGrid& map, int max_frames, double max_linear_mps,
                             double max_angular_rps, double frame_s) {
  ControllerDrive d;
  d.poses.push_back(pose);
  for (; d.frames < max_frames; ++d.frames) {
    const auto cmd = c.compute(pose, path, map);
    d.last = cmd.status;
    d.cut = cmd.cut;
    d.cut_at = cmd.cut_at_O;
    if (cmd.status == planners::LocalController::Status::Reached) break;
    EXPECT_LE(std::abs(cmd.v_mps), max_linear_mps + 1e-12);
    EXPECT_LE(std::abs(cmd.w_rps), max_angular_rps + 1e-12);
    pose = planners::driveArc(pose, cmd.v_mps, cmd.w_rps, frame_s);
    d.poses.push_back(pose);
  }
  return d;
}

}  // namespace hitmap::test
