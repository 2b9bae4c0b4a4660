#include "hitmap/map/GlobalElevationMap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/common/Rng.h"
#include "hitmap/map/LocalElevationMap.h"
#include "hitmap/sim/DepthCamera.h"
#include "hitmap/sim/Lidar.h"
#include "hitmap/world/HeightFieldRayCaster.h"
#include "hitmap/world/World.h"
#include "support/Expect.h"

using hitmap::Bounds2;
using hitmap::Iso3;
using hitmap::Pose2;
using hitmap::Rng;
using hitmap::Vec2;
using hitmap::Vec3;
using hitmap::map::CorrectionStats;
using hitmap::map::GlobalElevationMap;
using hitmap::map::IntegrationStats;
using hitmap::map::LocalElevationMap;
using hitmap::map::WindowGrid;
using hitmap::sim::DepthCamera;
using hitmap::sim::Lidar;
using hitmap::sim::SensorFrame;
using hitmap::test::errorOf;
using hitmap::test::expectContains;
using hitmap::world::HeightFieldRayCaster;
using hitmap::world::World;

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace {

std::size_t total(const IntegrationStats& s) {
  return s.non_finite + s.outside_window + s.outside_band + s.initialized + s.fused + s.replaced + s.rejected;
}

// Floor at z = 0 with random boxes of 0.05-0.45 m, a clear disc of 1.8 m around the origin and a clear
// corridor along y = 0 (|y| < 1) for driving east.
World boxWorld(std::uint64_t seed, double min_x, double size_x_m) {
  World w("boxes", "test", min_x, -10.0, static_cast<int>(size_x_m / 0.05), 400, 0.05);
  Rng rng(seed);
  const int boxes = static_cast<int>(3.0 * size_x_m);
  for (int i = 0; i < boxes; ++i) {
    const Vec2 c(rng.uniform(min_x + 1.0, min_x + size_x_m - 1.0), rng.uniform(-9.0, 9.0));
    if (c.norm() < 1.8 || std::abs(c.y()) < 1.5) continue;
    w.raiseRect(c, Vec2(rng.uniform(0.1, 1.0), rng.uniform(0.1, 1.0)), rng.uniform(-M_PI, M_PI),
                static_cast<float>(rng.uniform(0.05, 0.45)));
  }
  return w;
}

// True tops over the closed footprint of the cell [x0, x0 + res) x [y0, y0 + res), dilated by d cells.
struct Truth {
  float lo = std::numeric_limits<float>::infinity();
  float hi = -std::numeric_limits<float>::infinity();
  bool uniform() const { return lo == hi; }
};

Truth truthOf(const World& w, double x0, double y0, double res, int d = 0) {
  const double eps = 1e-6 + d * res;
  const Bounds2 b = w.bounds();
  const double r = w.resolution();
  Truth t;
  const int ax = std::max(0, static_cast<int>(std::floor((x0 - eps - b.min_x) / r)));
  const int bx = std::min(w.sizeX() - 1, static_cast<int>(std::floor((x0 + res + eps - b.min_x) / r)));
  const int ay = std::max(0, static_cast<int>(std::floor((y0 - eps - b.min_y) / r)));
  const int by = std::min(w.sizeY() - 1, static_cast<int>(std::floor((y0 + res + eps - b.min_y) / r)));
  for (int y = ay; y <= by; ++y)
    for (int x = ax; x <= bx; ++x) {
      t.lo = std::min(t.lo, w.top(x, y));
      t.hi = std::max(t.hi, w.top(x, y));
    }
  return t;
}

// A window over the map's touched bounds (whole cells), for cell-by-cell comparisons.
WindowGrid boundsWindow(const GlobalElevationMap& a, const GlobalElevationMap& b) {
  const Bounds2 ba = a.bounds(), bb = b.bounds();
  const double res = a.params().resolution_m;
  WindowGrid g;
  g.resolution_m = res;
  const double x0 = std::min(ba.min_x, bb.min_x), y0 = std::min(ba.min_y, bb.min_y);
  const double x1 = std::max(ba.max_x, bb.max_x), y1 = std::max(ba.max_y, bb.max_y);
  g.origin_O = Vec2(std::round(x0 / res) * res, std::round(y0 / res) * res);
  g.size = static_cast<int>(std::ceil(std::max(x1 - x0, y1 - y0) / res)) + 1;
  return g;
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

// Compares every known cell of the global map with the truth, as the local map's test does: a cell whose
// footprint holds one true top must hold it to tol, any other must lie within its footprint's tops +- tol.
int expectMatchesTruth(const GlobalElevationMap& map, const World& w, float tol) {
  const WindowGrid g = boundsWindow(map, map);
  std::vector<float> h, v;
  map.extract(g, h, v);
  int known = 0, failures = 0;
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) {
      const float z = h[g.index(ix, iy)];
      if (std::isnan(z)) continue;
      ++known;
      const Vec2 lo = g.origin_O + Vec2(ix * g.resolution_m, iy * g.resolution_m);
      const Truth t = truthOf(w, lo.x(), lo.y(), g.resolution_m);
      const bool ok = t.uniform() ? std::abs(z - t.lo) <= tol : (z >= t.lo - tol && z <= t.hi + tol);
      if (!ok && ++failures <= 5)
        ADD_FAILURE() << "cell at " << g.cellCenter(ix, iy).transpose() << ": height " << z << ", true tops ["
                      << t.lo << ", " << t.hi << "]";
    }
  EXPECT_EQ(failures, 0);
  return known;
}

DepthCamera::Params downCamera() {
  DepthCamera::Params cp;
  cp.pitch_rad = 0.25;  // looks down a little: floor from about 0.3 m on
  cp.mount_height_m = 0.5;
  return cp;
}

}  // namespace

