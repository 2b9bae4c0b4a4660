#include "hitmap/world/scenes/LargeScene.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "hitmap/common/Rng.h"
#include "hitmap/world/scenes/SceneKit.h"

namespace hitmap::world::scenes {

namespace {
constexpr char kName[] = "large";
constexpr double kRing = 6.0;          // ring road width, the perimeter wall included
constexpr double kPitch = 39.0;        // nominal street spacing
constexpr double kWall = 0.3, kWallHeight = 3.0;
constexpr double kAlley = 2.5;

struct Span {
  double lo, hi;
};

// Streets across one axis: the ring road at both ends and jittered streets in between; returns the blocks.
std::vector<Span> blocksAlong(double size, Rng& rng) {
  const int n = std::max(1, static_cast<int>(std::lround((size - kRing) / kPitch)));
  const double pitch = (size - kRing) / n;
  std::vector<Span> streets = {{0.0, kRing}};
  for (int k = 1; k < n; ++k) {
    const double centre = 0.5 * kRing + k * pitch + rng.uniform(-0.15, 0.15) * pitch;
    const double width = rng.uniform(6.0, 10.0);
    streets.push_back({centre - 0.5 * width, centre + 0.5 * width});
  }
  streets.push_back({size - kRing, size});
  std::vector<Span> blocks;
  for (std::size_t k = 0; k + 1 < streets.size(); ++k) blocks.push_back({streets[k].hi, streets[k + 1].lo});
  return blocks;
}

// Cuts [lo, hi] into `parts` pieces separated by alleys.
std::vector<Span> lots(const Span& s, int parts) {
  const double each = ((s.hi - s.lo) - (parts - 1) * kAlley) / parts;
  std::vector<Span> out;
  for (int k = 0; k < parts; ++k) out.push_back({s.lo + k * (each + kAlley), s.lo + k * (each + kAlley) + each});
  return out;
}

void addPark(World& world, const Span& bx, const Span& by, Rng& rng) {
  struct Tree {
    Vec2 c;
    double r;
  };
  std::vector<Tree> trees;
  const double inset = 1.0, clearance = 1.5;
  const int wanted = static_cast<int>(0.04 * (bx.hi - bx.lo) * (by.hi - by.lo));
  for (int attempt = 0; attempt < 30 * wanted && static_cast<int>(trees.size()) < wanted; ++attempt) {
    const double r = rng.uniform(0.2, 0.5);
    const Tree t{{rng.uniform(bx.lo + inset + r, bx.hi - inset - r), rng.uniform(by.lo + inset + r, by.hi - inset - r)},
                 r};
    const bool fits = std::none_of(trees.begin(), trees.end(),
                                   [&](const Tree& o) { return (o.c - t.c).norm() < o.r + t.r + clearance; });
    if (fits) trees.push_back(t);
  }
  for (const Tree& t : trees) world.raiseDisc(t.c, t.r, static_cast<float>(rng.uniform(4.0, 10.0)));
}

void addPlaza(World& world, const Span& bx, const Span& by) {
  for (double y = by.lo + 3.0; y < by.hi - 2.5; y += 6.0)
    for (double x = bx.lo + 3.0; x < bx.hi - 2.5; x += 6.0) world.raiseDisc({x, y}, 0.4, 4.0f);
}

void addBuildings(World& world, const Span& bx, const Span& by, Rng& rng) {
  const Span sx{bx.lo + rng.uniform(1.0, 2.5), bx.hi - rng.uniform(1.0, 2.5)};
  const Span sy{by.lo + rng.uniform(1.0, 2.5), by.hi - rng.uniform(1.0, 2.5)};
  const bool long_x = (sx.hi - sx.lo) >= (sy.hi - sy.lo);
  // Lots stay at least 4 m long, so small blocks get fewer of them.
  auto parts = [&](const Span& s, int most) {
    const int fit = std::max(1, static_cast<int>(((s.hi - s.lo) + kAlley) / (4.0 + kAlley)));
    return std::min(fit, static_cast<int>(rng.uniformInt(1, most)));
  };
  const int px = parts(sx, long_x ? 3 : 2), py = parts(sy, long_x ? 2 : 3);
  for (const Span& lx : lots(sx, px))
    for (const Span& ly : lots(sy, py)) addBlock(world, lx.lo, ly.lo, lx.hi, ly.hi, rng.uniform(6.0, 30.0));
}
}  // namespace

LargeSceneParams LargeSceneParams::fromOptions(const Options& options) {
  LargeSceneParams p;
  p.seed = readSeed(options, kName);
  p.resolution_m = readResolution(options, kName, p.resolution_m);
  p.size_m = readDouble(options, kName, "size_m", p.size_m, 30.0, 5000.0);
  return p;
}

World makeLargeScene(const LargeSceneParams& p) {
  World world = emptySceneWorld(kName, p.size_m, p.size_m, p.resolution_m);
  Rng rng(p.seed);
  addBorder(world, kWall, kWallHeight);
  const std::vector<Span> cols = blocksAlong(p.size_m, rng);
  const std::vector<Span> rows = blocksAlong(p.size_m, rng);
  for (const Span& by : rows)
    for (const Span& bx : cols) {
      const double kind = rng.uniform01();
      if (kind < 0.12)
        addPark(world, bx, by, rng);
      else if (kind < 0.2)
        addPlaza(world, bx, by);
      else
        addBuildings(world, bx, by, rng);
    }
  setDefaultQuery(world, {0.5 * kRing, 0.5 * kRing}, 0.0, {p.size_m - 0.5 * kRing, p.size_m - 0.5 * kRing});
  return world;
}

}  // namespace hitmap::world::scenes
