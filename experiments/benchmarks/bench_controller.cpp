// Local controller micro-benchmark (DESIGN 5.7): one compute() of PurePursuitController and of
// TrajectoryRolloutController on the sim profile's local map (5 m at 0.1 m, robot radius 0.27 m inflated).
//   bin/bench_controller [--benchmark_filter=...] [--benchmark_repetitions=20 --benchmark_report_aggregates_only]
// The map is frozen here (add a new one rather than change it): a wall across the window with a 1 m door, the robot
// 1.2 m south of the door. Cases (Arg): 0, the path straight ahead through the door (a forward command); 1, the
// path behind the robot (a turn on the spot: the rollout controller scores the rollouts of every heading).

#include <benchmark/benchmark.h>

#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Types.h"
#include "hitmap/map/Inflation.h"
#include "hitmap/map/OccupancyGrid.h"
#include "hitmap/planners/controller/PurePursuitController.h"
#include "hitmap/planners/controller/TrajectoryRolloutController.h"

using hitmap::Pose2;
using hitmap::Vec2;
using hitmap::map::CellClass;

namespace {

const hitmap::map::OccupancyGrid& benchMap() {
  static const hitmap::map::OccupancyGrid map = [] {
    hitmap::map::WindowGrid g;
    g.size = 50;
    g.resolution_m = 0.1;
    g.origin_O = Vec2(-2.5, -2.5);
    std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
    for (int iy = 0; iy < g.size; ++iy)
      for (int ix = 0; ix < g.size; ++ix) {
        const Vec2 c = g.cellCenter(ix, iy);
        if (c.y() > 1.2 && c.y() < 1.4 && (c.x() < -0.5 || c.x() > 0.5))
          classes[g.index(ix, iy)] = CellClass::NonTraversable;
      }
    hitmap::map::Inflation::Params ip;
    ip.robot_radius_m = 0.27;
    hitmap::map::Inflation inflation(ip);
    inflation.update(g, classes);
    hitmap::map::OccupancyGrid out;
    hitmap::map::makeOccupancyGrid(classes, inflation, out);
    return out;
  }();
  return map;
}

const Pose2 kRobot(0.0, 0.0, 1.5707963267948966);

std::vector<Vec2> benchPath(int which) {
  if (which == 0) return {{0.0, 0.0}, {0.0, 1.3}, {0.0, 2.3}};
  return {{0.0, 0.0}, {0.0, -2.0}};
}

void run(benchmark::State& state, const hitmap::planners::LocalController& controller) {
  const auto& map = benchMap();
  const std::vector<Vec2> path = benchPath(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(controller.compute(kRobot, path, map));
}

void BM_PurePursuit(benchmark::State& state) {
  const hitmap::planners::PurePursuitController c(hitmap::planners::PurePursuitController::Params{});
  run(state, c);
}
BENCHMARK(BM_PurePursuit)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_TrajectoryRollout(benchmark::State& state) {
  const hitmap::planners::TrajectoryRolloutController c(hitmap::planners::PurePursuitController::Params{},
                                                        hitmap::planners::TrajectoryRolloutController::Params{});
  run(state, c);
}
BENCHMARK(BM_TrajectoryRollout)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
