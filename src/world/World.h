#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Types.h"

namespace hitmap::world {

// A start/goal pair that comes with a world: a procedural scene's default, or a Moving AI scenario line.
struct WorldQuery {
  Vec2 start = Vec2::Zero();
  double start_yaw = 0.0;
  Vec2 goal = Vec2::Zero();
  double optimal_length_m = -1.0;  // as stated by the source (Moving AI), -1 when unknown
};

// First intersection of a ray with the height field.
struct RayHit {
  bool hit = false;
  double range_m = 0.0;   // distance along the ray from its origin
  Vec3 point_W = Vec3::Zero();
};

// Ground truth of the simulator: a 2.5D height field on a regular grid (DESIGN 5.1).
//
// Grid conventions: cell (ix, iy) covers [min_x + ix * res, min_x + (ix + 1) * res) x [min_y + iy * res, ...);
// ix grows with +x (east), iy with +y (north); cells are stored row by row, index = iy * sizeX() + ix.
// Every cell has a ground height (the floor a robot stands on) and a top height (the highest surface:
// equal to the ground on open floor, the top of a wall or pillar otherwise). A cell with no data (a point
// cloud's unseen area) is void: rays pass through it and robots may not enter it. Outside the bounds rays
// end without a hit and every cell counts as blocked.
//
// Life cycle: a loader or scene generator creates the World and paints it; afterwards it is read only and
// shared (const) by the sensors, the robot and the evaluation. Only the simulator side links this module.
class World {
 public:
  static constexpr double kDefaultStepMaxM = 0.05;

  World(std::string name, std::string source, double min_x, double min_y, int size_x, int size_y,
        double resolution_m, float ground_z = 0.0f);

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  double resolution() const { return resolution_; }
  int sizeX() const { return size_x_; }
  int sizeY() const { return size_y_; }
  std::size_t cellCount() const { return top_.size(); }
  Bounds2 bounds() const;

  // The robot's step limit used for blocked/free counts and for collision; loaders may set it.
  double stepMax() const { return step_max_m_; }
  void setStepMax(double step_max_m) { step_max_m_ = step_max_m; }

  // --- Index math -------------------------------------------------------------------------------------
  bool isInside(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < size_x_ && iy < size_y_; }
  // Cell holding (x, y); false when outside the bounds.
  bool cellOf(double x, double y, int& ix, int& iy) const;
  Vec2 cellCenter(int ix, int iy) const;
  std::size_t index(int ix, int iy) const { return static_cast<std::size_t>(iy) * size_x_ + ix; }

  // --- Cells --------------------------------------------------------------------------------------------
  float ground(int ix, int iy) const { return ground_[index(ix, iy)]; }
  float top(int ix, int iy) const { return top_[index(ix, iy)]; }
  bool isVoid(int ix, int iy) const;
  // Sets ground and top (top below ground is raised to the ground).
  void setCell(int ix, int iy, float ground_z, float top_z);
  void setVoid(int ix, int iy);
  // Raises the top of a cell to at least top_z (obstacles painted over each other keep the highest).
  void raiseTop(int ix, int iy, float top_z);
  // Blocked: void, or the top rises above the ground by more than the step limit.
  bool isBlocked(int ix, int iy) const;
  bool isBlocked(int ix, int iy, double step_max_m) const;

  // Painting helpers in metres, used by scenes and loaders. The footprint covers the cells whose centre
  // lies inside it; each covered cell's top is raised to at least top_z.
  void raiseRect(const Vec2& center, const Vec2& size, double yaw, float top_z);
  void raiseDisc(const Vec2& center, double radius_m, float top_z);
  // Raises cells above their own ground by height_m (walls standing on uneven ground).
  void raiseRectAboveGround(const Vec2& center, const Vec2& size, double yaw, double height_m);

  // --- Queries ------------------------------------------------------------------------------------------
  // Surface (top) and ground height at a point; NaN outside the bounds or in a void cell.
  double surfaceHeight(double x, double y) const;
  double groundHeight(double x, double y) const;
  // True if any cell under the disc is blocked (or outside the bounds).
  bool collidesDisc(const Vec2& center, double radius_m) const;
  bool collidesDisc(const Vec2& center, double radius_m, double step_max_m) const;
  // Exact first hit of the ray origin + t * direction (direction need not be unit), t in [0, max_range_m]
  // measured in metres along the ray. This is the reference implementation: a cell-by-cell walk.
  RayHit castRay(const Vec3& origin_W, const Vec3& direction_W, double max_range_m) const;

  // Highest top and lowest ground over the non-void cells (NaN for an all-void world).
  double maxTop() const;
  double minGround() const;
  std::size_t blockedCellCount() const;
  std::size_t voidCellCount() const;

  // --- Metadata -------------------------------------------------------------------------------------------
  // Things a loader could not represent (meshes, unresolved includes), named so a user can act on them.
  std::vector<std::string>& warnings() { return warnings_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  // Start/goal pairs carried by the world (scene default first, or scenario queries in file order).
  std::vector<WorldQuery>& queries() { return queries_; }
  const std::vector<WorldQuery>& queries() const { return queries_; }

  std::size_t memoryBytes() const;

 private:
  template <typename Visit>
  void forCellsInRect(const Vec2& center, const Vec2& size, double yaw, Visit&& visit);

  std::string name_;
  std::string source_;
  double min_x_, min_y_;
  int size_x_, size_y_;
  double resolution_;
  double step_max_m_ = kDefaultStepMaxM;
  std::vector<float> ground_;
  std::vector<float> top_;
  std::vector<std::string> warnings_;
  std::vector<WorldQuery> queries_;
};

}  // namespace hitmap::world
