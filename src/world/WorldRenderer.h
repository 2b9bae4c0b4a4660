#pragma once

#include <string>

#include "hitmap/io/TopDownCanvas.h"
#include "hitmap/world/World.h"

namespace hitmap::world {

// Paints the ground truth top-down: open floor shaded by ground height, obstacles (cells above the step
// limit) dark by their height above ground, void cells hatched grey, the bounds frame, a scale bar, the
// world's first query as start (green) and goal (red), and a title with the name and size.
void drawWorld(const World& world, io::TopDownCanvas& canvas);

// drawWorld() on a canvas of about pixels_per_m and writes the PNG (atomically).
void renderWorldPng(const World& world, const std::string& png_path, double pixels_per_m = 20.0);

}  // namespace hitmap::world
