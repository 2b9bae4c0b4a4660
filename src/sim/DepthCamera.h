#pragma once

#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Rng.h"
#include "hitmap/sim/SensorFrame.h"
#include "hitmap/world/HeightFieldRayCaster.h"

namespace hitmap::sim {

// A simulated depth camera (DESIGN 5.2): a pinhole camera whose rays go through the pixel centres and
// are cast into the ground-truth height field. Depth is measured along the optical axis (x of S) and
// clipped to [min_range_m, max_range_m] as real depth cameras clip; a pixel whose first hit lies outside
// that band returns nothing (a hit closer than min_range_m hides what is behind it). Noise, when on, is
// added along the ray after clipping: stddev = noise_a_m + noise_b_per_m * depth^2.
// Frames: see sensorPoseInWorld() (positive pitch tilts the camera down). Points come ordered by pixel
// column (left to right), then from the bottom row up.
//
// Life cycle: built once per world from its HeightFieldRayCaster (which must outlive the camera);
// capture() is const and may run on several threads, each with its own Rng.
class DepthCamera {
 public:
  struct Params {
    int width = 160;                         // pixels
    int height = 120;
    double hfov_rad = 77.0 * M_PI / 180.0;   // paper's simulated camera
    double vfov_rad = 48.0 * M_PI / 180.0;
    double min_range_m = 0.4;                // depth along the optical axis
    double max_range_m = 5.0;
    double mount_height_m = 0.12;            // optical centre above the ground under the robot
    double pitch_rad = 0.0;                  // positive tilts the camera down
    double noise_a_m = 0.0;                  // depth noise stddev = a + b * depth^2 (0: off)
    double noise_b_per_m = 0.0;
  };

  // Throws hitmap::Error naming the first invalid parameter.
  DepthCamera(const world::HeightFieldRayCaster& caster, const Params& params);

  const Params& params() const { return params_; }
  // True pose of the camera for a robot at T_W_B.
  Iso3 sensorPose(const Pose2& T_W_B) const;
  // Ray through the centre of pixel (u, v) in S, scaled to unit depth (x = 1); u grows to the right of
  // the image (towards -y), v downwards (towards -z).
  Vec3 pixelRay(int u, int v) const { return Vec3(1.0, column_y_[u], row_z_[v]); }

  SensorFrame capture(const Pose2& T_W_B, Rng& rng) const;
  // The same, reusing frame's memory (the cloud is cleared first).
  void capture(const Pose2& T_W_B, Rng& rng, SensorFrame& frame) const;

 private:
  const world::HeightFieldRayCaster& caster_;
  Params params_;
  std::vector<double> column_y_;  // per pixel column u
  std::vector<double> row_z_;     // per pixel row v
  // Per column u, rows from the bottom of the image up (ascending slope, a fan's order): the column's
  // fan for a level camera, and each pixel's unit-depth ray length (index u * height + i).
  std::vector<world::HeightFieldRayCaster::Fan> column_fans_;
  std::vector<double> ray_length_;
};

}  // namespace hitmap::sim
