// Local elevation map micro-benchmark (DESIGN 5.3): LocalElevationMap::integrate() of recorded sensor frames.
//   bin/bench_local_map [--benchmark_filter=...] [--benchmark_repetitions=20 --benchmark_report_aggregates_only]
// Frames are captured once, outside the timed loops, in the frozen 60 x 70 m world of bench_raycast (same
// seed and construction; do not change it, add a new scene instead), at 8 spots x 8 small moves each, and
// replayed in order: per iteration one moveTo() + integrate(), on one thread.
//   Depth: 160 x 120 depth camera (paper's sim camera, 5 m) into the 5 m / 0.1 m window (sim config).
//   Lidar: 32 x 1800 lidar (15 m) into the 15 m / 0.2 m window (real-world-like config).

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "hitmap/common/Rng.h"
#include "hitmap/map/LocalElevationMap.h"
#include "hitmap/sim/DepthCamera.h"
#include "hitmap/sim/Lidar.h"
#include "hitmap/world/HeightFieldRayCaster.h"
#include "BenchWorld.h"
#include "hitmap/world/World.h"

using hitmap::Pose2;
using hitmap::Rng;
using hitmap::Vec2;
using hitmap::map::LocalElevationMap;
using hitmap::sim::SensorFrame;
using hitmap::world::HeightFieldRayCaster;
using hitmap::world::World;

namespace {

constexpr std::uint64_t kSeed = 1234567;

// A robot drives 8 short steps (5 cm, 0.1 rad) from each spot; the spots are cleared to a 0.6 m disc.
std::vector<Pose2> poses() {
  std::vector<Pose2> out;
  for (const Pose2& s : hitmap::bench::benchSpots())
    for (int k = 0; k < 8; ++k)
      out.emplace_back(s.x + 0.05 * k * std::cos(s.yaw), s.y + 0.05 * k * std::sin(s.yaw), s.yaw + 0.1 * k);
  return out;
}

struct Recorded {
  std::vector<Pose2> poses;
  std::vector<SensorFrame> depth, lidar;
  double depth_points = 0.0, lidar_points = 0.0;  // per frame
};

const Recorded& recorded() {
  static const Recorded r = [] {
    World world = hitmap::bench::buildBenchWorld("bench_local_map");
    hitmap::bench::clearSpots(world, hitmap::bench::benchSpots());
    const HeightFieldRayCaster caster(world);
    const hitmap::sim::DepthCamera camera(caster, hitmap::sim::DepthCamera::Params());
    const hitmap::sim::Lidar lidar(caster, hitmap::sim::Lidar::Params());
    Recorded out;
    out.poses = poses();
    Rng rng(kSeed);
    for (const Pose2& p : out.poses) {
      out.depth.push_back(camera.capture(p, rng));
      out.lidar.push_back(lidar.capture(p, rng));
      out.depth_points += static_cast<double>(out.depth.back().cloud.size()) / static_cast<double>(out.poses.size());
      out.lidar_points += static_cast<double>(out.lidar.back().cloud.size()) / static_cast<double>(out.poses.size());
    }
    return out;
  }();
  return r;
}

void runIntegrate(benchmark::State& state, const std::vector<SensorFrame>& frames, double size_m,
                  double resolution_m, double points_per_frame) {
  const Recorded& r = recorded();
  LocalElevationMap::Params params;
  params.size_m = size_m;
  params.resolution_m = resolution_m;
  LocalElevationMap map(params);
  std::size_t k = 0;
  std::size_t written = 0;
  for (auto _ : state) {
    const Pose2& p = r.poses[k];
    map.moveTo(p.translation());
    const auto stats = map.integrate(frames[k].cloud, frames[k].T_W_S, 0.0);
    written += stats.written();
    benchmark::DoNotOptimize(written);
    k = (k + 1) % frames.size();
  }
  state.counters["points"] = points_per_frame;
  state.counters["Mpoints/s"] =
      benchmark::Counter(points_per_frame * static_cast<double>(state.iterations()) / 1e6, benchmark::Counter::kIsRate);
  state.counters["map_bytes"] = static_cast<double>(map.memoryBytes());
}

void BM_IntegrateDepth160x120_5m_0p1(benchmark::State& state) {
  const Recorded& r = recorded();
  runIntegrate(state, r.depth, 5.0, 0.1, r.depth_points);
}
BENCHMARK(BM_IntegrateDepth160x120_5m_0p1)->Unit(benchmark::kMicrosecond);

void BM_IntegrateLidar32x1800_15m_0p2(benchmark::State& state) {
  const Recorded& r = recorded();
  runIntegrate(state, r.lidar, 15.0, 0.2, r.lidar_points);
}
BENCHMARK(BM_IntegrateLidar32x1800_15m_0p2)->Unit(benchmark::kMicrosecond);

// The copy-out the per-frame layers start from.
void BM_Unroll(benchmark::State& state) {
  const Recorded& r = recorded();
  LocalElevationMap::Params params;
  params.size_m = state.range(0) == 0 ? 5.0 : 15.0;
  params.resolution_m = state.range(0) == 0 ? 0.1 : 0.2;
  LocalElevationMap map(params);
  map.moveTo(r.poses[0].translation());
  const SensorFrame& f = (state.range(0) == 0 ? r.depth : r.lidar)[0];
  map.integrate(f.cloud, f.T_W_S, 0.0);
  std::vector<float> h, v;
  for (auto _ : state) {
    map.unroll(h, v);
    benchmark::DoNotOptimize(h.data());
  }
}
BENCHMARK(BM_Unroll)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
