#include "Profiles.h"

#include "CliSupport.h"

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
    p.lidar = true;
    p.target_ms = 4.0;
  } else {
    throw UsageError("--profile '" + name + "' is not a profile (expected sim or real)");
  }
  return p;
}

}  // namespace hitmap::cli
