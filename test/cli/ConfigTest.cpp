// --config FILE and --set key=value in `hitmap snapshot` and `hitmap mapping-bench`: they change the run (the
// window's cell count follows elevation.size_m / resolution_m, a larger robot radius frees fewer cells), the
// JSON echoes the effective parameters and that echo reproduces the run, experiments/config/{sim,real}.yaml
// reproduce the two profiles exactly, and bad keys or values exit 2 with one line naming the file:line or
// the --set and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/Expect.h"
#include "support/RunCommand.h"

using hitmap::test::runHitmap;
using hitmap::test::ScratchDir;
using nlohmann::json;

namespace {

const std::string kConfigDir = std::string(HITMAP_SOURCE_DIR) + "/experiments/config/";
// The bug trap's start, facing the closed end of the U pocket (SnapshotTest): floor, a wall and a frontier.
const std::vector<std::string> kBugTrap = {"--world", "scene:bugtrap", "--pose", "7.5,4.5,1.5708"};

std::string scratch() {
  static const std::string dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("hitmap_config_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir;
}

// Runs `hitmap snapshot` on the bug trap with the extra arguments (cached: the same arguments, the same run).
json snapshot(const std::vector<std::string>& extra) {
  static std::map<std::vector<std::string>, json> cache;
  if (const auto it = cache.find(extra); it != cache.end()) return it->second;
  static int run = 0;
  std::vector<std::string> args = {"snapshot", "--out", scratch() + "/snap" + std::to_string(run++)};
  args.insert(args.end(), kBugTrap.begin(), kBugTrap.end());
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = runHitmap(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return json();
  return cache[extra] = json::parse(r.lastLine());
}

// The whole output but what may differ between runs of the same parameters: the names of their sources and
// the times.
json withoutSources(json j) {
  for (const char* key : {"profile", "config_files", "set", "ms"}) j.erase(key);
  return j;
}

long cells(const json& j) {
  return j["traversable_cells"].get<long>() + j["non_traversable_cells"].get<long>() + j["unknown_cells"].get<long>();
}

// Exit 2, exactly one stderr line, equal to "hitmap COMMAND: " + message. (Every kind of error is checked in
// ParamTableTest; these are the CLI's path for a few.)
void expectRefused(const std::vector<std::string>& args, const std::string& message) {
  SCOPED_TRACE(message);
  const auto r = runHitmap(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "hitmap " + args[0] + ": " + message + "\n");
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(Config, SetChangesTheWindowAndTheRadiusAndIsEchoed) {
  SCOPED_TRACE("seed 0");
  const json base = snapshot({});
  ASSERT_FALSE(base.is_null());
  EXPECT_EQ(base["params"]["elevation"]["size_m"], 5.0);
  EXPECT_EQ(base["params"]["inflation"]["robot_radius_m"], 0.2);
  EXPECT_EQ(base["params"]["sensor"], "depth_camera");
  EXPECT_EQ(base["params"]["traversability"]["max_variance_m2"], "inf");
  EXPECT_EQ(base["set"], json::array());
  EXPECT_EQ(base["config_files"], json::array());
  EXPECT_EQ(cells(base), 50 * 50);

  // A 3 m window at 0.1 m: 30 x 30 cells (the later --set wins).
  const json small = snapshot({"--set", "elevation.size_m=4", "--set", "elevation.size_m=3"});
  ASSERT_FALSE(small.is_null());
  EXPECT_EQ(small["params"]["elevation"]["size_m"], 3.0);
  EXPECT_EQ(small["window"]["size_cells"], 30);
  EXPECT_EQ(cells(small), 30 * 30);
  EXPECT_EQ(small["set"], (json{"elevation.size_m=4", "elevation.size_m=3"}));
  EXPECT_EQ(small["points"], base["points"]);  // the same sensing
  EXPECT_LT(small["known_cells"].get<long>(), base["known_cells"].get<long>());

  // A wider robot: the same traversability, fewer free cells.
  const json wide = snapshot({"--set", "inflation.robot_radius_m=0.3"});
  ASSERT_FALSE(wide.is_null());
  EXPECT_EQ(wide["params"]["inflation"]["robot_radius_m"], 0.3);
  EXPECT_EQ(wide["traversable_cells"], base["traversable_cells"]);
  EXPECT_LT(wide["free_cells"].get<long>(), base["free_cells"].get<long>());
  EXPECT_GT(wide["free_cells"].get<long>(), 0);

  // The echo is a config file: fed back, it gives the same run.
  const std::string echo = scratch() + "/echo.json";
  std::ofstream(echo) << wide["params"].dump(2);
  const json again = snapshot({"--config", echo});
  ASSERT_FALSE(again.is_null());
  EXPECT_EQ(withoutSources(again), withoutSources(wide));
}

TEST(Config, FilesThenSetsInTheOrderGiven) {
  SCOPED_TRACE("seed 0");
  ScratchDir dir;
  const std::string a =
      dir.write("a.yaml", "elevation:\n  size_m: 4.0\n  resolution_m: 0.2\ninflation.robot_radius_m: 0.3\n");
  const std::string b = dir.write("b.yaml", "elevation: {size_m: 6}\n");
  const json j = snapshot({"--config", a, "--set", "elevation.resolution_m=0.1", "--config", b});
  ASSERT_FALSE(j.is_null());
  // a, then b (size 6 m), then the --set (0.1 m): 60 x 60 cells.
  EXPECT_EQ(j["params"]["elevation"]["size_m"], 6.0);
  EXPECT_EQ(j["params"]["elevation"]["resolution_m"], 0.1);
  EXPECT_EQ(j["params"]["inflation"]["robot_radius_m"], 0.3);
  EXPECT_EQ(j["window"]["size_cells"], 60);
  EXPECT_EQ(j["window"]["resolution_m"], 0.1);
  EXPECT_EQ(cells(j), 60 * 60);
  EXPECT_EQ(j["config_files"], (json{a, b}));
}

// Each file turns either profile into its own: the whole output matches, parameters and counts.
TEST(Config, ProfileFilesReproduceTheProfiles) {
  SCOPED_TRACE("seed 0");
  const json sim = snapshot({}), real = snapshot({"--profile", "real"});
  const json sim_file = snapshot({"--profile", "real", "--config", kConfigDir + "sim.yaml"});
  const json real_file = snapshot({"--profile", "sim", "--config", kConfigDir + "real.yaml"});
  ASSERT_FALSE(sim.is_null() || real.is_null() || sim_file.is_null() || real_file.is_null());
  EXPECT_EQ(sim_file["params"], sim["params"]);
  EXPECT_EQ(real_file["params"], real["params"]);
  EXPECT_EQ(withoutSources(sim_file), withoutSources(sim));
  EXPECT_EQ(withoutSources(real_file), withoutSources(real));
  EXPECT_NE(sim["params"], real["params"]);
  EXPECT_EQ(real["params"]["sensor"], "lidar");
  EXPECT_EQ(real["window"]["size_cells"], 75);
}

// (ProfileFilesReproduceTheProfiles checks the values of both files; this, that real.yaml is the listing.)
TEST(Config, HelpListsTheProfilesValuesAsTheConfigFiles) {
  const auto r = runHitmap({"snapshot", "--help", "--profile", "real"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The listing (from its first key on) is the file's body after its header comments.
  const std::string file = readFile(kConfigDir + "real.yaml");
  const std::size_t from_file = file.find("\nsensor:"), from_help = r.out.find("\nsensor:");
  ASSERT_NE(from_file, std::string::npos);
  ASSERT_NE(from_help, std::string::npos) << r.out;
  EXPECT_EQ(r.out.substr(from_help), file.substr(from_file));
  const auto bench = runHitmap({"mapping-bench", "--help"});
  ASSERT_EQ(bench.exit_code, 0);
  hitmap::test::expectContains(bench.out, {"--config FILE.yaml", "--set key=value", "\nrobot:\n  radius_m: 0.2",
                                           "\nwalk:\n  frame_period_s: 0.5", "\nelevation:\n  size_m: 5.0"});
}

TEST(Config, MappingBenchTakesConfigAndSet) {
  SCOPED_TRACE("seed 3");
  const auto r = runHitmap({"mapping-bench", "--world", "scene:bugtrap", "--frames", "2", "--seed", "3", "--out",
                            scratch() + "/bench", "--config", kConfigDir + "real.yaml", "--set", "lidar.beams=16",
                            "--set", "robot.max_linear_mps=0.1", "--set", "walk.frame_period_s=1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.lastLine());
  EXPECT_EQ(j["params"]["lidar"]["beams"], 16);
  EXPECT_EQ(j["params"]["robot"]["max_linear_mps"], 0.1);
  EXPECT_EQ(j["params"]["walk"]["frame_period_s"], 1.0);
  EXPECT_EQ(j["sensor"]["type"], "lidar");
  EXPECT_EQ(j["sensor"]["beams"], 16);
  EXPECT_EQ(j["window_m"], 15.0);
  EXPECT_EQ(j["resolution_m"], 0.2);
  EXPECT_LE(j["points_per_frame"].get<double>(), 16.0 * 1800.0);
  // One move of at most 0.1 m/s for 1 s.
  EXPECT_GT(j["path_length_m"].get<double>(), 0.0);
  EXPECT_LE(j["path_length_m"].get<double>(), 0.1 + 1e-9);
}

TEST(Config, BadKeysAndValuesExitTwoWithOneLine) {
  ScratchDir dir;
  std::vector<std::string> snap = {"snapshot", "--out", dir.file("o")};
  snap.insert(snap.end(), kBugTrap.begin(), kBugTrap.end());
  const auto with = [](std::vector<std::string> args, const std::vector<std::string>& extra) {
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  const std::string typo = dir.write("typo.yaml", "elevation:\n  size_m: 4\n  resolutoin_m: 0.2\n");
  expectRefused(with(snap, {"--config", typo}),
                typo + ":3: unknown key 'elevation.resolutoin_m' (did you mean 'elevation.resolution_m'?)");
  expectRefused(with(snap, {"--config", dir.file("missing.yaml")}),
                dir.file("missing.yaml") + ": cannot open the config file (no such file)");
  expectRefused(with(snap, {"--set", "elevation.size_m=abc"}),
                "--set 'elevation.size_m=abc': elevation.size_m: expected a number, got 'abc'");
  // robot.* belongs to mapping-bench only.
  expectRefused(with(snap, {"--set", "robot.radius_m=0.3"}),
                "--set 'robot.radius_m=0.3': unknown key 'robot.radius_m' (did you mean 'inflation.robot_radius_m'?)");
  // Typed right but out of the component's range: its constructor names the field.
  expectRefused(with(snap, {"--set", "elevation.size_m=5.05"}),
                "LocalElevationMap: size_m must be a whole number of cells of resolution_m, got 5.05");

  const std::vector<std::string> bench = {"mapping-bench", "--world",    "scene:bugtrap", "--frames", "1",
                                          "--out",         dir.file("b")};
  expectRefused(with(bench, {"--set", "walk.lookahead_s=0"}), "walk.lookahead_s must be in (0, 3600] s, got 0.0");
  EXPECT_FALSE(std::filesystem::exists(dir.file("o")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("b")));
}
