// One frame of local mapping (issue 3 speed targets): LocalMapper::update (integrate + traversability +
// inflation + frontiers) against OctoMap's insertPointCloud of the same recorded frames, on one thread.
//   bin/bench_mapping_frame [--benchmark_filter=...] [--benchmark_repetitions=10 --benchmark_report_aggregates_only]
// Frames are recorded once, outside the timed loops, in the frozen world of BenchWorld.h: from each of its
// 8 spots a seeded random walk of 25 frames (0.5 s apart) that turns on the spot when the arc ahead would
// collide. Replayed in order, cycling.
//   Sim:  160 x 120 depth camera (5 m) into the 5 m / 0.1 m window (target <= 1 ms).
//   Real: 32 x 1800 lidar (15 m) into the 15 m / 0.2 m window (target <= 4 ms).
// OctoMap gets the cloud already in W (converted outside the timing) and the sensor origin, at the window's
// resolution and the farthest range a hit can have; its tree keeps growing over the iterations, as a
// global map does (the CLI's `hitmap mapping-bench` reports the single-pass numbers).

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <vector>

#include "BenchWorld.h"
#include "hitmap/common/Rng.h"
#include "hitmap/hitmap/LocalMapper.h"
#include "hitmap/sim/DepthCamera.h"
#include "hitmap/sim/DiffDriveRobot.h"
#include "hitmap/sim/Lidar.h"
#include "hitmap/world/HeightFieldRayCaster.h"

using hitmap::Pose2;
using hitmap::Rng;
using hitmap::Vec3;
using hitmap::sim::SensorFrame;

namespace {

constexpr int kFramesPerSpot = 25;
constexpr double kPeriodS = 0.5, kLookaheadS = 1.5;

bool arcCollides(const hitmap::sim::DiffDriveRobot& robot, double v, double w) {
  const Pose2& s = robot.pose();
  const int steps = std::max(1, static_cast<int>(std::ceil(v * kLookaheadS / 0.02)));
  for (int i = 1; i <= steps; ++i) {
    const double t = kLookaheadS * i / steps, yaw = s.yaw + w * t;
    Pose2 p = s;
    if (std::abs(w) < 1e-9) {
      p.x += v * t * std::cos(s.yaw);
      p.y += v * t * std::sin(s.yaw);
    } else {
      p.x += v / w * (std::sin(yaw) - std::sin(s.yaw));
      p.y -= v / w * (std::cos(yaw) - std::cos(s.yaw));
    }
    if (robot.collidesAt(p)) return true;
  }
  return false;
}

struct Recorded {
  std::vector<Pose2> poses;
  std::vector<SensorFrame> depth, lidar;
  std::vector<octomap::Pointcloud> depth_W, lidar_W;  // the same clouds in W, for OctoMap
  double depth_points = 0.0, lidar_points = 0.0;       // per frame
};

octomap::Pointcloud inWorld(const SensorFrame& f) {
  octomap::Pointcloud out;
  out.reserve(f.cloud.size());
  for (const auto& p : f.cloud.points) {
    const Vec3 w = f.T_W_S * Vec3(p.x, p.y, p.z);
    out.push_back(static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z()));
  }
  return out;
}

const Recorded& recorded() {
  static const Recorded r = [] {
    auto world = hitmap::bench::buildBenchWorld("bench_mapping_frame");
    const auto spots = hitmap::bench::benchSpots();
    hitmap::bench::clearSpots(world, spots);
    const hitmap::world::HeightFieldRayCaster caster(world);
    const hitmap::sim::DepthCamera camera(caster, hitmap::sim::DepthCamera::Params());
    const hitmap::sim::Lidar lidar(caster, hitmap::sim::Lidar::Params());
    Recorded out;
    Rng walk(hitmap::bench::kBenchSeed), noise(Rng::derive(hitmap::bench::kBenchSeed, 1));
    for (const Pose2& spot : spots) {
      hitmap::sim::DiffDriveRobot robot(world, spot, hitmap::sim::DiffDriveRobot::Params());
      const double v_max = robot.params().max_linear_mps, w_max = robot.params().max_angular_rps;
      for (int k = 0; k < kFramesPerSpot; ++k) {
        if (k > 0) {
          double v = walk.uniform(0.5 * v_max, v_max), w = walk.uniform(-0.5 * w_max, 0.5 * w_max);
          if (arcCollides(robot, v, w)) v = 0.0, w = w_max;
          robot.move(v, w, kPeriodS);
        }
        out.poses.push_back(robot.pose());
        out.depth.push_back(camera.capture(robot.pose(), noise));
        out.lidar.push_back(lidar.capture(robot.pose(), noise));
        out.depth_W.push_back(inWorld(out.depth.back()));
        out.lidar_W.push_back(inWorld(out.lidar.back()));
        out.depth_points += static_cast<double>(out.depth.back().cloud.size());
        out.lidar_points += static_cast<double>(out.lidar.back().cloud.size());
      }
    }
    out.depth_points /= static_cast<double>(out.poses.size());
    out.lidar_points /= static_cast<double>(out.poses.size());
    return out;
  }();
  return r;
}

