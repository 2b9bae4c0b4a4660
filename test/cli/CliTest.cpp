// The `hitmap` command line: exit codes, last-line JSON, world info against values computed independently
// from the files, and one clear stderr line for every kind of bad input (DESIGN.md section 8).
#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/RunCommand.h"
#include "support/SharedData.h"

using hitmap::test::runHitmap;
using hitmap::test::sharedData;
using nlohmann::json;

namespace {

std::filesystem::path scratchDir() {
  static const std::filesystem::path dir = hitmap::test::scratchDirectory("cli_test");
  return dir;
}

std::string writeFile(const std::string& name, const std::string& content) {
  const auto path = scratchDir() / name;
  std::ofstream(path, std::ios::binary) << content;
  return path.string();
}

json infoOf(const std::vector<std::string>& args) {
  const auto r = runHitmap(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return json::parse(r.lastLine());
}

// Reads width and height from a binary PGM header (independently of the loaders).
std::pair<int, int> pgmSize(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int w = 0, h = 0;
  in >> magic;
  auto skip = [&] {
    in >> std::ws;
    while (in.peek() == '#') {
      std::string line;
      std::getline(in, line);
      in >> std::ws;
    }
  };
  skip();
  in >> w;
  skip();
  in >> h;
  return {w, h};
}

void expectBounds(const json& j, double min_x, double max_x, double min_y, double max_y, double tol) {
  EXPECT_NEAR(j["bounds"]["min_x"].get<double>(), min_x, tol);
  EXPECT_NEAR(j["bounds"]["max_x"].get<double>(), max_x, tol);
  EXPECT_NEAR(j["bounds"]["min_y"].get<double>(), min_y, tol);
  EXPECT_NEAR(j["bounds"]["max_y"].get<double>(), max_y, tol);
  EXPECT_EQ(j["cells"].get<long>(), j["size_x"].get<long>() * j["size_y"].get<long>());
  EXPECT_EQ(j["blocked_cells"].get<long>() + j["free_cells"].get<long>(), j["cells"].get<long>());
}

// Bad input must exit 2 with exactly one stderr line that names `needle` (the file or key).
void expectBadInput(const std::vector<std::string>& args, const std::string& needle) {
  const auto r = runHitmap(args);
  std::string joined;
  for (const auto& a : args) joined += a + " ";
  EXPECT_EQ(r.exit_code, 2) << joined << "\nstderr: " << r.err;
  ASSERT_FALSE(r.err.empty()) << joined;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line for " << joined << ":\n" << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr does not name '" << needle << "': " << r.err;
}

}  // namespace

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(runHitmap({}).exit_code, 2);
  EXPECT_EQ(runHitmap({"--help"}).exit_code, 0);
  expectBadInput({"frobnicate"}, "unknown command 'frobnicate'");
  expectBadInput({"world", "info"}, "expected one WORLD argument");
  expectBadInput({"world"}, "expected a verb");
  expectBadInput({"world", "paint", "scene:bugtrap"}, "unknown world verb 'paint'");
  EXPECT_EQ(runHitmap({"world", "--help"}).exit_code, 0);
  expectBadInput({"world", "info", "scene:bugtrap", "--bogus", "1"}, "unknown option --bogus");
  expectBadInput({"world", "render", "scene:bugtrap"}, "missing required option --out");
  expectBadInput({"world", "info", "scene:nosuchscene"}, "nosuchscene");
}

TEST(Cli, SceneInfoIsConsistentJson) {
  const json j = infoOf({"world", "info", "scene:bugtrap?seed=1"});
  EXPECT_EQ(j["name"], "scene:bugtrap");
  expectBounds(j, j["bounds"]["min_x"], j["bounds"]["max_x"], j["bounds"]["min_y"], j["bounds"]["max_y"], 0.0);
  EXPECT_GT(j["blocked_cells"].get<long>(), 0);
  EXPECT_FALSE(j["first_query"].is_null());
}

