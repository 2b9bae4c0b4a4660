#include "hitmap/sim/Lidar.h"

#include <cmath>
#include <string>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/sim/RangeNoise.h"

namespace hitmap::sim {

namespace {

void require(bool ok, const std::string& key, const std::string& what, double value) {
  if (!ok) throw Error("Lidar: " + key + " " + what + ", got " + std::to_string(value));
}

const Lidar::Params& validated(const Lidar::Params& p) {
  require(p.beams > 0, "beams", "must be positive", p.beams);
  require(p.horizontal_samples > 0, "horizontal_samples", "must be positive", p.horizontal_samples);
  require(p.vertical_min_rad > -M_PI / 2 && p.vertical_min_rad < M_PI / 2, "vertical_min_rad",
          "must be in (-pi/2, pi/2)", p.vertical_min_rad);
  require(p.vertical_max_rad > -M_PI / 2 && p.vertical_max_rad < M_PI / 2, "vertical_max_rad",
          "must be in (-pi/2, pi/2)", p.vertical_max_rad);
  // The vertical field of view max - min lies in (0, pi) then; a single beam may have min == max.
  require(p.beams == 1 ? p.vertical_max_rad >= p.vertical_min_rad : p.vertical_max_rad > p.vertical_min_rad,
          "vertical_max_rad", "must be above vertical_min_rad", p.vertical_max_rad);
  require(p.min_range_m >= 0.0, "min_range_m", "must be >= 0", p.min_range_m);
  require(std::isfinite(p.max_range_m) && p.max_range_m > p.min_range_m, "max_range_m",
          "must be finite and above min_range_m", p.max_range_m);
  require(std::isfinite(p.mount_height_m), "mount_height_m", "must be finite", p.mount_height_m);
  require(p.pitch_rad > -M_PI / 2 && p.pitch_rad < M_PI / 2, "pitch_rad", "must be in (-pi/2, pi/2)", p.pitch_rad);
  require(p.noise_stddev_m >= 0.0 && std::isfinite(p.noise_stddev_m), "noise_stddev_m", "must be finite and >= 0",
          p.noise_stddev_m);
  return p;
}

std::vector<double> elevations(const Lidar::Params& p) {
  std::vector<double> e;
  for (int i = 0; i < p.beams; ++i)
    e.push_back(p.beams == 1 ? p.vertical_min_rad
                             : p.vertical_min_rad + (p.vertical_max_rad - p.vertical_min_rad) * i / (p.beams - 1));
  return e;
}

// Elevations ascend with the beam index: the order a fan wants.
world::HeightFieldRayCaster::Fan beamFan(const Lidar::Params& p) {
  std::vector<double> slopes;
  for (double e : elevations(p)) slopes.push_back(std::tan(e));
  return {slopes, std::vector<double>(slopes.size(), p.max_range_m)};
}

}  // namespace

Lidar::Lidar(const world::HeightFieldRayCaster& caster, const Params& params)
    : caster_(caster), params_(validated(params)), elevation_(elevations(params_)), beam_fan_(beamFan(params_)) {
  for (double e : elevation_) {
    cos_el_.push_back(std::cos(e));
    sin_el_.push_back(std::sin(e));
  }
  for (int j = 0; j < params_.horizontal_samples; ++j) {
    cos_az_.push_back(std::cos(azimuth(j)));
    sin_az_.push_back(std::sin(azimuth(j)));
  }
}

Iso3 Lidar::sensorPose(const Pose2& T_W_B) const {
  return sensorPoseInWorld(caster_.world(), T_W_B, params_.mount_height_m, params_.pitch_rad, "Lidar");
}

SensorFrame Lidar::capture(const Pose2& T_W_B, Rng& rng) const {
  SensorFrame frame;
  capture(T_W_B, rng, frame);
  return frame;
}

void Lidar::capture(const Pose2& T_W_B, Rng& rng, SensorFrame& frame) const {
  const Params& p = params_;
  frame.T_W_S = sensorPose(T_W_B);
  auto& points = frame.cloud.points;
  points.clear();
  points.reserve(static_cast<std::size_t>(p.beams) * p.horizontal_samples);
  const Vec3 origin = frame.T_W_S.translation();
  const Eigen::Matrix3d R_W_S = frame.T_W_S.linear();
  const bool level = p.pitch_rad == 0.0;

  std::vector<double> range(static_cast<std::size_t>(p.beams));
  for (int j = 0; j < p.horizontal_samples; ++j) {
    if (level) {
      // A level lidar's beams at one azimuth share a vertical plane: one fan.
      const Vec3 heading = R_W_S * Vec3(cos_az_[j], sin_az_[j], 0.0);
      caster_.castFan(origin, Vec2(heading.x(), heading.y()), beam_fan_, range.data());
    } else {
      for (int i = 0; i < p.beams; ++i) {
        const Vec3 d_S(cos_el_[i] * cos_az_[j], cos_el_[i] * sin_az_[j], sin_el_[i]);
        const world::RayHit hit = caster_.castRay(origin, R_W_S * d_S, p.max_range_m);
        range[i] = hit.hit ? hit.range_m : -1.0;
      }
    }
    for (int i = 0; i < p.beams; ++i) {
      if (range[i] < p.min_range_m) continue;  // no return (negative) or blinded
      const double r = noisyRange(range[i], p.noise_stddev_m, rng);
      points.emplace_back(static_cast<float>(r * cos_el_[i] * cos_az_[j]),
                          static_cast<float>(r * cos_el_[i] * sin_az_[j]), static_cast<float>(r * sin_el_[i]));
    }
  }
  frame.cloud.width = static_cast<std::uint32_t>(points.size());
  frame.cloud.height = 1;
  frame.cloud.is_dense = true;
}

}  // namespace hitmap::sim
