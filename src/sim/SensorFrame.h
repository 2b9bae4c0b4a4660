#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <string>

#include "hitmap/common/Error.h"
#include "hitmap/common/Pose2.h"
#include "hitmap/common/Types.h"
#include "hitmap/world/World.h"

namespace hitmap::sim {

// One simulated sensor frame: the hits in the sensor frame S (x forward, y left, z up; no max-range or
// no-return points) and the true sensor pose T_W_S they were taken from (p_W = T_W_S * p_S).
struct SensorFrame {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  Iso3 T_W_S = Iso3::Identity();
};

// The sensor pose of a robot at T_W_B: body frame B on the ground under the robot (z = the World's ground
// height there), sensor S mount_height_m above B, pitched about its y axis by pitch_rad. Positive pitch
// tilts the sensor DOWN (a right-handed turn about y, which points left, takes x towards -z).
// `who` names the sensor in the error thrown when the robot is outside the world or over a void cell.
inline Iso3 sensorPoseInWorld(const world::World& world, const Pose2& T_W_B, double mount_height_m,
                              double pitch_rad, const std::string& who) {
  const double ground = world.groundHeight(T_W_B.x, T_W_B.y);
  if (!std::isfinite(ground))
    throw Error(who + ": robot pose (" + std::to_string(T_W_B.x) + ", " + std::to_string(T_W_B.y) +
                ") is outside the world or over a void cell");
  Iso3 T_W_S = T_W_B.toIso3(ground);
  T_W_S.translate(Vec3(0.0, 0.0, mount_height_m));
  T_W_S.rotate(Eigen::AngleAxisd(pitch_rad, Vec3::UnitY()));
  return T_W_S;
}

}  // namespace hitmap::sim