// --- Parameters and bad input --------------------------------------------------------------------------------

TEST(GlobalElevationMap, RefusesImpossibleParameters) {
  using P = GlobalElevationMap::Params;
  const auto check = [](const P& p, const std::string& key, const std::string& what) {
    expectContains(errorOf([&] { GlobalElevationMap m(p); }), {"GlobalElevationMap", key, what});
  };
  P p;
  p.resolution_m = 0.0; check(p, "resolution_m", ">= 0.001");
  p = P(); p.resolution_m = std::nan(""); check(p, "resolution_m", "finite");
  p = P(); p.chunk_cells = 0; check(p, "chunk_cells", "[1, 1024]");
  p = P(); p.chunk_cells = 5000; check(p, "chunk_cells", "[1, 1024]");
  p = P(); p.band_below_m = -1.0; check(p, "band_below_m", ">= 0");
  p = P(); p.mahalanobis_threshold = 0.0; check(p, "mahalanobis_threshold", "> 0");
  p = P(); p.min_variance_m2 = 0.0; check(p, "min_variance_m2", ">= 1e-12");
  p = P(); p.max_variance_m2 = 1e-5; check(p, "max_variance_m2", ">= min_variance_m2");
  p = P(); p.noise_b_per_m = -1.0; check(p, "noise_b_per_m", ">= 0");
  // fromLocal carries the fusion fields and the resolution.
  LocalElevationMap::Params lp;
  lp.resolution_m = 0.2;
  lp.mahalanobis_threshold = 2.5;
  const P g = P::fromLocal(lp);
  EXPECT_EQ(g.resolution_m, 0.2);
  EXPECT_EQ(g.mahalanobis_threshold, 2.5);
}

