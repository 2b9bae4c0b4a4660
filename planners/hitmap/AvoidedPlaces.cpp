#include "hitmap/planners/hitmap/AvoidedPlaces.h"

#include <algorithm>

namespace hitmap::planners {

void AvoidedPlaces::note(const std::vector<Vec2>& path_O) {
  double along = 0.0;
  bool reached_beyond = false;
  for (std::size_t i = 1; i < path_O.size(); ++i) {
    along += (path_O[i] - path_O[i - 1]).norm();
    if (along > params_.ahead_m && reached_beyond) break;
    reached_beyond = reached_beyond || (path_O[i] - path_O.front()).norm() > params_.beyond_m;
    const bool known = std::any_of(noted_.begin(), noted_.end(),
                                   [&](const Vec2& p) { return (p - path_O[i]).norm() <= params_.radius_m; });
    if (!known) noted_.push_back(path_O[i]);
  }
}

void AvoidedPlaces::avoidNoted(std::uint32_t frame, int hold_frames) {
  const std::uint32_t until = frame + static_cast<std::uint32_t>(std::max(0, hold_frames));
  for (const Vec2& q : noted_) {
    bool renewed = false;
    for (Place& p : places_)
      if ((p.position_O - q).norm() <= params_.radius_m) {
        p.until_frame = std::max(p.until_frame, until);
        renewed = true;
      }
    if (!renewed) places_.push_back({q, until});
  }
  noted_.clear();
}

bool AvoidedPlaces::contains(const Vec2& q) const {
  return std::any_of(places_.begin(), places_.end(),
                     [&](const Place& p) { return (p.position_O - q).norm() <= params_.radius_m; });
}

bool AvoidedPlaces::blocks(const std::vector<Vec2>& path_O, const Vec2& robot_O, double exempt_m) const {
  return std::any_of(path_O.begin(), path_O.end(),
                     [&](const Vec2& w) { return (w - robot_O).norm() > exempt_m && contains(w); });
}

void AvoidedPlaces::expire(std::uint32_t frame) {
  places_.erase(
      std::remove_if(places_.begin(), places_.end(), [frame](const Place& p) { return frame >= p.until_frame; }),
      places_.end());
}

bool AvoidedPlaces::mask(const std::vector<topology::LocalAreaNode>& nodes, std::vector<std::uint8_t>& mask) const {
  mask.assign(nodes.size(), 0);
  bool any = false;
  const double r2 = params_.radius_m * params_.radius_m;
  for (std::size_t n = 0; n < nodes.size(); ++n)
    for (const Place& p : places_)
      if ((nodes[n].position_O - p.position_O).squaredNorm() <= r2) {
        mask[n] = 1;
        any = true;
        break;
      }
  return any;
}

}  // namespace hitmap::planners
