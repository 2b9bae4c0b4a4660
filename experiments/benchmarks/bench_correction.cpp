// The cost of a loop correction (issue 4): HiTMap moves submap anchors (a pose-graph solve), the GEM-like
// GlobalElevationMap re-fuses every stored observation at the corrected anchors. Both after the same drifted
// run, on one thread.
//   bin/bench_correction [--benchmark_repetitions=5 --benchmark_report_aggregates_only=true]
// The run (recorded once, outside the timing): the real-world-like configuration (32 x 1800 lidar, 15 m /
// 0.2 m window, 10 m submaps) twice round the south-west block of scene:campus and once round the next one,
// 0.25 m between frames, odometry drifting (0.01 m/sqrt(m), 0.0015 rad/m heading bias), place recognition
// within 5 m. HiTMap handles its loop candidates as it goes; the global map gets the same frames and a submap
// whenever HiTMap starts one, anchored at the same odometry pose.
//   BM_HiTMapLastCorrection: the run's last correction as it happened (warm start, its new loop).
//   BM_HiTMapCorrection: the pose graph of the run solved from the odometry anchors (the whole correction).
//   BM_GlobalElevationMapCorrection: applyCorrection() with the anchors that solve gives.

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <vector>

#include "BenchRoutes.h"
#include "hitmap/common/Rng.h"
#include "hitmap/hitmap/HiTMap.h"
#include "hitmap/map/GlobalElevationMap.h"
#include "hitmap/sim/Lidar.h"
#include "hitmap/sim/OdometryDrift.h"
#include "hitmap/sim/PlaceRecognizer.h"
#include "hitmap/world/HeightFieldRayCaster.h"
#include "hitmap/world/WorldLoader.h"

using hitmap::Pose2;
using hitmap::Vec2;

namespace {

struct Run {
  std::unique_ptr<hitmap::HiTMap> hitmap;
  // The pose graph just before the run's last correction, and that correction's loop edge.
  std::unique_ptr<hitmap::topology::PoseGraph> before_last;
  hitmap::topology::PoseGraph::Edge last_loop;
  std::unique_ptr<hitmap::map::GlobalElevationMap> gem;
  std::map<int, Pose2> odometry_anchors, corrected_anchors;  // T_O_M per submap
  std::size_t frames = 0, loops = 0;
};

const Run& run() {
  static const Run r = [] {
    Run out;
    const hitmap::world::World world = hitmap::world::loadWorld("scene:campus");
    const hitmap::world::HeightFieldRayCaster caster(world);
    const hitmap::sim::Lidar lidar(caster, hitmap::sim::Lidar::Params());
    std::vector<Vec2> legs = hitmap::bench::campusBlockLoop();
    const auto loop1 = hitmap::bench::campusBlockLoop();
    legs.insert(legs.end(), loop1.begin() + 1, loop1.end());
    for (const Vec2& p : std::vector<Vec2>{{20.6, 2.3}, {39.5, 2.3}, {39.5, 22.6}, {20.6, 22.6}, {20.6, 2.3}})
      legs.push_back(p);
    const std::vector<Pose2> poses = hitmap::bench::posesAlongLegs(legs, 0.25);

    hitmap::HiTMap::Params p;
    p.mapper.elevation.size_m = 15.0;
    p.mapper.elevation.resolution_m = 0.2;
    p.mapper.frontiers.start_search_radius_m = 1.0;
    p.roadmap.sample_interval_m = 0.8;
    p.topology.submap_interval_m = 10.0;
    out.hitmap = std::make_unique<hitmap::HiTMap>(p);
    out.gem = std::make_unique<hitmap::map::GlobalElevationMap>(
        hitmap::map::GlobalElevationMap::Params::fromLocal(p.mapper.elevation));
    hitmap::sim::OdometryDrift::Params drift;
    drift.trans_noise_per_m = 0.01;
    drift.yaw_bias_per_m = 0.0015;
    hitmap::sim::OdometryDrift odom(drift, 8, poses.front());
    hitmap::sim::PlaceRecognizer::Params pr;
    pr.exclude_recent = 3;
    hitmap::sim::PlaceRecognizer recognizer(pr, 9);
    hitmap::Rng rng(7);
    hitmap::sim::SensorFrame frame;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const Pose2& T_W_B = poses[i];
      const Pose2 T_O_B = i == 0 ? odom.estimate() : odom.update(poses[i - 1].inverse() * T_W_B);
      lidar.capture(T_W_B, rng, frame);
      const hitmap::Iso3 T_O_S = (T_O_B * T_W_B.inverse()).toIso3(0.0) * frame.T_W_S;
      std::optional<hitmap::LoopCandidate> candidate;
      if (out.hitmap->currentSubmap() >= 0)
        if (auto c = recognizer.query(out.hitmap->currentSubmap(), T_W_B)) candidate = hitmap::LoopCandidate{c->submap_id, c->T_K_B};
      const double base = world.groundHeight(T_W_B.x, T_W_B.y);
      hitmap::topology::PoseGraph before = out.hitmap->topology().poseGraph();
      const auto& f = out.hitmap->update(frame.cloud, T_O_S, T_O_B, base, candidate);
      if (f.correction && !f.new_submap) {  // (a submap started in the same frame would need its anchor too)
        out.before_last = std::make_unique<hitmap::topology::PoseGraph>(before);
        out.last_loop = out.hitmap->topology().poseGraph().edges().back();
      }
      if (f.new_submap) {
        recognizer.addKeyframe(f.submap_id, T_W_B);
        out.gem->beginSubmap(f.submap_id, T_O_B);
        out.odometry_anchors[f.submap_id] = T_O_B;
      }
      out.loops += f.loop.has_value();
      out.gem->integrate(frame.cloud, T_O_S, base);
    }
    out.frames = poses.size();
    const auto& t = out.hitmap->topology();
    for (std::size_t s = 0; s < t.submapCount(); ++s)
      out.corrected_anchors[static_cast<int>(s)] = t.anchorEstimate(static_cast<int>(s));
    return out;
  }();
  return r;
}

