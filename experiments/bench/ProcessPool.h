#pragma once

#include <sys/types.h>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "hitmap/common/Timer.h"

namespace hitmap::bench {

// Runs commands as child processes, at most `jobs` at a time: each run of a sweep in its own process, so a run
// that crashes (or is killed) takes nothing else with it. Children inherit the environment and the process
// group; stdin is /dev/null, stdout and stderr go to the files a job names.
class ProcessPool {
 public:
  struct Job {
    std::size_t id = 0;
    std::vector<std::string> argv;  // argv[0] is the executable's path
    std::string stdout_path, stderr_path;
  };
  struct Finished {
    std::size_t id = 0;
    int exit_code = -1;  // -1 when killed by a signal
    int signal = 0;      // the signal that ended it, or 0
    double wall_s = 0.0;
  };

  explicit ProcessPool(int jobs);
  ~ProcessPool();  // terminates children still running (SIGTERM), then reaps them
  ProcessPool(const ProcessPool&) = delete;
  ProcessPool& operator=(const ProcessPool&) = delete;

  bool full() const { return static_cast<int>(running_.size()) >= jobs_; }
  bool idle() const { return running_.empty(); }
  std::size_t running() const { return running_.size(); }

  // Starts a job; throws hitmap::Error naming the executable or file when it cannot.
  void start(const Job& job);
  // Blocks until one child ends. Returns false (and leaves `done` alone) when interrupted by a signal before
  // any ended, so the caller can look at its stop flag; never call it while idle().
  bool waitOne(Finished& done);
  // Sends sig to every running child.
  void signalAll(int sig);

 private:
  struct Child {
    std::size_t id;
    Timer wall;
  };
  int jobs_;
  std::map<pid_t, Child> running_;
};

}  // namespace hitmap::bench