// Decision: integrate() before any beginSubmap() is refused (an observation outside every submap could never
// be corrected); so are re-used ids, bad anchors, bad poses; none of them changes the map.
TEST(GlobalElevationMap, RefusesFramesWithoutASubmapAndBadPosesAndIds) {
  GlobalElevationMap map;
  Cloud cloud;
  cloud.push_back(pcl::PointXYZ(1.0f, 0.0f, 0.0f));
  expectContains(errorOf([&] { map.integrate(cloud, Iso3::Identity(), 0.0); }), {"integrate", "beginSubmap"});
  EXPECT_EQ(map.currentSubmap(), -1);
  expectContains(errorOf([&] { map.beginSubmap(3, Pose2(std::nan(""), 0.0, 0.0)); }),
                 {"beginSubmap", "submap 3", "not finite"});
  map.beginSubmap(3, Pose2(0.0, 0.0, 0.0));
  expectContains(errorOf([&] { map.beginSubmap(3, Pose2(1.0, 0.0, 0.0)); }), {"beginSubmap", "id 3", "already"});
  Iso3 bad = Iso3::Identity();
  bad.translation().y() = INFINITY;
  expectContains(errorOf([&] { map.integrate(cloud, bad, 0.0); }), {"integrate", "T_O_S", "not finite"});
  expectContains(errorOf([&] { map.integrate(cloud, Iso3::Identity(), std::nan("")); }), {"integrate", "base_z_O"});
  expectContains(errorOf([&] { map.integrate(cloud, Iso3::Identity(), 2e6); }), {"integrate", "base_z_O"});
  EXPECT_FALSE(map.isKnown(1.0, 0.0));
  EXPECT_EQ(map.chunkCount(), 0u);
  EXPECT_EQ(map.observationCount(), 0u);

  map.integrate(cloud, Iso3::Identity(), 0.0);
  ASSERT_TRUE(map.isKnown(1.0, 0.0));
  expectContains(errorOf([&] { map.applyCorrection({{3, Pose2(1.0, 0.0, 0.0)}, {4, Pose2()}}); }),
                 {"applyCorrection", "unknown submap id 4"});
  expectContains(errorOf([&] { map.applyCorrection({{3, Pose2(0.0, 0.0, INFINITY)}}); }),
                 {"applyCorrection", "submap 3", "not finite"});
  EXPECT_TRUE(map.isKnown(1.0, 0.0));  // nothing moved
  EXPECT_EQ(map.anchor(3).x, 0.0);
  expectContains(errorOf([&] { map.anchor(9); }), {"anchor", "unknown submap id 9"});
  WindowGrid g;
  g.size = 4;
  g.resolution_m = 0.2;
  std::vector<float> h, v;
  expectContains(errorOf([&] { map.extract(g, h, v); }), {"extract", "resolution 0.2", "0.1"});
}

TEST(GlobalElevationMap, CountsAndDropsBadPointsWithoutWritingThem) {
  GlobalElevationMap map;
  map.beginSubmap(0, Pose2());
  Cloud c;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.push_back(pcl::PointXYZ(nan, 0.05f, 0.0f));
  c.push_back(pcl::PointXYZ(0.05f, INFINITY, 0.0f));
  c.push_back(pcl::PointXYZ(0.05f, 0.05f, nan));
  c.push_back(pcl::PointXYZ(2e8f, 0.05f, 0.0f));    // 2e9 cells from the origin: beyond the index range
  c.push_back(pcl::PointXYZ(0.35f, 0.35f, 0.95f));  // above the band (0.1 + 0.8)
  c.push_back(pcl::PointXYZ(0.45f, 0.45f, -4.95f)); // below it (0.1 - 5)
  c.push_back(pcl::PointXYZ(0.55f, 0.55f, 0.2f));   // good
  c.push_back(pcl::PointXYZ(0.56f, 0.56f, 0.21f));  // same cell: fused in the frame
  const IntegrationStats s = map.integrate(c, Iso3::Identity(), 0.1);
  EXPECT_EQ(s.points_in, 8u);
  EXPECT_EQ(s.non_finite, 3u);
  EXPECT_EQ(s.outside_window, 1u);
  EXPECT_EQ(s.outside_band, 2u);
  EXPECT_EQ(s.initialized, 1u);
  EXPECT_EQ(s.fused, 1u);
  EXPECT_EQ(total(s), s.points_in);
  EXPECT_EQ(map.knownCellCount(), 1u);
  EXPECT_EQ(map.chunkCount(), 1u);
  EXPECT_EQ(map.observationCount(), 1u);
  EXPECT_EQ(map.count(0.55, 0.55), 2u);
  EXPECT_FALSE(map.isKnown(0.35, 0.35));
  EXPECT_FALSE(map.isKnown(0.45, 0.45));
  EXPECT_TRUE(std::isnan(map.height(0.35, 0.35)));
  EXPECT_FALSE(map.isKnown(std::nan(""), 0.0));
  EXPECT_FALSE(map.isKnown(1e300, 0.0));
  const Bounds2 b = map.bounds();
  EXPECT_NEAR(b.min_x, 0.5, 1e-12);
  EXPECT_NEAR(b.max_x, 0.6, 1e-12);
  EXPECT_NEAR(b.min_y, 0.5, 1e-12);
  // Empty cloud: counted as nothing, no observation.
  const IntegrationStats e = map.integrate(Cloud(), Iso3::Identity(), 0.0);
  EXPECT_EQ(e.points_in, 0u);
  EXPECT_EQ(map.observationCount(), 1u);
}

