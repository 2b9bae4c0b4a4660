// `hitmap navigate` (DESIGN 8): a forest episode with HiTMap reaches the goal and its four files agree with each
// other and with the ground truth (no drift in the sim profile: the estimated poses are the true ones); the same
// command twice gives the same run apart from wall times; bad input exits 2 naming the key or value; an
// unreachable goal is a result (exit 0, timeout or stuck, optimal length null).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/RunCommand.h"

using hitmap::test::runHitmap;
using nlohmann::json;

namespace {

std::filesystem::path scratchDir() {
  static const std::filesystem::path dir = hitmap::test::scratchDirectory("navigate_test");
  return dir;
}

std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::stringstream in(s);
  while (std::getline(in, item, sep)) out.push_back(item);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

// frames.csv as a header and rows of fields.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double number(std::size_t row, const std::string& name) const { return std::stod(rows[row][column(name)]); }
};

Csv readCsv(const std::filesystem::path& p) {
  Csv csv;
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  csv.header = split(line, ',');
  while (std::getline(in, line)) csv.rows.push_back(split(line, ','));
  return csv;
}

const std::vector<std::string> kForest = {"navigate", "--world", "scene:forest", "--seed", "1", "--max-frames", "400"};

struct NavRun {
  hitmap::test::CommandResult result;
  std::filesystem::path dir;
};

NavRun navigate(const std::vector<std::string>& args, const std::string& name) {
  NavRun run;
  run.dir = scratchDir() / name;
  std::vector<std::string> a = args;
  a.insert(a.end(), {"--out", run.dir.string()});
  run.result = runHitmap(a);
  return run;
}

// The forest run, once for the tests that read it.
const NavRun& forest() {
  static const NavRun run = navigate(kForest, "forest");
  return run;
}

// Exit 2, exactly one stderr line, and it contains each of `what`.
void expectRefused(std::vector<std::string> args, const std::vector<std::string>& what) {
  SCOPED_TRACE(what.front());
  args.insert(args.end(), {"--out", (scratchDir() / "refused").string()});
  const auto r = runHitmap(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  for (const auto& w : what) EXPECT_NE(r.err.find(w), std::string::npos) << r.err;
}

}  // namespace

TEST(Navigate, ForestWithHiTMapReachesTheGoalAndTheSummaryIsComplete) {
  SCOPED_TRACE("seed 1");
  const NavRun& run = forest();
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  const json s = json::parse(readFile(run.dir / "summary.json"));
  json printed = json::parse(run.result.lastLine());
  json without_config = s;
  without_config.erase("config");
  EXPECT_EQ(printed, without_config);
  for (const char* key : {"world", "planner", "termination"}) EXPECT_TRUE(s.at(key).is_string()) << key;
  EXPECT_TRUE(s.at("success").is_boolean());
  for (const char* key : {"seed", "frames", "collisions", "loops_detected", "loops_accepted", "loops_rejected",
                          "map_bytes_peak", "map_bytes_final", "active_bytes_peak", "reversals", "vertices", "submaps"})
    EXPECT_TRUE(s.at(key).is_number_integer()) << key;
  for (const char* key : {"sim_time_s", "wall_time_s", "path_length_m", "optimal_length_m", "frame_ms_p50",
                          "frame_ms_p95", "frame_ms_max"})
    EXPECT_TRUE(s.at(key).is_number()) << key;
  EXPECT_TRUE(s.at("config").is_object());
  EXPECT_EQ(s["config"]["map"]["elevation"]["size_m"].get<double>(), 5.0);  // Table I, sim
  EXPECT_EQ(s["config"]["episode"]["max_frames"].get<int>(), 400);
  EXPECT_EQ(s["config"]["hitmap"]["w_d"].get<double>(), 0.8);
  EXPECT_EQ(s["world"], "scene:forest");
  EXPECT_EQ(s["planner"], "hitmap");
  EXPECT_EQ(s["termination"], "goal");
  EXPECT_TRUE(s["success"].get<bool>());
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  EXPECT_DOUBLE_EQ(s["sim_time_s"].get<double>(), 0.5 * s["frames"].get<int>());
  EXPECT_LE(s["final_distance_m"].get<double>(), 0.3);
  EXPECT_GT(s["optimal_length_m"].get<double>(), 1.0);
  EXPECT_LE(s["optimal_length_m"].get<double>(), s["path_length_m"].get<double>());
  EXPECT_LE(s["frame_ms_p50"].get<double>(), s["frame_ms_p95"].get<double>());
  EXPECT_LE(s["frame_ms_p95"].get<double>(), s["frame_ms_max"].get<double>());
  EXPECT_LE(s["active_bytes_peak"].get<long>(), s["map_bytes_peak"].get<long>());
  EXPECT_LE(s["map_bytes_final"].get<long>(), s["map_bytes_peak"].get<long>());
  EXPECT_EQ(s["loops_detected"].get<int>(), s["loops_accepted"].get<int>() + s["loops_rejected"].get<int>());
  EXPECT_GE(s["submaps"].get<int>(), 1);
}

