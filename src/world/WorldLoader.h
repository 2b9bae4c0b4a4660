#pragma once

#include <string>
#include <vector>

#include "hitmap/common/Options.h"
#include "hitmap/world/World.h"

namespace hitmap::world {

// Loads a world from a URI as the CLI takes it (DESIGN.md section 8):
//   scene:NAME[?k=v&...]           a procedural scene (makeScene)
//   PATH.world|PATH.sdf[?...]      Gazebo SDF through libsdformat (loadSdfWorld)
//   PATH.yaml[?...]                ROS map_server YAML + PGM/PNG (loadMapServerWorld)
//   PATH.map[?...]                 Moving AI grid map (loadMovingAiWorld)
//   PATH.pcd[?...]                 point cloud through PCL (loadPcdWorld)
//   PATH.bt[?...]                  OctoMap binary tree (loadOctomapWorld)
// Options every source takes: step_max (m, the robot's step limit for blocked/free counts).
// Unknown option keys, unreadable or malformed files throw hitmap::Error naming the file/line/key.
World loadWorld(const std::string& uri);

// Splits "path?a=1&b=2" into the path and its options (context = the path).
void splitUri(const std::string& uri, std::string& path, Options& options);

// --- One function per source. Each reads the options it knows; loadWorld() refuses the rest. ---------------
// Procedural scenes: bugtrap, lowwall, rooms, campus, forest, slopes, large. Options: seed, resolution and
// per-scene sizes (see Scenes.cpp). Each carries a default start/goal as queries()[0].
World makeScene(const std::string& name, const Options& options);
std::vector<std::string> sceneNames();

// Gazebo SDF. Options: model_path (':'-separated dirs for model://, searched before GAZEBO_MODEL_PATH,
// SDF_PATH, <world dir>/../models, <world dir>/models), resolution (default 0.05),
// strict (refuse meshes/unresolved includes instead of warning), margin (m around the geometry, default 0),
// ceiling (m; shapes entirely above it are skipped with a warning, default 2.0).
World loadSdfWorld(const std::string& path, const Options& options);

// map_server YAML. Options: wall_height (m, default 1.0), unknown (blocked|free, default blocked).
World loadMapServerWorld(const std::string& yaml_path, const Options& options);

// Moving AI .map. Options: cell_size (m per map cell, default 1.0), resolution (default cell_size),
// wall_height (default 1.0). If PATH.scen exists beside it its queries are NOT loaded; use loadMovingAiScenarios.
World loadMovingAiWorld(const std::string& path, const Options& options);
// Scenario lines of a .scen file as world start/goal pairs, for a map loaded with the given cell size.
// Throws if the file names a map size other than the world's.
std::vector<WorldQuery> loadMovingAiScenarios(const std::string& scen_path, const World& map_world,
                                              double cell_size_m);

// Point clouds. Options: resolution (default 0.1), ceiling (m above the local ground where points stop
// counting as obstacles, default 1.0), min_points (per cell for ground, default 1), ground_band (m, default
// 0.1), fill_holes (0 = off, else min non-void 8-neighbours, default 0), overhead_window (m, default 1.0;
// 0 = off); .pcd also drop_origin (default true: points at exactly (0, 0, 0), the no-return marker, are
// dropped). Algorithm: HeightFieldBuilder.h.
World loadPcdWorld(const std::string& path, const Options& options);
World loadOctomapWorld(const std::string& path, const Options& options);

}  // namespace hitmap::world