// --- Against the local map and the truth -------------------------------------------------------------------------

// Fed the same frames with the window never scrolling: one frame (noisy) gives bit-identical cells and stats;
// several noise-free frames from poses near the origin give the same known cells, the same height in every
// cell whose footprint has one true top, and heights within the tops elsewhere; both match the truth.
TEST(GlobalElevationMap, AgreesWithTheLocalMapInItsWindow) {
  const std::uint64_t seed = 7;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const World w = boxWorld(seed, -10.0, 20.0);
  const HeightFieldRayCaster caster(w);
  Rng rng(seed);
  {
    SCOPED_TRACE("one noisy depth frame");
    DepthCamera::Params cp = downCamera();
    cp.noise_a_m = 0.01;
    cp.noise_b_per_m = 0.005;
    const DepthCamera camera(caster, cp);
    LocalElevationMap::Params lp;
    lp.size_m = 15.0;  // holds all the camera sees (5 m)
    LocalElevationMap local(lp);
    GlobalElevationMap global(GlobalElevationMap::Params::fromLocal(lp));
    global.beginSubmap(0, Pose2());
    const Pose2 pose(0.2, -0.1, 0.7);
    local.moveTo(Vec2::Zero());
    const SensorFrame f = camera.capture(pose, rng);
    const IntegrationStats sl = local.integrate(f.cloud, f.T_W_S, 0.0);
    const IntegrationStats sg = global.integrate(f.cloud, f.T_W_S, 0.0);
    EXPECT_EQ(sl.outside_window, 0u);
    EXPECT_EQ(sg.outside_window, 0u);
    EXPECT_EQ(sg.outside_band, sl.outside_band);
    EXPECT_EQ(sg.initialized, sl.initialized);
    EXPECT_EQ(sg.fused, sl.fused);
    EXPECT_EQ(sg.replaced, sl.replaced);
    EXPECT_EQ(sg.rejected, sl.rejected);
    const WindowGrid g = local.grid();
    std::vector<float> h, v;
    global.extract(g, h, v);
    int known = 0;
    for (int iy = 0; iy < g.size; ++iy)
      for (int ix = 0; ix < g.size; ++ix) {
        const std::size_t i = g.index(ix, iy);
        ASSERT_EQ(local.isKnown(ix, iy), !std::isnan(h[i])) << ix << ", " << iy;
        if (!local.isKnown(ix, iy)) continue;
        ++known;
        ASSERT_TRUE(sameBits(local.height(ix, iy), h[i])) << ix << ", " << iy;
        ASSERT_TRUE(sameBits(local.variance(ix, iy), v[i])) << ix << ", " << iy;
        const Vec2 c = g.cellCenter(ix, iy);
        ASSERT_EQ(local.count(ix, iy), global.count(c.x(), c.y()));
      }
    EXPECT_GT(known, 300);
  }
  {
    SCOPED_TRACE("noise-free depth and lidar frames from five poses");
    const DepthCamera camera(caster, downCamera());
    const Lidar lidar(caster, Lidar::Params());
    LocalElevationMap::Params lp;
    lp.size_m = 15.0;
    lp.resolution_m = 0.1;
    LocalElevationMap local(lp);
    GlobalElevationMap global(GlobalElevationMap::Params::fromLocal(lp));
    global.beginSubmap(0, Pose2());
    local.moveTo(Vec2::Zero());
    const std::vector<Pose2> poses = {{0.0, 0.0, 0.0}, {0.4, 0.1, 1.3}, {-0.3, 0.5, -2.4}, {0.6, -0.6, 2.9},
                                      {0.1, 0.3, -0.8}};
    for (const Pose2& pose : poses) {
      const SensorFrame fd = camera.capture(pose, rng);
      local.integrate(fd.cloud, fd.T_W_S, 0.0);
      global.integrate(fd.cloud, fd.T_W_S, 0.0);
      const SensorFrame fl = lidar.capture(pose, rng);
      local.integrate(fl.cloud, fl.T_W_S, 0.0);
      const IntegrationStats s = global.integrate(fl.cloud, fl.T_W_S, 0.0);
      EXPECT_EQ(total(s), s.points_in);
    }
    const WindowGrid g = local.grid();
    std::vector<float> h, v;
    global.extract(g, h, v);
    int known = 0, uniform = 0;
    for (int iy = 0; iy < g.size; ++iy)
      for (int ix = 0; ix < g.size; ++ix) {
        const std::size_t i = g.index(ix, iy);
        ASSERT_EQ(local.isKnown(ix, iy), !std::isnan(h[i])) << ix << ", " << iy;
        if (!local.isKnown(ix, iy)) continue;
        ++known;
        const Vec2 lo = g.origin_O + Vec2(ix * g.resolution_m, iy * g.resolution_m);
        const Truth t = truthOf(w, lo.x(), lo.y(), g.resolution_m);
        if (t.uniform()) {
          ++uniform;
          ASSERT_NEAR(h[i], local.height(ix, iy), 1e-6f) << ix << ", " << iy;
        } else {
          ASSERT_GE(h[i], t.lo - 1e-3f);
          ASSERT_LE(h[i], t.hi + 1e-3f);
        }
      }
    EXPECT_GT(uniform, 5000);
    EXPECT_GT(known, uniform);
    // Beyond the 15 m window the global map holds the lidar's far cells too, all matching the truth.
    const int global_known = expectMatchesTruth(global, w, 1e-3f);
    EXPECT_GT(global_known, known);
  }
}

