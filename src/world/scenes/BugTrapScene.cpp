#include "hitmap/world/scenes/BugTrapScene.h"

#include <cmath>

#include "hitmap/common/Rng.h"
#include "hitmap/world/scenes/SceneKit.h"

namespace hitmap::world::scenes {

namespace {
constexpr char kName[] = "bugtrap";
constexpr double kSizeX = 15.0, kSizeY = 20.0;
constexpr double kWall = 0.2;  // wall thickness
// U pocket (wall centre lines): sides at x = 4.5 and 10.5 from y = 1.8 up to the closed top at y = 6.5.
constexpr double kUx0 = 4.5, kUx1 = 10.5, kUy0 = 1.8, kUy1 = 6.5;
constexpr double kDividerY = 10.0;
constexpr double kGapX = 2.2;  // nominal centre of the dividing wall's gap
// Goal box (centre lines) and its door in the north side.
constexpr double kBx0 = 8.5, kBx1 = 12.5, kBy0 = 14.0, kBy1 = 18.0;
}  // namespace

BugTrapSceneParams BugTrapSceneParams::fromOptions(const Options& options) {
  BugTrapSceneParams p;
  p.seed = readSeed(options, kName);
  p.resolution_m = readResolution(options, kName, p.resolution_m);
  p.wall_height_m = readDouble(options, kName, "wall_height", p.wall_height_m, 0.01, 100.0);
  p.gap_width_m = readDouble(options, kName, "gap_width", p.gap_width_m, 0.5, 3.0);
  p.door_width_m = readDouble(options, kName, "door_width", p.door_width_m, 0.5, 3.0);
  return p;
}

World makeBugTrapScene(const BugTrapSceneParams& p) {
  World world = emptySceneWorld(kName, kSizeX, kSizeY, p.resolution_m);
  Rng rng(p.seed);
  const double gap_x = kGapX + rng.uniform(-0.3, 0.3);
  const double door_x = 0.5 * (kBx0 + kBx1) + rng.uniform(-0.8, 0.8);
  const double h = p.wall_height_m;

  addBorder(world, kWall, h);
  // The U around the start, open to the south.
  addWall(world, {kUx0, kUy0}, {kUx0, kUy1}, kWall, h);
  addWall(world, {kUx1, kUy0}, {kUx1, kUy1}, kWall, h);
  addWall(world, {kUx0, kUy1}, {kUx1, kUy1}, kWall, h);
  // The dividing wall from border to border, one gap.
  addWallWithGaps(world, {0.0, kDividerY}, {kSizeX, kDividerY}, {{gap_x, p.gap_width_m}}, kWall, h);
  // The goal box, its door in the north side.
  addWall(world, {kBx0, kBy0}, {kBx1, kBy0}, kWall, h);
  addWall(world, {kBx0, kBy0}, {kBx0, kBy1}, kWall, h);
  addWall(world, {kBx1, kBy0}, {kBx1, kBy1}, kWall, h);
  addWallWithGaps(world, {kBx0, kBy1}, {kBx1, kBy1}, {{door_x - kBx0, p.door_width_m}}, kWall, h);

  setDefaultQuery(world, {0.5 * (kUx0 + kUx1), 4.5}, M_PI / 2.0, {0.5 * (kBx0 + kBx1), 0.5 * (kBy0 + kBy1)});
  return world;
}

}  // namespace hitmap::world::scenes
