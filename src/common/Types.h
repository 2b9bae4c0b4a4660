#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hitmap {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec2i = Eigen::Vector2i;
using Iso3 = Eigen::Isometry3d;

// Axis-aligned rectangle in metres.
struct Bounds2 {
  double min_x = 0.0;
  double max_x = 0.0;
  double min_y = 0.0;
  double max_y = 0.0;

  double sizeX() const { return max_x - min_x; }
  double sizeY() const { return max_y - min_y; }
  bool contains(double x, double y) const { return x >= min_x && x < max_x && y >= min_y && y < max_y; }
};

}  // namespace hitmap
