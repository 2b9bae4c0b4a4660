// `hitmap mapping-bench` (DESIGN 8): a short run's JSON is complete and self-consistent, the file equals the
// printed line, the same seed gives the same frames and the same octree, and bad input exits 2 with one line.
// Times are only checked to be positive (no wall-clock thresholds in tests).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/RunCommand.h"

using hitmap::test::runHitmap;
using nlohmann::json;

namespace {

std::filesystem::path scratchDir() {
  static const std::filesystem::path dir = hitmap::test::scratchDirectory("mapping_bench_test");
  return dir;
}

json runBench(const std::vector<std::string>& extra, const std::string& out_name) {
  std::vector<std::string> args = {"mapping-bench", "--out", (scratchDir() / out_name).string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = runHitmap(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return json::parse(r.lastLine());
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

TEST(MappingBench, ShortRunOnBugtrapIsConsistent) {
  SCOPED_TRACE("seed 7");
  const json j = runBench({"--world", "scene:bugtrap", "--frames", "20", "--seed", "7"}, "sim20");
  for (const char* key : {"hitmap_ms_p50", "hitmap_ms_p95", "octomap_ms_p50", "octomap_ms_p95", "ratio",
                          "hitmap_bytes", "octomap_bytes", "octomap_leaves", "points_per_frame", "points_total",
                          "frames", "hitmap_stage_ms_p50", "collisions", "path_length_m"})
    ASSERT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["profile"], "sim");
  EXPECT_EQ(j["frames"].get<int>(), 20);
  EXPECT_DOUBLE_EQ(j["window_m"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(j["resolution_m"].get<double>(), 0.1);
  EXPECT_EQ(j["sensor"]["type"], "depth_camera");
  EXPECT_EQ(j["collisions"].get<int>(), 0);  // the walk looks ahead and turns away
  EXPECT_GT(j["path_length_m"].get<double>(), 0.5);
  // The average is the stored total over the stored frame count; a 160 x 120 frame has at most 19200 points,
  // and in the bug trap the floor alone fills the lower half of the image.
  const double ppf = j["points_per_frame"].get<double>();
  EXPECT_DOUBLE_EQ(ppf, j["points_total"].get<double>() / 20.0);
  EXPECT_GT(ppf, 160.0 * 60.0);
  EXPECT_LE(ppf, 160.0 * 120.0);
  const double h = j["hitmap_ms_p50"].get<double>(), o = j["octomap_ms_p50"].get<double>();
  EXPECT_GT(h, 0.0);
  EXPECT_GT(o, 0.0);
  EXPECT_GE(j["hitmap_ms_p95"].get<double>(), h);
  EXPECT_GE(j["octomap_ms_p95"].get<double>(), o);
  EXPECT_NEAR(j["ratio"].get<double>(), o / h, 1e-9 * o / h);
  for (const char* stage : {"integrate", "traversability", "inflation", "frontiers"})
    EXPECT_GT(j["hitmap_stage_ms_p50"][stage].get<double>(), 0.0) << stage;
  EXPECT_GT(j["hitmap_bytes"].get<double>(), 0.0);
  EXPECT_TRUE(j["hitmap_bytes_constant"].get<bool>());
  EXPECT_GT(j["octomap_bytes"].get<double>(), 0.0);
  EXPECT_GT(j["octomap_leaves"].get<double>(), 0.0);

  const auto file = scratchDir() / "sim20" / "mapping_bench.json";
  ASSERT_TRUE(std::filesystem::exists(file));
  std::ifstream in(file);
  EXPECT_EQ(json::parse(in), j);
}

TEST(MappingBench, SameSeedSameFramesAndOctree) {
  SCOPED_TRACE("seeds 3 and 4");
  const std::vector<std::string> base = {"--world", "scene:bugtrap", "--frames", "8"};
  auto with = [&](const std::string& seed) {
    auto a = base;
    a.insert(a.end(), {"--seed", seed});
    return a;
  };
  const json a = runBench(with("3"), "det_a"), b = runBench(with("3"), "det_b"), c = runBench(with("4"), "det_c");
  EXPECT_EQ(a["points_total"], b["points_total"]);
  EXPECT_EQ(a["points_per_frame"], b["points_per_frame"]);
  EXPECT_EQ(a["octomap_leaves"], b["octomap_leaves"]);
  EXPECT_EQ(a["octomap_bytes"], b["octomap_bytes"]);
  EXPECT_EQ(a["hitmap_bytes"], b["hitmap_bytes"]);
  EXPECT_EQ(a["path_length_m"], b["path_length_m"]);
  EXPECT_EQ(a["reached_cells_p50"], b["reached_cells_p50"]);
  // Another seed drives another walk.
  EXPECT_NE(a["path_length_m"], c["path_length_m"]);
}

TEST(MappingBench, RealProfileUsesLidarAndWideWindow) {
  const json j = runBench({"--world", "scene:bugtrap", "--profile", "real", "--frames", "3"}, "real3");
  EXPECT_EQ(j["profile"], "real");
  EXPECT_DOUBLE_EQ(j["window_m"].get<double>(), 15.0);
  EXPECT_DOUBLE_EQ(j["resolution_m"].get<double>(), 0.2);
  EXPECT_EQ(j["sensor"]["type"], "lidar");
  EXPECT_DOUBLE_EQ(j["octomap_max_range_m"].get<double>(), 15.0);
  const double ppf = j["points_per_frame"].get<double>();
  EXPECT_DOUBLE_EQ(ppf, j["points_total"].get<double>() / 3.0);
  EXPECT_GT(ppf, 0.0);
  EXPECT_LE(ppf, 32.0 * 1800.0);
}

TEST(MappingBench, BadInputExitsTwoWithOneLine) {
  const std::string out = (scratchDir() / "bad").string();
  const std::vector<std::string> ok = {"mapping-bench", "--world", "scene:bugtrap", "--out", out};
  auto with = [&](std::vector<std::string> extra) {
    auto a = ok;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  expectRefused(with({"--profile", "fast"}), "--profile 'fast' is not a profile");
  expectRefused(with({"--frames", "0"}), "--frames must be >= 1");
  expectRefused(with({"--frames", "ten"}), "--frames 'ten' is not an integer");
  expectRefused(with({"--seed", "1.5"}), "--seed '1.5' is not an integer");
  expectRefused(with({"--speed", "2"}), "--speed");
  expectRefused(with({"--config", "x.yaml"}), "x.yaml: cannot open the config file");
  expectRefused({"mapping-bench", "--out", out}, "--world");
  expectRefused(with({"--start", "1,2,3,4"}), "--start '1,2,3,4' is not X,Y or X,Y,YAW");
  expectRefused(with({"--start", "-50,-50"}), "outside the world");

  // A Moving AI map with a 3 x 3 m block in the middle: no default start, and a start on the block collides.
  const auto map = scratchDir() / "block.map";
  std::ofstream(map) << "type octile\nheight 5\nwidth 5\nmap\n.....\n.@@@.\n.@@@.\n.@@@.\n.....\n";
  expectRefused({"mapping-bench", "--world", map.string(), "--out", out}, "has no default start");
  expectRefused({"mapping-bench", "--world", map.string(), "--start", "2.5,2.5", "--out", out}, map.string());
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(out) / "mapping_bench.json"));
}

}  // namespace
