// `hitmap bench` (DESIGN 8): an experiment file's matrix of navigation runs, in parallel processes, resumable and
// shardable, into per-run folders and one OMPL benchmark log per (world, parameter set).
#include <unistd.h>

#include <climits>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "CliSupport.h"
#include "hitmap/bench/Experiment.h"
#include "hitmap/bench/RunMatrix.h"
#include "hitmap/bench/Sweep.h"
#include "hitmap/common/Error.h"

namespace hitmap::cli {

namespace {

const char* kBenchUsage =
    "usage: hitmap bench EXPERIMENT.yaml --out DIR [--jobs N] [--shard K/N] [--db FILE.db] [--dry-run]\n"
    "Runs the experiment's worlds x planners x seeds x grid as `hitmap navigate` episodes, --jobs at a time (default\n"
    "1), each into DIR/runs/<world>/<planner>/<parameters>/seed_<n>/ (summary.json, frames.csv, map.png, run.log,\n"
    "stdout.txt, stderr.txt). A run with a summary.json is finished and not run again: rerunning the same command\n"
    "resumes. A run that fails is recorded (termination error, with its message) and the sweep goes on.\n"
    "Each world x parameter set gets DIR/logs/<world>__<parameters>.log, an OMPL benchmark log with a block per\n"
    "planner, written when its runs have finished; --db loads them into an SQLite database with\n"
    "ompl_benchmark_statistics (Planner Arena's format).\n"
    "--shard K/N runs every N-th run from the K-th (1-based, in matrix order; DIR/matrix.json lists the shard of\n"
    "each run); shard logs are named <group>.shard-K-of-N.log and load into one database together.\n"
    "--dry-run checks the file and prints the matrix without running it.\n"
    "The experiment file format: experiments/README.md. On a terminal a progress bar, else one line per run.\n"
    "Exit 0 when the sweep finished (failed runs included), 2 for a bad experiment file or usage, 130 interrupted.\n";

volatile std::sig_atomic_t g_stop = 0;

void onSignal(int) { g_stop = 1; }

std::string selfExecutable() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) throw Error("bench: cannot find the hitmap executable (/proc/self/exe)");
  buf[n] = '\0';
  return buf;
}

void parseShard(const std::string& text, std::size_t& k, std::size_t& n) {
  unsigned long a = 0, b = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lu/%lu%c", &a, &b, &tail) != 2 || b < 1 || a < 1 || a > b)
    throw UsageError("--shard '" + text + "' is not K/N with 1 <= K <= N");
  k = a;
  n = b;
}

}  // namespace

int benchCommand(const std::vector<std::string>& argv) {
  const Args args(argv, {"--help", "--dry-run"});
  if (args.has("--help")) {
    std::cout << kBenchUsage;
    return 0;
  }
  args.requireKnown({"--out", "--jobs", "--shard", "--db", "--dry-run"});
  if (args.positionals().size() != 1) throw UsageError("expected one EXPERIMENT.yaml (hitmap bench --help)");
  const bench::Experiment experiment = bench::loadExperiment(args.positionals()[0]);
  const bench::RunMatrix matrix = bench::expandMatrix(experiment);
  const auto settings = bench::validateMatrix(experiment, matrix);

  bench::SweepOptions options;
  if (args.has("--shard")) parseShard(args.get("--shard"), options.shard, options.shards);
  if (args.has("--dry-run")) {
    for (const auto& r : matrix.runs) {
      if (!bench::inShard(r.index, options.shard, options.shards)) continue;
      std::cout << r.dir << ": hitmap navigate";
      for (const auto& a : r.args) std::cout << " " << a;
      std::cout << "\n";
    }
    printJson({{"experiment", experiment.name}, {"runs", matrix.runs.size()}, {"groups", matrix.groups.size()}});
    return 0;
  }
  options.out = args.require("--out");
  options.jobs = static_cast<int>(args.getInteger("--jobs", 1, 1));
  options.executable = selfExecutable();
  options.progress_bar = ::isatty(STDERR_FILENO) != 0;

  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: waitpid returns so the sweep sees the flag
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  const bench::SweepResult r = bench::runSweep(experiment, matrix, settings, options, &g_stop, std::cerr);
  nlohmann::json out = {{"experiment", experiment.name},
                        {"runs", r.runs},
                        {"shard", std::to_string(options.shard) + "/" + std::to_string(options.shards)},
                        {"in_shard", r.in_shard},
                        {"skipped", r.skipped},
                        {"ran", r.ran},
                        {"failed", r.failed},
                        {"interrupted", r.interrupted},
                        {"wall_time_s", r.wall_s},
                        {"logs", r.logs},
                        {"out", options.out}};
  if (args.has("--db") && !r.interrupted) {
    bench::buildDatabase(r.logs, args.get("--db"));
    out["db"] = args.get("--db");
  }
  printJson(out);
  return r.interrupted ? 130 : 0;
}

}  // namespace hitmap::cli
