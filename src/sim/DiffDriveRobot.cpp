#include "hitmap/sim/DiffDriveRobot.h"

#include <algorithm>
#include <cmath>

#include "hitmap/common/Error.h"

namespace hitmap::sim {

namespace {

// Pose reached after driving the twist (v, w) for dt from the origin (exact arc).
Pose2 arc(double v, double w, double dt) {
  const double th = w * dt;
  if (std::abs(th) < 1e-9) return {v * dt, 0.0, th};
  const double r = v / w;
  return {r * std::sin(th), r * (1.0 - std::cos(th)), wrapAngle(th)};
}

}  // namespace

DiffDriveRobot::DiffDriveRobot(const world::World& world, const Pose2& start, const Params& params)
    : world_(world), params_(params), pose_(start) {
  if (!(params.radius_m > 0.0) || !(params.max_linear_mps > 0.0) || !(params.max_angular_rps > 0.0) ||
      !(params.max_substep_m > 0.0) || !(params.max_substep_rad > 0.0))
    throw Error("robot: radius, velocity limits and sub-steps must be positive");
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.yaw))
    throw Error("robot: start pose is not finite");
  if (collidesAt(start))
    throw Error("robot: start pose (" + std::to_string(start.x) + ", " + std::to_string(start.y) +
                ") is in collision with " + world.name() + " (an obstacle, void or off the map within " +
                std::to_string(params.radius_m) + " m)");
}

bool DiffDriveRobot::collidesAt(const Pose2& pose) const {
  return world_.collidesDisc(pose.translation(), params_.radius_m);
}

DiffDriveRobot::MoveResult DiffDriveRobot::move(double v_mps, double w_rps, double dt_s) {
  MoveResult result;
  if (!std::isfinite(v_mps) || !std::isfinite(w_rps) || !std::isfinite(dt_s) || dt_s < 0.0)
    throw Error("robot: command (v, w, dt) must be finite with dt >= 0");
  const double v = std::clamp(v_mps, -params_.max_linear_mps, params_.max_linear_mps);
  const double w = std::clamp(w_rps, -params_.max_angular_rps, params_.max_angular_rps);
  const double substeps = std::ceil(std::max(std::abs(v) * dt_s / params_.max_substep_m,
                                              std::abs(w) * dt_s / params_.max_substep_rad));
  if (substeps > 1e7) throw Error("robot: dt " + std::to_string(dt_s) + " s is too long for one move");
  const int steps = std::max(1, static_cast<int>(substeps));
  const double h = dt_s / steps;
  const Pose2 start = pose_;
  for (int i = 0; i < steps; ++i) {
    const Pose2 next = pose_ * arc(v, w, h);
    if (collidesAt(next)) {
      result.collided = true;
      break;
    }
    result.distance_m += std::abs(v) * h;
    pose_ = next;
  }
  result.delta = start.inverse() * pose_;
  return result;
}

}  // namespace hitmap::sim