// Driving 40 m east with the lidar (two submaps): the local map forgets the start, the global map still knows it, at
// the true heights; memory and chunks grow with the distance driven (2x distance ~ 2x chunks) while the
// local map's bytes stay constant.
TEST(GlobalElevationMap, RemembersWhatTheLocalMapForgotAndGrowsWithTheExploredArea) {
  const std::uint64_t seed = 21;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const World w = boxWorld(seed, -5.0, 60.0);
  const HeightFieldRayCaster caster(w);
  const Lidar lidar(caster, Lidar::Params());
  LocalElevationMap::Params lp;  // 5 m / 0.1 m
  LocalElevationMap local(lp);
  GlobalElevationMap::Params gp = GlobalElevationMap::Params::fromLocal(lp);
  gp.chunk_cells = 32;  // 3.2 m chunks: finer growth steps
  GlobalElevationMap global(gp);
  const std::size_t local_bytes = local.memoryBytes();
  Rng rng(seed);
  SensorFrame f;
  std::vector<std::size_t> chunks, bytes;  // after the first frame, after 20 m, after 40 m
  int frame = 0;
  double x = 0.0;
  for (int leg = 1; leg <= 2; ++leg) {
    global.beginSubmap(leg, Pose2(x, 0.0, 0.0));
    for (; x <= 20.0 * leg + 1e-9; x += 0.5, ++frame) {
      const Pose2 pose(x, 0.0, 0.0);
      local.moveTo(pose.translation());
      lidar.capture(pose, rng, f);
      local.integrate(f.cloud, f.T_W_S, 0.0);
      global.integrate(f.cloud, f.T_W_S, 0.0);
      ASSERT_EQ(local.memoryBytes(), local_bytes);
      if (frame == 0) {
        chunks.push_back(global.chunkCount());
        bytes.push_back(global.memoryBytes());
      }
    }
    chunks.push_back(global.chunkCount());
    bytes.push_back(global.memoryBytes());
  }
  // The lidar's first frame covers ~30 m x 30 m; driving 2x the distance adds ~2x the chunks and bytes.
  const double chunk_ratio = static_cast<double>(chunks[2] - chunks[0]) / (chunks[1] - chunks[0]);
  const double byte_ratio = static_cast<double>(bytes[2] - bytes[0]) / (bytes[1] - bytes[0]);
  EXPECT_GT(chunk_ratio, 1.7) << chunks[0] << " " << chunks[1] << " " << chunks[2];
  EXPECT_LT(chunk_ratio, 2.3) << chunks[0] << " " << chunks[1] << " " << chunks[2];
  EXPECT_GT(byte_ratio, 1.7) << bytes[0] << " " << bytes[1] << " " << bytes[2];
  EXPECT_LT(byte_ratio, 2.3) << bytes[0] << " " << bytes[1] << " " << bytes[2];
  EXPECT_GE(bytes[1], chunks[1] * 32u * 32u * 12u);
  // The start is far behind the local window but still known to the global map, at the true heights.
  int ix = 0, iy = 0;
  EXPECT_FALSE(local.grid().cellOf(Vec2(1.0, 0.5), ix, iy));
  EXPECT_TRUE(global.isKnown(1.0, 0.5));
  EXPECT_NEAR(global.height(1.0, 0.5), 0.0f, 1e-3f);
  const int known = expectMatchesTruth(global, w, 1e-3f);
  EXPECT_GT(known, 50000);
}

