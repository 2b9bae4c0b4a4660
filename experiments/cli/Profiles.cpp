#include "Profiles.h"

#include "hitmap/hitmap/BindParams.h"
#include "hitmap/sim/BindParams.h"

namespace hitmap::cli {

SensingProfile sensingProfile(const std::string& name) {
  SensingProfile p;
  p.name = name;
  if (name == "sim") {
    p.mapper.elevation.size_m = 5.0;
    p.mapper.elevation.resolution_m = 0.1;
    p.target_ms = 1.0;
  } else if (name == "real") {
    p.mapper.elevation.size_m = 15.0;
    p.mapper.elevation.resolution_m = 0.2;
    // The lidar at 0.5 m with its lowest beam at -30.67 deg first sees the ground about 0.84 m away: the
    // frontier wave must be allowed to start that far from the robot's (unseen) cell.
    p.mapper.frontiers.start_search_radius_m = 1.0;
    p.sensor = "lidar";
    p.target_ms = 4.0;
  } else {
    throw UsageError("--profile '" + name + "' is not a profile (expected sim or real)");
  }
  return p;
}

void bindParams(io::ParamTable& table, SensingProfile& p) {
  table.addChoice("sensor", &p.sensor, {"depth_camera", "lidar"}, "which sensor senses: camera.* or lidar.*");
  sim::bindParams(table, "camera", p.camera);
  sim::bindParams(table, "lidar", p.lidar);
  bindParams(table, "", p.mapper);
}

void applyConfig(const Args& args, io::ParamTable& table) {
  for (const auto& file : args.all("--config")) table.loadYaml(file);
  for (const auto& assignment : args.all("--set")) table.set(assignment);
}

std::string parameterHelp(const io::ParamTable& table, const std::string& profile) {
  return "\nParameters: --profile gives the values, then each --config FILE.yaml (nested maps as below, or dotted\n"
         "keys) and each --set key=value (e.g. --set elevation.size_m=4) change them, in order; the JSON output\n"
         "echoes them as \"params\". Values of --profile " +
         profile + " (this listing is itself a config file):\n\n" + table.listing();
}

}  // namespace hitmap::cli
