#include "hitmap/state_spaces/FclValidityChecker.h"

// Narrow includes on purpose: fcl/fcl.h costs seconds per file (DESIGN 5.6).
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/state_spaces/LocalMapSpace.h"

namespace hitmap::state_spaces {

namespace {

enum class BoxKind { Obstacle, Unknown };

// A box's exact footprint, for the Unknown point and segment tests and for telling boxes from the robot.
struct BoxRecord {
  BoxKind kind;
  double x0, y0, x1, y1;
};

bool pointInBox(const Vec2& p, const BoxRecord& b) {
  return p.x() >= b.x0 && p.x() <= b.x1 && p.y() >= b.y0 && p.y() <= b.y1;
}

// Closed segment against closed axis-aligned box (slab clipping).
bool segmentTouchesBox(const Vec2& a, const Vec2& b, const BoxRecord& box) {
  double t0 = 0.0, t1 = 1.0;
  const double lo[2] = {box.x0, box.y0}, hi[2] = {box.x1, box.y1};
  for (int k = 0; k < 2; ++k) {
    const double p = a[k], d = b[k] - a[k];
    if (d == 0.0) {
      if (p < lo[k] || p > hi[k]) return false;
      continue;
    }
    double te = (lo[k] - p) / d, tx = (hi[k] - p) / d;
    if (te > tx) std::swap(te, tx);
    t0 = std::max(t0, te);
    t1 = std::min(t1, tx);
    if (t0 > t1) return false;
  }
  return true;
}

struct Query {
  Vec2 a, b;
  bool segment = false;
  bool unknown_footprint = false;
  fcl::CollisionRequestd request;
  bool hit = false;
};

// Broad-phase callback: true stops the traversal.
bool collideCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
  auto* q = static_cast<Query*>(data);
  if (q->hit) return true;
  const auto* box = static_cast<const BoxRecord*>(o1->getUserData() ? o1->getUserData() : o2->getUserData());
  if (box != nullptr && box->kind == BoxKind::Unknown && !q->unknown_footprint) {
    q->hit = q->segment ? segmentTouchesBox(q->a, q->b, *box) : pointInBox(q->a, *box);
  } else {
    fcl::CollisionResultd result;
    fcl::collide(o1, o2, q->request, result);
    q->hit = result.isCollision();
  }
  return q->hit;
}

std::shared_ptr<const map::OccupancyGrid> checked(std::shared_ptr<const map::OccupancyGrid> map) {
  if (!map) throw Error("FclValidityChecker: no occupancy grid (null pointer)");
  map::checkOccupancyGrid(*map, "FclValidityChecker");
  if (!(std::isfinite(map->robot_radius_m) && map->robot_radius_m > 0.0))
    throw Error("FclValidityChecker: the occupancy grid's robot_radius_m must be finite and positive, got " +
                std::to_string(map->robot_radius_m));
  return map;
}

}  // namespace

struct FclValidityChecker::Impl {
  double radius_m = 0.0;
  double box_height_m = 0.0;
  bool unknown_footprint = false;
  std::vector<BoxRecord> records;  // filled before any object points into it; never resized after
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> boxes;
  std::size_t obstacle_boxes = 0, unknown_boxes = 0;
  std::shared_ptr<fcl::Cylinderd> robot;
  fcl::DynamicAABBTreeCollisionManagerd manager;

  bool query(fcl::CollisionObjectd& robot_object, const Vec2& a, const Vec2& b, bool segment) const {
    Query q;
    q.a = a;
    q.b = b;
    q.segment = segment;
    q.unknown_footprint = unknown_footprint;
    q.request.num_max_contacts = 1;
    manager.collide(&robot_object, &q, collideCallback);
    return q.hit;
  }
};

FclValidityChecker::FclValidityChecker(const ompl::base::SpaceInformationPtr& si,
                                       std::shared_ptr<const map::OccupancyGrid> map, bool optimistic)
    : FclValidityChecker(si.get(), std::move(map), optimistic) {}