hitmap::LocalMapper::Params mapperParams(bool real) {
  hitmap::LocalMapper::Params p;
  p.elevation.size_m = real ? 15.0 : 5.0;
  p.elevation.resolution_m = real ? 0.2 : 0.1;
  return p;
}

void runLocalMapping(benchmark::State& state, bool real) {
  const Recorded& r = recorded();
  const std::vector<SensorFrame>& frames = real ? r.lidar : r.depth;
  hitmap::LocalMapper mapper(mapperParams(real));
  double integrate = 0, trav = 0, infl = 0, front = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    // Ground is flat at z = 0 in the bench world: the base height is 0.
    const auto t = mapper.update(frames[k].cloud, frames[k].T_W_S, r.poses[k], 0.0);
    integrate += t.integrate_ms, trav += t.traversability_ms, infl += t.inflation_ms, front += t.frontiers_ms;
    benchmark::DoNotOptimize(mapper.frontiers().frontier_count);
    k = (k + 1) % frames.size();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["points"] = real ? r.lidar_points : r.depth_points;
  state.counters["integrate_ms"] = integrate / n;
  state.counters["traversability_ms"] = trav / n;
  state.counters["inflation_ms"] = infl / n;
  state.counters["frontiers_ms"] = front / n;
  state.counters["map_bytes"] = static_cast<double>(mapper.memoryBytes());
}

void runOctomap(benchmark::State& state, bool real) {
  const Recorded& r = recorded();
  const std::vector<SensorFrame>& frames = real ? r.lidar : r.depth;
  const std::vector<octomap::Pointcloud>& clouds = real ? r.lidar_W : r.depth_W;
  double max_range = 15.0;
  if (!real) {  // a camera clips depth: its corner ray reaches farther than max_range_m
    const hitmap::sim::DepthCamera::Params c;
    const double ty = std::tan(c.hfov_rad / 2), tz = std::tan(c.vfov_rad / 2);
    max_range = c.max_range_m * std::sqrt(1.0 + ty * ty + tz * tz);
  }
  octomap::OcTree tree(mapperParams(real).elevation.resolution_m);
  std::size_t k = 0;
  for (auto _ : state) {
    const Vec3 o = frames[k].T_W_S.translation();
    tree.insertPointCloud(clouds[k], octomap::point3d(static_cast<float>(o.x()), static_cast<float>(o.y()),
                                                      static_cast<float>(o.z())),
                          max_range);
    k = (k + 1) % frames.size();
  }
  state.counters["points"] = real ? r.lidar_points : r.depth_points;
  state.counters["map_bytes"] = static_cast<double>(tree.memoryUsage());
  state.counters["leaves"] = static_cast<double>(tree.getNumLeafNodes());
}

void BM_LocalMappingFrameSimDepth160x120_5m_0p1(benchmark::State& s) { runLocalMapping(s, false); }
void BM_LocalMappingFrameRealLidar32x1800_15m_0p2(benchmark::State& s) { runLocalMapping(s, true); }
void BM_OctomapInsertSimDepth160x120_0p1(benchmark::State& s) { runOctomap(s, false); }
void BM_OctomapInsertRealLidar32x1800_0p2(benchmark::State& s) { runOctomap(s, true); }

}  // namespace

BENCHMARK(BM_LocalMappingFrameSimDepth160x120_5m_0p1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LocalMappingFrameRealLidar32x1800_15m_0p2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OctomapInsertSimDepth160x120_0p1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OctomapInsertRealLidar32x1800_0p2)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
