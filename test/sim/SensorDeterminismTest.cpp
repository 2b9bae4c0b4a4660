// Same seed, same frames: noisy sensors must reproduce their clouds bit for bit, so runs are reproducible.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "hitmap/sim/DepthCamera.h"
#include "hitmap/sim/Lidar.h"
#include "hitmap/world/HeightFieldRayCaster.h"

using hitmap::Pose2;
using hitmap::Rng;
using hitmap::Vec2;
using hitmap::sim::DepthCamera;
using hitmap::sim::Lidar;
using hitmap::sim::SensorFrame;
using hitmap::world::HeightFieldRayCaster;
using hitmap::world::World;

namespace {

World boxesWorld() {
  World w("boxes", "test", -10.0, -10.0, 400, 400, 0.05);
  w.raiseRect(Vec2(3.0, 0.5), Vec2(0.5, 2.0), 0.3, 1.0f);
  w.raiseDisc(Vec2(-2.0, 2.0), 0.4, 0.6f);
  w.raiseRect(Vec2(0.0, -3.0), Vec2(4.0, 0.2), 0.0, 0.09f);
  return w;
}

bool sameCloud(const SensorFrame& a, const SensorFrame& b) {
  return a.cloud.size() == b.cloud.size() &&
         std::memcmp(a.cloud.points.data(), b.cloud.points.data(), a.cloud.size() * sizeof(pcl::PointXYZ)) == 0;
}

template <typename Sensor>
void expectReproducible(const Sensor& sensor, std::uint64_t seed) {
  SCOPED_TRACE("seed " + std::to_string(seed));
  const Pose2 pose(0.3, -0.2, 0.4);
  Rng a(seed), b(seed), c(seed + 1);
  for (int frame = 0; frame < 3; ++frame) {
    const SensorFrame fa = sensor.capture(pose, a), fb = sensor.capture(pose, b), fc = sensor.capture(pose, c);
    ASSERT_GT(fa.cloud.size(), 100u);
    EXPECT_TRUE(sameCloud(fa, fb)) << "frame " << frame;
    EXPECT_FALSE(sameCloud(fa, fc)) << "frame " << frame << ": another seed gave the same noise";
  }
}

}  // namespace

TEST(SensorDeterminism, NoisyLidarFramesRepeatForTheSameSeed) {
  const World w = boxesWorld();
  const HeightFieldRayCaster caster(w);
  Lidar::Params p;
  p.noise_stddev_m = 0.02;
  expectReproducible(Lidar(caster, p), 42);
}

TEST(SensorDeterminism, NoisyDepthFramesRepeatForTheSameSeed) {
  const World w = boxesWorld();
  const HeightFieldRayCaster caster(w);
  DepthCamera::Params p;
  p.noise_a_m = 0.005;
  p.noise_b_per_m = 0.002;
  expectReproducible(DepthCamera(caster, p), 42);
}
