#include "hitmap/planners/common/PathShaping.h"

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hitmap/common/Error.h"

namespace hitmap::planners {

void keepClearOfObstacles(const map::OccupancyGrid& in, int cells, map::OccupancyGrid& out) {
  if (cells < 0) throw Error("keepClearOfObstacles: cells must be >= 0");
  out = in;
  const map::WindowGrid& g = in.grid;
  const int s = g.size;
  if (cells == 0 || s <= 0 || in.free_optimistic.size() != g.cellCount()) return;
  // blocked: not free_optimistic, grown one 8-neighbourhood step per round.
  std::vector<std::uint8_t> blocked(g.cellCount()), grown;
  for (std::size_t i = 0; i < blocked.size(); ++i) blocked[i] = in.free_optimistic[i] ? 0 : 1;
  for (int round = 0; round < cells; ++round) {
    grown = blocked;
    for (int iy = 0; iy < s; ++iy)
      for (int ix = 0; ix < s; ++ix) {
        const std::size_t i = g.index(ix, iy);
        if (blocked[i]) continue;
        bool near = ix == 0 || iy == 0 || ix == s - 1 || iy == s - 1;
        for (int dy = -1; dy <= 1 && !near; ++dy)
          for (int dx = -1; dx <= 1 && !near; ++dx) near = blocked[g.index(ix + dx, iy + dy)] != 0;
        if (near) grown[i] = 1;
      }
    blocked.swap(grown);
  }
  for (std::size_t i = 0; i < blocked.size(); ++i)
    if (blocked[i]) out.free[i] = out.free_optimistic[i] = out.free_cautious[i] = 0;
}

void CornerRecovery::apply(const PlannerInput& in, std::vector<Vec2>& waypoints) {
  const Vec2 robot = in.T_O_B.translation();
  if (frames_left_ > 0) {
    if (in.last_control.status == ControlFeedback::Status::Reached || waypoints.empty()) {
      clear();
    } else {
      --frames_left_;
      leg_.front() = robot;
      waypoints = leg_;
      return;
    }
  }
  if (in.last_control.status != ControlFeedback::Status::Blocked || waypoints.size() < 3) return;
  for (std::size_t k = 1; k + 1 < waypoints.size(); ++k)
    if ((waypoints[k] - robot).norm() >= kMinLegM) {
      leg_.assign(waypoints.begin(), waypoints.begin() + static_cast<std::ptrdiff_t>(k) + 1);
      frames_left_ = kFrames;
      waypoints = leg_;
      return;
    }
}

}  // namespace hitmap::planners
