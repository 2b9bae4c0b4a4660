// `hitmap bench` end to end (issue 6): the logs load with ompl_benchmark_statistics into one database holding every
// run and progress row; three shards merged give the same runs as the whole sweep (which also shows that the same
// file and seeds give the same run columns apart from timings); a sweep killed at any moment and restarted loses no
// finished run and leaves no torn log; a run that fails is recorded with its message and the sweep goes on; a bad
// experiment file exits 2 naming file and line.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "hitmap/navigation/BenchmarkLog.h"
#include "support/RunCommand.h"

namespace {

namespace fs = std::filesystem;
using hitmap::test::runHitmap;
using hitmap::test::shellQuote;

fs::path scratch() {
  static const fs::path d = hitmap::test::scratchDirectory("bench_command_test");
  return d;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string run(const std::string& cmd) {
  std::string out;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), pipe)) > 0) out.append(buf, n);
  ::pclose(pipe);
  return out;
}

bool haveTools() { return !run("command -v ompl_benchmark_statistics").empty() && !run("command -v sqlite3").empty(); }

std::string sql(const fs::path& db, const std::string& query) {
  return run("sqlite3 " + shellQuote(db.string()) + " " + shellQuote(query));
}

// Two planners, a grid of two values for one of them, two seeds, 20 frames: 6 runs of under a second each.
// Seed 2 of hitmap with w_d 0.5 is started in a wall (navigate refuses it: a failed run, not a failed sweep).
const char* kExperiment = R"(name: bench_test
description: the bench command test
max_frames: 20
seeds: [1, 2]
worlds:
  - scene:bugtrap
  - {world: scene:bugtrap, name: walled, start: [0.05, 0.05, 0], goal: [7, 7]}
planners:
  - hitmap
  - frontier
grid:
  hitmap.w_d: [0.8, 0.5]
)";

fs::path experimentFile() {
  static const fs::path p = [] {
    const fs::path f = scratch() / "bench_test.yaml";
    std::ofstream(f) << kExperiment;
    return f;
  }();
  return p;
}

// The runs of a database as sorted text rows, without the columns that time the machine.
std::string runRows(const fs::path& db) {
  return sql(db,
             "SELECT e.world_id, e.parameter_set, p.name, r.seed, r.termination, r.frames, r.path_length_m, "
             "r.reversals, r.vertices, r.submaps, r.map_bytes_peak, r.active_bytes_peak, r.final_distance_m, "
             "r.error FROM runs r JOIN experiments e ON r.experimentid = e.id JOIN plannerConfigs p ON "
             "p.id = r.plannerid ORDER BY 1, 2, 3, 4;");
}

hitmap::test::CommandResult bench(const fs::path& out, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"bench", experimentFile().string(), "--out", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return runHitmap(args);
}

TEST(BenchCommandTest, WholeSweepLoadsIntoOneDatabase) {
  if (!haveTools()) GTEST_SKIP() << "ompl_benchmark_statistics or sqlite3 not installed (scripts/install-deps.sh)";
  const fs::path out = scratch() / "whole";
  const auto r = bench(out, {"--jobs", "2", "--db", (out / "runs.db").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.lastLine());
  // Per world: hitmap 2 values x 2 seeds, frontier 2 seeds.
  EXPECT_EQ(j["runs"], 12);
  EXPECT_EQ(j["ran"], 12);
  EXPECT_EQ(j["failed"], 6);  // every run in the walled world: the start is inside an obstacle
  ASSERT_EQ(j["logs"].size(), 4u);
  const fs::path db = out / "runs.db";
  EXPECT_EQ(sql(db, "SELECT count(*) FROM experiments;"), "4\n");
  // Every group lists frontier's two runs (shared by the parameter sets) and hitmap's two.
  EXPECT_EQ(sql(db, "SELECT count(*) FROM runs;"), "16\n");
  EXPECT_EQ(sql(db, "SELECT DISTINCT param_hitmap_w_d FROM experiments ORDER BY 1;"), "0.5\n0.8\n");
  EXPECT_EQ(sql(db, "SELECT count(*) FROM runs WHERE frames = 20 AND termination = 2;"), "8\n");  // timeout
  EXPECT_EQ(sql(db, "SELECT count(*) FROM runs WHERE termination = 5 AND frames = 0;"), "8\n");    // error
  // One progress row per frame of each successful run.
  EXPECT_EQ(sql(db, "SELECT count(*) FROM progress;"), "160\n");
  EXPECT_EQ(sql(db, "SELECT count(DISTINCT runid) FROM progress WHERE vertices > 0 AND map_bytes > 0;"), "8\n");
  // The failed runs carry navigate's message.
  const std::string errors = sql(db, "SELECT DISTINCT error FROM runs WHERE termination = 5;");
  EXPECT_NE(errors.find("inside an obstacle"), std::string::npos) << errors;
  const auto failed = nlohmann::json::parse(readFile(out / "runs/walled/frontier/default/seed_1/summary.json"));
  EXPECT_EQ(failed["termination"], "error");

  // Resuming a finished sweep runs nothing and rewrites the same logs.
  const auto again = bench(out);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto k = nlohmann::json::parse(again.lastLine());
  EXPECT_EQ(k["ran"], 0);
  EXPECT_EQ(k["skipped"], 12);

  // The experiment changed (another frame limit): its runs are not the ones in the folder, and bench says so.
  const fs::path changed = scratch() / "changed" / "bench_test.yaml";
  fs::create_directories(changed.parent_path());
  std::string text = kExperiment;
  text.replace(text.find("max_frames: 20"), 14, "max_frames: 21");
  std::ofstream(changed) << text;
  const auto refused = runHitmap({"bench", changed.string(), "--out", out.string()});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("made with another command"), std::string::npos) << refused.err;
}

