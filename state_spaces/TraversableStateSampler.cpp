#include "hitmap/state_spaces/TraversableStateSampler.h"

#include <ompl/base/SpaceInformation.h>

#include <cmath>
#include <utility>

#include "hitmap/common/Error.h"
#include "hitmap/state_spaces/LocalMapSpace.h"

namespace hitmap::state_spaces {

namespace {

std::shared_ptr<const map::OccupancyGrid> checked(std::shared_ptr<const map::OccupancyGrid> map) {
  if (!map) throw Error("TraversableStateSampler: no occupancy grid (null pointer)");
  map::checkOccupancyGrid(*map, "TraversableStateSampler");
  return map;
}

}  // namespace

TraversableStateSampler::TraversableStateSampler(const ompl::base::SpaceInformation* si,
                                                 std::shared_ptr<const map::OccupancyGrid> map, bool optimistic)
    : ompl::base::ValidStateSampler(si), map_(checked(std::move(map))), optimistic_(optimistic) {
  name_ = "traversable";
  const std::vector<std::uint8_t>& mask = optimistic_ ? map_->free_optimistic : map_->free;
  for (std::size_t i = 0; i < mask.size(); ++i)
    if (mask[i] != 0) free_cells_.push_back(static_cast<std::uint32_t>(i));
}

bool TraversableStateSampler::sample(ompl::base::State* state) {
  if (free_cells_.empty()) return false;
  const map::WindowGrid& g = map_->grid;
  const int last = static_cast<int>(free_cells_.size()) - 1;
  for (unsigned int k = 0; k < attempts_; ++k) {
    const std::uint32_t i = free_cells_[static_cast<std::size_t>(rng_.uniformInt(0, last))];
    const int ix = static_cast<int>(i % static_cast<std::uint32_t>(g.size));
    const int iy = static_cast<int>(i / static_cast<std::uint32_t>(g.size));
    const Vec2 p = g.origin_O + g.resolution_m * Vec2(ix + rng_.uniform01(), iy + rng_.uniform01());
    // Rounding can put a point drawn at the cell's far edge into the next cell: check the cell, then the checker.
    if (!map_->isFree(p, optimistic_)) continue;
    setPosition(state, p);
    if (si_->isValid(state)) return true;
  }
  return false;
}

bool TraversableStateSampler::sampleNear(ompl::base::State* state, const ompl::base::State* near, double distance) {
  if (free_cells_.empty() || !(distance >= 0.0)) return false;
  const Vec2 c = positionOf(near);
  for (unsigned int k = 0; k < attempts_; ++k) {
    const double r = distance * std::sqrt(rng_.uniform01());
    const double phi = rng_.uniformReal(-M_PI, M_PI);
    const Vec2 p = c + r * Vec2(std::cos(phi), std::sin(phi));
    if (!map_->isFree(p, optimistic_)) continue;
    setPosition(state, p);
    if (si_->isValid(state)) return true;
  }
  return false;
}

}  // namespace hitmap::state_spaces
