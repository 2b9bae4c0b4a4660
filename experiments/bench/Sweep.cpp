#include "hitmap/bench/Sweep.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "hitmap/bench/ProcessPool.h"
#include "hitmap/common/Error.h"
#include "hitmap/common/Timer.h"
#include "hitmap/io/AtomicFile.h"
#include "hitmap/navigation/BenchmarkLog.h"

namespace hitmap::bench {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string lastLine(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

// The summary of a finished run, or null when the run has not finished (or its summary is unreadable: then it is
// run again).
json readSummary(const fs::path& dir) {
  const fs::path p = dir / "summary.json";
  if (!fs::is_regular_file(p)) return nullptr;
  try {
    return json::parse(readFile(p));
  } catch (const json::exception&) {
    return nullptr;
  }
}

std::string duration(double s) {
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof(buf), "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(std::fmod(s, 3600) / 60));
  else if (s >= 60)
    std::snprintf(buf, sizeof(buf), "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(std::fmod(s, 60)));
  else
    std::snprintf(buf, sizeof(buf), "%.0fs", s);
  return buf;
}

bool isNumber(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0' && std::isfinite(v);
}

// "param_hitmap_w_d": a grid key as an experiments column name.
std::string columnName(const std::string& key) {
  std::string s = "param_" + key;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

// The log of one group from the finished runs of this shard.
class GroupLog {
 public:
  GroupLog(const Experiment& e, const RunMatrix& m, const std::vector<RunSettings>& settings, const SweepOptions& o)
      : e_(e), m_(m), settings_(settings), o_(o) {}

  std::string path(const BenchGroup& g) const {
    std::string name = g.id;
    if (o_.shards > 1) name += ".shard-" + std::to_string(o_.shard) + "-of-" + std::to_string(o_.shards);
    return (fs::path(o_.out) / "logs" / (name + ".log")).string();
  }

  void write(const BenchGroup& g) const {
    navigation::LogExperiment log;
    const WorldEntry& world = e_.worlds[g.world];
    log.name = e_.name + ":" + g.id;
    std::string uri = world.uri;
    RunSettings limits;
    double total_s = 0.0;
    for (std::size_t p = 0; p < e_.planners.size(); ++p) {
      navigation::LogPlanner block;
      block.name = "exploration_" + e_.planners[p].label;
      block.progress_names = navigation::progressNames();
      for (const std::size_t i : g.runs[p]) {
        if (!inShard(i, o_.shard, o_.shards)) continue;
        const BenchRun& r = m_.runs[i];
        block.settings = settings_[i].planner;
        limits = settings_[i];
        if (r.world_uri != world.uri) uri = r.world_uri;
        const fs::path dir = fs::path(o_.out) / r.dir;
        const json summary = readSummary(dir);
        if (summary.is_null()) throw Error(dir.string() + ": the run has not finished");
        if (summary.contains("wall_time_s") && summary["wall_time_s"].is_number())
          total_s += summary["wall_time_s"].get<double>();
        navigation::LogRun run;
        run.columns = navigation::runColumns(summary);
        // The progress rows from the run's own log (a run that failed before writing one has none). The log was
        // written before the summary, so it is whole; one that does not parse is reported, not fatal.
        const fs::path run_log = dir / "run.log";
        if (fs::is_regular_file(run_log)) {
          try {
            const auto parsed = navigation::parseBenchmarkLog(readFile(run_log), run_log.string());
            if (!parsed.planners.empty() && !parsed.planners.front().runs.empty() &&
                parsed.planners.front().progress_names == block.progress_names)
              run.progress = parsed.planners.front().runs.front().progress;
          } catch (const Error& err) {
            warnings_.push_back(err.what());
          }
        }
        block.runs.push_back(std::move(run));
      }
      if (!block.runs.empty()) log.planners.push_back(std::move(block));
    }
    log.properties = {{"experiment TEXT", e_.name},
                      {"world TEXT", uri},
                      {"world_id TEXT", world.id},
                      {"profile TEXT", e_.profile},
                      {"parameter_set TEXT", g.parameter_text},
                      {"shard TEXT", std::to_string(o_.shard) + "/" + std::to_string(o_.shards)},
                      {"max_frames INTEGER", std::to_string(limits.max_frames)},
                      {"frame_period_s REAL", formatNumber(limits.frame_period_s)}};
    for (const auto& [key, value] : g.parameters) {
      bool numeric = true;
      for (const auto& axis : e_.grid)
        if (axis.key == key)
          for (const auto& v : axis.values) numeric = numeric && isNumber(v);
      log.properties.push_back({columnName(key) + (numeric ? " REAL" : " TEXT"), value});
    }
    std::string seeds;
    for (const auto s : e_.seeds) seeds += (seeds.empty() ? "" : "+") + std::to_string(s);
    log.seed = seeds;
    log.time_limit_s = limits.max_frames * limits.frame_period_s;  // simulated
    log.total_time_s = total_s;
    std::ostringstream setup;
    setup << "hitmap bench " << e_.file << " (experiment " << e_.name << ")\n";
    if (!e_.description.empty()) setup << e_.description << "\n";
    setup << "world = " << uri << "\nparameters = " << g.parameter_text << "\nseeds = " << seeds << "\n";
    log.setup = setup.str();
    io::writeFileAtomically(path(g), navigation::formatBenchmarkLog(log));
  }

 private:
  const Experiment& e_;
  const RunMatrix& m_;
  const std::vector<RunSettings>& settings_;
  const SweepOptions& o_;
  mutable std::vector<std::string> warnings_;

 public:
  const std::vector<std::string>& warnings() const { return warnings_; }
};

// The run's navigate arguments, one per line (command.txt in its folder: what made it).
std::string commandText(const BenchRun& r) {
  std::string text = "navigate\n";
  for (const auto& a : r.args) text += a + "\n";
  return text;
}

// The summary a run that left none gets: what is known (world, planner, seed) and why it failed.
json failedSummary(const Experiment& e, const BenchRun& r, const std::string& message, double wall_s) {
  return json{{"world", r.world_uri},
              {"planner", e.planners[r.planner].name},
              {"profile", e.profile},
              {"seed", r.seed},
              {"success", false},
              {"termination", "error"},
              {"error", message},
              {"frames", 0},
              {"wall_time_s", wall_s}};
}

}  // namespace

SweepResult runSweep(const Experiment& e, const RunMatrix& m, const std::vector<RunSettings>& settings,
                     const SweepOptions& o, volatile std::sig_atomic_t* stop, std::ostream& progress) {
  if (o.shards < 1 || o.shard < 1 || o.shard > o.shards)
    throw Error("bench: shard " + std::to_string(o.shard) + "/" + std::to_string(o.shards) + " is not K/N with 1 <= K <= N");
  const Timer wall;
  SweepResult result;
  result.runs = m.runs.size();
  io::makeDirectories((fs::path(o.out) / "logs").string());

  // The matrix, for the record (and to see what a shard holds).
  json matrix = json::array();
  for (const auto& r : m.runs)
    matrix.push_back({{"index", r.index}, {"dir", r.dir}, {"shard", r.index % o.shards + 1}, {"args", r.args}});
  io::writeFileAtomically((fs::path(o.out) / "matrix.json").string(), matrix.dump(1) + "\n");

  std::vector<std::size_t> todo;
  std::vector<bool> finished(m.runs.size(), false);
  for (const auto& r : m.runs) {
    if (!inShard(r.index, o.shard, o.shards)) continue;
    ++result.in_shard;
    // A run folder made by another command (the experiment file changed since) must not pass as this run.
    const fs::path command = fs::path(o.out) / r.dir / "command.txt";
    if (fs::is_regular_file(command) && readFile(command) != commandText(r))
      throw Error((fs::path(o.out) / r.dir).string() + ": this run was made with another command (see its "
                  "command.txt; the experiment file changed?): use another --out or remove the folder");
    const json s = readSummary(fs::path(o.out) / r.dir);
    if (s.is_null()) {
      todo.push_back(r.index);
      continue;
    }
    finished[r.index] = true;
    ++result.skipped;
    if (s.value("termination", "") == "error") ++result.failed;
  }

  const GroupLog logs(e, m, settings, o);
  std::vector<bool> written(m.groups.size(), false);
  auto writeCompleteGroups = [&]() {
    for (std::size_t gi = 0; gi < m.groups.size(); ++gi) {
      if (written[gi]) continue;
      const BenchGroup& g = m.groups[gi];
      bool complete = true, any = false;
      for (const auto& runs : g.runs)
        for (const std::size_t i : runs) {
          if (!inShard(i, o.shard, o.shards)) continue;
          any = true;
          complete = complete && finished[i];
        }
      if (!any || !complete) continue;
      logs.write(g);
      written[gi] = true;
      result.logs.push_back(logs.path(g));
    }
  };
  writeCompleteGroups();  // groups finished in an earlier call may lack their log (killed before writing it)

  ProcessPool pool(o.jobs);
  std::size_t next = 0, done_now = 0;
  double run_wall_sum = 0.0;
  auto report = [&](const BenchRun& r, const json& s, double wall_s) {
    const std::size_t done = result.skipped + done_now;
    const std::size_t left = result.in_shard - done;
    const double eta = done_now > 0 ? run_wall_sum / static_cast<double>(done_now) * static_cast<double>(left) /
                                          std::max(1, std::min(o.jobs, static_cast<int>(std::max<std::size_t>(left, 1))))
                                    : 0.0;
    if (o.progress_bar) {
      const int width = 30;
      const int filled = static_cast<int>(width * static_cast<double>(done) / std::max<std::size_t>(result.in_shard, 1));
      progress << "\r[" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << done << "/"
               << result.in_shard << " runs, " << result.failed << " failed, " << duration(eta) << " left   "
               << std::flush;
    } else {
      progress << "bench: " << done << "/" << result.in_shard << " " << r.dir << ": " << s.value("termination", "?")
               << ", " << s.value("frames", 0) << " frames, " << std::fixed << std::setprecision(1) << wall_s
               << " s; " << result.failed << " failed, " << duration(eta) << " left\n"
               << std::defaultfloat << std::flush;
    }
  };

  while ((next < todo.size() || !pool.idle())) {
    while (!*stop && next < todo.size() && !pool.full()) {
      const BenchRun& r = m.runs[todo[next++]];
      const fs::path dir = fs::path(o.out) / r.dir;
      io::makeDirectories(dir.string());
      io::writeFileAtomically((dir / "command.txt").string(), commandText(r));
      ProcessPool::Job job;
      job.id = r.index;
      job.argv = {o.executable, "navigate"};
      job.argv.insert(job.argv.end(), r.args.begin(), r.args.end());
      job.argv.insert(job.argv.end(), {"--out", dir.string()});
      job.stdout_path = (dir / "stdout.txt").string();
      job.stderr_path = (dir / "stderr.txt").string();
      pool.start(job);
    }
    if (pool.idle()) break;  // stopped with nothing running
    ProcessPool::Finished f;
    if (!pool.waitOne(f)) {
      if (*stop) pool.signalAll(SIGTERM);
      continue;
    }
    const BenchRun& r = m.runs[f.id];
    const fs::path dir = fs::path(o.out) / r.dir;
    json s = readSummary(dir);
    if (*stop && f.signal != 0) continue;  // interrupted: left unfinished, run again on resume
    if (s.is_null()) {
      std::string message = lastLine(readFile(dir / "stderr.txt"));
      if (f.signal != 0)
        message = "killed by signal " + std::to_string(f.signal) + (message.empty() ? "" : " (" + message + ")");
      else if (message.empty())
        message = "exit code " + std::to_string(f.exit_code) + " without a summary";
      s = failedSummary(e, r, message, f.wall_s);
      io::writeFileAtomically((dir / "summary.json").string(), s.dump(2) + "\n");
    }
    if (s.value("termination", "") == "error") ++result.failed;
    finished[f.id] = true;
    ++done_now;
    ++result.ran;
    run_wall_sum += f.wall_s;
    report(r, s, f.wall_s);
    writeCompleteGroups();
  }
  if (o.progress_bar && done_now > 0) progress << "\n";
  result.interrupted = *stop != 0;
  writeCompleteGroups();
  for (const auto& w : logs.warnings()) progress << "bench: warning: " << w << "\n";
  result.wall_s = wall.elapsedMs() / 1000.0;
  return result;
}

void buildDatabase(const std::vector<std::string>& logs, const std::string& database) {
  if (logs.empty()) throw Error(database + ": no logs to load");
  std::string tool;
  const char* path_env = std::getenv("PATH");
  std::istringstream dirs(path_env ? path_env : "/usr/bin");
  for (std::string d; std::getline(dirs, d, ':');)
    if (!d.empty() && ::access((fs::path(d) / "ompl_benchmark_statistics").c_str(), X_OK) == 0) {
      tool = (fs::path(d) / "ompl_benchmark_statistics").string();
      break;
    }
  if (tool.empty()) throw Error(database + ": ompl_benchmark_statistics not found on PATH (Debian package ompl-demos? "
                                           "see scripts/install-deps.sh)");
  const std::string tmp = database + ".tmp." + std::to_string(::getpid());
  fs::remove(tmp);
  ProcessPool pool(1);
  ProcessPool::Job job;
  job.argv = {tool};
  job.argv.insert(job.argv.end(), logs.begin(), logs.end());
  job.argv.insert(job.argv.end(), {"-d", tmp});
  job.stdout_path = tmp + ".out";
  job.stderr_path = tmp + ".err";
  pool.start(job);
  ProcessPool::Finished f;
  while (!pool.waitOne(f)) {  // false only when a signal interrupted the wait: wait on
  }
  const std::string err = lastLine(readFile(job.stderr_path));
  fs::remove(job.stdout_path);
  fs::remove(job.stderr_path);
  if (f.exit_code != 0 || !fs::is_regular_file(tmp)) {
    fs::remove(tmp);
    throw Error(database + ": ompl_benchmark_statistics failed" + (err.empty() ? std::string() : ": " + err));
  }
  fs::rename(tmp, database);
}

}  // namespace hitmap::bench
