#include "hitmap/sim/DepthCamera.h"

#include <cmath>
#include <string>

#include "hitmap/common/Error.h"
#include "hitmap/sim/RangeNoise.h"

namespace hitmap::sim {

namespace {

void require(bool ok, const std::string& key, const std::string& what, double value) {
  if (!ok) throw Error("DepthCamera: " + key + " " + what + ", got " + std::to_string(value));
}

}  // namespace

DepthCamera::DepthCamera(const world::HeightFieldRayCaster& caster, const Params& params)
    : caster_(caster), params_(params) {
  const Params& p = params_;
  require(p.width > 0, "width", "must be a positive number of pixels", p.width);
  require(p.height > 0, "height", "must be a positive number of pixels", p.height);
  require(p.hfov_rad > 0.0 && p.hfov_rad < M_PI, "hfov_rad", "must be in (0, pi)", p.hfov_rad);
  require(p.vfov_rad > 0.0 && p.vfov_rad < M_PI, "vfov_rad", "must be in (0, pi)", p.vfov_rad);
  require(p.min_range_m >= 0.0, "min_range_m", "must be >= 0", p.min_range_m);
  require(std::isfinite(p.max_range_m) && p.max_range_m > p.min_range_m, "max_range_m",
          "must be finite and above min_range_m", p.max_range_m);
  require(std::isfinite(p.mount_height_m), "mount_height_m", "must be finite", p.mount_height_m);
  require(p.pitch_rad > -M_PI / 2 && p.pitch_rad < M_PI / 2, "pitch_rad", "must be in (-pi/2, pi/2)", p.pitch_rad);
  require(p.noise_a_m >= 0.0 && std::isfinite(p.noise_a_m), "noise_a_m", "must be finite and >= 0", p.noise_a_m);
  require(p.noise_b_per_m >= 0.0 && std::isfinite(p.noise_b_per_m), "noise_b_per_m", "must be finite and >= 0",
          p.noise_b_per_m);

  // Focal lengths in pixels from the fields of view; the image edges lie at +-fov/2.
  const double fx = 0.5 * p.width / std::tan(0.5 * p.hfov_rad);
  const double fy = 0.5 * p.height / std::tan(0.5 * p.vfov_rad);
  column_y_.resize(static_cast<std::size_t>(p.width));
  row_z_.resize(static_cast<std::size_t>(p.height));
  for (int u = 0; u < p.width; ++u) column_y_[u] = -(u + 0.5 - 0.5 * p.width) / fx;
  for (int v = 0; v < p.height; ++v) row_z_[v] = -(v + 0.5 - 0.5 * p.height) / fy;

  ray_length_.resize(static_cast<std::size_t>(p.width) * p.height);
  std::vector<double> slopes(static_cast<std::size_t>(p.height)), max_ranges(slopes.size());
  for (int u = 0; u < p.width; ++u) {
    const double a = column_y_[u];
    const double horizontal = std::sqrt(1.0 + a * a);
    for (int i = 0; i < p.height; ++i) {
      const double b = row_z_[p.height - 1 - i];
      const std::size_t k = static_cast<std::size_t>(u) * p.height + i;
      ray_length_[k] = std::sqrt(1.0 + a * a + b * b);
      slopes[i] = b / horizontal;
      max_ranges[i] = p.max_range_m * ray_length_[k];
    }
    column_fans_.emplace_back(slopes, max_ranges);
  }
}

Iso3 DepthCamera::sensorPose(const Pose2& T_W_B) const {
  return sensorPoseInWorld(caster_.world(), T_W_B, params_.mount_height_m, params_.pitch_rad, "DepthCamera");
}

SensorFrame DepthCamera::capture(const Pose2& T_W_B, Rng& rng) const {
  SensorFrame frame;
  capture(T_W_B, rng, frame);
  return frame;
}

void DepthCamera::capture(const Pose2& T_W_B, Rng& rng, SensorFrame& frame) const {
  const Params& p = params_;
  frame.T_W_S = sensorPose(T_W_B);
  auto& points = frame.cloud.points;
  points.clear();
  points.reserve(static_cast<std::size_t>(p.width) * p.height);
  const Vec3 origin = frame.T_W_S.translation();
  const Eigen::Matrix3d R_W_S = frame.T_W_S.linear();
  const bool level = p.pitch_rad == 0.0;

  std::vector<double> range(static_cast<std::size_t>(p.height));
  for (int u = 0; u < p.width; ++u) {
    const double a = column_y_[u];
    const std::size_t column = static_cast<std::size_t>(u) * p.height;
    if (level) {
      // A level camera's pixel column is a vertical plane through the optical centre: one fan.
      const Vec3 heading = R_W_S * Vec3(1.0, a, 0.0);
      caster_.castFan(origin, Vec2(heading.x(), heading.y()), column_fans_[u], range.data());
    } else {
      for (int i = 0; i < p.height; ++i) {
        const Vec3 ray_S(1.0, a, row_z_[p.height - 1 - i]);
        const world::RayHit hit = caster_.castRay(origin, R_W_S * ray_S, p.max_range_m * ray_length_[column + i]);
        range[i] = hit.hit ? hit.range_m : -1.0;
      }
    }
    for (int i = 0; i < p.height; ++i) {
      if (range[i] < 0.0) continue;
      const double b = row_z_[p.height - 1 - i];
      const double depth = range[i] / ray_length_[column + i];
      if (depth < p.min_range_m || depth > p.max_range_m) continue;
      const double measured = noisyRange(depth, p.noise_a_m + p.noise_b_per_m * depth * depth, rng);
      points.emplace_back(static_cast<float>(measured), static_cast<float>(measured * a),
                          static_cast<float>(measured * b));
    }
  }
  frame.cloud.width = static_cast<std::uint32_t>(points.size());
  frame.cloud.height = 1;
  frame.cloud.is_dense = true;
}

}  // namespace hitmap::sim
