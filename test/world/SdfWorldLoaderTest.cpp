#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/common/Options.h"
#include "hitmap/world/WorldLoader.h"
#include "support/SharedData.h"

using hitmap::Error;
using hitmap::Options;
using hitmap::world::loadSdfWorld;
using hitmap::world::World;
namespace fs = std::filesystem;
using Points = std::vector<std::pair<double, double>>;

namespace {

const char* const kStages = "sdf/turtlebot3_dqn_stages";

std::string stage(int n) {
  return hitmap::test::sharedData(std::string(kStages) + "/worlds/turtlebot3_dqn_stage" + std::to_string(n) +
                                  ".world");
}
std::string sharedModels() { return hitmap::test::sharedData(std::string(kStages) + "/models"); }

Options opts(const std::string& context, std::initializer_list<std::pair<std::string, std::string>> kv = {}) {
  Options o(context);
  for (const auto& [k, v] : kv) o.set(k, v);
  return o;
}

World load(const std::string& path, std::initializer_list<std::pair<std::string, std::string>> kv = {}) {
  return loadSdfWorld(path, opts(path, kv));
}

// The message of the hitmap::Error that loading throws ("" if it does not throw).
std::string loadError(const std::string& path, std::initializer_list<std::pair<std::string, std::string>> kv = {}) {
  try {
    load(path, kv);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

double topAt(const World& w, double x, double y) { return w.surfaceHeight(x, y); }
bool blockedAt(const World& w, double x, double y) {
  int ix = 0, iy = 0;
  if (!w.cellOf(x, y, ix, iy)) return true;
  return w.isBlocked(ix, iy);
}
bool hasWarning(const World& w, const std::string& a, const std::string& b = "") {
  for (const auto& text : w.warnings())
    if (text.find(a) != std::string::npos && text.find(b) != std::string::npos) return true;
  return false;
}
std::string allWarnings(const World& w) {
  std::string s;
  for (const auto& text : w.warnings()) s += text + "\n";
  return s;
}

void expectBounds(const World& w, double min_x, double max_x, double min_y, double max_y) {
  EXPECT_NEAR(w.bounds().min_x, min_x, 1e-9);
  EXPECT_NEAR(w.bounds().max_x, max_x, 1e-9);
  EXPECT_NEAR(w.bounds().min_y, min_y, 1e-9);
  EXPECT_NEAR(w.bounds().max_y, max_y, 1e-9);
}

// A fresh directory per test for the SDF files it writes.
class SdfFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) /
           ("hitmap_sdf_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& relative, const std::string& text) {
    const fs::path p = dir_ / relative;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
  // A world file holding the given SDF inside <world name="test">.
  std::string world(const std::string& relative, const std::string& body) {
    return write(relative, "<?xml version=\"1.0\"?>\n<sdf version=\"1.8\">\n<world name=\"test\">\n" + body +
                               "\n</world>\n</sdf>\n");
  }
  // A model:// directory with one box link (size 0.2 x 0.2 x 0.4) at the model's own pose.
  void boxModel(const std::string& models_dir, const std::string& name, const std::string& pose) {
    write(models_dir + "/" + name + "/model.config",
          "<?xml version=\"1.0\"?><model><name>" + name + "</name><sdf version=\"1.8\">model.sdf</sdf></model>\n");
    write(models_dir + "/" + name + "/model.sdf",
          "<?xml version=\"1.0\"?>\n<sdf version=\"1.8\"><model name=\"" + name + "\"><pose>" + pose +
              "</pose><link name=\"l\"><collision name=\"c\"><geometry><box><size>0.2 0.2 0.4</size></box>"
              "</geometry></collision></link></model></sdf>\n");
  }

  fs::path dir_;
};

std::string boxModelSdf(const std::string& name, const std::string& pose, const std::string& size,
                        const std::string& extra_link = "") {
  return "<model name=\"" + name + "\"><static>true</static><pose>" + pose +
         "</pose><link name=\"l\"><collision name=\"c\"><geometry><box><size>" + size +
         "</size></box></geometry></collision></link>" + extra_link + "</model>";
}

// Sets an environment variable for one scope and puts the old value back.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (had_) ::setenv(name_, old_.c_str(), 1);
    else ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

}  // namespace

// --- The four TurtleBot3 DQN stages (shared data) -----------------------------------------------------------
//
// Derivation from models/turtlebot3_dqn_world/**/model.sdf (cell centres lie at 0.025 + 0.05 k):
// - turtlebot3_square (all stages, pose 0): four 5 x 0.15 x 0.5 boxes at z 0.25 (top 0.5):
//   Wall_1 (2.425, 0, yaw 1.5708) spans x [2.35, 2.50], y [-2.5, 2.5]; Wall_3 mirrors it at x [-2.50, -2.35];
//   Wall_2 (0, 2.425, yaw 0) spans y [2.35, 2.50]; Wall_4 y [-2.50, -2.35]. Bounds [-2.5, 2.5]^2 = 100 x 100
//   cells; the ring is 3 cells thick: 100^2 - 94^2 = 1164 blocked cells.
// - obstacles (stages 2, 3; pose 0): cylinders r 0.15, length 0.5 at (+-1, +-1, 0.25), top 0.5. Centre
//   offsets +-0.025, +-0.075, +-0.125 per axis: all 36 pairs but the 4 with both at 0.125 lie within
//   0.15 (0.075^2 + 0.125^2 = 0.02125 <= 0.0225) -> 32 cells each; 1164 + 4 * 32 = 1292.
// - obstacle1 / obstacle2 (stage 4): model pose (2, 2, 0.25) / (-2, -2, 0.25), cylinder r 0.12, length
//   0.25 -> top 0.375; offsets 0.025 and 0.075 only (0.125 > 0.12): 4 x 4 = 16 cells each.
// - inner_walls (stage 4): seven 1 x 0.15 x 0.5 boxes (yaw +-1.5708 swaps the extents):
//   1 (-2.0, -1.5): x [-2.5, -1.5], y [-1.575, -1.425]   2 (-0.5, -2.0, -90): x [-0.575, -0.425], y [-2.5, -1.5]
//   3 (1.0, -1.0, 90): x [0.925, 1.075], y [-1.5, -0.5]  4 (1.2, 1.9, -90): x [1.125, 1.275], y [1.4, 2.4]
//   5 (1.9, 0.4): x [1.4, 2.4], y [0.325, 0.475]           6 (-0.5, 1.5): x [-1.0, 0.0], y [1.425, 1.575]
//   7 (-1.2, 0.092, -90): x [-1.275, -1.125], y [-0.408, 0.592]
//   The 0.15 sides have edges on cell centres (-1.575, -0.425, ...), which count as covered: each wall is
//   20 x 4 = 80 cells. Overlaps with the outer ring: wall 1 with Wall_3 (3 x 4 = 12), wall 2 with Wall_4
//   (12), wall 4 with Wall_2 (one row: 4), wall 5 with Wall_1 (one column: 4) -> 560 - 32 = 528 new cells.
//   Stage 4: 1164 + 528 + 2 * 16 = 1724.

class SdfStages : public ::testing::TestWithParam<int> {};

TEST_P(SdfStages, LoadWithModelPathFallback) {
  HITMAP_REQUIRE_SHARED_DATA(std::string(kStages) + "/worlds");
  const int n = GetParam();
  SCOPED_TRACE("stage " + std::to_string(n));
  const World w = load(stage(n));  // model:// found through <world dir>/../models
  EXPECT_EQ(w.name(), "dqn");
  EXPECT_EQ(w.source(), stage(n));
  EXPECT_DOUBLE_EQ(w.resolution(), 0.05);
  expectBounds(w, -2.5, 2.5, -2.5, 2.5);
  EXPECT_EQ(w.sizeX(), 100);
  EXPECT_EQ(w.sizeY(), 100);

  // The Fuel ground plane is the only thing left out.
  ASSERT_EQ(w.warnings().size(), 1u) << allWarnings(w);
  EXPECT_TRUE(hasWarning(w, "remote include 'https://fuel.gazebosim.org/1.0/OpenRobotics/models/Ground Plane'",
                         "skipped"))
      << allWarnings(w);

  // Outer walls, 3 cells thick, top 0.5; free just inside them.
  for (const auto& [x, y] : Points{{2.475, 0.0}, {2.375, 1.0}, {-2.475, -1.0}, {-2.375, 0.0}, {0.3, 2.475},
                             {0.0, 2.375}, {-0.7, -2.475}, {2.475, 2.475}, {-2.475, -2.475}}) {
    EXPECT_TRUE(blockedAt(w, x, y)) << x << ", " << y;
    EXPECT_NEAR(topAt(w, x, y), 0.5, 1e-6) << x << ", " << y;
  }
  for (const auto& [x, y] : Points{{2.325, 0.0}, {-2.325, 0.3}, {0.0, 2.325}, {0.5, -2.325}, {0.0, 0.0}}) {
    EXPECT_FALSE(blockedAt(w, x, y)) << x << ", " << y;
    EXPECT_NEAR(topAt(w, x, y), 0.0, 1e-9);
  }

  const std::size_t expected_blocked[] = {0, 1164, 1292, 1292, 1724};
  EXPECT_EQ(w.blockedCellCount(), expected_blocked[n]);

  if (n == 2 || n == 3) {
    for (const auto& [x, y] : Points{{1.0, 1.0}, {-1.0, 1.0}, {1.0, -1.0}, {-1.0, -1.0}}) {
      EXPECT_TRUE(blockedAt(w, x, y)) << x << ", " << y;
      EXPECT_NEAR(topAt(w, x, y), 0.5, 1e-6);
      EXPECT_TRUE(blockedAt(w, x + 0.1, y + 0.07));   // centre offsets 0.125, 0.075: inside r 0.15
      EXPECT_FALSE(blockedAt(w, x + 0.11, y + 0.11)); // 0.125, 0.125: outside
      EXPECT_FALSE(blockedAt(w, x + 0.2, y));
    }
  }
  if (n == 4) {
    for (const auto& [x, y] : Points{{2.0, 2.0}, {-2.0, -2.0}}) {
      EXPECT_TRUE(blockedAt(w, x, y));
      EXPECT_NEAR(topAt(w, x, y), 0.375, 1e-6);
      EXPECT_TRUE(blockedAt(w, x + 0.07, y - 0.07));
      EXPECT_FALSE(blockedAt(w, x + 0.11, y));  // centre offset 0.125 > 0.12
    }
    // One probe per inner wall, and the free cell just past its thin side.
    const double walls[7][4] = {{-2.0, -1.5, 0.0, 0.11},  {-0.5, -2.0, 0.11, 0.0}, {1.0, -1.0, 0.11, 0.0},
                                {1.2, 1.9, 0.11, 0.0},    {1.9, 0.4, 0.0, 0.11},  {-0.5, 1.5, 0.0, 0.11},
                                {-1.2, 0.092, 0.11, 0.0}};
    for (const auto& wall : walls) {
      EXPECT_TRUE(blockedAt(w, wall[0], wall[1])) << wall[0] << ", " << wall[1];
      EXPECT_NEAR(topAt(w, wall[0], wall[1]), 0.5, 1e-6);
      EXPECT_FALSE(blockedAt(w, wall[0] + wall[2], wall[1] + wall[3])) << wall[0] << ", " << wall[1];
    }
    // The rows whose centres sit on inner wall 1's edges y = -1.575 and -1.425 are covered, not the next.
    EXPECT_TRUE(blockedAt(w, -2.0, -1.574));
    EXPECT_TRUE(blockedAt(w, -2.0, -1.426));
    EXPECT_FALSE(blockedAt(w, -2.0, -1.624));
    EXPECT_FALSE(blockedAt(w, -2.0, -1.376));
  } else {
    EXPECT_FALSE(blockedAt(w, 2.0, 2.0));
    EXPECT_FALSE(blockedAt(w, 1.0, -1.4));
  }
}

INSTANTIATE_TEST_SUITE_P(Stages, SdfStages, ::testing::Values(1, 2, 3, 4));

TEST(SdfWorldLoader, StrictRefusesTheFuelInclude) {
  HITMAP_REQUIRE_SHARED_DATA(std::string(kStages) + "/worlds");
  const std::string message = loadError(stage(1), {{"strict", "true"}});
  EXPECT_NE(message.find(stage(1) + ": "), std::string::npos) << message;
  EXPECT_NE(message.find("https://fuel.gazebosim.org/1.0/OpenRobotics/models/Ground Plane"), std::string::npos)
      << message;
  EXPECT_NE(message.find("strict"), std::string::npos) << message;
}

TEST(SdfWorldLoader, ResolutionAndMarginOptions) {
  HITMAP_REQUIRE_SHARED_DATA(std::string(kStages) + "/worlds");
  // At 0.1 m the centres 2.35 and 2.45 are both under Wall_1 (x [2.35, 2.5]; 2.35 on its edge, which
  // counts): the ring is 2 cells thick, 50^2 - 46^2 = 384 cells.
  const World coarse = load(stage(1), {{"resolution", "0.1"}});
  EXPECT_EQ(coarse.sizeX(), 50);
  EXPECT_EQ(coarse.blockedCellCount(), 384u);
  // A 0.5 m margin: bounds [-3, 3], the ring itself unchanged.
  const World wide = load(stage(1), {{"margin", "0.5"}});
  expectBounds(wide, -3.0, 3.0, -3.0, 3.0);
  EXPECT_EQ(wide.blockedCellCount(), 1164u);
  EXPECT_FALSE(blockedAt(wide, 2.7, 0.0));
}

TEST(SdfWorldLoader, PrintsNothingOnANormalLoad) {
  HITMAP_REQUIRE_SHARED_DATA(std::string(kStages) + "/worlds");
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  const World w = load(stage(4));
  const std::string err = ::testing::internal::GetCapturedStderr();
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(err, "");
  EXPECT_EQ(out, "");
  EXPECT_EQ(w.warnings().size(), 1u);
}

TEST(SdfWorldLoader, LinksIntoLoadWorldWithItsOptions) {
  HITMAP_REQUIRE_SHARED_DATA(std::string(kStages) + "/worlds");
  // Through the URI front end: options are read by the loader, unknown ones refused.
  const World w = hitmap::world::loadWorld(stage(2) + "?resolution=0.1&ceiling=1.0&margin=0&strict=false");
  EXPECT_EQ(w.sizeX(), 50);
  EXPECT_TRUE(blockedAt(w, 1.0, 1.0));
  try {
    hitmap::world::loadWorld(stage(2) + "?resolutoin=0.1");
    ADD_FAILURE() << "unknown option accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("resolutoin"), std::string::npos) << e.what();
  }
}

// --- Worlds written by the tests ----------------------------------------------------------------------------

TEST_F(SdfFiles, IncludePoseOverridesTheModelsOwnPose) {
  HITMAP_REQUIRE_SHARED_DATA(std::string(kStages) + "/models");
  // obstacle1's model.sdf puts it at (2, 2, 0.25); the include moves it to (0.5, -0.5, 0.25) and renames it.
  const std::string path = world("w.world",
                                 "<include><uri>model://turtlebot3_dqn_world/obstacle1</uri><name>moved</name>"
                                 "<pose>0.5 -0.5 0.25 0 0 0</pose></include>");
  const World w = load(path, {{"model_path", sharedModels()}});
  EXPECT_TRUE(w.warnings().empty()) << allWarnings(w);
  // Disc r 0.12 around (0.5, -0.5): extent [0.38, 0.62] x [-0.62, -0.38], snapped to the 0.05 grid.
  expectBounds(w, 0.35, 0.65, -0.65, -0.35);
  EXPECT_TRUE(blockedAt(w, 0.5, -0.5));
  EXPECT_NEAR(topAt(w, 0.5, -0.5), 0.375, 1e-6);
  EXPECT_EQ(w.blockedCellCount(), 16u);
}

TEST_F(SdfFiles, ModelPathOrder) {
  // The same model name in three places: option model_path, GAZEBO_MODEL_PATH, <world dir>/../models.
  boxModel("opt", "crate", "1 0 0.2 0 0 0");
  boxModel("env", "crate", "2 0 0.2 0 0 0");
  boxModel("models", "crate", "3 0 0.2 0 0 0");
  const std::string path = world("worlds/w.world", "<include><uri>model://crate</uri></include>");
  const auto crateX = [](const World& w) { return 0.5 * (w.bounds().min_x + w.bounds().max_x); };
  {
    ScopedEnv env("GAZEBO_MODEL_PATH", "");
    EXPECT_NEAR(crateX(load(path)), 3.0, 1e-9);
    EXPECT_NEAR(crateX(load(path, {{"model_path", (dir_ / "opt").string()}})), 1.0, 1e-9);
  }
  {
    ScopedEnv env("GAZEBO_MODEL_PATH", (dir_ / "nonexistent").string() + ":" + (dir_ / "env").string());
    EXPECT_NEAR(crateX(load(path)), 2.0, 1e-9);
    EXPECT_NEAR(crateX(load(path, {{"model_path", (dir_ / "opt").string()}})), 1.0, 1e-9);
  }
  const std::string message = loadError(path, {{"model_path", (dir_ / "nope").string()}});
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("model_path"), std::string::npos) << message;
}