TEST(Navigate, FramesCsvAgreesWithTheSummaryAndTheTruth) {
  SCOPED_TRACE("seed 1");
  const NavRun& run = forest();
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  const json s = json::parse(readFile(run.dir / "summary.json"));
  const Csv csv = readCsv(run.dir / "frames.csv");
  for (const char* col : {"frame",
                          "sim_time_s",
                          "true_x",
                          "true_y",
                          "true_yaw",
                          "est_x",
                          "est_y",
                          "est_yaw",
                          "mode",
                          "plan_x",
                          "plan_y",
                          "plan_waypoints",
                          "sense_ms",
                          "map_ms",
                          "traversability_ms",
                          "inflation_ms",
                          "frontiers_ms",
                          "roadmap_ms",
                          "topology_ms",
                          "plan_ms",
                          "control_ms",
                          "total_ms",
                          "total_bytes",
                          "vertices",
                          "submaps",
                          "frontier_clusters",
                          "event"})
    csv.column(col);
  ASSERT_EQ(static_cast<int>(csv.rows.size()), s["frames"].get<int>());
  for (const auto& row : csv.rows) ASSERT_EQ(row.size(), csv.header.size());
  // The first row senses at the start; frame k is at k * 0.5 s.
  EXPECT_NEAR(csv.number(0, "true_x"), s["start"][0].get<double>(), 1e-9);
  EXPECT_NEAR(csv.number(0, "true_y"), s["start"][1].get<double>(), 1e-9);
  double driven = 0.0, chords = 0.0;
  int submap_events = 0, backtrace_frames = 0;
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    // The plan's end: empty for an empty plan. In the forest every backtrace is local, so it ends at the goal (O is
    // the world frame without drift).
    const bool planned = csv.number(k, "plan_waypoints") > 0;
    EXPECT_EQ(csv.rows[k][csv.column("plan_x")].empty(), !planned) << "frame " << k;
    if (csv.rows[k][csv.column("mode")] == "backtrace") {
      ++backtrace_frames;
      EXPECT_NEAR(csv.number(k, "plan_x"), s["goal"][0].get<double>(), 1e-9) << "frame " << k;
      EXPECT_NEAR(csv.number(k, "plan_y"), s["goal"][1].get<double>(), 1e-9) << "frame " << k;
    }
    EXPECT_EQ(std::stoi(csv.rows[k][csv.column("frame")]), static_cast<int>(k));
    EXPECT_NEAR(csv.number(k, "sim_time_s"), 0.5 * static_cast<double>(k), 1e-9);
    // No drift in the sim profile: odometry is the truth.
    EXPECT_NEAR(csv.number(k, "est_x"), csv.number(k, "true_x"), 1e-6);
    EXPECT_NEAR(csv.number(k, "est_y"), csv.number(k, "true_y"), 1e-6);
    driven += csv.number(k, "step_m");
    if (k > 0)
      chords += std::hypot(csv.number(k, "true_x") - csv.number(k - 1, "true_x"),
                           csv.number(k, "true_y") - csv.number(k - 1, "true_y"));
    if (csv.rows[k][csv.column("event")].find("submap") != std::string::npos) ++submap_events;
    EXPECT_GE(csv.number(k, "total_bytes"), csv.number(k, "elevation_bytes"));
  }
  // The summary's path is the sum of the frames' driven arcs; the chords between the sensed poses are no longer.
  EXPECT_NEAR(driven, s["path_length_m"].get<double>(), 1e-6);
  EXPECT_LE(chords, driven + 1e-9);
  EXPECT_GT(chords, 0.9 * (driven - csv.number(csv.rows.size() - 1, "step_m")));
  EXPECT_EQ(submap_events, s["submaps"].get<int>());  // submap 0 starts at frame 0
  EXPECT_GT(backtrace_frames, 0);                     // the forest's goal comes into view before it is reached
  EXPECT_NE(csv.rows.back()[csv.column("event")].find("goal"), std::string::npos);
  EXPECT_EQ(csv.number(csv.rows.size() - 1, "vertices"), s["vertices"].get<double>());
  EXPECT_EQ(csv.number(csv.rows.size() - 1, "total_bytes"), s["map_bytes_final"].get<double>());
}

