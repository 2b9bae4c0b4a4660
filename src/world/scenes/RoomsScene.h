#pragma once

#include <cstdint>

#include "hitmap/common/Options.h"
#include "hitmap/world/World.h"

namespace hitmap::world::scenes {

// Offices: `bands` east-west corridors, each with a row of rooms on either side, and two north-south
// corridors along the west and east walls joining them (so the corridors form loops when bands >= 2).
// Every room has a door into its corridor at a seeded position; neighbouring rooms in a row share a door
// with probability interior_door_prob. Start in the south-west room, goal in the north-east room.
// Defaults: 5 x 4 m rooms per row, 2 bands, 2 m corridors: 24 x 20 m.
struct RoomsSceneParams {
  double resolution_m = 0.05;
  int cols = 5;                 // rooms per row
  int bands = 2;                // corridors (each with two rows of rooms)
  double room_size_m = 4.0;     // square rooms
  double corridor_width_m = 2.0;
  double door_width_m = 1.0;
  double interior_door_prob = 0.3;
  double wall_height_m = 1.0;
  std::uint64_t seed = 0;

  // Option keys: resolution, cols, bands, room_size, corridor_width, door_width, interior_door_prob,
  // wall_height, seed.
  static RoomsSceneParams fromOptions(const Options& options);
};

World makeRoomsScene(const RoomsSceneParams& params);

}  // namespace hitmap::world::scenes
