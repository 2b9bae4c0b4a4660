// One frame of the whole HiTMap representation (issue 4): HiTMap::update (local mapping, occupancy, roadmap,
// submaps and topology) and the local-area merge a planner asks for, on one thread.
//   bin/bench_hitmap_frame [--benchmark_repetitions=5 --benchmark_report_aggregates_only=true]
// Frames are recorded once, outside the timing, along the streets round the south-west block of scene:campus
// (0.13 m apart: 0.26 m/s at 0.5 s frames), no drift. The timed loop replays them in order; at the end of the
// route the map starts again, outside the timing. Counters: per-stage means and the bytes of the last frame.
//   Sim:  160 x 120 depth camera, 5 m / 0.1 m window, 0.3 m lattice, 5 m submaps.
//   Real: 32 x 1800 lidar, 15 m / 0.2 m window, 0.8 m lattice, 10 m submaps.

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "BenchRoutes.h"
#include "hitmap/common/Rng.h"
#include "hitmap/common/Timer.h"
#include "hitmap/hitmap/HiTMap.h"
#include "hitmap/sim/DepthCamera.h"
#include "hitmap/sim/Lidar.h"
#include "hitmap/world/HeightFieldRayCaster.h"
#include "hitmap/world/WorldLoader.h"

using hitmap::Pose2;
using hitmap::Vec2;

namespace {

struct Route {
  std::vector<Pose2> poses;
  std::vector<hitmap::sim::SensorFrame> frames;
  std::vector<double> base_z;
};

const Route& route(bool real) {
  static const auto record = [](bool lidar) {
    static const hitmap::world::World world = hitmap::world::loadWorld("scene:campus");
    static const hitmap::world::HeightFieldRayCaster caster(world);
    Route r;
    r.poses = hitmap::bench::posesAlongLegs(hitmap::bench::campusBlockLoop(), 0.13, lidar ? 300 : 600);
    hitmap::Rng rng(1);
    const hitmap::sim::DepthCamera camera(caster, hitmap::sim::DepthCamera::Params());
    const hitmap::sim::Lidar sensor(caster, hitmap::sim::Lidar::Params());
    for (const Pose2& p : r.poses) {
      r.frames.push_back(lidar ? sensor.capture(p, rng) : camera.capture(p, rng));
      r.base_z.push_back(world.groundHeight(p.x, p.y));
    }
    return r;
  };
  static const Route sim = record(false), lidar = record(true);
  return real ? lidar : sim;
}

hitmap::HiTMap::Params params(bool real) {
  hitmap::HiTMap::Params p;
  p.mapper.elevation.size_m = real ? 15.0 : 5.0;
  p.mapper.elevation.resolution_m = real ? 0.2 : 0.1;
  if (real) p.mapper.frontiers.start_search_radius_m = 1.0;
  p.roadmap.sample_interval_m = real ? 0.8 : 0.3;
  p.topology.submap_interval_m = real ? 10.0 : 5.0;
  return p;
}

void runHiTMapFrame(benchmark::State& state, bool real) {
  const Route& r = route(real);
  auto map = std::make_unique<hitmap::HiTMap>(params(real));
  double local = 0, occupancy = 0, roadmap = 0, topology = 0, area = 0;
  std::size_t k = 0, frames = 0;
  for (auto _ : state) {
    if (k == r.poses.size()) {
      state.PauseTiming();
      map = std::make_unique<hitmap::HiTMap>(params(real));
      k = 0;
      state.ResumeTiming();
    }
    const auto& f = map->update(r.frames[k].cloud, r.frames[k].T_W_S, r.poses[k], r.base_z[k]);
    const hitmap::Timer t;
    benchmark::DoNotOptimize(map->localArea().nodes().size());
    area += t.elapsedMs();
    local += f.local.total_ms;
    occupancy += f.occupancy_ms;
    roadmap += f.roadmap_ms;
    topology += f.topology_ms;
    ++k;
    ++frames;
  }
  const double n = static_cast<double>(frames);
  state.counters["local_ms"] = local / n;
  state.counters["occupancy_ms"] = occupancy / n;
  state.counters["roadmap_ms"] = roadmap / n;
  state.counters["topology_ms"] = topology / n;
  state.counters["local_area_ms"] = area / n;
  const auto m = map->memory();
  state.counters["active_bytes"] = static_cast<double>(m.active());
  state.counters["stored_bytes"] = static_cast<double>(m.topology);
}

void BM_HiTMapFrameSimDepth(benchmark::State& s) { runHiTMapFrame(s, false); }
void BM_HiTMapFrameRealLidar(benchmark::State& s) { runHiTMapFrame(s, true); }
BENCHMARK(BM_HiTMapFrameSimDepth)->Unit(benchmark::kMicrosecond)->Iterations(600);
BENCHMARK(BM_HiTMapFrameRealLidar)->Unit(benchmark::kMicrosecond)->Iterations(300);

}  // namespace

BENCHMARK_MAIN();
