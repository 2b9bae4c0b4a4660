#pragma once

#include <cstdint>

#include "hitmap/common/Options.h"
#include "hitmap/world/World.h"

namespace hitmap::world::scenes {

// The paper's real-world-like environment (60 x 70 m): a fenced campus of 3 x 3 blocks between 4-5 m
// streets, so a robot can drive loops around any block (the drift / loop-closure experiment). The centre
// block is a plaza with a fountain and a grid of pillars; the north-west block is a building around a
// courtyard with two gates (a short cut through it); the south-east block is two buildings with an alley
// between them; a colonnade of pillars lines the central east-west street. The other blocks are solid
// buildings. The seed shrinks the blocks (streets only widen), moves the gates, the alley and the pillars.
// Start in the south-west corner, goal in the north-east corner.
struct CampusSceneParams {
  double resolution_m = 0.05;
  double building_height_m = 3.0;
  std::uint64_t seed = 0;

  // Option keys: resolution, building_height, seed.
  static CampusSceneParams fromOptions(const Options& options);
};

World makeCampusScene(const CampusSceneParams& params);

}  // namespace hitmap::world::scenes
