#pragma once

#include <string>

#include "CliSupport.h"
#include "hitmap/hitmap/LocalMapper.h"
#include "hitmap/io/ParamTable.h"
#include "hitmap/sim/DepthCamera.h"
#include "hitmap/sim/Lidar.h"

namespace hitmap::cli {

// The paper's two configurations (Table I) as the commands select them with --profile:
//   sim:  depth camera (160 x 120, 5 m), 5 m window at 0.1 m;
//   real: 32-beam lidar (15 m), 15 m window at 0.2 m.
// experiments/config/sim.yaml and real.yaml hold the same values as files (ConfigTest checks they agree).
struct SensingProfile {
  std::string name;
  LocalMapper::Params mapper;
  std::string sensor = "depth_camera";  // depth_camera | lidar
  sim::DepthCamera::Params camera;
  sim::Lidar::Params lidar;
  double target_ms = 0.0;  // issue 3 speed target for one local-mapping frame (median); not a parameter

  bool usesLidar() const { return sensor == "lidar"; }
};

// Throws UsageError for a name other than sim or real.
SensingProfile sensingProfile(const std::string& name);

// LocalMapper::Params under prefix: elevation., traversability., inflation., frontiers. (Its place is
// src/hitmap beside LocalMapper; it lives here until that module takes it.)

// The profile's parameters at the top level: sensor, camera., lidar. and the LocalMapper's groups.
void bindParams(io::ParamTable& table, SensingProfile& p);

// Applies each --config FILE, then each --set k=v, in the order given (later wins).
void applyConfig(const Args& args, io::ParamTable& table);

// The --help text on the parameters: how to set them and the listing with the current values.
std::string parameterHelp(const io::ParamTable& table, const std::string& profile);

}  // namespace hitmap::cli
