#pragma once

#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Rng.h"
#include "hitmap/sim/SensorFrame.h"
#include "hitmap/world/HeightFieldRayCaster.h"

namespace hitmap::sim {

// A simulated spinning lidar (DESIGN 5.2): `beams` rays at elevations evenly spaced from
// vertical_min_rad to vertical_max_rad (both included), each swept over `horizontal_samples` azimuths
// 2 pi j / horizontal_samples, j = 0.., counter-clockwise from x of S. A ray returns its first hit when
// the hit's range lies in [min_range_m, max_range_m] (a closer hit blinds the ray); noise, when on, is
// added along the ray after that test. Frames: see sensorPoseInWorld() (positive pitch tilts down).
// Points come ordered by azimuth, then by elevation from the lowest beam up.
//
// Life cycle: built once per world from its HeightFieldRayCaster (which must outlive the lidar);
// capture() is const and may run on several threads, each with its own Rng.
class Lidar {
 public:
  struct Params {
    int beams = 32;                                  // paper's real robot
    double vertical_min_rad = -30.67 * M_PI / 180.0;
    double vertical_max_rad = 10.67 * M_PI / 180.0;
    int horizontal_samples = 1800;                   // over 360 deg (0.2 deg)
    double min_range_m = 0.5;
    double max_range_m = 15.0;                       // range used in the paper
    double mount_height_m = 0.5;                     // above the ground under the robot
    double pitch_rad = 0.0;                          // positive tilts the lidar down
    double noise_stddev_m = 0.0;                     // range noise (0: off)
  };

  // Throws hitmap::Error naming the first invalid parameter.
  Lidar(const world::HeightFieldRayCaster& caster, const Params& params);

  const Params& params() const { return params_; }
  Iso3 sensorPose(const Pose2& T_W_B) const;
  double beamElevation(int beam) const { return elevation_[beam]; }
  double azimuth(int sample) const { return 2.0 * M_PI * sample / params_.horizontal_samples; }

  SensorFrame capture(const Pose2& T_W_B, Rng& rng) const;
  // The same, reusing frame's memory (the cloud is cleared first).
  void capture(const Pose2& T_W_B, Rng& rng, SensorFrame& frame) const;

 private:
  const world::HeightFieldRayCaster& caster_;
  Params params_;
  std::vector<double> elevation_, cos_el_, sin_el_;           // per beam
  std::vector<double> cos_az_, sin_az_;                       // per horizontal sample
  world::HeightFieldRayCaster::Fan beam_fan_;                 // the beams of one azimuth, lowest first
};

}  // namespace hitmap::sim
