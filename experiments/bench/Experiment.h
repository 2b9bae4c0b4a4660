#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hitmap::bench {

// An experiment file for `hitmap bench` (DESIGN 8, issue 6): worlds x planners x seeds x a parameter grid.
//
//   name: paper_bugtrap            # required: names the logs and the database's experiments
//   description: text              # optional, copied into each log's setup
//   profile: sim                   # sim | real (the paper's Table I), default sim
//   max_frames: 1500               # optional episode limit
//   seeds: [1, 2, 3]               # a list, or {first: 1, count: 10}; default [1]
//   config: [extra.yaml]           # optional config files (paths relative to this file), applied in order
//   set: {map.roadmap.sample_interval_m: 0.3}   # parameters for every run (after the config files)
//   worlds:
//     - scene:bugtrap              # a URI: the world's default start and goal
//     - {world: scene:rooms?seed=2, name: rooms2, start: [1, 1, 0], goal: [9, 9]}
//     - {world: scene:campus, via: [[20.5, 2], [20.5, 23.5]]}  # a patrol: the waypoints, then the goal
//     - {world: maps/maze.map, scen: maps/maze.map.scen, queries: [0, 4]}   # or {first: 0, count: 5}
//   planners:
//     - hitmap                     # a registered name or ompl:<Name>
//     - {name: hitmap, label: hitmap_nocheck, set: {map.topology.loop_check.enabled: false}}
//   grid:                          # the cartesian product of these values, in the order written
//     hitmap.w_d: [0.2, 0.5, 0.8]
//     world.size_m: [50, 100]      # `world.` keys become URI parameters (scene:large?size_m=50)
//
// A grid key belongs to the planners whose parameter group it starts with (hitmap.*: the hitmap planner and its
// labels; ompl_rrt.*: ompl:RRT); others (map.*, episode.*, world.*) to every planner. A planner a key does not
// belong to runs once for all of that key's values: its run is shared by the logs of those parameter sets.
// Relative file paths (worlds, scen, config) are relative to the experiment file's folder.
struct WorldEntry {
  std::string uri;     // without grid parameters
  std::string id;      // a folder/file name: the given name, or one made from the URI (and query)
  std::optional<std::vector<double>> start;  // x, y[, yaw]
  std::optional<std::vector<double>> goal;   // x, y
  std::vector<std::vector<double>> via;      // a patrol's waypoints (x, y each) before the goal
  std::string scen;    // a Moving AI scenario file, with query
  int query = -1;
  int line = 0;        // in the experiment file, for messages
};

struct PlannerEntry {
  std::string name;    // registry name
  std::string label;   // the block's name in the logs (exploration_<label>) and the run folders'
  std::vector<std::pair<std::string, std::string>> sets;  // key, value
  int line = 0;
};

struct GridAxis {
  std::string key;
  std::vector<std::string> values;  // as written (scalars)
  int line = 0;
};

struct Experiment {
  std::string file;    // as given
  std::string name;
  std::string description;
  std::string profile = "sim";
  std::optional<int> max_frames;
  std::vector<std::uint64_t> seeds{1};
  std::vector<std::string> config_files;  // resolved
  std::vector<std::pair<std::string, std::string>> sets;
  std::vector<int> set_lines;  // the line of each of sets, for messages
  std::vector<WorldEntry> worlds;
  std::vector<PlannerEntry> planners;
  std::vector<GridAxis> grid;
};

// Reads and checks the file's structure: every key known, types right, lists non-empty, labels unique, names
// that can be folder names. Throws hitmap::Error "FILE:LINE: what" (naming the key). Whether planner names and
// parameter keys exist is for validateExperiment (it needs the registry).
Experiment loadExperiment(const std::string& path);

// A planner's parameter group ("hitmap", "ompl_rrt"): the first segment of the keys that belong to it only.
std::string plannerGroup(const PlannerEntry& p);

// Text as a file or folder name: every character outside [A-Za-z0-9._=+-] becomes '_' (labels, world ids and
// parameter assignments in run folders all go through it).
std::string fileSafe(const std::string& text);

}  // namespace hitmap::bench
