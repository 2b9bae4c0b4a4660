// `hitmap query-bench` (DESIGN 8) on scene:bugtrap, short: the OMPL benchmark logs are written with a fixed
// version line and parse (by the log grammar here, and by OMPL's ompl_benchmark_statistics when installed),
// every planner has --runs rows per query, and HiTMapBacktrace solves every query exactly (the queries are
// drawn among pairs its roadmap connects). Bad input exits 2 with one line. No wall-clock thresholds.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "hitmap/world/WorldLoader.h"
#include "support/NavigationConfig.h"
#include "support/RunCommand.h"

using hitmap::test::runHitmap;
using nlohmann::json;

namespace {

std::filesystem::path scratchDir() {
  static const std::filesystem::path dir = hitmap::test::scratchDirectory("query_bench_test");
  return dir;
}

// One planner block of a benchmark log.
struct LogPlanner {
  std::string name;
  std::vector<std::string> properties;               // "time REAL", ...
  std::vector<std::map<std::string, std::string>> runs;  // property -> value
};

struct Log {
  std::string version_line;
  std::vector<LogPlanner> planners;
};

int leadingInt(const std::string& line, const std::string& rest) {
  const auto pos = line.find(rest);
  if (pos == std::string::npos) throw std::runtime_error("expected '" + rest + "' in '" + line + "'");
  return std::stoi(line.substr(0, pos));
}

// The grammar of OMPL's benchmark log (ompl-notes 3), strictly enough to catch a broken file.
Log parseLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  Log log;
  std::string line;
  std::getline(in, log.version_line);
  auto next = [&]() -> const std::string& {
    if (!std::getline(in, line)) throw std::runtime_error("log ends early");
    return line;
  };
  const std::regex planners_line("^([0-9]+) planners$");
  std::smatch m;
  while (!std::regex_match(next(), m, planners_line)) {
  }
  const int planners = std::stoi(m[1].str());
  for (int p = 0; p < planners; ++p) {
    LogPlanner lp;
    lp.name = next();
    const int common = leadingInt(next(), " common properties");
    for (int c = 0; c < common; ++c) next();
    const int props = leadingInt(next(), " properties for each run");
    for (int c = 0; c < props; ++c) lp.properties.push_back(next());
    const int runs = leadingInt(next(), " runs");
    for (int r = 0; r < runs; ++r) {
      std::map<std::string, std::string> run;
      std::stringstream values(next());
      std::string v;
      for (const auto& prop : lp.properties) {
        if (!std::getline(values, v, ';')) throw std::runtime_error("short run line in " + lp.name);
        if (!v.empty() && v.front() == ' ') v.erase(0, 1);
        run[prop] = v;
      }
      lp.runs.push_back(run);
    }
    if (next().find("progress properties") != std::string::npos) {
      const int q = leadingInt(line, " progress properties");
      for (int c = 0; c < q; ++c) next();
      const int n = leadingInt(next(), " runs");
      for (int r = 0; r < n; ++r) next();
      next();
    }
    if (line != ".") throw std::runtime_error("planner block " + lp.name + " does not end with '.': " + line);
    log.planners.push_back(lp);
  }
  return log;
}

// The runs of one planner block with a given property as numbers.
std::vector<long> column(const LogPlanner& p, const std::string& property) {
  std::vector<long> out;
  for (const auto& run : p.runs) out.push_back(std::stol(run.at(property)));
  return out;
}

// Exit 2, exactly one stderr line, and it contains `what`.
void expectRefused(const std::vector<std::string>& args, const std::string& what) {
  SCOPED_TRACE(what);
  const auto r = runHitmap(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
}

}  // namespace

