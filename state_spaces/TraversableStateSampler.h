#pragma once

#include <ompl/base/ValidStateSampler.h>
#include <ompl/util/RandomNumbers.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "hitmap/map/OccupancyGrid.h"

namespace hitmap::state_spaces {

// Valid-state sampler restricted to the free cells of the local map (DESIGN 5.6), for RealVectorStateSpace(2).
//
// sample(): a free cell uniformly (free, or free_optimistic when optimistic), then a point uniformly inside it;
// so states are uniform over the free area. sampleNear(near, d): a point uniformly in the disc of radius d
// around near, kept when its cell is free. Either way a state is returned only when the SpaceInformation's
// checker accepts it too (with GridValidityChecker always; with FclValidityChecker a free cell near an
// obstacle may be refused), trying up to getNrAttempts() times (OMPL's default 100) before returning false.
// Draws from an ompl::RNG, so ompl::RNG::setSeed before constructing makes it deterministic.
//
// Life cycle: built by the SpaceInformation's allocator (makeLocalMapSpaceInformation) for one map; the free
// cell list is collected once, in the constructor.
class TraversableStateSampler : public ompl::base::ValidStateSampler {
 public:
  // Throws hitmap::Error when map is null or unusable (map::checkOccupancyGrid).
  TraversableStateSampler(const ompl::base::SpaceInformation* si, std::shared_ptr<const map::OccupancyGrid> map,
                          bool optimistic = false);

  bool sample(ompl::base::State* state) override;
  bool sampleNear(ompl::base::State* state, const ompl::base::State* near, double distance) override;

  std::size_t freeCellCount() const { return free_cells_.size(); }

 private:
  std::shared_ptr<const map::OccupancyGrid> map_;
  bool optimistic_;
  std::vector<std::uint32_t> free_cells_;  // window indices
  ompl::RNG rng_;
};

}  // namespace hitmap::state_spaces