TEST_F(SdfFiles, MissingModelIncludeIsWarnedOrRefused) {
  const std::string path = world("w.world",
                                 "<include><uri>model://no_such_model</uri></include>\n" +
                                     boxModelSdf("crate", "0 0 0.25 0 0 0", "0.5 0.5 0.5"));
  const World w = load(path);
  EXPECT_TRUE(hasWarning(w, "include 'model://no_such_model' at " + path + ":4", "skipped")) << allWarnings(w);
  const std::string message = loadError(path, {{"strict", "1"}});
  EXPECT_NE(message.find(path + ": "), std::string::npos) << message;
  EXPECT_NE(message.find("model://no_such_model"), std::string::npos) << message;
}

TEST_F(SdfFiles, SavedStateMovesAModel) {
  // The crate's own pose is (1, 0); the saved state puts it at (-1, 2) turned by 90 degrees.
  const std::string path = world(
      "w.world",
      "<model name=\"ground\"><static>true</static><link name=\"l\"><collision name=\"c\"><geometry><plane>"
      "<normal>0 0 1</normal><size>100 100</size></plane></geometry></collision></link></model>\n" +
          boxModelSdf("crate", "1 0 0.25 0 0 0", "0.4 0.2 0.5") +
          "\n<state world_name=\"test\"><sim_time>12 0</sim_time>"
          "<model name=\"crate\"><pose>-1 2 0.25 0 0 1.5707963267948966</pose><scale>1 1 1</scale>"
          "<link name=\"l\"><pose>-1 2 0.25 0 0 1.5707963267948966</pose></link></model>"
          "<model name=\"ground\"><pose>0 0 0 0 0 0</pose></model></state>");
  const World w = load(path);
  EXPECT_TRUE(w.warnings().empty()) << allWarnings(w);  // the plane is the ground: nothing to say
  // Turned: 0.2 along x, 0.4 along y -> [-1.1, -0.9] x [1.8, 2.2], 4 x 8 cells.
  expectBounds(w, -1.1, -0.9, 1.8, 2.2);
  EXPECT_EQ(w.blockedCellCount(), 32u);
  EXPECT_TRUE(blockedAt(w, -1.0, 2.0));
  EXPECT_NEAR(topAt(w, -1.0, 2.0), 0.5, 1e-6);
  EXPECT_FALSE(w.bounds().contains(1.0, 0.0));  // the crate's own pose is not in the world at all
}