// --- Corrections --------------------------------------------------------------------------------------------------

// Re-fusing with unchanged anchors (noisy lidar frames in three submaps) rebuilds the map bit for bit and
// re-fuses exactly the stored observations.
TEST(GlobalElevationMap, RefusingWithUnchangedAnchorsRebuildsTheSameMap) {
  const std::uint64_t seed = 31;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const World w = boxWorld(seed, -10.0, 20.0);
  const HeightFieldRayCaster caster(w);
  Lidar::Params lp;
  lp.noise_stddev_m = 0.03;
  lp.horizontal_samples = 600;
  const Lidar lidar(caster, lp);
  GlobalElevationMap::Params mp;
  // 3 cm noise spans more than vertical_span_m in a cell: off, so that every in-band point is kept.
  mp.vertical_span_m = std::numeric_limits<double>::infinity();
  GlobalElevationMap map(mp);
  Rng rng(seed);
  std::size_t in_band = 0;
  std::map<int, Pose2> same;
  for (int sub = 0; sub < 3; ++sub) {
    const Pose2 anchor(0.7 * sub, 0.2 * sub, 0.3 * sub);
    map.beginSubmap(10 + sub, anchor);
    same[10 + sub] = anchor;
    for (int k = 0; k < 3; ++k) {
      const Pose2 pose = anchor * Pose2(0.3 * k, 0.0, 0.1 * k);
      const SensorFrame f = lidar.capture(pose, rng);
      const IntegrationStats st = map.integrate(f.cloud, f.T_W_S, 0.0);
      in_band += st.points_in - st.non_finite - st.outside_window - st.outside_band;
    }
  }
  const WindowGrid g = boundsWindow(map, map);
  std::vector<float> h0, v0, h1, v1;
  map.extract(g, h0, v0);
  const std::size_t known = map.knownCellCount();
  const CorrectionStats s = map.applyCorrection(same);
  EXPECT_EQ(s.submaps_moved, 0u);
  EXPECT_EQ(s.observations, map.observationCount());
  EXPECT_EQ(s.points, map.storedPointCount());
  EXPECT_LE(s.points, in_band);  // points replaced or rejected within their frame cell are not kept
  EXPECT_GT(s.points, in_band * 9 / 10);
  EXPECT_EQ(s.chunks_after, map.chunkCount());
  map.extract(g, h1, v1);
  EXPECT_EQ(map.knownCellCount(), known);
  for (std::size_t i = 0; i < h0.size(); ++i) {
    ASSERT_TRUE(sameBits(h0[i], h1[i])) << i;
    ASSERT_TRUE(sameBits(v0[i], v1[i])) << i;
  }
}

