#include "hitmap/world/scenes/RoomsScene.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/common/Rng.h"
#include "hitmap/world/scenes/SceneKit.h"

namespace hitmap::world::scenes {

namespace {
constexpr char kName[] = "rooms";
constexpr double kWall = 0.15;
}  // namespace

RoomsSceneParams RoomsSceneParams::fromOptions(const Options& options) {
  RoomsSceneParams p;
  p.seed = readSeed(options, kName);
  p.resolution_m = readResolution(options, kName, p.resolution_m);
  p.cols = readInt(options, kName, "cols", p.cols, 1, 50);
  p.bands = readInt(options, kName, "bands", p.bands, 1, 20);
  p.room_size_m = readDouble(options, kName, "room_size", p.room_size_m, 2.0, 20.0);
  p.corridor_width_m = readDouble(options, kName, "corridor_width", p.corridor_width_m, 1.0, 10.0);
  p.door_width_m = readDouble(options, kName, "door_width", p.door_width_m, 0.6, 3.0);
  p.interior_door_prob = readDouble(options, kName, "interior_door_prob", p.interior_door_prob, 0.0, 1.0);
  p.wall_height_m = readDouble(options, kName, "wall_height", p.wall_height_m, 0.01, 100.0);
  if (p.door_width_m > p.room_size_m - 0.6)
    throw Error(fileError("scene:rooms", "option 'door_width' must leave 0.3 m of wall either side of a door "
                                         "(room_size - 0.6 m at most)"));
  return p;
}

World makeRoomsScene(const RoomsSceneParams& p) {
  const double room = p.room_size_m, corr = p.corridor_width_m, door = p.door_width_m;
  const double band_h = 2.0 * room + corr;
  const double size_x = 2.0 * corr + p.cols * room;
  const double size_y = p.bands * band_h;
  World world = emptySceneWorld(kName, size_x, size_y, p.resolution_m);
  Rng rng(p.seed);
  const double h = p.wall_height_m;
  auto doorOffset = [&] { return rng.uniform(0.3 + 0.5 * door, room - 0.3 - 0.5 * door); };

  addBorder(world, kWall, h);
  const double x0 = corr, x1 = size_x - corr;
  for (int b = 0; b < p.bands; ++b) {
    const double y0 = b * band_h;
    // Two rows: the south one faces north into the corridor, the north one faces south.
    for (int row = 0; row < 2; ++row) {
      const double ry0 = y0 + row * (room + corr), ry1 = ry0 + room;
      const double door_y = row == 0 ? ry1 : ry0;  // the wall on the corridor side
      const double back_y = row == 0 ? ry0 : ry1;
      std::vector<WallGap> doors;
      for (int i = 0; i < p.cols; ++i) doors.push_back({i * room + doorOffset(), door});
      addWallWithGaps(world, {x0, door_y}, {x1, door_y}, doors, kWall, h);
      addWall(world, {x0, back_y}, {x1, back_y}, kWall, h);  // the back wall (shared, or the border)
      addWall(world, {x0, ry0}, {x0, ry1}, kWall, h);
      addWall(world, {x1, ry0}, {x1, ry1}, kWall, h);
      for (int i = 1; i < p.cols; ++i) {
        const double x = x0 + i * room;
        std::vector<WallGap> inner;
        if (rng.uniform01() < p.interior_door_prob) inner.push_back({doorOffset(), door});
        addWallWithGaps(world, {x, ry0}, {x, ry1}, inner, kWall, h);
      }
    }
  }

  const Vec2 start(x0 + 0.5 * room, 0.5 * room);
  const Vec2 goal(x1 - 0.5 * room, size_y - 0.5 * room);
  setDefaultQuery(world, start, M_PI / 2.0, goal);
  return world;
}

}  // namespace hitmap::world::scenes
