#include "hitmap/sim/OdometryDrift.h"

#include <cmath>
#include <string>

#include "hitmap/common/Error.h"

namespace hitmap::sim {

namespace {

void requireNoise(double value, const std::string& key) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw Error("OdometryDrift: " + key + " must be finite and >= 0, got " + std::to_string(value));
}

}  // namespace

OdometryDrift::OdometryDrift(const Params& params, std::uint64_t seed, const Pose2& T_O_B_start)
    : params_(params), rng_(seed), T_O_B_(T_O_B_start) {
  requireNoise(params.trans_noise_per_m, "trans_noise_per_m");
  requireNoise(params.rot_noise_per_m, "rot_noise_per_m");
  if (!std::isfinite(params.yaw_bias_per_m))
    throw Error("OdometryDrift: yaw_bias_per_m must be finite, got " + std::to_string(params.yaw_bias_per_m));
}

const Pose2& OdometryDrift::update(const Pose2& true_delta_B) {
  if (!std::isfinite(true_delta_B.x) || !std::isfinite(true_delta_B.y) || !std::isfinite(true_delta_B.yaw))
    throw Error("OdometryDrift: the motion delta is not finite");
  const double d = std::hypot(true_delta_B.x, true_delta_B.y);
  distance_m_ += d;
  Pose2 measured = true_delta_B;
  if (params_.trans_noise_per_m > 0.0) {
    const double sigma = params_.trans_noise_per_m * std::sqrt(d);
    measured.x += rng_.gaussian(0.0, sigma);
    measured.y += rng_.gaussian(0.0, sigma);
  }
  if (params_.rot_noise_per_m > 0.0) measured.yaw += rng_.gaussian(0.0, params_.rot_noise_per_m * std::sqrt(d));
  if (params_.yaw_bias_per_m != 0.0) measured.yaw += params_.yaw_bias_per_m * d;
  T_O_B_ = T_O_B_ * measured;
  return T_O_B_;
}

void OdometryDrift::reset(const Pose2& T_O_B) {
  T_O_B_ = T_O_B;
  distance_m_ = 0.0;
}

}  // namespace hitmap::sim
