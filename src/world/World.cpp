#include "hitmap/world/World.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hitmap/common/Error.h"

namespace hitmap::world {

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
}

World::World(std::string name, std::string source, double min_x, double min_y, int size_x, int size_y,
             double resolution_m, float ground_z)
    : name_(std::move(name)),
      source_(std::move(source)),
      min_x_(min_x),
      min_y_(min_y),
      size_x_(size_x),
      size_y_(size_y),
      resolution_(resolution_m) {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m))
    throw Error(source_ + ": resolution must be a positive number of metres, got " + std::to_string(resolution_m));
  if (size_x <= 0 || size_y <= 0)
    throw Error(source_ + ": world has no cells (" + std::to_string(size_x) + " x " + std::to_string(size_y) + ")");
  if (static_cast<double>(size_x) * size_y > 4.0e8)
    throw Error(source_ + ": world of " + std::to_string(size_x) + " x " + std::to_string(size_y) +
                " cells is too large; use a coarser resolution");
  if (!std::isfinite(min_x) || !std::isfinite(min_y)) throw Error(source_ + ": world origin is not finite");
  ground_.assign(static_cast<std::size_t>(size_x) * size_y, ground_z);
  top_.assign(ground_.size(), ground_z);
}

Bounds2 World::bounds() const {
  return {min_x_, min_x_ + size_x_ * resolution_, min_y_, min_y_ + size_y_ * resolution_};
}

bool World::cellOf(double x, double y, int& ix, int& iy) const {
  const double fx = std::floor((x - min_x_) / resolution_);
  const double fy = std::floor((y - min_y_) / resolution_);
  if (!(fx >= 0.0 && fy >= 0.0 && fx < size_x_ && fy < size_y_)) return false;
  ix = static_cast<int>(fx);
  iy = static_cast<int>(fy);
  return true;
}

Vec2 World::cellCenter(int ix, int iy) const {
  return {min_x_ + (ix + 0.5) * resolution_, min_y_ + (iy + 0.5) * resolution_};
}

bool World::isVoid(int ix, int iy) const { return std::isnan(ground_[index(ix, iy)]); }

void World::setCell(int ix, int iy, float ground_z, float top_z) {
  const std::size_t i = index(ix, iy);
  ground_[i] = ground_z;
  top_[i] = std::max(ground_z, top_z);
}

void World::setVoid(int ix, int iy) {
  const std::size_t i = index(ix, iy);
  ground_[i] = kNaN;
  top_[i] = kNaN;
}

void World::raiseTop(int ix, int iy, float top_z) {
  const std::size_t i = index(ix, iy);
  if (std::isnan(ground_[i])) return;
  top_[i] = std::max(top_[i], top_z);
}

bool World::isBlocked(int ix, int iy) const { return isBlocked(ix, iy, step_max_m_); }

bool World::isBlocked(int ix, int iy, double step_max_m) const {
  const std::size_t i = index(ix, iy);
  if (std::isnan(ground_[i])) return true;
  return top_[i] - ground_[i] > step_max_m;
}

template <typename Visit>
void World::forCellsInRect(const Vec2& center, const Vec2& size, double yaw, Visit&& visit) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double hx = 0.5 * size.x(), hy = 0.5 * size.y();
  const double ex = std::abs(c) * hx + std::abs(s) * hy;  // half extents of the rotated box's AABB
  const double ey = std::abs(s) * hx + std::abs(c) * hy;
  const int ix0 = std::max(0, static_cast<int>(std::floor((center.x() - ex - min_x_) / resolution_)));
  const int iy0 = std::max(0, static_cast<int>(std::floor((center.y() - ey - min_y_) / resolution_)));
  const int ix1 = std::min(size_x_ - 1, static_cast<int>(std::floor((center.x() + ex - min_x_) / resolution_)));
  const int iy1 = std::min(size_y_ - 1, static_cast<int>(std::floor((center.y() + ey - min_y_) / resolution_)));
  for (int iy = iy0; iy <= iy1; ++iy) {
    for (int ix = ix0; ix <= ix1; ++ix) {
      const Vec2 p = cellCenter(ix, iy) - center;
      const double u = c * p.x() + s * p.y();  // into the box frame
      const double v = -s * p.x() + c * p.y();
      if (std::abs(u) <= hx && std::abs(v) <= hy) visit(ix, iy);
    }
  }
}

void World::raiseRect(const Vec2& center, const Vec2& size, double yaw, float top_z) {
  forCellsInRect(center, size, yaw, [&](int ix, int iy) { raiseTop(ix, iy, top_z); });
}

void World::raiseRectAboveGround(const Vec2& center, const Vec2& size, double yaw, double height_m) {
  forCellsInRect(center, size, yaw, [&](int ix, int iy) {
    raiseTop(ix, iy, static_cast<float>(ground(ix, iy) + height_m));
  });
}

void World::raiseDisc(const Vec2& center, double radius_m, float top_z) {
  const int ix0 = std::max(0, static_cast<int>(std::floor((center.x() - radius_m - min_x_) / resolution_)));
  const int iy0 = std::max(0, static_cast<int>(std::floor((center.y() - radius_m - min_y_) / resolution_)));
  const int ix1 = std::min(size_x_ - 1, static_cast<int>(std::floor((center.x() + radius_m - min_x_) / resolution_)));
  const int iy1 = std::min(size_y_ - 1, static_cast<int>(std::floor((center.y() + radius_m - min_y_) / resolution_)));
  const double r2 = radius_m * radius_m;
  for (int iy = iy0; iy <= iy1; ++iy)
    for (int ix = ix0; ix <= ix1; ++ix)
      if ((cellCenter(ix, iy) - center).squaredNorm() <= r2) raiseTop(ix, iy, top_z);
}