// Two submaps; the second's frames and anchor carry a known odometry error D (whole cells, dyadic numbers so
// every step is exact). Correcting the anchor re-fuses a map bit-identical to the one built with the right
// poses, from exactly the stored observations; before the correction the two maps differ.
TEST(GlobalElevationMap, CorrectingAWrongAnchorEqualsTheMapBuiltWithTheRightOne) {
  const std::uint64_t seed = 41;
  SCOPED_TRACE("seed " + std::to_string(seed));
  Rng rng(seed);
  GlobalElevationMap::Params p;
  p.resolution_m = 0.125;
  p.chunk_cells = 16;
  // Frames: random points near the cell centres (never on borders) in a sensor frame; true sensor poses.
  // A frame's points in one cell share a height (so none is replaced or rejected within the frame and every
  // in-band point is stored); heights vary by frame.
  std::vector<Cloud> clouds;
  std::vector<Iso3> poses;
  for (int k = 0; k < 8; ++k) {
    Cloud c;
    for (int i = 0; i < 3000; ++i) {
      const double cx = std::floor(rng.uniform(-24.0, 24.0)), cy = std::floor(rng.uniform(-24.0, 24.0));
      c.push_back(pcl::PointXYZ(static_cast<float>((cx + rng.uniform(0.2, 0.8)) * 0.125),
                                static_cast<float>((cy + rng.uniform(0.2, 0.8)) * 0.125),
                                static_cast<float>(0.01 * std::fmod(std::abs(7.0 * cx + 3.0 * cy), 11.0) +
                                                   0.002 * k)));
    }
    clouds.push_back(c);
    poses.push_back(Pose2(0.5 * k, 0.25 * (k % 3), 0.0).toIso3(0.375));
  }
  const Pose2 anchor1(0.0, 0.0, 0.0), anchor2(2.0, 0.25, 0.0);
  const Pose2 D(1.5, -0.75, 0.0);  // the odometry error of the second submap
  GlobalElevationMap right(p), drifted(p);
  right.beginSubmap(1, anchor1);
  drifted.beginSubmap(1, anchor1);
  std::size_t stored_points = 0;
  for (int k = 0; k < 8; ++k) {
    if (k == 4) {
      right.beginSubmap(2, anchor2);
      drifted.beginSubmap(2, D * anchor2);
    }
    const Iso3 T_drift = k >= 4 ? D.toIso3() * poses[k] : poses[k];
    right.integrate(clouds[k], poses[k], 0.0);
    const IntegrationStats s = drifted.integrate(clouds[k], T_drift, 0.0);
    EXPECT_EQ(s.outside_band, 0u);
    stored_points += s.points_in - s.non_finite - s.outside_window - s.outside_band;
  }
  const auto compare = [&](bool expect_equal) {
    const WindowGrid g = boundsWindow(right, drifted);
    std::vector<float> h0, v0, h1, v1;
    right.extract(g, h0, v0);
    drifted.extract(g, h1, v1);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < h0.size(); ++i) differ += !(sameBits(h0[i], h1[i]) && sameBits(v0[i], v1[i]));
    if (expect_equal) EXPECT_EQ(differ, 0u);
    else EXPECT_GT(differ, 1000u);
  };
  compare(false);
  const std::size_t observations = drifted.observationCount();
  EXPECT_EQ(observations, right.observationCount());
  const CorrectionStats s = drifted.applyCorrection({{2, anchor2}});
  EXPECT_EQ(s.submaps_moved, 1u);
  EXPECT_EQ(s.observations, observations);
  EXPECT_EQ(s.points, stored_points);
  EXPECT_EQ(drifted.storedPointCount(), stored_points);
  EXPECT_EQ(drifted.anchor(2).x, anchor2.x);
  compare(true);
  EXPECT_EQ(drifted.chunkCount(), right.chunkCount());
  EXPECT_EQ(drifted.knownCellCount(), right.knownCellCount());
  const Bounds2 a = drifted.bounds(), b = right.bounds();
  EXPECT_EQ(a.min_x, b.min_x);
  EXPECT_EQ(a.max_y, b.max_y);
}