TEST_F(SdfFiles, SavedStateNamingAMissingModelIsReported) {
  const std::string path = world("w.world", boxModelSdf("crate", "1 0 0.25 0 0 0", "0.4 0.4 0.5") +
                                                "<state world_name=\"test\"><model name=\"ghost\">"
                                                "<pose>5 5 0 0 0 0</pose></model></state>");
  const World w = load(path);
  EXPECT_TRUE(hasWarning(w, "state names model 'ghost'", "ignored")) << allWarnings(w);
  EXPECT_TRUE(blockedAt(w, 1.0, 0.0));
}

TEST_F(SdfFiles, CylinderAndSphereFootprintsAndHeights) {
  // Centres on cell corners; in cells, centre offsets are half-integers u, v and a cell is covered when
  // u^2 + v^2 <= (r / 0.05)^2 (no ties: odd squares sum to 2 mod 8).
  // Cylinder r 0.3 (6 cells), per quadrant row u = 0.5..5.5: v counts 6, 6, 5, 5, 4, 2 = 28 -> 112 cells;
  //   length 1.0 at z 0.5 -> top 1.0.
  // Sphere r 0.25 (5 cells): 5, 5, 4, 4, 2 = 20 -> 80 cells; centre z 0.4 -> top z + r = 0.65.
  const std::string path = world(
      "w.world",
      "<model name=\"shapes\"><static>true</static><link name=\"l\">"
      "<collision name=\"post\"><pose>0 0 0.5 0 0 0</pose><geometry><cylinder><radius>0.3</radius>"
      "<length>1.0</length></cylinder></geometry></collision>"
      "<collision name=\"ball\"><pose>1 0 0.4 0 0 0</pose><geometry><sphere><radius>0.25</radius></sphere>"
      "</geometry></collision></link></model>");
  const World w = load(path);
  EXPECT_TRUE(w.warnings().empty()) << allWarnings(w);
  expectBounds(w, -0.3, 1.25, -0.3, 0.3);
  EXPECT_EQ(w.blockedCellCount(), 192u);
  EXPECT_NEAR(topAt(w, 0.01, 0.01), 1.0, 1e-6);
  EXPECT_NEAR(topAt(w, 0.99, -0.01), 0.65, 1e-6);
  EXPECT_TRUE(blockedAt(w, 0.26, 0.06));   // centre (0.275, 0.075): 0.08125 <= 0.09
  EXPECT_FALSE(blockedAt(w, 0.26, 0.11));  // centre (0.275, 0.125): 0.09125 > 0.09
  EXPECT_TRUE(blockedAt(w, 1.0 + 0.22, 0.06));   // sphere: (0.225, 0.075): 0.05625 <= 0.0625
  EXPECT_FALSE(blockedAt(w, 1.0 + 0.22, 0.11));  // (0.225, 0.125): 0.06625 > 0.0625
}

