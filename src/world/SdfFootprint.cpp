#include "hitmap/world/SdfFootprint.h"

#include <algorithm>
#include <cmath>

#include "hitmap/world/World.h"

namespace hitmap::world {

namespace {

// An axis this close to vertical counts as vertical (tilt below 4.5e-5 rad): poses composed from SDF's
// decimal angles leave such residues, and they move an edge by less than the rasteriser's tolerance.
constexpr double kVerticalCos = 1.0 - 1e-9;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double distanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

// Convex hull (Andrew's monotone chain), counter-clockwise, collinear points dropped.
std::vector<Vec2> convexHull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(),
            [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (points.size() < 3) return points;
  std::vector<Vec2> hull(2 * points.size());
  std::size_t k = 0;
  for (const Vec2& p : points) {
    while (k >= 2 && cross(hull[k - 1] - hull[k - 2], p - hull[k - 2]) <= 0.0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

Bounds2 boundsOf(const std::vector<Vec2>& points) {
  Bounds2 b{points[0].x(), points[0].x(), points[0].y(), points[0].y()};
  for (const Vec2& p : points) {
    b.min_x = std::min(b.min_x, p.x());
    b.max_x = std::max(b.max_x, p.x());
    b.min_y = std::min(b.min_y, p.y());
    b.max_y = std::max(b.max_y, p.y());
  }
  return b;
}

}  // namespace

void SdfFootprint::setPolygon(const std::vector<Vec2>& points) {
  kind_ = Kind::kPolygon;
  polygon_ = convexHull(points);
  extent_ = boundsOf(polygon_);
}

SdfFootprint SdfFootprint::box(const Vec3& size_m, const Iso3& T_W_S) {
  SdfFootprint f;
  const Eigen::Matrix3d R = T_W_S.linear();
  const Vec3 c = T_W_S.translation();
  const Vec3 h = 0.5 * size_m;
  const double half_height = std::abs(R(2, 0)) * h.x() + std::abs(R(2, 1)) * h.y() + std::abs(R(2, 2)) * h.z();
  f.bottom_z_ = c.z() - half_height;
  f.top_z_ = c.z() + half_height;

  // With one box axis vertical the footprint is the rectangle of the other two; otherwise the hull of the
  // eight projected corners (four of them inside it).
  std::vector<Vec2> corners;
  int vertical = -1;
  for (int k = 0; k < 3; ++k)
    if (std::abs(R(2, k)) >= kVerticalCos) vertical = k;
  if (vertical >= 0) {
    const int i = (vertical + 1) % 3, j = (vertical + 2) % 3;
    const Vec2 u = R.col(i).head<2>() * h[i], v = R.col(j).head<2>() * h[j];
    corners = {c.head<2>() - u - v, c.head<2>() + u - v, c.head<2>() + u + v, c.head<2>() - u + v};
  } else {
    for (int sx = -1; sx <= 1; sx += 2)
      for (int sy = -1; sy <= 1; sy += 2)
        for (int sz = -1; sz <= 1; sz += 2)
          corners.push_back((T_W_S * Vec3(sx * h.x(), sy * h.y(), sz * h.z())).head<2>());
  }
  f.setPolygon(corners);
  return f;
}

SdfFootprint SdfFootprint::cylinder(double radius_m, double length_m, const Iso3& T_W_S) {
  SdfFootprint f;
  const Vec3 axis = T_W_S.linear().col(2);
  const Vec3 c = T_W_S.translation();
  const double horizontal = axis.head<2>().norm();
  const double vertical = std::abs(axis.z());
  const double h = 0.5 * length_m;
  // Highest point: an end disc's rim, h along the axis and r across it.
  const double half_height = h * vertical + radius_m * horizontal;
  f.bottom_z_ = c.z() - half_height;
  f.top_z_ = c.z() + half_height;
  f.center_ = c.head<2>();
  if (vertical >= kVerticalCos) {
    f.kind_ = Kind::kStadium;
    f.a_ = f.b_ = f.center_;
    f.radius_m_ = radius_m;
    f.extent_ = {c.x() - radius_m, c.x() + radius_m, c.y() - radius_m, c.y() + radius_m};
    return f;
  }
  // Projection = projected axis segment swept by the projected end disc, an ellipse with semi-axes
  // r * |axis_z| along the axis and r across it.
  f.kind_ = Kind::kSweptEllipse;
  f.axis_ = axis.head<2>() / horizontal;
  f.half_length_m_ = h * horizontal;
  f.axial_radius_m_ = radius_m * vertical;
  f.lateral_radius_m_ = radius_m;
  const Vec2 across(-f.axis_.y(), f.axis_.x());
  const double ex = std::abs(f.axis_.x()) * f.half_length_m_ +
                    std::hypot(f.axial_radius_m_ * f.axis_.x(), f.lateral_radius_m_ * across.x());
  const double ey = std::abs(f.axis_.y()) * f.half_length_m_ +
                    std::hypot(f.axial_radius_m_ * f.axis_.y(), f.lateral_radius_m_ * across.y());
  f.extent_ = {c.x() - ex, c.x() + ex, c.y() - ey, c.y() + ey};
  return f;
}

SdfFootprint SdfFootprint::sphere(double radius_m, const Iso3& T_W_S) {
  return capsule(radius_m, 0.0, T_W_S);
}

SdfFootprint SdfFootprint::capsule(double radius_m, double length_m, const Iso3& T_W_S) {
  SdfFootprint f;
  const Vec3 half_axis = 0.5 * length_m * T_W_S.linear().col(2);
  const Vec3 c = T_W_S.translation();
  f.kind_ = Kind::kStadium;
  f.a_ = (c - half_axis).head<2>();
  f.b_ = (c + half_axis).head<2>();
  f.radius_m_ = radius_m;
  const double half_height = std::abs(half_axis.z()) + radius_m;
  f.bottom_z_ = c.z() - half_height;
  f.top_z_ = c.z() + half_height;
  f.extent_ = {std::min(f.a_.x(), f.b_.x()) - radius_m, std::max(f.a_.x(), f.b_.x()) + radius_m,
               std::min(f.a_.y(), f.b_.y()) - radius_m, std::max(f.a_.y(), f.b_.y()) + radius_m};
  return f;
}

SdfFootprint SdfFootprint::ellipsoid(const Vec3& radii_m, const Iso3& T_W_S) {
  SdfFootprint f;
  // The ellipsoid is {x : x^T (R S^2 R^T)^-1 x <= 1}; its shadow on x-y has shape matrix M's top-left block.
  const Eigen::Matrix3d R = T_W_S.linear();
  const Eigen::Matrix3d M = R * radii_m.cwiseProduct(radii_m).asDiagonal() * R.transpose();
  const Eigen::Matrix2d B = M.topLeftCorner<2, 2>();
  const Vec3 c = T_W_S.translation();
  f.kind_ = Kind::kEllipse;
  f.center_ = c.head<2>();
  f.inverse_shape_ = B.inverse();
  const double mean = 0.5 * (B(0, 0) + B(1, 1));
  const double spread = std::hypot(0.5 * (B(0, 0) - B(1, 1)), B(0, 1));
  f.min_semi_axis_m_ = std::sqrt(std::max(mean - spread, 0.0));
  const double ex = std::sqrt(B(0, 0)), ey = std::sqrt(B(1, 1)), ez = std::sqrt(M(2, 2));
  f.extent_ = {c.x() - ex, c.x() + ex, c.y() - ey, c.y() + ey};
  f.bottom_z_ = c.z() - ez;
  f.top_z_ = c.z() + ez;
  return f;
}

bool SdfFootprint::contains(const Vec2& p, double tolerance_m) const {
  switch (kind_) {
    case Kind::kPolygon:
      for (std::size_t i = 0; i < polygon_.size(); ++i) {
        const Vec2& a = polygon_[i];
        const Vec2 edge = polygon_[(i + 1) % polygon_.size()] - a;
        if (cross(edge, p - a) < -tolerance_m * edge.norm()) return false;
      }
      return polygon_.size() >= 3;
    case Kind::kStadium:
      return distanceToSegment(p, a_, b_) <= radius_m_ + tolerance_m;
    case Kind::kEllipse: {
      const Vec2 d = p - center_;
      const double q = d.dot(inverse_shape_ * d);
      // Radial growth by tolerance_m at the narrowest point, a bound for the rest.
      const double grow = min_semi_axis_m_ > 0.0 ? 1.0 + tolerance_m / min_semi_axis_m_ : 1.0;
      return q <= grow * grow;
    }
    case Kind::kSweptEllipse: {
      const Vec2 d = p - center_;
      const double along = d.dot(axis_);
      const double across = std::abs(cross(axis_, d));
      if (across > lateral_radius_m_ + tolerance_m) return false;
      const double s = std::min(across / lateral_radius_m_, 1.0);
      const double reach = axial_radius_m_ * std::sqrt(1.0 - s * s);
      return std::abs(along) - half_length_m_ <= reach + tolerance_m;
    }
  }
  return false;
}

std::size_t SdfFootprint::rasterise(World& world, double tolerance_m) const {
  const Bounds2 b = world.bounds();
  const double res = world.resolution();
  // Cells whose centre min + (i + 0.5) * res lies within the grown extent.
  const int ix0 = std::max(0, static_cast<int>(std::ceil((extent_.min_x - tolerance_m - b.min_x) / res - 0.5)));
  const int iy0 = std::max(0, static_cast<int>(std::ceil((extent_.min_y - tolerance_m - b.min_y) / res - 0.5)));
  const int ix1 = std::min(world.sizeX() - 1,
                           static_cast<int>(std::floor((extent_.max_x + tolerance_m - b.min_x) / res - 0.5)));
  const int iy1 = std::min(world.sizeY() - 1,
                           static_cast<int>(std::floor((extent_.max_y + tolerance_m - b.min_y) / res - 0.5)));
  std::size_t cells = 0;
  for (int iy = iy0; iy <= iy1; ++iy) {
    for (int ix = ix0; ix <= ix1; ++ix) {
      if (!contains(world.cellCenter(ix, iy), tolerance_m)) continue;
      world.raiseTop(ix, iy, static_cast<float>(top_z_));
      ++cells;
    }
  }
  return cells;
}

}  // namespace hitmap::world
