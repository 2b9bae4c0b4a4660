#include "hitmap/planners/common/GlobalCostmap.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "hitmap/common/Error.h"
#include "hitmap/common/Timer.h"

namespace hitmap::planners {

GlobalCostmap::Params GlobalCostmap::fromLocal(const LocalMapper::Params& local) {
  Params p;
  p.elevation = map::GlobalElevationMap::Params::fromLocal(local.elevation);
  p.traversability = local.traversability;
  p.inflation = local.inflation;
  p.frontiers = local.frontiers;
  return p;
}

GlobalCostmap::GlobalCostmap(const Params& p)
    : params_(p), elevation_(p.elevation), traversability_(p.traversability), inflation_(p.inflation), detector_(p.frontiers) {
  if (!std::isfinite(p.margin_m) || p.margin_m < 0.0) throw Error("GlobalCostmap: margin_m must be finite and >= 0");
  if (p.grow_cells < 1 || p.grow_cells > 4096) throw Error("GlobalCostmap: grow_cells must be in 1..4096");
}

void GlobalCostmap::update(const PlannerInput& in, const std::vector<Vec2>& cover_O) {
  if (in.cloud_S == nullptr || in.map == nullptr) throw Error("GlobalCostmap: the planner input has no cloud or no map");
  const Timer total;
  const topology::Topology& topo = in.map->topology();
  corrected_ = false;
  correction_ms_ = 0.0;

  // Corrections first (they move the submaps that exist), then a new submap, then this frame's cloud.
  if (params_.follow_corrections && in.map->lastFrame().correction && elevation_.submapCount() > 0) {
    std::map<int, Pose2> anchors;
    for (std::size_t id = 0; id < elevation_.submapCount() && id < topo.submapCount(); ++id)
      anchors[static_cast<int>(id)] = topo.anchorInOdometry(static_cast<int>(id));
    const Timer t;
    elevation_.applyCorrection(anchors);
    correction_ms_ = t.elapsedMs();
    corrected_ = true;
  }
  const int current = in.map->currentSubmap();
  if (current >= 0 && current != elevation_.currentSubmap()) elevation_.beginSubmap(current, topo.anchorInOdometry(current));
  elevation_.integrate(*in.cloud_S, in.T_O_S, in.base_z_O);

  // The window: known cells, the robot and cover_O, plus the margin, in whole cells; it only grows.
  const double res = params_.elevation.resolution_m;
  const Vec2 robot = in.T_O_B.translation();
  Bounds2 want{robot.x(), robot.x(), robot.y(), robot.y()};
  auto include = [&want](double x, double y) {
    want.min_x = std::min(want.min_x, x);
    want.max_x = std::max(want.max_x, x);
    want.min_y = std::min(want.min_y, y);
    want.max_y = std::max(want.max_y, y);
  };
  if (elevation_.knownCellCount() > 0) {
    const Bounds2 known = elevation_.bounds();
    include(known.min_x, known.min_y);
    include(known.max_x, known.max_y);
  }
  for (const Vec2& q : cover_O)
    if (q.allFinite()) include(q.x(), q.y());
  const double m = params_.margin_m;
  std::int64_t x0 = static_cast<std::int64_t>(std::floor((want.min_x - m) / res));
  std::int64_t y0 = static_cast<std::int64_t>(std::floor((want.min_y - m) / res));
  std::int64_t x1 = static_cast<std::int64_t>(std::ceil((want.max_x + m) / res));
  std::int64_t y1 = static_cast<std::int64_t>(std::ceil((want.max_y + m) / res));
  const std::int64_t g = params_.grow_cells;
  if (window_.size > 0) {
    // Keep the window while what it must cover fits; else grow with g cells of slack on each side that overflowed
    // (keeping the old far corners instead made the square grow by g every frame that one new row was seen).
    const std::int64_t wx1 = window_x0_ + window_.size, wy1 = window_y0_ + window_.size;
    x0 = x0 < window_x0_ ? x0 - g : window_x0_;
    y0 = y0 < window_y0_ ? y0 - g : window_y0_;
    x1 = x1 > wx1 ? x1 + g : wx1;
    y1 = y1 > wy1 ? y1 + g : wy1;
  }
  const std::int64_t size = (std::max(x1 - x0, y1 - y0) + g - 1) / g * g;
  if (size > 20000) throw Error("GlobalCostmap: the explored area needs a window of " + std::to_string(size) +
                                " cells per side (at most 20000)");
  if (size != window_.size || x0 != window_x0_ || y0 != window_y0_) {
    window_x0_ = x0;
    window_y0_ = y0;
    window_.size = static_cast<int>(size);
    window_.resolution_m = res;
    window_.origin_O = Vec2(static_cast<double>(x0) * res, static_cast<double>(y0) * res);
  }

  elevation_.extract(window_, heights_, variances_);
  traversability_.update(window_, heights_, variances_);
  inflation_.update(window_, traversability_.classes());
  map::makeOccupancyGrid(traversability_.classes(), inflation_, occupancy_);
  if (!window_.cellOf(robot, robot_ix_, robot_iy_)) robot_ix_ = robot_iy_ = window_.size / 2;
  detector_.update(window_, traversability_.classes(), inflation_.freeMask(), robot_ix_, robot_iy_, frontiers_);
  update_ms_ = total.elapsedMs();
}

std::size_t GlobalCostmap::memoryBytes() const {
  return elevation_.memoryBytes() + traversability_.memoryBytes() + inflation_.memoryBytes() + detector_.memoryBytes() +
         occupancy_.memoryBytes() + frontiers_.memoryBytes() + (heights_.capacity() + variances_.capacity()) * sizeof(float);
}

GlobalCostmap& updateGlobalCostmap(std::unique_ptr<GlobalCostmap>& costmap, const PlannerInput& in,
                                   const char* planner, PlannerTimes& times,
                                   const std::function<void(GlobalCostmap::Params&)>& configure) {
  if (in.map == nullptr) throw Error(std::string(planner) + ": no map in the planner input");
  if (!costmap) {
    GlobalCostmap::Params p = GlobalCostmap::fromLocal(in.map->params().mapper);
    if (configure) configure(p);
    costmap = std::make_unique<GlobalCostmap>(p);
  }
  costmap->update(in, {in.goal_O});
  times.map_ms = costmap->lastUpdateMs();
  times.correction_ms = costmap->lastCorrectionMs();
  return *costmap;
}

}  // namespace hitmap::planners
