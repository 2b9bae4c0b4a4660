#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "hitmap/bench/Experiment.h"

namespace hitmap::bench {

using Assignments = std::vector<std::pair<std::string, std::string>>;

// One episode of the matrix: `hitmap navigate` with args, into dir.
struct BenchRun {
  std::size_t index = 0;    // position in the matrix (the order shards are dealt from)
  std::size_t world = 0;    // Experiment::worlds
  std::size_t planner = 0;  // Experiment::planners
  std::uint64_t seed = 1;
  std::string world_uri;    // with the grid's world.* values as URI parameters
  Assignments grid;         // the grid values this run takes (the ones that belong to its planner)
  std::string dir;          // relative to the output folder: runs/<world>/<label>/<parameters>/seed_<n>
  std::vector<std::string> args;  // navigate's arguments after "navigate", without --out
};

// One OMPL benchmark log: a world and one combination of the grid's values, a block per planner.
struct BenchGroup {
  std::size_t world = 0;
  Assignments parameters;   // every grid key with its value here (empty without a grid)
  std::string id;           // "<world id>__<parameters>" : the log's file name without .log
  std::string parameter_text;  // "hitmap.w_d=0.5,hitmap.w_l=0.2" or "default"
  std::vector<std::vector<std::size_t>> runs;  // per planner: indices into RunMatrix::runs, seed order
};

struct RunMatrix {
  std::vector<BenchRun> runs;      // each distinct episode once (a baseline shared by parameter sets is one run)
  std::vector<BenchGroup> groups;
};

// Expands worlds x grid combinations x planners x seeds. A grid or set key belongs to a planner when its first
// segment is that planner's group (plannerGroup); such keys do not multiply the other planners' runs.
// Throws hitmap::Error (FILE:LINE) for a planner-specific key that no planner of the experiment has.
RunMatrix expandMatrix(const Experiment& e);

// What validation resolved for a run: the planner's settings as its log block lists them (the same text navigate
// writes into run.log) and the episode's limits.
struct RunSettings {
  Assignments planner;
  int max_frames = 0;
  double frame_period_s = 0.0;
};

// Checks what a run would refuse, before any run starts: planner names, every parameter key and value for every
// planner and grid combination (as navigate's table takes them), and that each world loads and has a start and
// goal. Throws hitmap::Error "FILE:LINE: ..." naming the entry. Returns the settings of each run.
std::vector<RunSettings> validateMatrix(const Experiment& e, const RunMatrix& m);

// Whether run index belongs to shard k of n (1-based k): runs are dealt round-robin in matrix order.
inline bool inShard(std::size_t index, std::size_t k, std::size_t n) { return index % n == k - 1; }

}  // namespace hitmap::bench
