#pragma once

#include <csignal>
#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#include "hitmap/bench/Experiment.h"
#include "hitmap/bench/RunMatrix.h"

namespace hitmap::bench {

struct SweepOptions {
  std::string out;              // output folder
  std::string executable;       // the hitmap binary the runs call (`EXECUTABLE navigate ...`)
  int jobs = 1;                 // runs at once
  std::size_t shard = 1, shards = 1;  // this is shard `shard` of `shards` (1-based)
  bool progress_bar = false;    // a one-line bar (a terminal) instead of a line per finished run
};

struct SweepResult {
  std::size_t runs = 0;         // in the whole matrix
  std::size_t in_shard = 0;
  std::size_t skipped = 0;      // finished before (resume)
  std::size_t ran = 0;          // in this call
  std::size_t failed = 0;       // of all in the shard: termination error
  bool interrupted = false;
  std::vector<std::string> logs;  // written (complete groups)
  double wall_s = 0.0;
};

// Runs the shard's part of the matrix (DESIGN 8 `hitmap bench`):
// - each run is `EXECUTABLE navigate ARGS --out OUT/<run dir>` in its own process, `jobs` at a time, its stdout
//   and stderr kept in the run folder with the command (command.txt); a run whose folder holds a summary.json is
//   finished and not run again; a folder whose command.txt differs (the file changed) is refused (hitmap::Error);
// - a run that fails without writing its summary (bad input, a crash, a kill) gets one written here with
//   termination error and the message (the last line of its stderr, or the signal), and the sweep goes on;
// - every group (world x parameter set) whose runs in this shard have all finished gets its OMPL benchmark log,
//   OUT/logs/<group id>.log (with shards: <group id>.shard-K-of-N.log), written atomically: a planner block per
//   planner label, the runs in seed order, their progress rows; experiment properties experiment, world,
//   world_id, profile, parameter_set, shard, max_frames, frame_period_s and one param_<key> per grid key;
// - `stop` (set by a signal handler) stops starting runs; running ones are signalled and their runs left
//   unfinished; logs of complete groups are still written.
// `settings` are validateMatrix()'s, per run. Progress goes to `progress` (stderr).
SweepResult runSweep(const Experiment& e, const RunMatrix& m, const std::vector<RunSettings>& settings,
                     const SweepOptions& options, volatile std::sig_atomic_t* stop, std::ostream& progress);

// Loads ompl_benchmark_statistics (found on PATH) with the logs into database (built beside it, then renamed:
// an existing file is replaced whole). Throws hitmap::Error with the tool's last output line on failure.
void buildDatabase(const std::vector<std::string>& logs, const std::string& database);

}  // namespace hitmap::bench