TEST_F(SdfFiles, CapsuleAndEllipsoid) {
  // Capsule r 0.1, length 0.4 at z 0.3: top 0.3 + 0.2 + 0.1 = 0.6; disc of 2 cells: 3 per quadrant -> 12.
  // Ellipsoid radii 0.3, 0.2, 0.1 at z 0.1: top 0.2; (u/6)^2 + (v/4)^2 <= 1 gives per quadrant row
  //   v = 0.5..3.5: 6, 6, 5, 3 = 20 -> 80 cells.
  const std::string path = world(
      "w.world",
      "<model name=\"shapes\"><static>true</static><link name=\"l\">"
      "<collision name=\"pill\"><pose>0 0 0.3 0 0 0</pose><geometry><capsule><radius>0.1</radius>"
      "<length>0.4</length></capsule></geometry></collision>"
      "<collision name=\"egg\"><pose>1 0 0.1 0 0 0</pose><geometry><ellipsoid><radii>0.3 0.2 0.1</radii>"
      "</ellipsoid></geometry></collision></link></model>");
  const World w = load(path);
  EXPECT_TRUE(w.warnings().empty()) << allWarnings(w);
  expectBounds(w, -0.1, 1.3, -0.2, 0.2);
  EXPECT_EQ(w.blockedCellCount(), 92u);
  EXPECT_NEAR(topAt(w, 0.01, 0.01), 0.6, 1e-6);
  EXPECT_NEAR(topAt(w, 1.01, 0.01), 0.2, 1e-6);
}

