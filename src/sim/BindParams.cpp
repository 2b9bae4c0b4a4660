#include "hitmap/sim/BindParams.h"

namespace hitmap::sim {

void bindParams(io::ParamTable& t, const std::string& prefix, DepthCamera::Params& p) {
  HITMAP_PARAM(t, prefix, p, width, "image width, pixels");
  HITMAP_PARAM(t, prefix, p, height, "image height, pixels");
  HITMAP_PARAM(t, prefix, p, hfov_rad, "horizontal field of view (paper: 77 deg)");
  HITMAP_PARAM(t, prefix, p, vfov_rad, "vertical field of view (paper: about 48 deg)");
  HITMAP_PARAM(t, prefix, p, min_range_m, "depth clip, along the optical axis");
  HITMAP_PARAM(t, prefix, p, max_range_m, "depth clip, along the optical axis");
  HITMAP_PARAM(t, prefix, p, mount_height_m, "optical centre above the ground under the robot");
  HITMAP_PARAM(t, prefix, p, pitch_rad, "positive tilts the camera down");
  HITMAP_PARAM(t, prefix, p, noise_a_m, "depth noise stddev = a + b * depth^2: a (0: off)");
  HITMAP_PARAM(t, prefix, p, noise_b_per_m, "depth noise stddev = a + b * depth^2: b");
}

void bindParams(io::ParamTable& t, const std::string& prefix, Lidar::Params& p) {
  HITMAP_PARAM(t, prefix, p, beams, "rays per azimuth (paper's real robot: 32)");
  HITMAP_PARAM(t, prefix, p, vertical_min_rad, "lowest beam elevation (paper: -30.67 deg)");
  HITMAP_PARAM(t, prefix, p, vertical_max_rad, "highest beam elevation (paper: +10.67 deg)");
  HITMAP_PARAM(t, prefix, p, horizontal_samples, "azimuths over 360 deg");
  HITMAP_PARAM(t, prefix, p, min_range_m, "a closer hit blinds the ray");
  HITMAP_PARAM(t, prefix, p, max_range_m, "range used (paper: 15 m)");
  HITMAP_PARAM(t, prefix, p, mount_height_m, "above the ground under the robot");
  HITMAP_PARAM(t, prefix, p, pitch_rad, "positive tilts the lidar down");
  HITMAP_PARAM(t, prefix, p, noise_stddev_m, "range noise stddev (0: off)");
}

void bindParams(io::ParamTable& t, const std::string& prefix, DiffDriveRobot::Params& p) {
  HITMAP_PARAM(t, prefix, p, radius_m, "disc footprint, checked against the ground truth");
  HITMAP_PARAM(t, prefix, p, max_linear_mps, "velocity limit");
  HITMAP_PARAM(t, prefix, p, max_angular_rps, "velocity limit");
  HITMAP_PARAM(t, prefix, p, max_substep_m, "collision check spacing along an arc");
  HITMAP_PARAM(t, prefix, p, max_substep_rad, "collision check spacing in heading");
}

void bindParams(io::ParamTable& t, const std::string& prefix, OdometryDrift::Params& p) {
  HITMAP_PARAM(t, prefix, p, trans_noise_per_m, "translation noise stddev per sqrt(metre) travelled (0: exact)");
  HITMAP_PARAM(t, prefix, p, rot_noise_per_m, "heading noise stddev (rad) per sqrt(metre) travelled");
  HITMAP_PARAM(t, prefix, p, yaw_bias_per_m, "systematic heading drift, rad per metre (signed)");
}

void bindParams(io::ParamTable& t, const std::string& prefix, PlaceRecognizer::Params& p) {
  HITMAP_PARAM(t, prefix, p, radius_m, "a keyframe this close (true positions) is a loop candidate (authors: 5)");
  HITMAP_PARAM(t, prefix, p, exclude_recent, "the last k submap ids, the current one included, are never candidates");
  HITMAP_PARAM(t, prefix, p, xy_noise_m, "stddev of the measured relative translation, per axis");
  HITMAP_PARAM(t, prefix, p, yaw_noise_rad, "stddev of the measured relative heading");
}

}  // namespace hitmap::sim
