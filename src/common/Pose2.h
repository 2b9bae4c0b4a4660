#pragma once

#include <cmath>

#include "hitmap/common/Types.h"

namespace hitmap {

// Wraps an angle into [-pi, pi).
inline double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

// A planar pose (x, y, yaw). As a transform T_A_B it maps points of frame B into frame A.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;

  Pose2() = default;
  Pose2(double x_in, double y_in, double yaw_in) : x(x_in), y(y_in), yaw(yaw_in) {}

  Vec2 translation() const { return {x, y}; }

  // this * other: T_A_C = T_A_B * T_B_C.
  Pose2 operator*(const Pose2& other) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {x + c * other.x - s * other.y, y + s * other.x + c * other.y, wrapAngle(yaw + other.yaw)};
  }

  Vec2 operator*(const Vec2& p) const;  // PointTransform2(*this)(p)

  Pose2 inverse() const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {-c * x - s * y, s * x - c * y, wrapAngle(-yaw)};
  }

  // The same pose as a 3D isometry at height z (roll = pitch = 0).
  Iso3 toIso3(double z = 0.0) const {
    Iso3 T = Iso3::Identity();
    T.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
    T.translation() = Vec3(x, y, z);
    return T;
  }
};

// A Pose2 applied to many points, its cosine and sine computed once (Pose2 * p makes one per point): the same
// results, bit for bit.
struct PointTransform2 {
  explicit PointTransform2(const Pose2& T) : c(std::cos(T.yaw)), s(std::sin(T.yaw)), x(T.x), y(T.y) {}
  Vec2 operator()(const Vec2& p) const { return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()}; }
  double c, s, x, y;
};

inline Vec2 Pose2::operator*(const Vec2& p) const { return PointTransform2(*this)(p); }

}  // namespace hitmap