TEST_F(SdfFiles, TiltedShapesUseTheirExactShadow) {
  const std::string path = world(
      "w.world",
      "<model name=\"tilted\"><static>true</static><link name=\"l\">"
      // Rolled 90 deg: the 0.6 side lies along y, the 0.2 side is the height. Footprint [-0.5, 0.5] x
      // [-0.3, 0.3] = 20 x 12 = 240 cells, top 0.1 + 0.1 = 0.2.
      "<collision name=\"slab\"><pose>0 0 0.1 1.5707963267948966 0 0</pose><geometry><box>"
      "<size>1 0.2 0.6</size></box></geometry></collision>"
      // A cylinder lying along x (pitch 90 deg): footprint the rectangle [2.5, 3.5] x [-0.1, 0.1] =
      // 20 x 4 = 80 cells (a conservative disc or stadium would take more), top 0.1 + r = 0.2.
      "<collision name=\"log\"><pose>3 0 0.1 0 1.5707963267948966 0</pose><geometry><cylinder>"
      "<radius>0.1</radius><length>1</length></cylinder></geometry></collision>"
      // A unit cube pitched 45 deg at (0, 3): shadow x within +-(0.5 cos 45 + 0.5 sin 45) = +-0.7071
      // (28 centres), y +-0.5 (20 centres) -> 560 cells, top 0.8 + 0.7071.
      "<collision name=\"cube\"><pose>0 3 0.8 0 0.7853981633974483 0</pose><geometry><box>"
      "<size>1 1 1</size></box></geometry></collision></link></model>");
  const World w = load(path);
  EXPECT_TRUE(w.warnings().empty()) << allWarnings(w);
  EXPECT_EQ(w.blockedCellCount(), 240u + 80u + 560u);
  EXPECT_NEAR(topAt(w, 0.01, 0.01), 0.2, 1e-6);
  EXPECT_TRUE(blockedAt(w, 0.49, 0.29));
  EXPECT_FALSE(blockedAt(w, 0.51, 0.0));
  EXPECT_NEAR(topAt(w, 3.01, 0.01), 0.2, 1e-6);
  EXPECT_TRUE(blockedAt(w, 2.51, 0.09));
  EXPECT_FALSE(blockedAt(w, 2.49, 0.0));
  EXPECT_FALSE(blockedAt(w, 3.0, 0.11));
  EXPECT_NEAR(topAt(w, 0.01, 3.01), 0.8 + std::sqrt(0.5), 1e-6);
  EXPECT_TRUE(blockedAt(w, 0.68, 3.0));   // centre 0.675 <= 0.7071
  EXPECT_FALSE(blockedAt(w, 0.71, 3.0));  // centre 0.725
}

