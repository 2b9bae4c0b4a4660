#include "hitmap/hitmap/LocalMapper.h"

#include <gtest/gtest.h>

#include <string>

#include "hitmap/common/Error.h"
#include "hitmap/common/Rng.h"
#include "hitmap/sim/Lidar.h"
#include "hitmap/world/HeightFieldRayCaster.h"
#include "hitmap/world/WorldLoader.h"

using hitmap::LocalMapper;
using hitmap::Pose2;
using hitmap::Vec2;
using hitmap::map::CellClass;

// The low wall of scene:lowwall (0.09 m: above the 0.05 m step limit, below the 0.5 m lidar) sensed through the
// simulator with the real-world-like profile: the wall's cells are refused, and the floor the lidar sees over
// it is known and traversable (it is not reachable, but it is not an obstacle either).
TEST(LocalMapper, LowWallSeenByTheLidarIsRefusedAndTheFloorBehindItIsTraversable) {
  const std::uint64_t seed = 3;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const hitmap::world::World world = hitmap::world::loadWorld("scene:lowwall");
  const hitmap::world::HeightFieldRayCaster caster(world);
  const hitmap::sim::Lidar lidar(caster, hitmap::sim::Lidar::Params{});
  LocalMapper::Params p;
  p.elevation.size_m = 15.0;
  p.elevation.resolution_m = 0.2;
  p.frontiers.start_search_radius_m = 1.0;
  LocalMapper mapper(p);
  hitmap::Rng rng(seed);
  // Three poses along the south side of the wall, 1.5 m from it, facing it.
  for (double x : {2.5, 3.0, 3.5}) {
    const Pose2 T_W_B(x, 4.5, M_PI / 2);
    const auto frame = lidar.capture(T_W_B, rng);
    mapper.update(frame.cloud, frame.T_W_S, T_W_B, world.groundHeight(T_W_B.x, T_W_B.y));
  }
  const auto& t = mapper.traversability();
  const auto g = t.grid();
  const auto& fr = mapper.frontiers();
  int columns = 0, blocked_columns = 0, behind = 0, behind_known = 0, behind_traversable = 0, reached_behind = 0;
  for (int ix = 0; ix < g.size; ++ix) {
    const double x = g.cellCenter(ix, 0).x();
    if (x < 1.5 || x > 4.5) continue;
    bool seen = false, refused = false;
    for (int iy = 0; iy < g.size; ++iy) {
      const Vec2 c = g.cellCenter(ix, iy);
      const CellClass k = t.classAt(ix, iy);
      if (c.y() > 5.6 && c.y() < 6.2) {  // the wall (y 5.9 .. 6.1) and the cells whose window it fills
        seen |= k != CellClass::Unknown;
        refused |= k == CellClass::NonTraversable;
      } else if (c.y() > 6.5 && c.y() < 8.0) {  // floor beyond the wall, off the wall's feature window
        ++behind;
        behind_known += k != CellClass::Unknown;
        behind_traversable += k == CellClass::Traversable;
        reached_behind += fr.isReached(g.index(ix, iy));
      }
    }
    columns += seen;
    blocked_columns += refused;
  }
  std::cout << "wall columns seen " << columns << ", blocked " << blocked_columns << "; floor behind " << behind
            << ", known " << behind_known << ", traversable " << behind_traversable << "\n";
  EXPECT_GE(columns, 14);
  EXPECT_EQ(blocked_columns, columns) << "the wall must be refused across every column it was seen in";
  EXPECT_GT(behind_known, behind * 8 / 10);
  EXPECT_EQ(behind_traversable, behind_known);
  EXPECT_EQ(reached_behind, 0) << "the wave from the robot must not cross the wall";
  EXPECT_GT(fr.reached_count, 100u);
}


// Footprint clearing: every update, the Unknown cells within footprint_ground_radius_m of the robot become ground at
// its base height (its wheels stand there), not only those around the first pose; 0 leaves them Unknown.
TEST(LocalMapper, FootprintGroundMakesTheCellsUnderTheRobotKnownEveryUpdate) {
  for (const double radius : {0.0, 0.2}) {
    SCOPED_TRACE("footprint_ground_radius_m " + std::to_string(radius));
    LocalMapper::Params p;
    p.elevation.size_m = 5.0;
    p.elevation.resolution_m = 0.1;
    p.footprint_ground_radius_m = radius;
    LocalMapper mapper(p);
    const pcl::PointCloud<pcl::PointXYZ> nothing;  // the camera sees nothing: only the footprint becomes known
    for (double x : {1.0, 1.5, 2.0}) {
      const Pose2 T_O_B(x, 1.0, 0.0);
      hitmap::Iso3 T_O_S = hitmap::Iso3::Identity();
      T_O_S.translation() = hitmap::Vec3(x, 1.0, 0.12);
      mapper.update(nothing, T_O_S, T_O_B, 0.0);
    }
    const auto& t = mapper.traversability();
    const auto g = t.grid();
    int known = 0, known_far = 0;
    for (int iy = 0; iy < g.size; ++iy)
      for (int ix = 0; ix < g.size; ++ix) {
        if (t.classes()[g.index(ix, iy)] == CellClass::Unknown) continue;
        ++known;
        const Vec2 c = g.cellCenter(ix, iy);
        // Within the radius of one of the three poses (centre distance, with a cell's slack for the rasterisation).
        bool near = false;
        for (double x : {1.0, 1.5, 2.0}) near = near || (c - Vec2(x, 1.0)).norm() <= radius + 0.08;
        if (!near) ++known_far;
        EXPECT_EQ(t.classes()[g.index(ix, iy)], CellClass::Traversable);
      }
    EXPECT_EQ(known_far, 0);
    if (radius == 0.0) EXPECT_EQ(known, 0);
    else EXPECT_GE(known, 3 * 9);  // at least the 3 x 3 cells around each pose
  }
}

TEST(LocalMapper, RefusesANegativeSeenForgetFramesNamingIt) {
  LocalMapper::Params p;
  p.seen_forget_frames = -1;
  try {
    LocalMapper mapper(p);
    FAIL() << "seen_forget_frames -1 accepted";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("seen_forget_frames"), std::string::npos) << e.what();
  }
  p.seen_forget_frames = 0;
  EXPECT_NO_THROW(LocalMapper{p});
}
