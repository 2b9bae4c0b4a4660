// Ray casting micro-benchmark (DESIGN 5.2): sensor frames in a frozen 60 x 70 m world.
//   bin/bench_raycast [--benchmark_filter=...]
// Reports ms per frame, cycling over fixed poses, on one thread. The world is built here from a fixed seed
// so that numbers stay comparable across commits; do not change it (add a new scene instead).

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "BenchWorld.h"
#include "hitmap/common/Rng.h"
#include "hitmap/sim/DepthCamera.h"
#include "hitmap/sim/Lidar.h"
#include "hitmap/world/HeightFieldRayCaster.h"
#include "hitmap/world/World.h"

using hitmap::Pose2;
using hitmap::Rng;
using hitmap::Vec2;
using hitmap::Vec3;
using hitmap::world::HeightFieldRayCaster;
using hitmap::world::World;

namespace {

constexpr std::uint64_t kSeed = hitmap::bench::kBenchSeed;

World buildWorld() { return hitmap::bench::buildBenchWorld("bench_raycast"); }

std::vector<Pose2> poses() { return hitmap::bench::benchSpots(); }

// The frozen scene with the robot's spots cleared (a robot stands on free floor).
struct Scene {
  World world = buildWorld();
  std::vector<Pose2> spots = poses();
  std::unique_ptr<HeightFieldRayCaster> caster;
  Scene() {
    hitmap::bench::clearSpots(world, spots, 0.6);
    caster = std::make_unique<HeightFieldRayCaster>(world);
  }
};

Scene& scene() {
  static Scene s;  // built once, outside the timed loops
  return s;
}

// Ray directions of the default sensors in S, and the sensor poses, for the per-ray benchmarks.
std::vector<Vec3> lidarRays(const hitmap::sim::Lidar& lidar) {
  std::vector<Vec3> rays;
  const auto& p = lidar.params();
  for (int j = 0; j < p.horizontal_samples; ++j)
    for (int i = 0; i < p.beams; ++i) {
      const double e = lidar.beamElevation(i), a = lidar.azimuth(j);
      rays.emplace_back(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    }
  return rays;
}

std::vector<Vec3> cameraRays(const hitmap::sim::DepthCamera& camera) {
  std::vector<Vec3> rays;
  for (int v = 0; v < camera.params().height; ++v)
    for (int u = 0; u < camera.params().width; ++u) rays.push_back(camera.pixelRay(u, v));
  return rays;
}

template <typename Sensor>
void runSensor(benchmark::State& state, const typename Sensor::Params& params) {
  Scene& s = scene();
  const Sensor sensor(*s.caster, params);
  Rng rng(kSeed);
  hitmap::sim::SensorFrame frame;
  std::size_t k = 0, points = 0, frames = 0;
  for (auto _ : state) {
    sensor.capture(s.spots[k++ % s.spots.size()], rng, frame);
    points += frame.cloud.size();
    ++frames;
    benchmark::DoNotOptimize(frame.cloud.points.data());
  }
  state.counters["points"] = static_cast<double>(points) / static_cast<double>(frames);
}

// Every ray of a frame on its own through `cast` (HeightFieldRayCaster::castRay or World::castRay).
template <typename Sensor, typename Cast>
void runPerRay(benchmark::State& state, const typename Sensor::Params& params, double range_scale_max,
               std::vector<Vec3> (*rays_of)(const Sensor&), Cast cast) {
  Scene& s = scene();
  const Sensor sensor(*s.caster, params);
  const std::vector<Vec3> rays = rays_of(sensor);
  std::size_t k = 0, hits = 0, frames = 0;
  for (auto _ : state) {
    const hitmap::Iso3 T_W_S = sensor.sensorPose(s.spots[k++ % s.spots.size()]);
    for (const Vec3& r : rays) {
      // Lidar rays are unit (range = max range); camera rays have unit depth (range = max depth * |r|).
      const double range = range_scale_max * r.norm();
      hits += cast(T_W_S.translation(), T_W_S.linear() * r, range).hit;
    }
    ++frames;
  }
  state.counters["hits"] = static_cast<double>(hits) / static_cast<double>(frames);
}

void BM_LidarFrame(benchmark::State& state) { runSensor<hitmap::sim::Lidar>(state, {}); }

void BM_LidarFrameNoisy(benchmark::State& state) {
  hitmap::sim::Lidar::Params p;
  p.noise_stddev_m = 0.02;
  runSensor<hitmap::sim::Lidar>(state, p);
}

void BM_LidarFramePitched(benchmark::State& state) {  // no fans: every ray walks on its own
  hitmap::sim::Lidar::Params p;
  p.pitch_rad = 0.1;
  runSensor<hitmap::sim::Lidar>(state, p);
}

void BM_LidarRaysCaster(benchmark::State& state) {
  runPerRay<hitmap::sim::Lidar>(state, {}, 15.0, &lidarRays, [](const Vec3& o, const Vec3& d, double r) {
    return scene().caster->castRay(o, d, r);
  });
}

void BM_LidarRaysWorld(benchmark::State& state) {
  runPerRay<hitmap::sim::Lidar>(state, {}, 15.0, &lidarRays, [](const Vec3& o, const Vec3& d, double r) {
    return scene().world.castRay(o, d, r);
  });
}

void BM_DepthFrame(benchmark::State& state) { runSensor<hitmap::sim::DepthCamera>(state, {}); }

void BM_DepthFrameNoisy(benchmark::State& state) {
  hitmap::sim::DepthCamera::Params p;
  p.noise_a_m = 0.005;
  p.noise_b_per_m = 0.002;
  runSensor<hitmap::sim::DepthCamera>(state, p);
}

void BM_DepthFramePitched(benchmark::State& state) {
  hitmap::sim::DepthCamera::Params p;
  p.pitch_rad = 0.2;
  runSensor<hitmap::sim::DepthCamera>(state, p);
}

void BM_DepthRaysCaster(benchmark::State& state) {
  runPerRay<hitmap::sim::DepthCamera>(state, {}, 5.0, &cameraRays, [](const Vec3& o, const Vec3& d, double r) {
    return scene().caster->castRay(o, d, r);
  });
}

void BM_DepthRaysWorld(benchmark::State& state) {
  runPerRay<hitmap::sim::DepthCamera>(state, {}, 5.0, &cameraRays, [](const Vec3& o, const Vec3& d, double r) {
    return scene().world.castRay(o, d, r);
  });
}

void BM_BuildCaster(benchmark::State& state) {
  const World& w = scene().world;
  for (auto _ : state) {
    const HeightFieldRayCaster caster(w);
    benchmark::DoNotOptimize(caster.levels());
  }
}

}  // namespace

BENCHMARK(BM_LidarFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LidarFrameNoisy)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LidarFramePitched)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LidarRaysCaster)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LidarRaysWorld)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DepthFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DepthFrameNoisy)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DepthFramePitched)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DepthRaysCaster)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DepthRaysWorld)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildCaster)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