TEST(Cli, MapServerInfoMatchesImageSizeTimesResolutionPlusOrigin) {
  HITMAP_REQUIRE_SHARED_DATA("maps/turtlebot3_world/turtlebot3_world.yaml");
  // turtlebot3_world.yaml: resolution 0.05, origin (-10, -10); willow-full-0.05.yaml: 0.05, origin (0, 0).
  auto [w, h] = pgmSize(sharedData("maps/turtlebot3_world/turtlebot3_world.pgm"));
  json j = infoOf({"world", "info", sharedData("maps/turtlebot3_world/turtlebot3_world.yaml")});
  expectBounds(j, -10.0, -10.0 + w * 0.05, -10.0, -10.0 + h * 0.05, 1e-9);
  EXPECT_EQ(j["cells"].get<long>(), static_cast<long>(w) * h);
  std::tie(w, h) = pgmSize(sharedData("maps/willow_garage/willow-full-0.05.pgm"));
  j = infoOf({"world", "info", sharedData("maps/willow_garage/willow-full-0.05.yaml")});
  expectBounds(j, 0.0, w * 0.05, 0.0, h * 0.05, 1e-9);
  EXPECT_EQ(w, 1165);
  EXPECT_EQ(h, 945);
}

TEST(Cli, MovingAiInfoMatchesWidthTimesCellSize) {
  HITMAP_REQUIRE_SHARED_DATA("movingai/arena/arena.map");
  const std::string arena = sharedData("movingai/arena/arena.map");
  expectBounds(infoOf({"world", "info", arena}), 0.0, 49.0, 0.0, 49.0, 1e-9);
  expectBounds(infoOf({"world", "info", arena, "--cell-size", "0.5"}), 0.0, 24.5, 0.0, 24.5, 1e-9);
  expectBounds(infoOf({"world", "info", sharedData("movingai/maze512-32-9/maze512-32-9.map")}), 0.0, 512.0, 0.0,
               512.0, 1e-9);
  // The scenario file: 160 queries (lines after 'version 1').
  const json j = infoOf({"world", "info", arena, "--scen", arena + ".scen"});
  EXPECT_EQ(j["queries"].get<int>(), 160);
}

TEST(Cli, SdfInfoMatchesOuterWallExtents) {
  HITMAP_REQUIRE_SHARED_DATA("sdf/turtlebot3_dqn_stages/worlds/turtlebot3_dqn_stage1.world");
  // models/turtlebot3_dqn_world/model.sdf: walls 5 x 0.15 m centred at +-2.425 m, so the outer faces
  // are at +-(2.425 + 0.075) = +-2.5 m on both axes.
  for (int stage = 1; stage <= 4; ++stage) {
    const auto path = sharedData("sdf/turtlebot3_dqn_stages/worlds/turtlebot3_dqn_stage" + std::to_string(stage) +
                                 ".world");
    const auto r = runHitmap({"world", "info", path});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json j = json::parse(r.lastLine());
    expectBounds(j, -2.5, 2.5, -2.5, 2.5, 1e-6);
    // The Fuel ground plane cannot be resolved offline: it is named in the warnings, not dropped silently.
    bool named = false;
    for (const auto& w : j["warnings"]) named |= w.get<std::string>().find("Ground Plane") != std::string::npos;
    EXPECT_TRUE(named) << j["warnings"].dump();
  }
  expectBadInput({"world", "info",
                  sharedData("sdf/turtlebot3_dqn_stages/worlds/turtlebot3_dqn_stage1.world") + "?strict=true"},
                 "Ground Plane");
}

TEST(Cli, PointCloudInfoMatchesCloudMinMax) {
  HITMAP_REQUIRE_SHARED_DATA("clouds/outdoor_velodyne/251370668.pcd");
  // The scan's x/y extent through PCL (points at exactly (0, 0, 0) are the scanner's no-return marker and
  // are dropped by the loader); bounds start at the minimum and end within one 0.1 m cell past the maximum.
  const std::string pcd = sharedData("clouds/outdoor_velodyne/251370668.pcd");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(pcd, cloud), 0);
  double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
  for (const auto& p : cloud.points) {
    if (!std::isfinite(p.x) || (p.x == 0.0f && p.y == 0.0f && p.z == 0.0f)) continue;
    min_x = std::min<double>(min_x, p.x);
    max_x = std::max<double>(max_x, p.x);
    min_y = std::min<double>(min_y, p.y);
    max_y = std::max<double>(max_y, p.y);
  }
  json j = infoOf({"world", "info", pcd});
  EXPECT_NEAR(j["bounds"]["min_x"].get<double>(), min_x, 1e-6);
  EXPECT_NEAR(j["bounds"]["min_y"].get<double>(), min_y, 1e-6);
  EXPECT_NEAR(j["bounds"]["max_x"].get<double>(), max_x, 0.1);
  EXPECT_NEAR(j["bounds"]["max_y"].get<double>(), max_y, 0.1);
  EXPECT_EQ(j["cells"].get<long>(), j["size_x"].get<long>() * j["size_y"].get<long>());

  HITMAP_REQUIRE_SHARED_DATA("clouds/fr079/geb079.bt");
  // The octree's occupied leaves (their cubes, not just centres) give the extent.
  const std::string bt = sharedData("clouds/fr079/geb079.bt");
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(bt));
  min_x = min_y = 1e9;
  max_x = max_y = -1e9;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double h = 0.5 * it.getSize();
    min_x = std::min(min_x, it.getX() - h);
    max_x = std::max(max_x, it.getX() + h);
    min_y = std::min(min_y, it.getY() - h);
    max_y = std::max(max_y, it.getY() + h);
  }
  j = infoOf({"world", "info", bt});
  EXPECT_NEAR(j["bounds"]["min_x"].get<double>(), min_x, 1e-6);
  EXPECT_NEAR(j["bounds"]["min_y"].get<double>(), min_y, 1e-6);
  EXPECT_NEAR(j["bounds"]["max_x"].get<double>(), max_x, 0.1);
  EXPECT_NEAR(j["bounds"]["max_y"].get<double>(), max_y, 0.1);
  EXPECT_GT(j["void_cells"].get<long>(), 0);
}

