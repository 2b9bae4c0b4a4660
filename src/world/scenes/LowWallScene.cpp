#include "hitmap/world/scenes/LowWallScene.h"

#include <cmath>

#include "hitmap/common/Rng.h"
#include "hitmap/world/scenes/SceneKit.h"

namespace hitmap::world::scenes {

namespace {
constexpr char kName[] = "lowwall";
constexpr double kSizeY = 12.0;
constexpr double kOpeningM = 4.0;  // free width between the low wall's end and the east border
constexpr double kBorder = 0.2, kBorderHeight = 1.0;
constexpr double kWallY = 6.0, kWallThickness = 0.2;
constexpr double kCrate = 0.5, kCrateHeight = 0.5;
constexpr int kCratesPerSide = 3;
}  // namespace

LowWallSceneParams LowWallSceneParams::fromOptions(const Options& options) {
  LowWallSceneParams p;
  p.seed = readSeed(options, kName);
  p.resolution_m = readResolution(options, kName, p.resolution_m);
  p.wall_height_m = readDouble(options, kName, "wall_height", p.wall_height_m, 0.01, 10.0);
  p.wall_length_m = readDouble(options, kName, "wall_length", p.wall_length_m, 8.0, 200.0);
  return p;
}

World makeLowWallScene(const LowWallSceneParams& p) {
  const double size_x = p.wall_length_m + kOpeningM;
  World world = emptySceneWorld(kName, size_x, kSizeY, p.resolution_m);
  Rng rng(p.seed);
  addBorder(world, kBorder, kBorderHeight);
  addWall(world, {0.0, kWallY}, {p.wall_length_m - 0.5 * kWallThickness, kWallY}, kWallThickness, p.wall_height_m);

  // Crates against the outer walls, mirrored across the low wall; they leave the 5 m channel beside it open.
  for (int i = 0; i < kCratesPerSide; ++i) {
    const double x = rng.uniform(2.0, p.wall_length_m - 2.0);
    const double y = kBorder + 0.5 * kCrate + rng.uniform(0.0, 0.3);
    addBlock(world, x - 0.5 * kCrate, y - 0.5 * kCrate, x + 0.5 * kCrate, y + 0.5 * kCrate, kCrateHeight);
    const double ym = kSizeY - y;
    addBlock(world, x - 0.5 * kCrate, ym - 0.5 * kCrate, x + 0.5 * kCrate, ym + 0.5 * kCrate, kCrateHeight);
  }

  setDefaultQuery(world, {3.0, kWallY - 1.5}, M_PI / 2.0, {3.0, kWallY + 1.5});
  return world;
}

}  // namespace hitmap::world::scenes