TEST_F(SdfFiles, CeilingSkipsOverheadShapesWithAWarning) {
  // A beam from z 2.3 to 2.5 over a post: above the default 2 m ceiling it does not block.
  const std::string path = world(
      "w.world", boxModelSdf("post", "0 0 0.5 0 0 0", "0.2 0.2 1") +
                     boxModelSdf("beam", "2 0 2.4 0 0 0", "1 0.2 0.2"));
  const World w = load(path);
  ASSERT_EQ(w.warnings().size(), 1u) << allWarnings(w);
  EXPECT_TRUE(hasWarning(w, "box in model 'beam', link 'l', collision 'c'", "above the ceiling")) << allWarnings(w);
  expectBounds(w, -0.1, 0.1, -0.1, 0.1);  // the beam does not count for the bounds either
  const World high = load(path, {{"ceiling", "3"}});
  EXPECT_TRUE(high.warnings().empty());
  EXPECT_TRUE(blockedAt(high, 2.0, 0.0));
  EXPECT_NEAR(topAt(high, 2.0, 0.0), 2.5, 1e-6);
}

TEST_F(SdfFiles, MeshIsWarnedByNameAndRefusedUnderStrict) {
  const std::string path = world(
      "w.world",
      "<model name=\"rocks\"><static>true</static><link name=\"base\">"
      "<collision name=\"block\"><geometry><box><size>1 1 1</size></box></geometry></collision>"
      "<collision name=\"rock_collision\"><geometry><mesh><uri>meshes/rock.dae</uri></mesh></geometry>"
      "</collision></link></model>");
  const World w = load(path);
  ASSERT_EQ(w.warnings().size(), 1u) << allWarnings(w);
  EXPECT_TRUE(hasWarning(w, "mesh 'meshes/rock.dae' in model 'rocks', link 'base', collision 'rock_collision'",
                         "skipped"))
      << allWarnings(w);
  EXPECT_EQ(w.blockedCellCount(), 400u);  // the box alone
  const std::string message = loadError(path, {{"strict", "true"}});
  EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
  EXPECT_NE(message.find("collision 'rock_collision'"), std::string::npos) << message;
  EXPECT_NE(message.find("strict"), std::string::npos) << message;
}

