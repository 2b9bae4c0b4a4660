#include "hitmap/world/scenes/SceneKit.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hitmap/common/Error.h"

namespace hitmap::world::scenes {

namespace {

std::string context(const std::string& scene) { return "scene:" + scene; }

std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// A rect of `length` along the unit direction u and `thickness` across it. Axis-aligned walls are painted
// with yaw 0: cos(pi/2) is not exactly 0, and a wall painted at yaw pi/2 wobbles by a cell where a cell
// centre lies on its face.
void paintAlong(World& world, const Vec2& centre, const Vec2& u, double length, double thickness, double height_m) {
  if (std::abs(u.x()) < 1e-12)
    world.raiseRectAboveGround(centre, Vec2(thickness, length), 0.0, height_m);
  else if (std::abs(u.y()) < 1e-12)
    world.raiseRectAboveGround(centre, Vec2(length, thickness), 0.0, height_m);
  else
    world.raiseRectAboveGround(centre, Vec2(length, thickness), std::atan2(u.y(), u.x()), height_m);
}

}  // namespace

std::uint64_t readSeed(const Options& options, const std::string& scene) {
  return static_cast<std::uint64_t>(readInt(options, scene, "seed", 0, 0, 2147483647));
}

double readResolution(const Options& options, const std::string& scene, double fallback_m) {
  const double res = options.getDouble("resolution", fallback_m);
  // Above 1 m a 0.2 m wall and a 0.4 m robot are no longer resolved at all.
  if (!(res > 0.0) || res > 1.0)
    throw Error(fileError(context(scene), "option 'resolution' must be in (0, 1] m, got " + number(res)));
  return res;
}

double readDouble(const Options& options, const std::string& scene, const std::string& key, double fallback,
                  double lo, double hi) {
  const double v = options.getDouble(key, fallback);
  if (!(v >= lo && v <= hi))
    throw Error(fileError(context(scene), "option '" + key + "' must be between " + number(lo) + " and " +
                                              number(hi) + ", got " + number(v)));
  return v;
}

int readInt(const Options& options, const std::string& scene, const std::string& key, int fallback, int lo, int hi) {
  const int v = options.getInt(key, fallback);
  if (v < lo || v > hi)
    throw Error(fileError(context(scene), "option '" + key + "' must be an integer between " + std::to_string(lo) +
                                              " and " + std::to_string(hi) + ", got " + std::to_string(v)));
  return v;
}

World emptySceneWorld(const std::string& scene, double size_x_m, double size_y_m, double resolution_m) {
  // 15 / 0.05 is 299.99999...: round when the size is a whole number of cells.
  auto cells = [&](double size_m) {
    const double n = size_m / resolution_m;
    return static_cast<int>(std::abs(n - std::round(n)) < 1e-6 ? std::round(n) : std::ceil(n));
  };
  return World(context(scene), context(scene), 0.0, 0.0, cells(size_x_m), cells(size_y_m), resolution_m);
}

void addWall(World& world, const Vec2& a, const Vec2& b, double thickness_m, double height_m) {
  const Vec2 d = b - a;
  const double t = std::max(thickness_m, 1.001 * world.resolution());
  const double length = d.norm();
  paintAlong(world, 0.5 * (a + b), length > 0.0 ? Vec2(d / length) : Vec2(1.0, 0.0), length + t, t, height_m);
}

void addWallWithGaps(World& world, const Vec2& a, const Vec2& b, std::vector<WallGap> gaps, double thickness_m,
                     double height_m) {
  const double length = (b - a).norm();
  if (!(length > 0.0)) return;
  const Vec2 u = (b - a) / length;
  const double t = std::max(thickness_m, 1.001 * world.resolution());
  std::sort(gaps.begin(), gaps.end(), [](const WallGap& p, const WallGap& q) { return p.center_m < q.center_m; });
  double begin = -0.5 * t;
  auto piece = [&](double end) {
    if (end > begin) paintAlong(world, a + u * (0.5 * (begin + end)), u, end - begin, t, height_m);
  };
  for (const WallGap& g : gaps) {
    piece(g.center_m - 0.5 * g.width_m);
    begin = std::max(begin, g.center_m + 0.5 * g.width_m);
  }
  piece(length + 0.5 * t);
}

void addBlock(World& world, double x0, double y0, double x1, double y1, double height_m) {
  world.raiseRectAboveGround(Vec2(0.5 * (x0 + x1), 0.5 * (y0 + y1)), Vec2(std::abs(x1 - x0), std::abs(y1 - y0)),
                             0.0, height_m);
}

void addBorder(World& world, double thickness_m, double height_m) {
  const Bounds2 b = world.bounds();
  const double h = 0.5 * std::max(thickness_m, 1.001 * world.resolution());
  addWall(world, Vec2(b.min_x + h, b.min_y + h), Vec2(b.max_x - h, b.min_y + h), thickness_m, height_m);
  addWall(world, Vec2(b.min_x + h, b.max_y - h), Vec2(b.max_x - h, b.max_y - h), thickness_m, height_m);
  addWall(world, Vec2(b.min_x + h, b.min_y + h), Vec2(b.min_x + h, b.max_y - h), thickness_m, height_m);
  addWall(world, Vec2(b.max_x - h, b.min_y + h), Vec2(b.max_x - h, b.max_y - h), thickness_m, height_m);
}

void setDefaultQuery(World& world, const Vec2& start, double start_yaw, const Vec2& goal) {
  WorldQuery q;
  q.start = start;
  q.start_yaw = start_yaw;
  q.goal = goal;
  world.queries().insert(world.queries().begin(), q);
}

}  // namespace hitmap::world::scenes
