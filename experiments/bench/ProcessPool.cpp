#include "hitmap/bench/ProcessPool.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <csignal>
#include <cstring>

#include "hitmap/common/Error.h"

extern char** environ;

namespace hitmap::bench {

ProcessPool::ProcessPool(int jobs) : jobs_(jobs) {
  if (jobs < 1) throw Error("ProcessPool: jobs must be >= 1 (got " + std::to_string(jobs) + ")");
}

ProcessPool::~ProcessPool() {
  signalAll(SIGTERM);
  for (const auto& child : running_) {
    int status = 0;
    while (::waitpid(child.first, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

void ProcessPool::start(const Job& job) {
  if (job.argv.empty()) throw Error("ProcessPool: a job without a command");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, job.stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, job.stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  for (const auto& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error(job.argv[0] + ": cannot start (" + std::strerror(rc) + ")");
  running_.emplace(pid, Child{job.id, Timer()});
}

bool ProcessPool::waitOne(Finished& done) {
  while (true) {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) return false;
      throw Error(std::string("ProcessPool: waitpid failed (") + std::strerror(errno) + ")");
    }
    const auto it = running_.find(pid);
    if (it == running_.end()) continue;  // not ours
    done.id = it->second.id;
    done.wall_s = it->second.wall.elapsedMs() / 1000.0;
    done.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    done.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    running_.erase(it);
    return true;
  }
}

void ProcessPool::signalAll(int sig) {
  for (const auto& child : running_) ::kill(child.first, sig);
}

}  // namespace hitmap::bench