// The run's last correction as it happened: the graph before it, its new loop, a warm-started solve.
void BM_HiTMapLastCorrection(benchmark::State& state) {
  const Run& r = run();
  hitmap::topology::PoseGraph graph = *r.before_last;
  hitmap::topology::PoseGraph::Summary summary;
  for (auto _ : state) {
    state.PauseTiming();
    graph = *r.before_last;
    graph.addLoop(r.last_loop.from, r.last_loop.to, r.last_loop.T_from_to, r.last_loop.sigma_scale);
    state.ResumeTiming();
    summary = graph.optimize();
    benchmark::DoNotOptimize(summary);
  }
  state.counters["submaps"] = static_cast<double>(graph.anchorCount());
  state.counters["iterations"] = summary.iterations;
}

// The whole correction: every anchor from odometry.
void BM_HiTMapCorrection(benchmark::State& state) {
  const Run& r = run();
  const hitmap::topology::PoseGraph& solved = r.hitmap->topology().poseGraph();
  hitmap::topology::PoseGraph graph = solved;
  hitmap::topology::PoseGraph::Summary summary;
  for (auto _ : state) {
    state.PauseTiming();
    graph = solved;
    for (const auto& [id, T_O_M] : r.odometry_anchors) graph.setAnchor(id, T_O_M);
    state.ResumeTiming();
    summary = graph.optimize();
    benchmark::DoNotOptimize(summary);
  }
  state.counters["submaps"] = static_cast<double>(graph.anchorCount());
  state.counters["loop_edges"] = static_cast<double>(graph.loopCount());
  state.counters["iterations"] = summary.iterations;
  state.counters["frames"] = static_cast<double>(r.frames);
  state.counters["stored_bytes"] = static_cast<double>(r.hitmap->memory().topology);
}

void BM_GlobalElevationMapCorrection(benchmark::State& state) {
  const Run& r = run();
  // Each iteration moves every anchor: to the corrected poses, then back, and so on.
  bool corrected = false;
  hitmap::map::CorrectionStats stats;
  for (auto _ : state) {
    corrected = !corrected;
    stats = r.gem->applyCorrection(corrected ? r.corrected_anchors : r.odometry_anchors);
    benchmark::DoNotOptimize(stats);
  }
  state.counters["observations"] = static_cast<double>(stats.observations);
  state.counters["points"] = static_cast<double>(stats.points);
  state.counters["bytes"] = static_cast<double>(r.gem->memoryBytes());
}

BENCHMARK(BM_HiTMapLastCorrection)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HiTMapCorrection)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GlobalElevationMapCorrection)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