TEST(QueryBench, ShortRunOnBugtrapWritesLogsWhereHiTMapSolvesEveryQuery) {
  SCOPED_TRACE("seed 3");
  const auto out = scratchDir() / "bugtrap";
  const auto r = runHitmap({"query-bench", "--world", "scene:bugtrap", "--planners", "hitmap,PRM,RRT,RRTstar",
                            "--time", "0.2", "--runs", "2", "--queries", "2", "--seed", "3", "--frames", "300",
                            "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.lastLine());
  EXPECT_EQ(j["planners"], json({"HiTMapBacktrace", "PRM", "RRT", "RRTstar"}));
  ASSERT_EQ(j["queries"].size(), 2u);
  for (const auto& q : j["queries"]) EXPECT_GE(q["distance_m"].get<double>(), 2.0);  // query.min_distance_m
  EXPECT_GT(j["exploration"]["roadmap_nodes"].get<int>(), 0);
  EXPECT_GT(j["exploration"]["free_cells"].get<int>(), 0);
  const json& h = j["results"]["HiTMapBacktrace"];
  EXPECT_EQ(h["runs"].get<int>(), 4);
  EXPECT_EQ(h["exact"].get<int>(), 4);
  EXPECT_DOUBLE_EQ(h["success_rate"].get<double>(), 1.0);
  EXPECT_GE(h["length_m_median"].get<double>(), 2.0);  // at least the straight distance of a query
  EXPECT_EQ(j["keep_edge_checks"], false);
  EXPECT_EQ(j["warmup"], 3);  // untimed solves before the direct timing's
  EXPECT_DOUBLE_EQ(j["progress_period_s"].get<double>(), 0.01);
  // Its time inside solve() is part of the run's time; the rest is Benchmark's.
  EXPECT_GT(h["solve_s_median"].get<double>(), 0.0);
  EXPECT_GE(h["benchmark_overhead_s_median"].get<double>(), 0.0);
  EXPECT_FALSE(j["results"]["PRM"].contains("solve_s_median"));
  for (const char* p : {"PRM", "RRT", "RRTstar"}) EXPECT_EQ(j["results"][p]["runs"].get<int>(), 4) << p;
  EXPECT_TRUE(j["ratios"]["hitmap_vs_RRTstar_length"].is_number() || j["results"]["RRTstar"]["exact"] == 0);

  ASSERT_EQ(j["logs"].size(), 2u);
  for (const auto& path_json : j["logs"]) {
    const std::string path = path_json.get<std::string>();
    SCOPED_TRACE(path);
    Log log;
    ASSERT_NO_THROW(log = parseLog(path));
    EXPECT_EQ(log.version_line, "OMPL version 1.5.2");
    ASSERT_EQ(log.planners.size(), 4u);
    const std::vector<std::string> names = {"geometric_HiTMapBacktrace", "geometric_PRM", "geometric_RRT",
                                            "geometric_RRTstar"};
    for (std::size_t p = 0; p < 4; ++p) {
      EXPECT_EQ(log.planners[p].name, names[p]);
      EXPECT_EQ(log.planners[p].runs.size(), 2u);
      for (const char* col : {"time REAL", "solved BOOLEAN"})
        EXPECT_NE(std::find(log.planners[p].properties.begin(), log.planners[p].properties.end(), col),
                  log.planners[p].properties.end())
            << names[p] << " " << col;
    }
    // Every run pays its own checks (Benchmark's clear() forgets them): the same count each run.
    const auto checked = column(log.planners[0], "motions checked INTEGER");
    for (const long c : checked) EXPECT_EQ(c, checked.front());
    for (const auto& run : log.planners[0].runs) {
      EXPECT_EQ(run.at("solved BOOLEAN"), "1");
      EXPECT_EQ(run.at("correct solution BOOLEAN"), "1");  // PathGeometric::check on the benchmark's SpaceInformation
      EXPECT_EQ(run.at("approximate solution BOOLEAN"), "0");
      EXPECT_EQ(run.at("graph nodes INTEGER"), std::to_string(j["exploration"]["roadmap_nodes"].get<int>()));
    }
  }

  // OMPL's own reader, when it and Debian's python are installed.
  if (std::filesystem::exists("/usr/bin/ompl_benchmark_statistics") && std::filesystem::exists("/usr/bin/python3")) {
    const auto db = out / "q.db";
    std::string cmd = "/usr/bin/python3 /usr/bin/ompl_benchmark_statistics";
    for (const auto& p : j["logs"]) cmd += " " + hitmap::test::shellQuote(p.get<std::string>());
    cmd += " -d " + hitmap::test::shellQuote(db.string()) + " > /dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    EXPECT_TRUE(std::filesystem::exists(db));
  } else {
    std::cout << "ompl_benchmark_statistics not installed: the logs were checked by the grammar only\n";
  }
}

// --keep-edge-checks: the first run of a query checks the path's edges, the later runs only the start and goal
// connections (at most query.connection_k = 5 each, plus the direct motion); the path stays the same and correct.
// (Without it every run checks as much as the first: the test above.) The graph path itself (query.shorten off):
// shortening checks a motion per segment it keeps, between nodes that are no edge, which no roadmap keeps.
TEST(QueryBench, KeptEdgeChecksAreNotCheckedAgainInLaterRuns) {
  SCOPED_TRACE("seed 3");
  const auto out = scratchDir() / "keep";
  const auto r = runHitmap({"query-bench", "--world", "scene:bugtrap", "--planners", "hitmap", "--runs", "3",
                            "--queries", "2", "--seed", "3", "--frames", "300", "--keep-edge-checks", "--set",
                            "query.shorten=false", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.lastLine());
  EXPECT_EQ(j["keep_edge_checks"], true);
  for (const auto& path_json : j["logs"]) {
    const Log log = parseLog(path_json.get<std::string>());
    ASSERT_EQ(log.planners.size(), 1u);
    const auto& p = log.planners[0];
    const auto checked = column(p, "motions checked INTEGER");
    const auto segments = column(p, "solution segments INTEGER");
    ASSERT_EQ(checked.size(), 3u);
    // The first run checks every graph edge on its path (segments - 2 of them) and at least two connections.
    EXPECT_GE(checked[0], segments[0]);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(p.runs[k].at("correct solution BOOLEAN"), "1") << k;
      EXPECT_EQ(segments[k], segments[0]) << k;
      if (k > 0) {
        EXPECT_LE(checked[k], 11) << k;
      }
    }
  }
}

TEST(QueryBench, BadInputExitsTwoWithOneLine) {
  const std::string out = (scratchDir() / "bad").string();
  expectRefused({"query-bench", "--world", "scene:bugtrap", "--planners", "hitmap,RTT", "--out", out},
                "unknown planner 'RTT'");
  expectRefused({"query-bench", "--world", "scene:nowhere", "--planners", "hitmap,PRM", "--out", out}, "nowhere");
  expectRefused({"query-bench", "--world", "scene:bugtrap", "--planners", "hitmap", "--runs", "0", "--out", out},
                "--runs");
  expectRefused({"query-bench", "--world", "scene:bugtrap", "--planners", "hitmap", "--checker", "ode", "--out", out},
                "checker");
  expectRefused({"query-bench", "--world", "scene:bugtrap", "--planners", "hitmap", "--progress-period", "0", "--out",
                 out},
                "--progress-period");
  expectRefused({"query-bench", "--world", "scene:bugtrap", "--planners", "hitmap", "--warmup", "-1", "--out", out},
                "--warmup");
  expectRefused({"query-bench", "--world", "scene:bugtrap", "--planners", "hitmap", "--set",
                 "query.active_landmarks=-2", "--out", out},
                "query.active_landmarks");
}

// The exploration planner ompl:<Name> (OmplReplanner) in an episode: it re-plans every frame on its own global
// costmap, optimistic about unknown space, and the shared controller follows. Ground truth: the goal reached
// in the forest without a collision (in rooms and the bug trap it gets stuck / times out at present).
TEST(OmplReplanner, ReachesTheGoalInTheForestWithoutCollision) {
  const std::uint64_t seed = 1;
  SCOPED_TRACE("scene:forest ompl:RRT, seed " + std::to_string(seed));
  const auto world = hitmap::world::loadWorld("scene:forest");
  const auto r = hitmap::test::runQuery(world, "ompl:RRT", seed, 600);
  std::cout << "scene:forest ompl:RRT: " << hitmap::sim::terminationName(r.termination) << " in " << r.frames
            << " frames, " << r.path_length_m << " m\n";
  EXPECT_EQ(r.termination, hitmap::sim::Termination::Goal);
  EXPECT_LE(r.final_distance_m, 0.3);
}