TEST(Cli, RenderWritesPng) {
  const auto out = (scratchDir() / "bugtrap.png").string();
  const auto r = runHitmap({"world", "render", "scene:bugtrap", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream png(out, std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  expectBadInput({"world", "render", "scene:bugtrap", "--out", (scratchDir() / "no/such/dir/x.png").string()},
                 "no/such/dir/x.png");
}

TEST(Cli, BadFilesExitTwoWithOneLineNamingTheFile) {
  const std::string pgm = writeFile("trunc.pgm", "P5\n10 10\n255\n" + std::string(20, '\x7f'));
  const std::string yaml_trunc = writeFile("trunc.yaml", "image: trunc.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"
                                                          "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  expectBadInput({"world", "info", yaml_trunc}, "trunc.pgm");
  const std::string yaml_type = writeFile("type.yaml", "image: trunc.pgm\nresolution: abc\norigin: [0, 0, 0]\n"
                                                       "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  expectBadInput({"world", "info", yaml_type}, "resolution");
  const std::string yaml_neg = writeFile("neg.yaml", "image: trunc.pgm\nresolution: -0.05\norigin: [0, 0, 0]\n"
                                                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  expectBadInput({"world", "info", yaml_neg}, "resolution");
  const std::string yaml_missing = writeFile("missing.yaml", "image: nothere.pgm\nresolution: 0.05\n"
                                                             "origin: [0, 0, 0]\nnegate: 0\n"
                                                             "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  expectBadInput({"world", "info", yaml_missing}, "nothere.pgm");
  const std::string yaml_bad = writeFile("bad.yaml", "image: [unclosed\n");
  expectBadInput({"world", "info", yaml_bad}, "bad.yaml");

  const std::string map_bad = writeFile("bad.map", "type octile\nheight 2\nwidth 3\nmap\n..#\n...\n");
  expectBadInput({"world", "info", map_bad}, "bad.map");
  const std::string map_short = writeFile("short.map", "type octile\nheight 3\nwidth 3\nmap\n...\n...\n");
  expectBadInput({"world", "info", map_short}, "short.map");
  const std::string map_ok = writeFile("ok.map", "type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n..@\r\n...\r\n");
  EXPECT_EQ(runHitmap({"world", "info", map_ok}).exit_code, 0);
  const std::string scen_bad = writeFile("bad.scen", "version 1\n0\tok.map\t5\t5\t0\t0\t1\t1\t1.4\n");
  expectBadInput({"world", "info", map_ok, "--scen", scen_bad}, "bad.scen");
  expectBadInput({"world", "info", map_ok + "?cel_size=2"}, "cel_size");
  expectBadInput({"world", "info", map_ok, "--cell-size", "-1"}, "cell_size");

  const std::string sdf_bad = writeFile("bad.world", "<?xml version=\"1.0\"?>\n<sdf version=\"1.8\"><world name=\"x\">\n");
  expectBadInput({"world", "info", sdf_bad}, "bad.world");
  const std::string pcd_bad = writeFile("bad.pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4\n");
  expectBadInput({"world", "info", pcd_bad}, "bad.pcd");
  const std::string bt_bad = writeFile("bad.bt", "# not an octree\n");
  expectBadInput({"world", "info", bt_bad}, "bad.bt");
  expectBadInput({"world", "info", (scratchDir() / "absent.pcd").string()}, "absent.pcd");
  expectBadInput({"world", "info", writeFile("x.txt", "hello")}, "x.txt");
}
