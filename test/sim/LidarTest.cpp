#include "hitmap/sim/Lidar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "hitmap/common/Error.h"

using hitmap::Iso3;
using hitmap::Pose2;
using hitmap::Rng;
using hitmap::Vec2;
using hitmap::Vec3;
using hitmap::sim::Lidar;
using hitmap::sim::SensorFrame;
using hitmap::world::HeightFieldRayCaster;
using hitmap::world::World;

namespace {

constexpr double kDeg = M_PI / 180.0;

// 32 x 32 m of flat floor, origin in the middle: every floor hit of a 15 m lidar at the centre lies inside.
World flatWorld(float ground = 0.0f) { return World("flat", "test", -16.0, -16.0, 640, 640, 0.05, ground); }

double norm(const pcl::PointXYZ& p) { return Vec3(p.x, p.y, p.z).norm(); }
double elevationOf(const pcl::PointXYZ& p) { return std::atan2(p.z, std::hypot(p.x, p.y)); }
double azimuthOf(const pcl::PointXYZ& p) {
  const double a = std::atan2(p.y, p.x);
  return a < 0.0 ? a + 2.0 * M_PI : a;
}

// The beam and azimuth sample a point came from, checking that its direction is one of the lidar's rays.
std::pair<int, int> rayOf(const Lidar& lidar, const pcl::PointXYZ& p) {
  const auto& params = lidar.params();
  const double e = elevationOf(p);
  const double step = (params.vertical_max_rad - params.vertical_min_rad) / (params.beams - 1);
  const int i = static_cast<int>(std::lround((e - params.vertical_min_rad) / step));
  EXPECT_NEAR(e, lidar.beamElevation(i), 1e-6);
  const int j = static_cast<int>(std::lround(azimuthOf(p) / (2.0 * M_PI / params.horizontal_samples))) %
                params.horizontal_samples;
  EXPECT_NEAR(std::remainder(azimuthOf(p) - lidar.azimuth(j), 2.0 * M_PI), 0.0, 1e-6);
  return {i, j};
}

std::string errorOf(const Lidar::Params& p, const HeightFieldRayCaster& caster) {
  try {
    Lidar lidar(caster, p);
  } catch (const hitmap::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Lidar, BeamsAndElevationsMatchTheParameters) {
  // Inside a tall ring wall every ray returns: 32 x 1800 points, each ray exactly once.
  World w = flatWorld();
  for (int iy = 0; iy < w.sizeY(); ++iy)
    for (int ix = 0; ix < w.sizeX(); ++ix)
      if (w.cellCenter(ix, iy).norm() > 6.0) w.setCell(ix, iy, 0.0f, 3.0f);
  const HeightFieldRayCaster caster(w);
  const Lidar lidar(caster, {});
  EXPECT_NEAR(lidar.beamElevation(0), -30.67 * kDeg, 1e-12);
  EXPECT_NEAR(lidar.beamElevation(31), 10.67 * kDeg, 1e-12);
  Rng rng(1);
  const SensorFrame f = lidar.capture(Pose2(0.0, 0.0, 0.0), rng);
  ASSERT_EQ(f.cloud.size(), 32u * 1800u);
  std::set<std::pair<int, int>> rays;
  std::set<int> beams;
  for (const auto& p : f.cloud) {
    const auto ij = rayOf(lidar, p);
    rays.insert(ij);
    beams.insert(ij.first);
  }
  EXPECT_EQ(rays.size(), 32u * 1800u);
  EXPECT_EQ(beams.size(), 32u);
  EXPECT_EQ(*beams.begin(), 0);
  EXPECT_EQ(*beams.rbegin(), 31);
}

// Every beam below the horizon meets the floor at h / sin(-elevation), on all azimuths, if that is in range.
TEST(Lidar, FlatFloorRangeIsHeightOverSinePerBeam) {
  const float ground = -0.4f;
  const World w = flatWorld(ground);
  const HeightFieldRayCaster caster(w);
  const Lidar lidar(caster, {});
  Rng rng(1);
  const SensorFrame f = lidar.capture(Pose2(0.7, -0.3, 2.0), rng);
  EXPECT_NEAR(f.T_W_S.translation().z(), ground + 0.5, 1e-12);
  int beams_on_floor = 0;
  for (int i = 0; i < 32; ++i) {
    const double e = lidar.beamElevation(i);
    if (e < 0.0 && 0.5 / std::sin(-e) <= 15.0) ++beams_on_floor;
  }
  EXPECT_EQ(beams_on_floor, 22);  // down to -2.67 deg; -1.33 deg reaches the floor at 21 m
  ASSERT_EQ(f.cloud.size(), static_cast<std::size_t>(beams_on_floor) * 1800u);
  for (const auto& p : f.cloud) {
    const auto ij = rayOf(lidar, p);
    const double expected = 0.5 / std::sin(-lidar.beamElevation(ij.first));
    ASSERT_NEAR(norm(p), expected, 1e-6 * expected);  // points are floats: 1e-6 relative
    ASSERT_NEAR((f.T_W_S * Vec3(p.x, p.y, p.z)).z(), ground, 1e-6 * expected);
  }
}

TEST(Lidar, PitchedFloorPointsLieOnTheFloor) {
  const World w = flatWorld();
  const HeightFieldRayCaster caster(w);
  Lidar::Params params;
  params.pitch_rad = 0.2;  // down: no fans, each ray walks alone
  const Lidar lidar(caster, params);
  Rng rng(1);
  const SensorFrame f = lidar.capture(Pose2(0.0, 0.0, 0.4), rng);
  int expected = 0;
  for (int j = 0; j < params.horizontal_samples; ++j)
    for (int i = 0; i < params.beams; ++i) {
      const double e = lidar.beamElevation(i), a = lidar.azimuth(j);
      const Vec3 d = f.T_W_S.linear() * Vec3(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
      if (d.z() < 0.0 && 0.5 / -d.z() >= 0.5 && 0.5 / -d.z() <= 15.0) ++expected;
    }
  EXPECT_EQ(static_cast<int>(f.cloud.size()), expected);
  for (const auto& p : f.cloud) ASSERT_NEAR((f.T_W_S * Vec3(p.x, p.y, p.z)).z(), 0.0, 2e-6 * norm(p));
}

TEST(Lidar, WallAtKnownDistanceInTheHorizontalBeam) {
  World w = flatWorld();
  for (int iy = 0; iy < w.sizeY(); ++iy)
    for (int ix = 400; ix < 404; ++ix) w.setCell(ix, iy, 0.0f, 2.0f);  // face at x = 4.0
  const HeightFieldRayCaster caster(w);
  Lidar::Params params;
  params.beams = 3;  // -10, 0, +10 deg: beam 1 is exactly level
  params.vertical_min_rad = -10.0 * kDeg;
  params.vertical_max_rad = 10.0 * kDeg;
  const Lidar lidar(caster, params);
  Rng rng(1);
  const SensorFrame f = lidar.capture(Pose2(0.0, 0.0, 0.0), rng);
  int level_hits = 0;
  for (const auto& p : f.cloud) {
    const auto ij = rayOf(lidar, p);
    if (ij.first != 1) continue;
    const double a = lidar.azimuth(ij.second);
    ASSERT_GT(std::cos(a), 0.0);  // nothing behind: the level beam only meets the wall ahead
    EXPECT_NEAR(norm(p), 4.0 / std::cos(a), 1e-6 * norm(p));
    EXPECT_NEAR(p.x, 4.0, 1e-6);
    EXPECT_NEAR(p.z, 0.0, 1e-6);
    ++level_hits;
  }
  // Level beam azimuths whose wall hit is within 15 m: |a| <= acos(4 / 15).
  int expected = 0;
  for (int j = 0; j < params.horizontal_samples; ++j)
    if (std::cos(lidar.azimuth(j)) * 15.0 >= 4.0) ++expected;
  EXPECT_EQ(level_hits, expected);
}

// Over a wall lower than the mount the floor behind it is seen beyond the wall's shadow; a wall taller
// than the mount hides all of it. (The low-wall experiment depends on this.)
TEST(Lidar, LowWallShowsTheFloorBehindTallWallHidesIt) {
  for (const float height : {0.3f, 1.0f}) {
    SCOPED_TRACE("wall height " + std::to_string(height));
    World w = flatWorld();
    for (int iy = 0; iy < w.sizeY(); ++iy)
      for (int ix = 380; ix < 382; ++ix) w.setCell(ix, iy, 0.0f, height);  // x in [3.0, 3.1)
    const HeightFieldRayCaster caster(w);
    const Lidar lidar(caster, {});
    Rng rng(1);
    const SensorFrame f = lidar.capture(Pose2(0.0, 0.0, 0.0), rng);
    const double shadow_end = height < 0.5f ? 3.1 * 0.5 / (0.5 - height) : 1e9;  // 7.75 m for 0.3 m
    int behind = 0;
    for (const auto& p : f.cloud) {
      const Vec3 q = f.T_W_S * Vec3(p.x, p.y, p.z);
      if (q.x() <= 3.1 + 1e-6) continue;
      EXPECT_NEAR(q.z(), 0.0, 1e-5);
      EXPECT_GE(q.x(), shadow_end - 1e-5);
      ++behind;
    }
    // Rays that clear the wall's back edge and meet the floor within range.
    int expected = 0;
    for (int j = 0; j < 1800; ++j)
      for (int i = 0; i < 32; ++i) {
        const double e = lidar.beamElevation(i), c = std::cos(lidar.azimuth(j));
        if (e >= 0.0 || c <= 0.0 || 0.5 / std::sin(-e) > 15.0) continue;
        const double floor_x = 0.5 / std::tan(-e) * c;
        if (floor_x > 3.1 && 0.5 + std::tan(e) * 3.1 / c > height) ++expected;
      }
    EXPECT_EQ(behind, expected);
    if (height < 0.5f) {
      EXPECT_GT(expected, 300);  // 439: the beam at -2.67 deg over a wide fan of azimuths
    } else {
      EXPECT_EQ(expected, 0);
    }
  }
}

TEST(Lidar, RangeNoiseMatchesItsStddev) {
  const World w = flatWorld();
  const HeightFieldRayCaster caster(w);
  Lidar::Params params;
  params.noise_stddev_m = 0.02;
  const Lidar lidar(caster, params);
  const std::uint64_t seed = 9;
  SCOPED_TRACE("seed " + std::to_string(seed));
  Rng rng(seed);
  const SensorFrame f = lidar.capture(Pose2(0.0, 0.0, 0.0), rng);
  ASSERT_EQ(f.cloud.size(), 22u * 1800u);  // the gate uses the true range: noise never adds or drops points
  double sum = 0.0, sum2 = 0.0;
  for (const auto& p : f.cloud) {
    const auto ij = rayOf(lidar, p);  // noise keeps the point on its ray
    const double e = norm(p) - 0.5 / std::sin(-lidar.beamElevation(ij.first));
    sum += e;
    sum2 += e * e;
  }
  const double n = static_cast<double>(f.cloud.size());
  const double mean = sum / n, stddev = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 3.0 * 0.02 / std::sqrt(n));
  EXPECT_NEAR(stddev, 0.02, 0.02 * 0.03);
}

// A level lidar casts one fan per azimuth; its points equal those of casting every ray on its own.
TEST(Lidar, FansAgreeWithSingleRayCasts) {
  const std::uint64_t seed = 3;
  SCOPED_TRACE("seed " + std::to_string(seed));
  Rng rng(seed);
  World w = flatWorld();
  for (int i = 0; i < 60; ++i)
    w.raiseRect(Vec2(rng.uniform(-15, 15), rng.uniform(-15, 15)), Vec2(rng.uniform(0.2, 2), rng.uniform(0.2, 2)),
                rng.uniform(-M_PI, M_PI), static_cast<float>(rng.uniform(0.1, 2.0)));
  const HeightFieldRayCaster caster(w);
  const Lidar lidar(caster, {});
  for (int k = 0; k < 3; ++k) {
    const Pose2 pose(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-M_PI, M_PI));
    Rng unused(1);
    const SensorFrame f = lidar.capture(pose, unused);
    std::size_t n = 0;
    for (int j = 0; j < 1800; ++j)
      for (int i = 0; i < 32; ++i) {
        const double e = lidar.beamElevation(i), a = lidar.azimuth(j);
        const Vec3 d_S(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
        const auto hit = caster.castRay(f.T_W_S.translation(), f.T_W_S.linear() * d_S, 15.0);
        if (!hit.hit || hit.range_m < 0.5) continue;
        ASSERT_LT(n, f.cloud.size());
        const auto& p = f.cloud[n++];
        ASSERT_NEAR((Vec3(p.x, p.y, p.z) - hit.range_m * d_S).norm(), 0.0, 1e-5) << "beam " << i << " azimuth " << j;
      }
    EXPECT_EQ(n, f.cloud.size());
  }
}

TEST(Lidar, RejectsBadParametersNamingThem) {
  const World w = flatWorld();
  const HeightFieldRayCaster caster(w);
  auto expectError = [&](Lidar::Params p, const std::string& key) {
    const std::string message = errorOf(p, caster);
    EXPECT_NE(message.find("Lidar: " + key), std::string::npos) << key << ": '" << message << "'";
  };
  Lidar::Params p;
  p.beams = 0;
  expectError(p, "beams");
  p = {};
  p.horizontal_samples = 0;
  expectError(p, "horizontal_samples");
  p = {};
  p.vertical_min_rad = -M_PI / 2;
  expectError(p, "vertical_min_rad");
  p = {};
  p.vertical_max_rad = 2.0;
  expectError(p, "vertical_max_rad");
  p = {};
  p.vertical_max_rad = p.vertical_min_rad;
  expectError(p, "vertical_max_rad");
  p = {};
  p.max_range_m = 0.2;
  expectError(p, "max_range_m");
  p = {};
  p.min_range_m = -0.1;
  expectError(p, "min_range_m");
  p = {};
  p.pitch_rad = -1.6;
  expectError(p, "pitch_rad");
  p = {};
  p.noise_stddev_m = -1.0;
  expectError(p, "noise_stddev_m");
  EXPECT_EQ(errorOf({}, caster), "");
  p = {};
  p.beams = 1;  // a single level beam is a 2D scanner
  p.vertical_min_rad = p.vertical_max_rad = 0.0;
  EXPECT_EQ(errorOf(p, caster), "");
}
