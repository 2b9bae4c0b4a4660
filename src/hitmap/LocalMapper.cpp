#include "hitmap/hitmap/LocalMapper.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "hitmap/common/Error.h"
#include "hitmap/common/Timer.h"

namespace hitmap {

namespace {

std::uint32_t seenForgetFrames(int frames) {
  if (frames < 0) throw Error("LocalMapper: seen_forget_frames must be >= 0 (0: never), got " + std::to_string(frames));
  return static_cast<std::uint32_t>(frames);
}

}  // namespace

LocalMapper::LocalMapper(const Params& params)
    : params_(params),
      elevation_(params.elevation),
      traversability_(params.traversability),
      inflation_(params.inflation),
      detector_(params.frontiers),
      seen_(seenForgetFrames(params.seen_forget_frames)) {
  if (!std::isfinite(params.initial_ground_radius_m) || params.initial_ground_radius_m < 0.0)
    throw Error("LocalMapper: initial_ground_radius_m must be finite and >= 0");
  if (!std::isfinite(params.initial_ground_sigma_m) || !(params.initial_ground_sigma_m > 0.0))
    throw Error("LocalMapper: initial_ground_sigma_m must be finite and > 0");
  if (!std::isfinite(params.footprint_ground_radius_m) || params.footprint_ground_radius_m < 0.0)
    throw Error("LocalMapper: footprint_ground_radius_m must be finite and >= 0");
}

LocalMappingTimes LocalMapper::update(const pcl::PointCloud<pcl::PointXYZ>& cloud_S, const Iso3& T_O_S,
                                      const Pose2& T_O_B, double base_z_O) {
  LocalMappingTimes times;
  Timer total, stage;
  elevation_.moveTo(T_O_B.translation());
  last_integration_ = elevation_.integrate(cloud_S, T_O_S, base_z_O);
  const double ground_radius_m =
      std::max(first_update_ ? params_.initial_ground_radius_m : 0.0, params_.footprint_ground_radius_m);
  if (ground_radius_m > 0.0)
    elevation_.assumeGround(T_O_B.translation(), ground_radius_m, base_z_O,
                            params_.initial_ground_sigma_m * params_.initial_ground_sigma_m);
  first_update_ = false;
  times.integrate_ms = stage.elapsedMs();

  stage.reset();
  const map::WindowGrid grid = elevation_.grid();
  elevation_.unroll(heights_, variances_);
  elevation_.unrollVertical(vertical_);
  elevation_.unrollLookedOver(looked_over_);
  traversability_.update(grid, heights_, variances_, vertical_);
  times.traversability_ms = stage.elapsedMs();

  stage.reset();
  inflation_.update(grid, traversability_.classes());
  times.inflation_ms = stage.elapsedMs();

  stage.reset();
  if (!grid.cellOf(T_O_B.translation(), robot_ix_, robot_iy_)) robot_ix_ = robot_iy_ = grid.size / 2;
  if (params_.remember_seen) {
    seen_.unroll(grid, seen_before_);
    detector_.update(grid, traversability_.classes(), inflation_.freeMask(), robot_ix_, robot_iy_, frontiers_,
                     &seen_before_);
    seen_.mark(grid, traversability_.classes());
  } else {
    detector_.update(grid, traversability_.classes(), inflation_.freeMask(), robot_ix_, robot_iy_, frontiers_);
  }
  times.frontiers_ms = stage.elapsedMs();
  times.total_ms = total.elapsedMs();
  return times;
}

std::size_t LocalMapper::memoryBytes() const {
  return elevation_.memoryBytes() + traversability_.memoryBytes() + inflation_.memoryBytes() +
         detector_.memoryBytes() + frontiers_.memoryBytes() + (heights_.capacity() + variances_.capacity()) * sizeof(float) +
         vertical_.capacity() + looked_over_.capacity() + seen_before_.capacity();
}

}  // namespace hitmap
