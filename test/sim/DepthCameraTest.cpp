#include "hitmap/sim/DepthCamera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hitmap/common/Error.h"

using hitmap::Iso3;
using hitmap::Pose2;
using hitmap::Rng;
using hitmap::Vec2;
using hitmap::Vec3;
using hitmap::sim::DepthCamera;
using hitmap::sim::SensorFrame;
using hitmap::world::HeightFieldRayCaster;
using hitmap::world::World;

namespace {

constexpr double kDeg = M_PI / 180.0;

// 20 x 20 m of flat floor at height `ground`, origin in the middle.
World flatWorld(float ground = 0.0f) { return World("flat", "test", -10.0, -10.0, 400, 400, 0.05, ground); }

Vec3 toWorld(const SensorFrame& f, const pcl::PointXYZ& p) { return f.T_W_S * Vec3(p.x, p.y, p.z); }

// Pixel (u, v) whose centre ray passes through a sensor-frame point, recovered from the pinhole model.
void pixelOf(const DepthCamera::Params& p, const pcl::PointXYZ& pt, double& u, double& v) {
  const double fx = 0.5 * p.width / std::tan(0.5 * p.hfov_rad);
  const double fy = 0.5 * p.height / std::tan(0.5 * p.vfov_rad);
  u = -pt.y / pt.x * fx + 0.5 * p.width - 0.5;
  v = -pt.z / pt.x * fy + 0.5 * p.height - 0.5;
}

std::string errorOf(const DepthCamera::Params& p, const HeightFieldRayCaster& caster) {
  try {
    DepthCamera camera(caster, p);
  } catch (const hitmap::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(DepthCamera, SensorPoseStandsOnTheGroundAndPitchTiltsDown) {
  const World w = flatWorld(0.25f);
  const HeightFieldRayCaster caster(w);
  DepthCamera::Params p;
  p.pitch_rad = 0.3;
  const DepthCamera camera(caster, p);
  const Iso3 T = camera.sensorPose(Pose2(1.0, -2.0, 0.5));
  EXPECT_NEAR((T.translation() - Vec3(1.0, -2.0, 0.25 + 0.12)).norm(), 0.0, 1e-12);
  const Vec3 forward = T.linear() * Vec3::UnitX();
  EXPECT_NEAR(forward.z(), -std::sin(0.3), 1e-12);  // positive pitch looks down
  EXPECT_NEAR(std::atan2(forward.y(), forward.x()), 0.5, 1e-12);
  EXPECT_THROW(camera.sensorPose(Pose2(50.0, 0.0, 0.0)), hitmap::Error);
}

// Every pixel that sees the floor returns the analytic depth; every point lies on the floor and on a
// pixel-centre ray; the count equals the number of pixel rays whose floor depth lies in [min, max].
TEST(DepthCamera, FlatFloorDepthIsAnalyticPerPixel) {
  const float ground = 0.3f;
  const World w = flatWorld(ground);
  const HeightFieldRayCaster caster(w);
  for (const double pitch : {0.0, 0.4}) {  // level: fans per column; pitched: one walk per pixel
    SCOPED_TRACE("pitch " + std::to_string(pitch));
    DepthCamera::Params p;
    p.pitch_rad = pitch;
    p.mount_height_m = 0.5;
    const DepthCamera camera(caster, p);
    Rng rng(1);
    const SensorFrame f = camera.capture(Pose2(0.3, -0.2, 0.7), rng);
    int expected = 0;
    for (int v = 0; v < p.height; ++v)
      for (int u = 0; u < p.width; ++u) {
        const Vec3 d = f.T_W_S.linear() * camera.pixelRay(u, v);  // unit depth
        if (d.z() >= 0.0) continue;
        const double depth = p.mount_height_m / -d.z();  // h / sin(angle below the horizon), per unit depth
        if (depth >= p.min_range_m && depth <= p.max_range_m) ++expected;
      }
    ASSERT_GT(expected, 2000);
    EXPECT_EQ(static_cast<int>(f.cloud.size()), expected);
    EXPECT_EQ(f.cloud.width, f.cloud.size());
    EXPECT_EQ(f.cloud.height, 1u);
    for (const auto& pt : f.cloud) {
      double u, v;
      pixelOf(p, pt, u, v);
      ASSERT_NEAR(u, std::round(u), 1e-4);  // a pixel-centre ray (float coordinates)
      ASSERT_NEAR(v, std::round(v), 1e-4);
      const Vec3 d = f.T_W_S.linear() * camera.pixelRay(static_cast<int>(std::round(u)), static_cast<int>(std::round(v)));
      // Points are floats: 1e-6 relative to the depth.
      EXPECT_NEAR(pt.x, p.mount_height_m / -d.z(), 1e-6 * pt.x);
      EXPECT_NEAR(toWorld(f, pt).z(), ground, 1e-6 * pt.x);
    }
  }
}

TEST(DepthCamera, WallAtKnownDistance) {
  World w = flatWorld();
  for (int iy = 0; iy < w.sizeY(); ++iy)
    for (int ix = 240; ix < 244; ++ix) w.setCell(ix, iy, 0.0f, 1.0f);  // face at x = 2.0
  const HeightFieldRayCaster caster(w);
  const DepthCamera camera(caster, {});
  Rng rng(1);
  const SensorFrame f = camera.capture(Pose2(0.0, 0.0, 0.0), rng);
  int on_wall = 0;
  for (const auto& pt : f.cloud) {
    const Vec3 q = toWorld(f, pt);
    if (q.z() > 1e-6) {  // not the floor: the wall face, at depth exactly 2 m
      EXPECT_NEAR(pt.x, 2.0, 1e-6);
      EXPECT_NEAR(q.x(), 2.0, 1e-6);
      ++on_wall;
    }
    EXPECT_LE(q.x(), 2.0 + 1e-6);  // nothing behind the 1 m wall (the camera is at 0.12 m)
  }
  // The wall's face covers every column and the rows from 0.12 m below to 0.88 m above the axis at 2 m.
  const double fy = 0.5 * 120 / std::tan(24.0 * kDeg);
  int rows = 0;
  for (int v = 0; v < 120; ++v) {
    const double z = -(v + 0.5 - 60.0) / fy * 2.0;
    if (z > -0.12 && z <= 0.88) ++rows;
  }
  EXPECT_EQ(on_wall, rows * 160);
}

TEST(DepthCamera, SeesNothingOutsideItsFieldOfView) {
  const DepthCamera::Params p;
  World w = flatWorld();
  // A tall pillar whose near edge is 3 degrees outside the left edge of the field of view, at 2 m.
  const double outside = 0.5 * p.hfov_rad + 3.0 * kDeg;
  const double r = 0.1, dist = 2.0;
  const double centre_az = outside + std::asin(r / dist);
  w.raiseDisc(Vec2(dist * std::cos(centre_az), dist * std::sin(centre_az)), r, 1.5f);
  // Its twin inside the field of view on the right.
  w.raiseDisc(Vec2(dist * std::cos(-0.3), dist * std::sin(-0.3)), r, 1.5f);
  const HeightFieldRayCaster caster(w);
  const DepthCamera camera(caster, p);
  Rng rng(1);
  const SensorFrame f = camera.capture(Pose2(0.0, 0.0, 0.0), rng);
  int on_outside = 0, on_inside = 0;
  for (const auto& pt : f.cloud) {
    EXPECT_LE(std::abs(std::atan2(pt.y, pt.x)), 0.5 * p.hfov_rad + 1e-9);
    EXPECT_LE(std::abs(std::atan2(pt.z, pt.x)), 0.5 * p.vfov_rad + 1e-9);
    EXPECT_GE(pt.x, p.min_range_m - 1e-6);
    EXPECT_LE(pt.x, p.max_range_m + 1e-6);
    const Vec3 q = toWorld(f, pt);
    if (q.z() > 1e-6) (q.y() > 0 ? on_outside : on_inside)++;
  }
  EXPECT_EQ(on_outside, 0);
  EXPECT_GT(on_inside, 100);
}

// The camera at 0.12 m over a 0.08 m wall sees the floor behind it beyond the wall's shadow; a 0.3 m wall
// hides the floor behind it entirely.
TEST(DepthCamera, LowWallShowsTheFloorBehindTallWallHidesIt) {
  const double wall_x = 1.0;  // face; the wall is 0.1 m thick
  for (const float height : {0.08f, 0.3f}) {
    SCOPED_TRACE("wall height " + std::to_string(height));
    World w = flatWorld();
    for (int iy = 0; iy < w.sizeY(); ++iy)
      for (int ix = 220; ix < 222; ++ix) w.setCell(ix, iy, 0.0f, height);
    const HeightFieldRayCaster caster(w);
    const DepthCamera camera(caster, {});
    Rng rng(1);
    const SensorFrame f = camera.capture(Pose2(0.0, 0.0, 0.0), rng);
    // The shadow of the wall's back top edge (x = 1.1) from the camera at 0.12 m.
    const double shadow_end = height < 0.12 ? 1.1 * 0.12 / (0.12 - height) : 1e9;
    // Pixels whose ray clears the wall and lands on the floor within range.
    int expected = 0;
    for (int v = 0; v < 120; ++v)
      for (int u = 0; u < 160; ++u) {
        const Vec3 d = camera.pixelRay(u, v);
        const double depth = d.z() < 0.0 ? 0.12 / -d.z() : 1e9;
        if (depth > 1.1 && depth <= 5.0 && 0.12 + 1.1 * d.z() > height) ++expected;
      }
    int behind = 0;
    for (const auto& pt : f.cloud) {
      const Vec3 q = toWorld(f, pt);
      if (q.x() <= wall_x + 0.1 + 1e-6) continue;
      EXPECT_NEAR(q.z(), 0.0, 1e-6);    // only floor behind the wall
      EXPECT_GE(q.x(), shadow_end - 1e-6);  // and none in its shadow
      ++behind;
    }
    EXPECT_EQ(behind, expected);
    if (height < 0.12f) {
      EXPECT_EQ(expected, 2 * 160);  // two image rows see the floor between 3.3 m and 5 m
    } else {
      EXPECT_EQ(expected, 0);
    }
  }
}

TEST(DepthCamera, NoiseAlongTheRayMatchesTheModel) {
  World w = flatWorld();
  for (int iy = 0; iy < w.sizeY(); ++iy)
    for (int ix = 240; ix < 244; ++ix) w.setCell(ix, iy, 0.0f, 2.0f);  // wall face at x = 2.0
  const HeightFieldRayCaster caster(w);
  DepthCamera::Params p;
  p.noise_a_m = 0.005;
  p.noise_b_per_m = 0.005;  // stddev at 2 m: 0.005 + 0.005 * 4 = 0.025
  const DepthCamera camera(caster, p);
  const std::uint64_t seed = 42;
  SCOPED_TRACE("seed " + std::to_string(seed));
  Rng rng(seed);
  const SensorFrame f = camera.capture(Pose2(0.0, 0.0, 0.0), rng);
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (const auto& pt : f.cloud) {
    double u, v;
    pixelOf(p, pt, u, v);
    ASSERT_NEAR(u, std::round(u), 1e-3);  // noise moves the point along its pixel's ray only
    ASSERT_NEAR(v, std::round(v), 1e-3);
    const Vec3 d = camera.pixelRay(static_cast<int>(std::round(u)), static_cast<int>(std::round(v)));
    if (d.z() * 2.0 > -0.12 + 0.01) {  // the ray meets the wall at depth 2
      const double e = pt.x - 2.0;
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  ASSERT_GT(n, 10000);
  const double mean = sum / n, stddev = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 3.0 * 0.025 / std::sqrt(n));
  EXPECT_NEAR(stddev, 0.025, 0.025 * 0.05);
  // Same seed, same frame.
  Rng again(seed);
  const SensorFrame g = camera.capture(Pose2(0.0, 0.0, 0.0), again);
  ASSERT_EQ(g.cloud.size(), f.cloud.size());
  EXPECT_EQ(g.cloud[1234].x, f.cloud[1234].x);
}

// A level camera casts one fan per pixel column; its points equal those of casting every pixel's ray on
// its own (the points' order: columns left to right, rows bottom up).
TEST(DepthCamera, FansAgreeWithSingleRayCasts) {
  const std::uint64_t seed = 4;
  SCOPED_TRACE("seed " + std::to_string(seed));
  Rng rng(seed);
  World w = flatWorld();
  for (int i = 0; i < 80; ++i)
    w.raiseRect(Vec2(rng.uniform(-8, 8), rng.uniform(-8, 8)), Vec2(rng.uniform(0.1, 1), rng.uniform(0.1, 1)),
                rng.uniform(-M_PI, M_PI), static_cast<float>(rng.uniform(0.05, 1.0)));
  const HeightFieldRayCaster caster(w);
  const DepthCamera::Params p;
  const DepthCamera camera(caster, p);
  int poses = 0;
  while (poses < 4) {
    const Pose2 pose(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-M_PI, M_PI));
    if (w.collidesDisc(pose.translation(), 0.2)) continue;  // a robot stands on free floor
    ++poses;
    Rng unused(1);
    const SensorFrame f = camera.capture(pose, unused);
    std::size_t n = 0;
    for (int u = 0; u < p.width; ++u)
      for (int v = p.height - 1; v >= 0; --v) {
        const Vec3 ray = camera.pixelRay(u, v);
        const auto hit = caster.castRay(f.T_W_S.translation(), f.T_W_S.linear() * ray, 5.0 * ray.norm());
        if (!hit.hit || hit.range_m / ray.norm() < p.min_range_m) continue;
        ASSERT_LT(n, f.cloud.size());
        const auto& q = f.cloud[n++];
        ASSERT_NEAR((Vec3(q.x, q.y, q.z) - hit.range_m / ray.norm() * ray).norm(), 0.0, 1e-5) << u << "," << v;
      }
    EXPECT_EQ(n, f.cloud.size());
    EXPECT_GT(n, 3000u);
  }
}

TEST(DepthCamera, RejectsBadParametersNamingThem) {
  const World w = flatWorld();
  const HeightFieldRayCaster caster(w);
  auto expectError = [&](DepthCamera::Params p, const std::string& key) {
    const std::string message = errorOf(p, caster);
    EXPECT_NE(message.find("DepthCamera: " + key), std::string::npos) << key << ": '" << message << "'";
  };
  DepthCamera::Params p;
  p.width = 0;
  expectError(p, "width");
  p = {};
  p.height = -3;
  expectError(p, "height");
  p = {};
  p.hfov_rad = M_PI;
  expectError(p, "hfov_rad");
  p = {};
  p.vfov_rad = 0.0;
  expectError(p, "vfov_rad");
  p = {};
  p.min_range_m = 6.0;
  expectError(p, "max_range_m");
  p = {};
  p.min_range_m = -1.0;
  expectError(p, "min_range_m");
  p = {};
  p.pitch_rad = 2.0;
  expectError(p, "pitch_rad");
  p = {};
  p.noise_a_m = -0.1;
  expectError(p, "noise_a_m");
  p = {};
  p.noise_b_per_m = NAN;
  expectError(p, "noise_b_per_m");
  EXPECT_EQ(errorOf({}, caster), "");
}