TEST_F(SdfFiles, NestedPoseComposition) {
  // outer at (2, 1) turned 90 deg; inner at (1, 0) in outer; link at (0.5, 0) in inner; collision at
  // (0, 0.25, 0.25) in the link. In outer's frame the box is at (1.5, 0.25); turned: (-0.25, 1.5); plus
  // (2, 1): (1.75, 2.5). A 0.1 x 0.1 box there covers [1.7, 1.8] x [2.45, 2.55]: 2 x 2 cells, top 0.5.
  //
  // tagged: relative_to the world frame 'marker' at (-3, 0) turned 90 deg, offset (1, 0) -> (-3, 1) turned
  // 90 deg. Its link is relative_to frame 'f' = (0.5, 0) in the model, offset (0, 0.5) -> (0.5, 0.5) in the
  // model; turned (-0.5, 0.5); in the world (-3.5, 1.5): covers [-3.55, -3.45] x [1.45, 1.55].
  const std::string small_box =
      "<geometry><box><size>0.1 0.1 0.5</size></box></geometry>";
  const std::string path = world(
      "w.world",
      "<model name=\"outer\"><static>true</static><pose>2 1 0 0 0 1.5707963267948966</pose>"
      "<model name=\"inner\"><pose>1 0 0 0 0 0</pose><link name=\"l\"><pose>0.5 0 0 0 0 0</pose>"
      "<collision name=\"c\"><pose>0 0.25 0.25 0 0 0</pose>" + small_box + "</collision></link></model>"
      "</model>\n"
      "<frame name=\"marker\"><pose>-3 0 0 0 0 1.5707963267948966</pose></frame>\n"
      "<model name=\"tagged\"><static>true</static><pose relative_to=\"marker\">1 0 0 0 0 0</pose>"
      "<frame name=\"f\"><pose>0.5 0 0 0 0 0</pose></frame>"
      "<link name=\"l\"><pose relative_to=\"f\">0 0.5 0.25 0 0 0</pose><collision name=\"c\">" + small_box +
      "</collision></link></model>");
  const World w = load(path);
  EXPECT_TRUE(w.warnings().empty()) << allWarnings(w);
  expectBounds(w, -3.55, 1.8, 1.45, 2.55);
  EXPECT_EQ(w.blockedCellCount(), 8u);
  for (const auto& [x, y] : Points{{1.725, 2.475}, {1.775, 2.525}, {-3.525, 1.475}, {-3.475, 1.525}}) {
    EXPECT_TRUE(blockedAt(w, x, y)) << x << ", " << y;
    EXPECT_NEAR(topAt(w, x, y), 0.5, 1e-6);
  }
  EXPECT_FALSE(blockedAt(w, 1.675, 2.475));
  EXPECT_FALSE(blockedAt(w, -3.425, 1.525));
}