// A realistic correction (rotation and a non-cell offset, noise-free depth frames): after correcting the
// anchor every re-fused known cell matches the truth within the tops of its 3 x 3 neighbourhood (a stored
// observation sits at its old cell's centre, so it may land one cell off), and the known area is close to
// the map built with the right poses.
TEST(GlobalElevationMap, CorrectionWithRotationPutsCellsBackNearTheTruth) {
  const std::uint64_t seed = 51;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const World w = boxWorld(seed, -10.0, 20.0);
  const HeightFieldRayCaster caster(w);
  const DepthCamera camera(caster, downCamera());
  Rng rng(seed);
  GlobalElevationMap right, drifted;
  const Pose2 D(0.37, -0.21, 0.12);
  const Pose2 anchor2(1.0, 0.5, 0.6);
  right.beginSubmap(1, Pose2());
  drifted.beginSubmap(1, Pose2());
  for (int k = 0; k < 6; ++k) {
    if (k == 3) {
      right.beginSubmap(2, anchor2);
      drifted.beginSubmap(2, D * anchor2);
    }
    const Pose2 pose = k < 3 ? Pose2(0.2 * k, 0.0, 1.1 * k) : anchor2 * Pose2(0.2 * (k - 3), 0.0, 1.1 * k);
    const SensorFrame f = camera.capture(pose, rng);
    right.integrate(f.cloud, f.T_W_S, 0.0);
    drifted.integrate(f.cloud, k >= 3 ? Iso3(D.toIso3() * f.T_W_S) : f.T_W_S, 0.0);
  }
  drifted.applyCorrection({{2, anchor2}});
  const WindowGrid g = boundsWindow(right, drifted);
  std::vector<float> h, v;
  drifted.extract(g, h, v);
  int known = 0, failures = 0;
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) {
      const float z = h[g.index(ix, iy)];
      if (std::isnan(z)) continue;
      ++known;
      const Vec2 lo = g.origin_O + Vec2(ix * g.resolution_m, iy * g.resolution_m);
      const Truth t = truthOf(w, lo.x(), lo.y(), g.resolution_m, 1);
      if (!(z >= t.lo - 1e-3f && z <= t.hi + 1e-3f) && ++failures <= 5)
        ADD_FAILURE() << g.cellCenter(ix, iy).transpose() << ": " << z << " not in [" << t.lo << ", " << t.hi << "]";
    }
  EXPECT_EQ(failures, 0);
  const double ratio = static_cast<double>(known) / right.knownCellCount();
  EXPECT_GT(ratio, 0.9);
  EXPECT_LT(ratio, 1.1);
}

TEST(GlobalElevationMap, ExtractCopiesAnyWindowInWindowOrderAndClearForgets) {
  GlobalElevationMap map;
  map.beginSubmap(0, Pose2());
  Cloud c;
  for (int i = -30; i < 30; ++i)
    for (int j = -30; j < 30; ++j)
      if ((i * 7 + j * 3) % 5 != 0)
        c.push_back(pcl::PointXYZ(0.1f * i + 0.05f, 0.1f * j + 0.05f, 0.005f * static_cast<float>(i + 2 * j)));
  map.integrate(c, Iso3::Identity(), 0.0);
  WindowGrid g;
  g.size = 80;  // larger than the touched area, origin off the map
  g.resolution_m = 0.1;
  g.origin_O = Vec2(-4.2, -3.7);
  std::vector<float> h, v;
  map.extract(g, h, v);
  ASSERT_EQ(h.size(), 6400u);
  int known = 0;
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) {
      const Vec2 p = g.cellCenter(ix, iy);
      const float z = h[g.index(ix, iy)];
      ASSERT_EQ(map.isKnown(p.x(), p.y()), !std::isnan(z));
      if (std::isnan(z)) continue;
      ++known;
      ASSERT_EQ(z, map.height(p.x(), p.y()));
      ASSERT_EQ(v[g.index(ix, iy)], map.variance(p.x(), p.y()));
    }
  EXPECT_EQ(static_cast<std::size_t>(known), map.knownCellCount());
  EXPECT_EQ(map.knownCellCount(), c.size());
  const Bounds2 b = map.bounds();
  EXPECT_NEAR(b.min_x, -3.0, 1e-9);
  EXPECT_NEAR(b.max_x, 3.0, 1e-9);
  map.clear();
  EXPECT_EQ(map.chunkCount(), 0u);
  EXPECT_EQ(map.submapCount(), 0u);
  EXPECT_FALSE(map.isKnown(0.05, 0.05));
  expectContains(errorOf([&] { map.integrate(c, Iso3::Identity(), 0.0); }), {"beginSubmap"});
}
