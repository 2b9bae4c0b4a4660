#include "hitmap/world/scenes/SlopesScene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "hitmap/common/Rng.h"
#include "hitmap/world/scenes/SceneKit.h"

namespace hitmap::world::scenes {

namespace {
constexpr char kName[] = "slopes";
constexpr double kSizeX = 30.0, kSizeY = 20.0;
constexpr double kFence = 0.2, kFenceHeight = 1.0;
constexpr int kFloor = 0, kPlateau = 1, kFirstRamp = 2;  // cell features

double deg2rad(double d) { return d * M_PI / 180.0; }

// Ramp height at p, or NaN when p is not on the ramp.
double rampHeight(const SlopeRamp& r, double plateau_h, const Vec2& p) {
  const Vec2 axis = r.head - r.foot;
  const double length = axis.norm();
  const Vec2 u = axis / length;
  const Vec2 d = p - r.foot;
  const double along = d.dot(u), across = d.x() * u.y() - d.y() * u.x();
  if (along < 0.0 || along > length || std::abs(across) > 0.5 * r.width_m) return std::nan("");
  return plateau_h * along / length;
}
}  // namespace

SlopesSceneParams SlopesSceneParams::fromOptions(const Options& options) {
  SlopesSceneParams p;
  p.seed = readSeed(options, kName);
  p.resolution_m = readResolution(options, kName, p.resolution_m);
  p.plateau_height_m = readDouble(options, kName, "plateau_height", p.plateau_height_m, 0.1, 3.0);
  p.rough_stddev_m = readDouble(options, kName, "rough_stddev", p.rough_stddev_m, 0.0, 0.2);
  p.step_max_m = readDouble(options, kName, "step_max", p.step_max_m, 1e-3, 10.0);
  return p;
}

SlopesLayout slopesLayout(const SlopesSceneParams& p) {
  SlopesLayout layout;
  const double h = p.plateau_height_m;
  layout.plateau = {12.0, 18.0, 6.0, 14.0};
  layout.plateau_height_m = h;
  const Bounds2& b = layout.plateau;
  auto run = [&](double deg) { return h / std::tan(deg2rad(deg)); };
  layout.ramps = {
      {{b.min_x - run(10.0), 10.0}, {b.min_x, 10.0}, 4.0, 10.0, false},  // west, gentle
      {{14.5, b.max_y + run(15.0)}, {14.5, b.max_y}, 3.0, 15.0, false},  // north, gentle
      {{b.max_x + run(40.0), 10.0}, {b.max_x, 10.0}, 3.0, 40.0, true},   // east, steep
      {{15.5, b.min_y - run(35.0)}, {15.5, b.min_y}, 3.0, 35.0, true},   // south, steep
  };
  Rng rng(Rng::derive(p.seed, 1));
  const double ax = 3.0 + rng.uniform(-1.0, 1.0), ay = 14.0 + rng.uniform(-0.5, 0.5);
  const double bx = 21.0 + rng.uniform(-0.5, 0.5), by = 7.5 + rng.uniform(-0.5, 0.5);
  layout.patches = {{{ax, ax + 4.0, ay, ay + 4.0}, p.rough_stddev_m}, {{bx, bx + 4.0, by, by + 5.0}, p.rough_stddev_m}};
  return layout;
}

World makeSlopesScene(const SlopesSceneParams& p) {
  const SlopesLayout layout = slopesLayout(p);
  World world = emptySceneWorld(kName, kSizeX, kSizeY, p.resolution_m);
  Rng noise(Rng::derive(p.seed, 2));

  // Ground and feature per cell.
  const int nx = world.sizeX(), ny = world.sizeY();
  std::vector<float> ground(world.cellCount(), 0.0f);
  std::vector<std::uint8_t> feature(world.cellCount(), kFloor);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const Vec2 c = world.cellCenter(ix, iy);
      const std::size_t i = world.index(ix, iy);
      if (layout.plateau.contains(c.x(), c.y())) {
        ground[i] = static_cast<float>(layout.plateau_height_m);
        feature[i] = kPlateau;
        continue;
      }
      for (std::size_t k = 0; k < layout.ramps.size(); ++k) {
        const double z = rampHeight(layout.ramps[k], layout.plateau_height_m, c);
        if (!std::isnan(z)) {
          ground[i] = static_cast<float>(z);
          feature[i] = static_cast<std::uint8_t>(kFirstRamp + k);
          break;
        }
      }
      if (feature[i] != kFloor) continue;
      for (const RoughPatch& patch : layout.patches)
        if (patch.area.contains(c.x(), c.y())) ground[i] = static_cast<float>(noise.gaussian(0.0, patch.stddev_m));
    }

  // Cliff walls: an edge cell of a raised feature that drops to a different feature by more than the step.
  // A ramp and the plateau it leads onto are one surface; within a feature (a steep ramp at a coarse
  // resolution, a rough patch) there is no cliff.
  auto joined = [](int a, int b) { return (a == kPlateau && b >= kFirstRamp) || (b == kPlateau && a >= kFirstRamp); };
  const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const std::size_t i = world.index(ix, iy);
      float floor_z = ground[i];
      for (int k = 0; k < 4; ++k) {
        const int jx = ix + dx[k], jy = iy + dy[k];
        if (!world.isInside(jx, jy)) continue;
        const std::size_t j = world.index(jx, jy);
        if (feature[j] == feature[i] || joined(feature[i], feature[j])) continue;
        if (ground[j] < ground[i] - p.step_max_m) floor_z = std::min(floor_z, ground[j]);
      }
      world.setCell(ix, iy, floor_z, ground[i]);
    }

  addBorder(world, kFence, kFenceHeight);
  setDefaultQuery(world, {3.0, 10.0}, 0.0, {27.0, 10.0});
  return world;
}

}  // namespace hitmap::world::scenes
