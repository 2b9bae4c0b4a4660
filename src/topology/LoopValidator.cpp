#include "hitmap/topology/LoopValidator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_set>

#include "hitmap/common/Error.h"

namespace hitmap::topology {

LoopValidator::LoopValidator(const Params& params) : params_(params) {
  if (params.min_connections < 1)
    throw Error("LoopValidator: min_connections must be >= 1, got " + std::to_string(params.min_connections));
  if (!(params.connect_radius_m >= 0.0) || !std::isfinite(params.connect_radius_m))
    throw Error("LoopValidator: connect_radius_m must be finite and >= 0");
  if (!(params.robot_radius_m >= 0.0) || !std::isfinite(params.robot_radius_m))
    throw Error("LoopValidator: robot_radius_m must be finite and >= 0");
}

LoopValidator::Result LoopValidator::validate(const Submap& candidate, const Pose2& T_O_M, const Vec2& robot_O,
                                              const roadmap::Roadmap& live, const map::OccupancyGrid& map,
                                              const roadmap::EdgeValidator& validator) const {
  Result r;
  const double diagonal = live.params().sample_interval_m * std::sqrt(2.0) + 1e-6;
  const double connect_m = params_.connect_radius_m > 0.0 ? params_.connect_radius_m : diagonal;
  const double robot_m = params_.robot_radius_m > 0.0 ? params_.robot_radius_m : diagonal;

  // The robot's vertex: the nearest live vertex it can drive to in a straight line.
  std::vector<std::uint32_t> near;
  live.verticesNear(robot_O, robot_m, near);
  std::uint32_t start = 0;
  for (std::uint32_t uid : near)
    if (validator.isValid(map, robot_O, live.findVertex(uid)->position_O)) {
      start = uid;
      break;
    }
  if (start == 0) {
    r.reason = "the robot has no live roadmap vertex within " + std::to_string(robot_m) + " m";
    return r;
  }
  const std::vector<std::uint32_t> reachable_list = live.component(start);
  const std::unordered_set<std::uint32_t> reachable(reachable_list.begin(), reachable_list.end());

  const PointTransform2 to_O(T_O_M);
  for (std::uint32_t i = 0; i < candidate.vertexCount(); ++i) {
    const Vec2 p = to_O(candidate.positionInAnchor(i));
    int ix = 0, iy = 0;
    if (!map.grid.cellOf(p, ix, iy)) continue;
    ++r.placed;
    if (!map.free[map.grid.index(ix, iy)]) continue;
    ++r.on_free;
    near.clear();
    live.verticesNear(p, connect_m, near);
    for (std::uint32_t uid : near) {
      if (!reachable.count(uid)) continue;
      if (!validator.isValid(map, p, live.findVertex(uid)->position_O)) continue;
      r.links.push_back({VertexRef{candidate.id(), i}, VertexRef{VertexRef::kLive, uid}});
      ++r.connections;
      break;  // one link per candidate vertex
    }
  }
  r.accepted = r.connections >= params_.min_connections;
  if (!r.accepted) {
    std::ostringstream why;
    if (r.placed == 0)
      why << "no vertex of submap " << candidate.id() << " falls inside the local map";
    else if (r.on_free == 0)
      why << "none of the " << r.placed << " placed vertices of submap " << candidate.id() << " lies on free space";
    else
      why << r.connections << " of " << r.on_free << " placed vertices on free space connect to the robot's roadmap ("
          << params_.min_connections << " needed)";
    r.reason = why.str();
    r.links.clear();
  }
  return r;
}

}  // namespace hitmap::topology
