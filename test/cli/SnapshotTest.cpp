// `hitmap snapshot`: layers written, counts consistent with each other and with the scene, bad input refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/Expect.h"
#include "support/RunCommand.h"
#include "support/SharedData.h"

using hitmap::test::runHitmap;
using hitmap::test::ScratchDir;
using nlohmann::json;

namespace {

json snapshot(const std::vector<std::string>& args, const std::string& out) {
  std::vector<std::string> full = {"snapshot", "--out", out};
  full.insert(full.end(), args.begin(), args.end());
  const auto r = runHitmap(full);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? json::parse(r.lastLine()) : json();
}

void expectConsistent(const json& j, const std::string& out) {
  for (const char* layer : {"elevation", "traversability", "inflation", "frontiers"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + layer + ".png")) << layer;
  EXPECT_TRUE(std::filesystem::exists(out + "/snapshot.json"));
  const long cells = j["window"]["size_cells"].get<long>() * j["window"]["size_cells"].get<long>();
  EXPECT_EQ(j["known_cells"].get<long>(),
            j["traversable_cells"].get<long>() + j["non_traversable_cells"].get<long>() + j["sparse_cells"].get<long>());
  EXPECT_EQ(j["traversable_cells"].get<long>() + j["non_traversable_cells"].get<long>() + j["unknown_cells"].get<long>(),
            cells);
  EXPECT_LE(j["free_cells"].get<long>(), j["traversable_cells"].get<long>());
  EXPECT_LE(j["frontier_cells"].get<long>(), j["free_cells"].get<long>());
  long in_clusters = 0;
  for (const auto& c : j["frontier_clusters"]) in_clusters += c["size"].get<long>();
  EXPECT_EQ(in_clusters, j["frontier_cells"].get<long>());
  EXPECT_EQ(j["clusters"].get<long>(), static_cast<long>(j["frontier_clusters"].size()));
  const auto& s = j["integration"];
  EXPECT_EQ(s["points_in"].get<long>(), j["points"].get<long>());
  EXPECT_EQ(s["points_in"].get<long>(), s["non_finite"].get<long>() + s["outside_window"].get<long>() +
                                            s["outside_band"].get<long>() + s["initialized"].get<long>() +
                                            s["fused"].get<long>() + s["replaced"].get<long>() + s["rejected"].get<long>());
}

}  // namespace

// The bug trap's start faces the closed end of the U pocket, 1.4 m ahead: the camera sees floor up to the
// wall, the wall is an obstacle, and the only frontier lies along the floor's seen edge.
TEST(Snapshot, BugTrapStartSeesFloorAndTheWallOfThePocket) {
  ScratchDir dir;
  const json j = snapshot({"--world", "scene:bugtrap", "--pose", "7.5,4.5,1.5708"}, dir.file("bt"));
  expectConsistent(j, dir.file("bt"));
  EXPECT_EQ(j["profile"], "sim");
  EXPECT_EQ(j["window"]["size_cells"], 50);
  EXPECT_GT(j["traversable_cells"].get<long>(), 100);
  EXPECT_GT(j["non_traversable_cells"].get<long>(), 20);  // the pocket's wall
  EXPECT_GE(j["clusters"].get<long>(), 1);
  // The same seed gives the same counts.
  const json again = snapshot({"--world", "scene:bugtrap", "--pose", "7.5,4.5,1.5708"}, dir.file("bt2"));
  for (const char* key : {"known_cells", "traversable_cells", "free_cells", "frontier_cells", "points"})
    EXPECT_EQ(j[key], again[key]) << key;
}

TEST(Snapshot, RealProfileOnTheSdfStages) {
  HITMAP_REQUIRE_SHARED_DATA("sdf/turtlebot3_dqn_stages/worlds/turtlebot3_dqn_stage1.world");
  ScratchDir dir;
  for (int stage = 1; stage <= 4; ++stage) {
    const std::string world = hitmap::test::sharedData("sdf/turtlebot3_dqn_stages/worlds/turtlebot3_dqn_stage" +
                                                       std::to_string(stage) + ".world");
    const std::string out = dir.file("stage" + std::to_string(stage));
    const json j = snapshot({"--world", world, "--pose", "0,0,0", "--profile", "real"}, out);
    expectConsistent(j, out);
    EXPECT_EQ(j["window"]["size_cells"], 75);
    // The 5 x 5 m arena inside a 15 m window: everything seen lies within the walls (25 m^2 = 625 cells).
    EXPECT_GT(j["known_cells"].get<long>(), 200);
    EXPECT_LE(j["known_cells"].get<long>(), 27 * 27);
    EXPECT_GT(j["non_traversable_cells"].get<long>(), 0);
  }
}

TEST(Snapshot, BadInputExitsTwoWithOneLine) {
  ScratchDir dir;
  const auto expectBad = [&](const std::vector<std::string>& args, const std::string& needle) {
    std::vector<std::string> full = {"snapshot"};
    full.insert(full.end(), args.begin(), args.end());
    const auto r = runHitmap(full);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  };
  const std::string out = dir.file("o");
  expectBad({"--world", "scene:bugtrap", "--pose", "7.5,4.5", "--out", out}, "--pose");
  expectBad({"--world", "scene:bugtrap", "--pose", "7.5,nan,0", "--out", out}, "--pose");
  expectBad({"--world", "scene:bugtrap", "--pose", "0,0,0", "--out", out}, "in collision");  // the outer wall
  expectBad({"--world", "scene:bugtrap", "--pose", "7.5,4.5,0", "--profile", "fast", "--out", out}, "--profile");
  expectBad({"--world", "scene:bugtrap", "--pose", "7.5,4.5,0"}, "--out");
  expectBad({"--world", "scene:bugtrap", "--pose", "7.5,4.5,0", "--out", out, "--set", "a=1"}, "unknown key 'a'");
  expectBad({"--world", dir.file("missing.yaml"), "--pose", "1,1,0", "--out", out}, "missing.yaml");
}