TEST(Navigate, MapPngIsAPictureOfTheWorld) {
  const NavRun& run = forest();
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  const std::string png = readFile(run.dir / "map.png");
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) | (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  EXPECT_GT(be32(16), 100u);  // width
  EXPECT_GT(be32(20), 100u);  // height
}

TEST(Navigate, RunLogIsAnOmplBenchmarkLogOfTheRun) {
  const NavRun& run = forest();
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  const json s = json::parse(readFile(run.dir / "summary.json"));
  std::ifstream in(run.dir / "run.log");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_GT(lines.size(), 20u);
  EXPECT_EQ(lines[0], "HiTMap version 0.1.0");
  EXPECT_EQ(lines[1], "Experiment navigate_scene:forest");
  std::size_t i = 0;
  auto find = [&](const std::string& suffix) {
    for (; i < lines.size(); ++i)
      if (lines[i].size() >= suffix.size() && lines[i].compare(lines[i].size() - suffix.size(), suffix.size(), suffix) == 0)
        return true;
    return false;
  };
  ASSERT_TRUE(find(" is the random seed"));
  EXPECT_EQ(lines[i], "1 is the random seed");
  ASSERT_TRUE(find(" runs per planner"));
  EXPECT_EQ(lines[i], "1 runs per planner");
  ASSERT_TRUE(find("1 planners"));
  EXPECT_EQ(lines[++i], "exploration_hitmap");
  ASSERT_TRUE(find(" properties for each run"));
  const int n = std::stoi(lines[i]);
  std::vector<std::string> names(lines.begin() + static_cast<long>(i) + 1, lines.begin() + static_cast<long>(i) + 1 + n);
  i += static_cast<std::size_t>(n) + 1;
  ASSERT_EQ(lines[i], "1 runs");
  const auto values = split(lines[i + 1], ';');
  ASSERT_EQ(values.size(), static_cast<std::size_t>(n) + 1);  // each value followed by "; "
  std::map<std::string, std::string> run_values;
  for (int k = 0; k < n; ++k) run_values[names[static_cast<std::size_t>(k)]] = values[static_cast<std::size_t>(k)].substr(k ? 1 : 0);
  ASSERT_TRUE(run_values.count("time REAL") && run_values.count("solved BOOLEAN"));  // the DB's views need them
  EXPECT_EQ(run_values["solved BOOLEAN"], "1");
  EXPECT_EQ(run_values["termination ENUM"], "0");  // goal
  EXPECT_EQ(std::stoi(run_values["frames INTEGER"]), s["frames"].get<int>());
  EXPECT_EQ(std::stoi(run_values["reversals INTEGER"]), s["reversals"].get<int>());
  EXPECT_NEAR(std::stod(run_values["path length m REAL"]), s["path_length_m"].get<double>(), 1e-9);
  EXPECT_NEAR(std::stod(run_values["optimal length m REAL"]), s["optimal_length_m"].get<double>(), 1e-9);
  EXPECT_NEAR(std::stod(run_values["time REAL"]), s["wall_time_s"].get<double>(), 1e-9);
  // One progress sample per frame, then the planner's terminator.
  EXPECT_EQ(std::stoi(run_values["seed INTEGER"]), 1);
  EXPECT_EQ(run_values["error TEXT"], "");  // no error
  ASSERT_EQ(lines[i + 2], "10 progress properties for each run");
  EXPECT_EQ(lines[i + 3], "time REAL");
  EXPECT_EQ(lines[i + 9], "frontier clusters INTEGER");
  EXPECT_EQ(lines[i + 13], "1 runs");
  EXPECT_EQ(static_cast<int>(split(lines[i + 14], ';').size()) - 1, s["frames"].get<int>());
  EXPECT_EQ(lines[i + 15], ".");
  // The reader itself, when installed (it writes an SQLite database).
  if (std::filesystem::exists("/usr/bin/ompl_benchmark_statistics")) {
    const auto db = run.dir / "run.db";
    const std::string cmd = "/usr/bin/ompl_benchmark_statistics " + hitmap::test::shellQuote((run.dir / "run.log").string()) +
                            " -d " + hitmap::test::shellQuote(db.string()) + " > /dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    EXPECT_TRUE(std::filesystem::exists(db));
  }
}

