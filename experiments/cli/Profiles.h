#pragma once

#include <string>

#include "hitmap/hitmap/LocalMapper.h"
#include "hitmap/sim/DepthCamera.h"
#include "hitmap/sim/Lidar.h"

namespace hitmap::cli {

// The paper's two configurations (Table I) as the commands select them with --profile:
//   sim:  depth camera (160 x 120, 5 m), 5 m window at 0.1 m;
//   real: 32-beam lidar (15 m), 15 m window at 0.2 m.
struct SensingProfile {
  std::string name;
  LocalMapper::Params mapper;
  bool lidar = false;
  sim::DepthCamera::Params camera;
  sim::Lidar::Params lidar_params;
  double target_ms = 0.0;  // issue 3 speed target for one local-mapping frame (median)
};

// Throws UsageError for a name other than sim or real.
SensingProfile sensingProfile(const std::string& name);

}  // namespace hitmap::cli
