#include "hitmap/world/scenes/ForestScene.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/common/Rng.h"
#include "hitmap/world/scenes/SceneKit.h"

namespace hitmap::world::scenes {

namespace {
constexpr char kName[] = "forest";
constexpr double kFence = 0.2, kFenceHeight = 1.0;
constexpr int kTriesPerTree = 40;
constexpr double kKeepOutM = 0.3;  // free disc around start and goal, before the clearance

struct Tree {
  Vec2 centre;
  double radius;
};
}  // namespace

ForestSceneParams ForestSceneParams::fromOptions(const Options& options) {
  ForestSceneParams p;
  p.seed = readSeed(options, kName);
  p.resolution_m = readResolution(options, kName, p.resolution_m);
  p.size_m = readDouble(options, kName, "size_m", p.size_m, 8.0, 500.0);
  p.density = readDouble(options, kName, "density", p.density, 0.0, 50.0);
  p.clearance_m = readDouble(options, kName, "clearance", p.clearance_m, 0.45, 20.0);
  p.min_radius_m = readDouble(options, kName, "min_radius", p.min_radius_m, 0.05, 5.0);
  p.max_radius_m = readDouble(options, kName, "max_radius", p.max_radius_m, 0.05, 5.0);
  if (p.max_radius_m < p.min_radius_m)
    throw Error(fileError("scene:forest", "option 'max_radius' must not be below min_radius"));
  return p;
}

World makeForestScene(const ForestSceneParams& p) {
  const double s = p.size_m;
  World world = emptySceneWorld(kName, s, s, p.resolution_m);
  Rng rng(p.seed);
  addBorder(world, kFence, kFenceHeight);
  const Vec2 start(1.5, 0.5 * s), goal(s - 1.5, 0.5 * s);

  // Dart throwing with a bucket grid, so that large forests place in linear time. A bucket is as wide as
  // the largest distance at which two trees can conflict, so only the 3 x 3 buckets around one matter.
  const double reach = 2.0 * std::max(p.max_radius_m, kKeepOutM) + p.clearance_m;
  const int buckets = std::max(1, static_cast<int>(s / reach));
  const double bucket_m = s / buckets;
  std::vector<std::vector<Tree>> grid(static_cast<std::size_t>(buckets) * buckets);
  auto bucketOf = [&](double v) { return std::min(buckets - 1, std::max(0, static_cast<int>(v / bucket_m))); };
  auto fits = [&](const Tree& t) {
    const int bx = bucketOf(t.centre.x()), by = bucketOf(t.centre.y());
    for (int j = std::max(0, by - 1); j <= std::min(buckets - 1, by + 1); ++j)
      for (int i = std::max(0, bx - 1); i <= std::min(buckets - 1, bx + 1); ++i)
        for (const Tree& o : grid[static_cast<std::size_t>(j) * buckets + i])
          if ((o.centre - t.centre).norm() < o.radius + t.radius + p.clearance_m) return false;
    return true;
  };
  // Start and goal sit in the grid as 0.3 m keep-out discs, so trees keep the clearance from them too.
  for (const Tree& t : {Tree{start, kKeepOutM}, Tree{goal, kKeepOutM}})
    grid[static_cast<std::size_t>(bucketOf(t.centre.y())) * buckets + bucketOf(t.centre.x())].push_back(t);

  std::vector<Tree> trees;
  const long wanted = std::lround(p.density * s * s / 100.0);
  // The fence's inner face is at kFence (one cell at least); trunks keep the clearance from it too.
  const double inner = std::max(kFence, 1.001 * p.resolution_m);
  for (long attempt = 0; attempt < wanted * kTriesPerTree && static_cast<long>(trees.size()) < wanted; ++attempt) {
    const double r = rng.uniform(p.min_radius_m, p.max_radius_m);
    const double lo = inner + p.clearance_m + r, hi = s - lo;
    if (hi <= lo) break;
    const Tree t{{rng.uniform(lo, hi), rng.uniform(lo, hi)}, r};
    if (!fits(t)) continue;
    trees.push_back(t);
    grid[static_cast<std::size_t>(bucketOf(t.centre.y())) * buckets + bucketOf(t.centre.x())].push_back(t);
  }
  for (const Tree& t : trees) world.raiseDisc(t.centre, t.radius, static_cast<float>(p.tree_height_m));

  setDefaultQuery(world, start, 0.0, goal);
  return world;
}

}  // namespace hitmap::world::scenes