TEST(Navigate, TheSameCommandGivesTheSameRunApartFromWallTimes) {
  SCOPED_TRACE("seed 1");
  const NavRun& a = forest();
  const NavRun b = navigate(kForest, "forest_again");
  ASSERT_EQ(a.result.exit_code, 0) << a.result.err;
  ASSERT_EQ(b.result.exit_code, 0) << b.result.err;
  const Csv ca = readCsv(a.dir / "frames.csv"), cb = readCsv(b.dir / "frames.csv");
  ASSERT_EQ(ca.header, cb.header);
  ASSERT_EQ(ca.rows.size(), cb.rows.size());
  for (std::size_t k = 0; k < ca.rows.size(); ++k)
    for (std::size_t c = 0; c < ca.header.size(); ++c) {
      const std::string& h = ca.header[c];
      if (h.size() > 3 && h.compare(h.size() - 3, 3, "_ms") == 0) continue;
      ASSERT_EQ(ca.rows[k][c], cb.rows[k][c]) << "row " << k << " column " << h;
    }
  json sa = json::parse(readFile(a.dir / "summary.json")), sb = json::parse(readFile(b.dir / "summary.json"));
  for (json* s : {&sa, &sb})
    for (const char* key : {"wall_time_s", "real_time_factor", "frame_ms_p50", "frame_ms_p95", "frame_ms_max"})
      s->erase(key);
  EXPECT_EQ(sa, sb);
}

TEST(Navigate, BadInputExitsTwoNamingTheKeyOrValue) {
  const std::vector<std::string> bug = {"navigate", "--world", "scene:bugtrap", "--max-frames", "5"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = bug;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  expectRefused(with({"--start", "100,100"}), {"start (100.0", "outside the world"});
  expectRefused(with({"--goal", "-50,3"}), {"goal (-50.0", "outside the world"});
  expectRefused(with({"--start", "1,x"}), {"--start '1,x'"});
  expectRefused(with({"--goal", "1,2,3"}), {"--goal '1,2,3'", "X,Y"});
  expectRefused(with({"--planner", "nope"}), {"unknown planner 'nope'", "hitmap", "gem_costmap"});
  expectRefused(with({"--set", "map.nonsense_m=1"}), {"map.nonsense_m"});
  expectRefused(with({"--set", "episode.frame_period_s=abc"}), {"episode.frame_period_s", "abc"});
  expectRefused(with({"--max-frames", "0"}), {"--max-frames"});
  expectRefused(with({"--set", "episode.frame_period_s=-1"}), {"episode.frame_period_s", "> 0"});
  const auto yaml = scratchDir() / "bad.yaml";
  std::ofstream(yaml) << "episode:\n  max_frames: [1,\n";
  expectRefused(with({"--config", yaml.string()}), {yaml.string(), "malformed YAML"});
}

TEST(Navigate, AStartInsideAnObstacleIsRefused) {
  // The bug trap's border wall (0.2 m thick along x = 0).
  expectRefused({"navigate", "--world", "scene:bugtrap", "--start", "0.05,10"}, {"start (0.05", "inside an obstacle"});
}

TEST(Navigate, AnUnreachableGoalIsAResultNotAnError) {
  // A goal in the bug trap's north-west corner, walled in by the 0.2 m border on two sides: no centre of a
  // 0.2 m disc comes within the 0.3 m goal tolerance of it. Exit 0, no goal, optimal length null.
  const NavRun run =
      navigate({"navigate", "--world", "scene:bugtrap", "--goal", "0.1,19.9", "--max-frames", "30"}, "walled_in");
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  const json s = json::parse(run.result.lastLine());
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_TRUE(s["termination"] == "timeout" || s["termination"] == "stuck") << s["termination"];
  EXPECT_TRUE(s["optimal_length_m"].is_null());
  EXPECT_EQ(s["frames"].get<int>(), 30);
}

TEST(Navigate, APlannersOwnSeedIsTheEpisodesUnlessSet) {
  // nbv samples its tree from its own seed: --seed gives it, so a sweep over seeds runs different trees; --set wins.
  auto plannerSeed = [](const NavRun& run) {
    return json::parse(readFile(run.dir / "summary.json"))["config"]["nbv"]["seed"].get<int>();
  };
  const std::vector<std::string> base = {"navigate", "--world", "scene:forest", "--planner", "nbv", "--max-frames", "3"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const NavRun two = navigate(with({"--seed", "2"}), "nbv_seed_2");
  ASSERT_EQ(two.result.exit_code, 0) << two.result.err;
  EXPECT_EQ(plannerSeed(two), 2);
  const NavRun set = navigate(with({"--seed", "2", "--set", "nbv.seed=5"}), "nbv_seed_set");
  ASSERT_EQ(set.result.exit_code, 0) << set.result.err;
  EXPECT_EQ(plannerSeed(set), 5);
}

TEST(Navigate, HelpListsEveryParameterGroup) {
  const auto r = runHitmap({"navigate", "--help", "--planner", "gem_costmap"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* text : {"--max-frames", "map:", "controller:", "episode:", "gem_costmap:", "max_linear_mps",
                           "frame_period_s", "stuck_window_s", "look_around_rps"})
    EXPECT_NE(r.out.find(text), std::string::npos) << text;
}
