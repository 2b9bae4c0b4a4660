#pragma once

#include <string>

#include "hitmap/io/ParamTable.h"
#include "hitmap/sim/DepthCamera.h"
#include "hitmap/sim/DiffDriveRobot.h"
#include "hitmap/sim/Lidar.h"
#include "hitmap/sim/OdometryDrift.h"
#include "hitmap/sim/PlaceRecognizer.h"

namespace hitmap::sim {

// Bind every field of a sensor or robot Params struct under prefix ("camera" -> "camera.width"); the keys are
// the field names (DESIGN 4). The struct must outlive the table; the constructors still validate the values.
void bindParams(io::ParamTable& table, const std::string& prefix, DepthCamera::Params& p);
void bindParams(io::ParamTable& table, const std::string& prefix, Lidar::Params& p);
void bindParams(io::ParamTable& table, const std::string& prefix, DiffDriveRobot::Params& p);
void bindParams(io::ParamTable& table, const std::string& prefix, OdometryDrift::Params& p);
void bindParams(io::ParamTable& table, const std::string& prefix, PlaceRecognizer::Params& p);

}  // namespace hitmap::sim
