#include "hitmap/world/scenes/CampusScene.h"

#include <cmath>

#include "hitmap/common/Rng.h"
#include "hitmap/world/scenes/SceneKit.h"

namespace hitmap::world::scenes {

namespace {
constexpr char kName[] = "campus";
constexpr double kSizeX = 60.0, kSizeY = 70.0;
constexpr double kFence = 0.3, kFenceHeight = 2.0;
// Block extents (the streets lie between them and along the fence).
constexpr double kBlockX[3][2] = {{4.0, 18.0}, {23.0, 37.0}, {42.0, 56.0}};
constexpr double kBlockY[3][2] = {{4.0, 21.0}, {26.0, 43.0}, {48.0, 66.0}};
constexpr double kPillarRadius = 0.3;

struct Rect {
  double x0, y0, x1, y1;
};

// A building around a courtyard: a ring `ring` thick with a gate in its south and in its east side.
void addCourtyardBuilding(World& world, const Rect& r, double ring, double height, Rng& rng) {
  const double gate = 3.0, half = 0.5 * ring;
  const double sx0 = r.x0 + half, sx1 = r.x1 - half, sy0 = r.y0 + half, sy1 = r.y1 - half;
  const double south_gate = rng.uniform(ring + 0.5 * gate, (sx1 - sx0) - ring - 0.5 * gate);
  const double east_gate = rng.uniform(ring + 0.5 * gate, (sy1 - sy0) - ring - 0.5 * gate);
  addWallWithGaps(world, {sx0, sy0}, {sx1, sy0}, {{south_gate, gate}}, ring, height);
  addWall(world, {sx0, sy1}, {sx1, sy1}, ring, height);
  addWall(world, {sx0, sy0}, {sx0, sy1}, ring, height);
  addWallWithGaps(world, {sx1, sy0}, {sx1, sy1}, {{east_gate, gate}}, ring, height);
}

// Two buildings with an alley between them, split across the block's longer side.
void addSplitBuilding(World& world, const Rect& r, double height, Rng& rng) {
  const double alley = 2.5;
  const bool split_x = (r.x1 - r.x0) > (r.y1 - r.y0);
  const double lo = split_x ? r.x0 : r.y0, hi = split_x ? r.x1 : r.y1;
  const double cut = rng.uniform(lo + 0.35 * (hi - lo), lo + 0.65 * (hi - lo));
  if (split_x) {
    addBlock(world, r.x0, r.y0, cut - 0.5 * alley, r.y1, height);
    addBlock(world, cut + 0.5 * alley, r.y0, r.x1, r.y1, height);
  } else {
    addBlock(world, r.x0, r.y0, r.x1, cut - 0.5 * alley, height);
    addBlock(world, r.x0, cut + 0.5 * alley, r.x1, r.y1, height);
  }
}

// A plaza: a fountain in the middle and a jittered grid of pillars around it.
void addPlaza(World& world, const Rect& r, double height, Rng& rng) {
  const Vec2 centre(0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1));
  world.raiseDisc(centre, 1.5, static_cast<float>(0.6));  // fountain rim: above the step limit
  const double spacing = 3.5;
  const int nx = static_cast<int>((r.x1 - r.x0) / spacing), ny = static_cast<int>((r.y1 - r.y0) / spacing);
  const double ox = r.x0 + 0.5 * ((r.x1 - r.x0) - (nx - 1) * spacing);
  const double oy = r.y0 + 0.5 * ((r.y1 - r.y0) - (ny - 1) * spacing);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Vec2 p(ox + i * spacing + rng.uniform(-0.4, 0.4), oy + j * spacing + rng.uniform(-0.4, 0.4));
      if ((p - centre).norm() < 3.5) continue;  // keep the ring around the fountain open
      world.raiseDisc(p, kPillarRadius, static_cast<float>(height));
    }
}

}  // namespace

CampusSceneParams CampusSceneParams::fromOptions(const Options& options) {
  CampusSceneParams p;
  p.seed = readSeed(options, kName);
  p.resolution_m = readResolution(options, kName, p.resolution_m);
  p.building_height_m = readDouble(options, kName, "building_height", p.building_height_m, 0.2, 200.0);
  return p;
}

World makeCampusScene(const CampusSceneParams& p) {
  World world = emptySceneWorld(kName, kSizeX, kSizeY, p.resolution_m);
  Rng rng(p.seed);
  const double h = p.building_height_m;
  addBorder(world, kFence, kFenceHeight);

  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      // Each side moves inwards by up to 1 m: streets never get narrower than drawn above.
      const Rect r{kBlockX[i][0] + rng.uniform(0.0, 1.0), kBlockY[j][0] + rng.uniform(0.0, 1.0),
                   kBlockX[i][1] - rng.uniform(0.0, 1.0), kBlockY[j][1] - rng.uniform(0.0, 1.0)};
      if (i == 1 && j == 1) {
        addPlaza(world, r, h, rng);
      } else if (i == 0 && j == 2) {
        addCourtyardBuilding(world, r, 3.0, h, rng);
      } else if (i == 2 && j == 0) {
        addSplitBuilding(world, r, h, rng);
      } else {
        addBlock(world, r.x0, r.y0, r.x1, r.y1, h);
      }
    }

  // Colonnade along the north edge of the central east-west street (y in [21, 26]), clear of crossings.
  for (double x = 6.0; x < kSizeX - 4.0; x += 4.0) {
    const bool crossing = (x > kBlockX[0][1] - 1.0 && x < kBlockX[1][0] + 1.0) ||
                          (x > kBlockX[1][1] - 1.0 && x < kBlockX[2][0] + 1.0);
    if (!crossing) world.raiseDisc({x + rng.uniform(-0.3, 0.3), 25.0}, 0.25, static_cast<float>(h));
  }

  setDefaultQuery(world, {2.0, 2.0}, 0.0, {kSizeX - 2.0, kSizeY - 2.0});
  return world;
}

}  // namespace hitmap::world::scenes
