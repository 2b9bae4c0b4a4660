#pragma once

#include <string>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Types.h"
#include "hitmap/hitmap/HiTMap.h"
#include "hitmap/io/TopDownCanvas.h"
#include "hitmap/world/World.h"

namespace hitmap::navigation {

// What one episode's picture shows beside the ground truth (the paper's Fig. 1 and 5).
struct EpisodeDrawing {
  std::vector<Pose2> trajectory_W;  // true poses, the start first
  Vec2 start_W = Vec2::Zero();
  Vec2 goal_W = Vec2::Zero();
  std::vector<Vec2> plan_O;         // the last plan's waypoints, if any
  std::string title, subtitle;
};

// Paints the episode over the ground truth: the local map's known cells (traversable light green, obstacles
// dark red, free space of the inflated map lighter), the topology (every submap's vertices and edges, the
// anchors and the submap edges between them), the local area's frontier nodes (blue), the live roadmap's
// edges (dark green), the driven path (black), the last plan (magenta), start and goal. The robot's frame O
// is drawn as W: the picture is true to the map the robot holds, so drift shows as a shifted map.
void drawEpisode(const world::World& world, HiTMap& map, const EpisodeDrawing& drawing, io::TopDownCanvas& canvas);

// drawEpisode() on a canvas over the world's bounds, written as a PNG (atomically).
void writeEpisodePng(const world::World& world, HiTMap& map, const EpisodeDrawing& drawing, const std::string& path,
                     double pixels_per_m = 40.0);

// A map picture of a baseline run: the ground truth, an occupancy grid the planner holds (any window), the
// path and the plan. For planners that keep their own global map.
void drawOccupancy(const map::OccupancyGrid& grid, io::TopDownCanvas& canvas);
void drawPathAndEnds(const EpisodeDrawing& drawing, io::TopDownCanvas& canvas);

}  // namespace hitmap::navigation
