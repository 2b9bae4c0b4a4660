#pragma once

#include <cstddef>
#include <vector>

#include "hitmap/common/Types.h"

namespace hitmap::world {

class World;

// Where one SDF collision shape stands on the ground: its vertical projection onto the x-y plane and the
// heights it spans, both in the world frame (DESIGN 5.1). The projection is exact for every shape and
// pose (a tilted box projects to the convex hull of its corners, a tilted cylinder to a segment swept by
// the ellipse its end disc projects to), so a leaning shape blocks exactly the cells it overhangs.
//
// Life cycle: built once per collision by the SDF loader from the shape's size and composed pose, then
// rasterised into the World; immutable.
class SdfFootprint {
 public:
  // T_W_S: the shape's frame (its centre, as SDF puts it) in the world frame.
  static SdfFootprint box(const Vec3& size_m, const Iso3& T_W_S);
  static SdfFootprint cylinder(double radius_m, double length_m, const Iso3& T_W_S);  // axis along S's z
  static SdfFootprint sphere(double radius_m, const Iso3& T_W_S);
  static SdfFootprint capsule(double radius_m, double length_m, const Iso3& T_W_S);  // length without the caps
  static SdfFootprint ellipsoid(const Vec3& radii_m, const Iso3& T_W_S);

  // Whether the ground point p lies in the footprint, its edges grown by tolerance_m.
  bool contains(const Vec2& p, double tolerance_m) const;
  // Axis-aligned box around the footprint (not grown).
  const Bounds2& extent() const { return extent_; }
  double bottomZ() const { return bottom_z_; }
  double topZ() const { return top_z_; }

  // Raises to topZ() the top of every world cell whose centre lies in the footprint (within tolerance_m);
  // returns how many cells that was.
  std::size_t rasterise(World& world, double tolerance_m) const;

 private:
  enum class Kind { kPolygon, kStadium, kEllipse, kSweptEllipse };

  SdfFootprint() = default;
  void setPolygon(const std::vector<Vec2>& points);

  Kind kind_ = Kind::kStadium;
  std::vector<Vec2> polygon_;               // kPolygon: convex hull, counter-clockwise
  Vec2 a_ = Vec2::Zero(), b_ = Vec2::Zero();  // kStadium: segment ends (equal for a disc)
  double radius_m_ = 0.0;                   // kStadium
  Vec2 center_ = Vec2::Zero();              // kEllipse, kSweptEllipse
  Eigen::Matrix2d inverse_shape_ = Eigen::Matrix2d::Identity();  // kEllipse: p^T inverse_shape_ p <= 1
  double min_semi_axis_m_ = 0.0;            // kEllipse
  Vec2 axis_ = Vec2::UnitX();               // kSweptEllipse: unit direction of the projected axis
  double half_length_m_ = 0.0;              // kSweptEllipse: half the projected axis
  double axial_radius_m_ = 0.0;             // kSweptEllipse: end ellipse's semi-axis along axis_
  double lateral_radius_m_ = 0.0;           // kSweptEllipse: end ellipse's semi-axis across axis_
  Bounds2 extent_;
  double bottom_z_ = 0.0;
  double top_z_ = 0.0;
};

}  // namespace hitmap::world