double World::surfaceHeight(double x, double y) const {
  int ix, iy;
  if (!cellOf(x, y, ix, iy)) return std::numeric_limits<double>::quiet_NaN();
  return top(ix, iy);
}

double World::groundHeight(double x, double y) const {
  int ix, iy;
  if (!cellOf(x, y, ix, iy)) return std::numeric_limits<double>::quiet_NaN();
  return ground(ix, iy);
}

bool World::collidesDisc(const Vec2& center, double radius_m) const {
  return collidesDisc(center, radius_m, step_max_m_);
}

bool World::collidesDisc(const Vec2& center, double radius_m, double step_max_m) const {
  const Bounds2 b = bounds();
  if (center.x() - radius_m < b.min_x || center.x() + radius_m > b.max_x || center.y() - radius_m < b.min_y ||
      center.y() + radius_m > b.max_y)
    return true;
  // A cell is under the disc when the disc overlaps the cell's square (closest point within the radius).
  const int ix0 = static_cast<int>(std::floor((center.x() - radius_m - min_x_) / resolution_));
  const int iy0 = static_cast<int>(std::floor((center.y() - radius_m - min_y_) / resolution_));
  const int ix1 = std::min(size_x_ - 1, static_cast<int>(std::floor((center.x() + radius_m - min_x_) / resolution_)));
  const int iy1 = std::min(size_y_ - 1, static_cast<int>(std::floor((center.y() + radius_m - min_y_) / resolution_)));
  const double r2 = radius_m * radius_m;
  for (int iy = std::max(0, iy0); iy <= iy1; ++iy) {
    const double cy0 = min_y_ + iy * resolution_;
    const double dy = std::max({cy0 - center.y(), 0.0, center.y() - (cy0 + resolution_)});
    for (int ix = std::max(0, ix0); ix <= ix1; ++ix) {
      const double cx0 = min_x_ + ix * resolution_;
      const double dx = std::max({cx0 - center.x(), 0.0, center.x() - (cx0 + resolution_)});
      if (dx * dx + dy * dy < r2 && isBlocked(ix, iy, step_max_m)) return true;
    }
  }
  return false;
}

RayHit World::castRay(const Vec3& origin_W, const Vec3& direction_W, double max_range_m) const {
  RayHit result;
  const double norm = direction_W.norm();
  if (!(norm > 0.0) || !std::isfinite(norm) || !origin_W.allFinite()) return result;
  const Vec3 d = direction_W / norm;
  int ix, iy;
  if (!cellOf(origin_W.x(), origin_W.y(), ix, iy)) return result;

  // Amanatides-Woo walk over the ray's ground projection; t is the distance along the 3D ray.
  const double inf = std::numeric_limits<double>::infinity();
  const int step_x = d.x() > 0.0 ? 1 : -1;
  const int step_y = d.y() > 0.0 ? 1 : -1;
  // Grid-line distances come from the cell index at every step (not accumulated), written exactly as
  // HeightFieldRayCaster writes them, so both walks step alike where a ray passes through a cell corner.
  auto lineX = [&](int i) { return (min_x_ + i * resolution_ - origin_W.x()) / d.x(); };
  auto lineY = [&](int i) { return (min_y_ + i * resolution_ - origin_W.y()) / d.y(); };

  double t_enter = 0.0;
  while (t_enter <= max_range_m) {
    const double t_max_x = d.x() != 0.0 ? lineX(step_x > 0 ? ix + 1 : ix) : inf;
    const double t_max_y = d.y() != 0.0 ? lineY(step_y > 0 ? iy + 1 : iy) : inf;
    const double t_exit = std::min({t_max_x, t_max_y, max_range_m});
    const float h = top(ix, iy);
    if (!std::isnan(h)) {
      const double z_enter = origin_W.z() + d.z() * t_enter;
      double t_hit = -1.0;
      if (z_enter <= h) {
        t_hit = t_enter;  // the ray meets the side of a column (or starts below the surface)
      } else if (d.z() < 0.0) {
        const double t_surface = (h - origin_W.z()) / d.z();  // where the ray reaches the column's top
        if (t_surface <= t_exit) t_hit = t_surface;
      }
      if (t_hit >= 0.0) {
        result.hit = true;
        result.range_m = t_hit;
        result.point_W = origin_W + t_hit * d;
        return result;
      }
    }
    if (t_exit >= max_range_m) break;
    if (t_max_x < t_max_y) {
      ix += step_x;
      t_enter = t_max_x;
    } else {
      iy += step_y;
      t_enter = t_max_y;
    }
    if (!isInside(ix, iy)) break;
  }
  return result;
}

double World::maxTop() const {
  double best = std::numeric_limits<double>::quiet_NaN();
  for (float t : top_)
    if (!std::isnan(t) && !(t <= best)) best = t;
  return best;
}

double World::minGround() const {
  double best = std::numeric_limits<double>::quiet_NaN();
  for (float g : ground_)
    if (!std::isnan(g) && !(g >= best)) best = g;
  return best;
}

std::size_t World::blockedCellCount() const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < top_.size(); ++i)
    if (std::isnan(ground_[i]) || top_[i] - ground_[i] > step_max_m_) ++n;
  return n;
}

std::size_t World::voidCellCount() const {
  return static_cast<std::size_t>(std::count_if(ground_.begin(), ground_.end(), [](float g) { return std::isnan(g); }));
}

std::size_t World::memoryBytes() const {
  std::size_t bytes = sizeof(*this) + ground_.capacity() * sizeof(float) + top_.capacity() * sizeof(float);
  for (const auto& w : warnings_) bytes += w.capacity();
  bytes += queries_.capacity() * sizeof(WorldQuery);
  return bytes;
}

}  // namespace hitmap::world