TEST(BenchCommandTest, ThreeShardsGiveTheWholeSweepsRuns) {
  if (!haveTools()) GTEST_SKIP() << "ompl_benchmark_statistics or sqlite3 not installed (scripts/install-deps.sh)";
  const fs::path whole = scratch() / "whole_for_shards";
  ASSERT_EQ(bench(whole, {"--db", (whole / "runs.db").string()}).exit_code, 0);
  const fs::path shards = scratch() / "shards";
  std::size_t ran = 0;
  for (int k = 1; k <= 3; ++k) {
    const auto r = bench(shards, {"--shard", std::to_string(k) + "/3"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ran += nlohmann::json::parse(r.lastLine())["ran"].get<std::size_t>();
  }
  EXPECT_EQ(ran, 12u);
  const fs::path db = scratch() / "shards.db";
  run("ompl_benchmark_statistics " + shellQuote((shards / "logs").string()) + "/*.log -d " + shellQuote(db.string()) +
      " > /dev/null");
  const std::string rows = runRows(db);
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 16);
  EXPECT_EQ(rows, runRows(whole / "runs.db"));
}

TEST(BenchCommandTest, KilledAndRestartedLosesNothing) {
  if (!haveTools()) GTEST_SKIP() << "ompl_benchmark_statistics or sqlite3 not installed (scripts/install-deps.sh)";
  const fs::path out = scratch() / "killed";
  // The sweep in a process group of its own, killed (with its runs) as soon as two runs have finished.
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::setpgid(0, 0);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execl(HITMAP_CLI_PATH, HITMAP_CLI_PATH, "bench", experimentFile().c_str(), "--out", out.c_str(), nullptr);
    ::_exit(127);
  }
  ::setpgid(pid, pid);
  auto finished = [&] {
    int n = 0;
    if (fs::exists(out / "runs"))
      for (const auto& f : fs::recursive_directory_iterator(out / "runs")) n += f.path().filename() == "summary.json";
    return n;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (finished() < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(-pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const int before = finished();
  ASSERT_GE(before, 2);
  ASSERT_LT(before, 12) << "the sweep finished before it was killed";
  // What the killed sweep left: whole logs only (a log is renamed into place complete).
  if (fs::exists(out / "logs"))
    for (const auto& f : fs::directory_iterator(out / "logs")) {
      if (f.path().extension() != ".log") continue;
      EXPECT_NO_THROW(hitmap::navigation::parseBenchmarkLog(readFile(f.path()), f.path().string())) << f.path();
    }
  const auto resumed = bench(out, {"--db", (out / "runs.db").string()});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto j = nlohmann::json::parse(resumed.lastLine());
  EXPECT_EQ(j["skipped"].get<int>(), before);
  EXPECT_EQ(j["ran"].get<int>(), 12 - before);
  const fs::path whole = scratch() / "whole_for_kill";
  ASSERT_EQ(bench(whole, {"--db", (whole / "runs.db").string()}).exit_code, 0);
  EXPECT_EQ(runRows(out / "runs.db"), runRows(whole / "runs.db"));
}

TEST(BenchCommandTest, BadExperimentExitsTwoNamingFileAndLine) {
  const fs::path f = scratch() / "bad.yaml";
  std::ofstream(f) << "name: bad\nworlds: [scene:bugtrap]\nplanners: [hitmap]\ngrid:\n  hitmap.w_x: [1]\n";
  const auto r = runHitmap({"bench", f.string(), "--out", (scratch() / "bad").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(f.string() + ":5:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("w_x"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(scratch() / "bad")) << "nothing is written for a bad file";
  const auto usage = runHitmap({"bench", experimentFile().string(), "--out", "x", "--shard", "4/3"});
  EXPECT_EQ(usage.exit_code, 2);
  EXPECT_NE(usage.err.find("--shard '4/3'"), std::string::npos) << usage.err;
}

}  // namespace