TEST_F(SdfFiles, BadInputThrowsNamingTheFile) {
  const std::string malformed =
      write("bad.world", "<?xml version=\"1.0\"?>\n<sdf version=\"1.8\">\n<world name=\"x\">\n"
                         "<model name=\"m\"><link name=\"l\"></model>\n</world></sdf>\n");
  std::string m = loadError(malformed);
  EXPECT_EQ(m.rfind(malformed + ":4: ", 0), 0u) << m;  // tinyxml2's line, through libsdformat
  EXPECT_NE(m.find("MISMATCHED_ELEMENT"), std::string::npos) << m;

  const std::string missing = (dir_ / "missing.world").string();
  m = loadError(missing);
  EXPECT_EQ(m.rfind(missing + ": ", 0), 0u) << m;
  EXPECT_NE(m.find("no such file"), std::string::npos) << m;

  const std::string not_sdf = write("robot.world", "<?xml version=\"1.0\"?>\n<!-- a URDF -->\n<robot name=\"r\"/>\n");
  m = loadError(not_sdf);
  EXPECT_EQ(m.rfind(not_sdf + ":3: ", 0), 0u) << m;
  EXPECT_NE(m.find("<robot>"), std::string::npos) << m;

  const std::string text = write("text.world", "hello world\n");
  m = loadError(text);
  EXPECT_EQ(m.rfind(text + ": ", 0), 0u) << m;
  EXPECT_NE(m.find("not an SDF file"), std::string::npos) << m;

  const std::string bad_value = world("value.world", boxModelSdf("m", "0 0 0 0 0 0", "a b c"));
  m = loadError(bad_value);
  EXPECT_EQ(m.rfind(bad_value + ":", 0), 0u) << m;
  EXPECT_NE(m.find("libsdformat"), std::string::npos) << m;
  EXPECT_NE(m.find("size"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;

  const std::string empty = world("empty.world", "<model name=\"m\"><link name=\"l\"/></model>");
  m = loadError(empty);
  EXPECT_EQ(m.rfind(empty + ": ", 0), 0u) << m;
  EXPECT_NE(m.find("no box"), std::string::npos) << m;

  const std::string good = world("good.world", boxModelSdf("m", "0 0 0.5 0 0 0", "1 1 1"));
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{{"resolution", "-0.05"},
                                   {"resolution", "0"}, {"margin", "-1"}, {"resolution", "abc"}}) {
    m = loadError(good, {{key, value}});
    EXPECT_NE(m.find(good), std::string::npos) << key << "=" << value << ": " << m;
    EXPECT_NE(m.find(key), std::string::npos) << m;
  }
}

TEST_F(SdfFiles, BareModelFileLoadsAsAWorld) {
  const std::string path = write("crate.sdf", "<?xml version=\"1.0\"?>\n<sdf version=\"1.8\">" +
                                                  boxModelSdf("crate", "1 1 0.25 0 0 0", "0.5 0.5 0.5") + "</sdf>\n");
  const World w = load(path);
  EXPECT_EQ(w.name(), "crate");
  expectBounds(w, 0.75, 1.25, 0.75, 1.25);
  EXPECT_EQ(w.blockedCellCount(), 100u);
}
