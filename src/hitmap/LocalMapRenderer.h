#pragma once

#include <string>

#include "hitmap/hitmap/LocalMapper.h"

namespace hitmap {

// PNG pictures of the local mapping layers, one cell = one square of pixels, north up, with the robot
// marked. Colours: unknown cells grey everywhere; elevation shaded low (dark blue) to high (yellow);
// traversability green (traversable) / red (not); inflation: free light green, inflated (traversable but
// within the robot radius of an obstacle) orange, obstacles dark red; frontiers: reached free cells light,
// kept frontier cells blue, dropped frontier cells light blue, each cluster's target as a dot.
// Each writer throws hitmap::Error naming the path when it cannot write.
void writeElevationPng(const LocalMapper& mapper, const Pose2& T_O_B, const std::string& path);
void writeTraversabilityPng(const LocalMapper& mapper, const Pose2& T_O_B, const std::string& path);
void writeInflationPng(const LocalMapper& mapper, const Pose2& T_O_B, const std::string& path);
void writeFrontiersPng(const LocalMapper& mapper, const Pose2& T_O_B, const std::string& path);

}  // namespace hitmap
