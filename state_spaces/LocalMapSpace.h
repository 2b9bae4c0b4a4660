#pragma once

#include <ompl/base/SpaceInformation.h>

#include <memory>
#include <string>

#include "hitmap/common/Types.h"
#include "hitmap/map/OccupancyGrid.h"

namespace hitmap::state_spaces {

// How makeLocalMapSpaceInformation sets up OMPL on one local map (DESIGN 5.6).
struct LocalMapSpaceOptions {
  enum class Checker { Grid, Fcl };
  Checker checker = Checker::Grid;  // grid: GridValidityChecker (default, fast); fcl: FclValidityChecker
  bool optimistic = false;          // Unknown cells count as standing room (planning optimistic about unknown)
  // true: the checker's own exact motion test (GridMotionValidator's supercover walk, FclMotionValidator's swept
  // capsule); false: OMPL's DiscreteMotionValidator, checking states motion_resolution_m apart.
  bool exact_motion = true;
  // Spacing of the states OMPL checks along a motion (the SpaceInformation's state validity checking
  // resolution, as a length); planners that interpolate use it too. <= 0: half a cell.
  double motion_resolution_m = 0.0;
};

// "grid" or "fcl"; throws hitmap::Error naming the key `checker` and the accepted names otherwise.
LocalMapSpaceOptions::Checker checkerFromName(const std::string& name);
const char* checkerName(LocalMapSpaceOptions::Checker checker);

// A set-up SpaceInformation over the map's window: RealVectorStateSpace(2) with bounds [origin, origin +
// size * resolution] on both axes (x, y in the odometry frame O), the chosen validity checker and motion
// validator, TraversableStateSampler as the valid-state sampler, and the motion resolution; setup() called.
// Every object keeps a shared_ptr to the map, so the SpaceInformation stays usable after the mapper moves on.
// Throws hitmap::Error when map is null or unusable, or an option is invalid (the message names it).
ompl::base::SpaceInformationPtr makeLocalMapSpaceInformation(std::shared_ptr<const map::OccupancyGrid> map,
                                                             const LocalMapSpaceOptions& options);

// (x, y) of a RealVectorStateSpace(2) state, and the reverse.
Vec2 positionOf(const ompl::base::State* state);
void setPosition(ompl::base::State* state, const Vec2& p_O);

}  // namespace hitmap::state_spaces