FclValidityChecker::FclValidityChecker(ompl::base::SpaceInformation* si, std::shared_ptr<const map::OccupancyGrid> map,
                                       bool optimistic)
    : ompl::base::StateValidityChecker(si),
      map_(checked(std::move(map))),
      optimistic_(optimistic),
      impl_(std::make_unique<Impl>()) {
  const map::WindowGrid& g = map_->grid;
  Impl& m = *impl_;
  m.radius_m = map_->robot_radius_m;
  m.box_height_m = 4.0 * m.radius_m + 1.0;
  m.unknown_footprint = map_->unknown_inflated;
  m.robot = std::make_shared<fcl::Cylinderd>(m.radius_m, 2.0 * m.radius_m);

  // Row runs of one kind: a run ends at a cell of another class (or the row's end).
  const auto kindOf = [this](map::CellClass c, BoxKind& kind) {
    if (c == map::CellClass::NonTraversable) {
      kind = BoxKind::Obstacle;
      return true;
    }
    if (c == map::CellClass::Unknown && !optimistic_) {
      kind = BoxKind::Unknown;
      return true;
    }
    return false;
  };
  const double res = g.resolution_m;
  for (int iy = 0; iy < g.size; ++iy) {
    int ix = 0;
    while (ix < g.size) {
      BoxKind kind{};
      if (!kindOf(map_->classes[g.index(ix, iy)], kind)) {
        ++ix;
        continue;
      }
      const map::CellClass c = map_->classes[g.index(ix, iy)];
      int end = ix + 1;
      while (end < g.size && map_->classes[g.index(end, iy)] == c) ++end;
      m.records.push_back({kind, g.origin_O.x() + ix * res, g.origin_O.y() + iy * res, g.origin_O.x() + end * res,
                           g.origin_O.y() + (iy + 1) * res});
      ix = end;
    }
  }
  m.boxes.reserve(m.records.size());
  std::vector<fcl::CollisionObjectd*> objects;
  objects.reserve(m.records.size());
  for (BoxRecord& r : m.records) {
    auto shape = std::make_shared<fcl::Boxd>(r.x1 - r.x0, r.y1 - r.y0, m.box_height_m);
    fcl::Transform3d T = fcl::Transform3d::Identity();
    T.translation() = fcl::Vector3d(0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1), 0.0);
    m.boxes.push_back(std::make_unique<fcl::CollisionObjectd>(shape, T));
    m.boxes.back()->setUserData(&r);
    objects.push_back(m.boxes.back().get());
    (r.kind == BoxKind::Obstacle ? m.obstacle_boxes : m.unknown_boxes)++;
  }
  m.manager.registerObjects(objects);
  m.manager.setup();
}

FclValidityChecker::~FclValidityChecker() = default;

std::size_t FclValidityChecker::obstacleBoxCount() const { return impl_->obstacle_boxes; }
std::size_t FclValidityChecker::unknownBoxCount() const { return impl_->unknown_boxes; }

bool FclValidityChecker::isValid(const ompl::base::State* state) const { return isValid(positionOf(state)); }

bool FclValidityChecker::isValid(const Vec2& p_O) const {
  int ix = 0, iy = 0;
  if (!map_->grid.cellOf(p_O, ix, iy)) return false;
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.translation() = fcl::Vector3d(p_O.x(), p_O.y(), 0.0);
  fcl::CollisionObjectd robot(impl_->robot, T);
  return !impl_->query(robot, p_O, p_O, false);
}

bool FclValidityChecker::motionIsValid(const Vec2& a_O, const Vec2& b_O) const {
  int ix = 0, iy = 0;
  if (!map_->grid.cellOf(a_O, ix, iy) || !map_->grid.cellOf(b_O, ix, iy)) return false;
  const Vec2 d = b_O - a_O;
  const double length = d.norm();
  if (length <= 1e-12) return isValid(a_O);
  // fcl::Capsule lies along its local z: turn z onto x (about y), then x onto the segment (about z).
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = (Eigen::AngleAxisd(std::atan2(d.y(), d.x()), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  const Vec2 mid = 0.5 * (a_O + b_O);
  T.translation() = fcl::Vector3d(mid.x(), mid.y(), 0.0);
  fcl::CollisionObjectd swept(std::make_shared<fcl::Capsuled>(impl_->radius_m, length), T);
  return !impl_->query(swept, a_O, b_O, true);
}

}  // namespace hitmap::state_spaces
