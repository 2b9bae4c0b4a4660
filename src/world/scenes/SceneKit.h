#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hitmap/common/Options.h"
#include "hitmap/common/Types.h"
#include "hitmap/world/World.h"

// Small helpers shared by the procedural scene generators (one generator per file beside this one).
namespace hitmap::world::scenes {

// Options every scene takes: seed (integer >= 0, default 0) and resolution (m, in (0, 1]).
std::uint64_t readSeed(const Options& options, const std::string& scene);
double readResolution(const Options& options, const std::string& scene, double fallback_m);
// A number option that must lie in [lo, hi]; the message names the scene, the key and the range.
double readDouble(const Options& options, const std::string& scene, const std::string& key, double fallback,
                  double lo, double hi);
int readInt(const Options& options, const std::string& scene, const std::string& key, int fallback, int lo, int hi);

// An empty flat world named "scene:NAME" covering [0, size_x_m] x [0, size_y_m].
World emptySceneWorld(const std::string& scene, double size_x_m, double size_y_m, double resolution_m);

// A straight wall from a to b (centre line), standing height_m above the local ground. Its ends are
// extended by half the thickness so that walls meeting at a corner close it, and it is never thinner than
// one cell, so a coarse resolution cannot make it vanish.
void addWall(World& world, const Vec2& a, const Vec2& b, double thickness_m, double height_m);
// A straight wall from a to b with openings: each gap is (distance of its centre from a, width). The wall
// ends at a and b are extended like addWall's; the gap edges are exact.
struct WallGap {
  double center_m;
  double width_m;
};
void addWallWithGaps(World& world, const Vec2& a, const Vec2& b, std::vector<WallGap> gaps, double thickness_m,
                     double height_m);
// An axis-aligned solid block [x0, x1] x [y0, y1] standing height_m above the local ground.
void addBlock(World& world, double x0, double y0, double x1, double y1, double height_m);
// Walls along the four edges, inside the bounds.
void addBorder(World& world, double thickness_m, double height_m);

// Sets queries()[0], the scene's default start (with its yaw) and goal.
void setDefaultQuery(World& world, const Vec2& start, double start_yaw, const Vec2& goal);

}  // namespace hitmap::world::scenes
