// Validity checking micro-benchmark (DESIGN 5.6, 7): GridValidityChecker vs FclValidityChecker, their motion
// validators, map::segmentIsFree, and building the FCL tree.
//   bin/bench_validity [--benchmark_filter=...] [--benchmark_repetitions=20 --benchmark_report_aggregates_only]
// The map is the real-world-like local window (15 m at 0.2 m, robot radius 0.2 m), frozen here (do not change
// it, add a new map instead): two walls with doors, pillars and boxes from a fixed seed, Unknown beyond 7 m of
// the centre (the window's corners, as a 15 m lidar leaves them) and in the shadow behind one wall. Queries are
// 4096 states uniform over the window and 4096 motions from uniform starts, in a uniform direction, of the
// roadmap's edge length (0.8 m, Arg 0) or up to 3 m (Arg 1); all through the SpaceInformation, as a planner calls
// them, strict (not optimistic).

#include <benchmark/benchmark.h>

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "hitmap/common/Rng.h"
#include "hitmap/map/Inflation.h"
#include "hitmap/map/OccupancyGrid.h"
#include "hitmap/state_spaces/FclValidityChecker.h"
#include "hitmap/state_spaces/LocalMapSpace.h"

namespace ob = ompl::base;
using hitmap::Rng;
using hitmap::Vec2;
using hitmap::map::CellClass;
using hitmap::map::OccupancyGrid;
using hitmap::map::WindowGrid;
using hitmap::state_spaces::LocalMapSpaceOptions;

namespace {

constexpr std::uint64_t kSeed = 1234567;
constexpr int kQueries = 4096;

std::shared_ptr<const OccupancyGrid> benchMap() {
  static const std::shared_ptr<const OccupancyGrid> map = [] {
    WindowGrid g;
    g.size = 75;
    g.resolution_m = 0.2;
    g.origin_O = Vec2(-7.5, -7.5);
    std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
    const auto cellAt = [&](const Vec2& p, CellClass c) {
      int ix = 0, iy = 0;
      if (g.cellOf(p, ix, iy)) classes[g.index(ix, iy)] = c;
    };
    Rng rng(kSeed);
    // Unknown first (range and shadow), obstacles over it.
    for (int iy = 0; iy < g.size; ++iy)
      for (int ix = 0; ix < g.size; ++ix) {
        const Vec2 c = g.cellCenter(ix, iy);
        if (c.norm() > 7.0 || (c.x() > 3.2 && std::abs(c.y() + 2.0) < 0.4 * (c.x() - 1.0)))
          classes[g.index(ix, iy)] = CellClass::Unknown;
      }
    for (double y = -7.5; y < 7.5; y += 0.1)  // wall x = 3, doors at y in (-0.5, 0.5) and (4, 5)
      if (!(std::abs(y) < 0.5 || (y > 4.0 && y < 5.0))) cellAt(Vec2(3.0, y), CellClass::NonTraversable);
    for (double x = -7.5; x < 3.0; x += 0.1)  // wall y = -2.5, door at x in (-3, -2)
      if (!(x > -3.0 && x < -2.0)) cellAt(Vec2(x, -2.5), CellClass::NonTraversable);
    for (int k = 0; k < 12; ++k) {  // pillars
      const Vec2 c(rng.uniform(-6.5, 6.5), rng.uniform(-6.5, 6.5));
      const double r = rng.uniform(0.2, 0.4);
      for (int iy = 0; iy < g.size; ++iy)
        for (int ix = 0; ix < g.size; ++ix)
          if ((g.cellCenter(ix, iy) - c).norm() <= r) classes[g.index(ix, iy)] = CellClass::NonTraversable;
    }
    for (int k = 0; k < 6; ++k) {  // boxes
      const Vec2 c(rng.uniform(-6.0, 6.0), rng.uniform(-6.0, 6.0));
      const Vec2 half(rng.uniform(0.3, 0.75), rng.uniform(0.3, 0.75));
      for (int iy = 0; iy < g.size; ++iy)
        for (int ix = 0; ix < g.size; ++ix) {
          const Vec2 d = (g.cellCenter(ix, iy) - c).cwiseAbs();
          if (d.x() <= half.x() && d.y() <= half.y()) classes[g.index(ix, iy)] = CellClass::NonTraversable;
        }
    }
    hitmap::map::Inflation::Params p;
    p.robot_radius_m = 0.2;
    hitmap::map::Inflation inflation(p);
    inflation.update(g, classes);
    auto out = std::make_shared<OccupancyGrid>();
    makeOccupancyGrid(classes, inflation, *out);
    return std::shared_ptr<const OccupancyGrid>(std::move(out));
  }();
  return map;
}

ob::SpaceInformationPtr spaceFor(LocalMapSpaceOptions::Checker checker) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  LocalMapSpaceOptions o;
  o.checker = checker;
  return makeLocalMapSpaceInformation(benchMap(), o);
}

std::vector<Vec2> queryStates() {
  const OccupancyGrid& m = *benchMap();
  Rng rng(kSeed + 1);
  std::vector<Vec2> out;
  const double side = m.grid.size * m.grid.resolution_m;
  for (int k = 0; k < kQueries; ++k)
    out.push_back(m.grid.origin_O + Vec2(rng.uniform(0.0, side), rng.uniform(0.0, side)));
  return out;
}

std::vector<std::pair<Vec2, Vec2>> queryMotions(double max_length_m, bool fixed_length) {
  const std::vector<Vec2> starts = queryStates();
  Rng rng(kSeed + 2);
  std::vector<std::pair<Vec2, Vec2>> out;
  for (const Vec2& a : starts) {
    const double len = fixed_length ? max_length_m : rng.uniform(0.0, max_length_m);
    const double phi = rng.uniform(-M_PI, M_PI);
    out.emplace_back(a, a + len * Vec2(std::cos(phi), std::sin(phi)));
  }
  return out;
}

void runIsValid(benchmark::State& state, LocalMapSpaceOptions::Checker checker) {
  const auto si = spaceFor(checker);
  std::vector<ob::State*> states;
  for (const Vec2& p : queryStates()) {
    states.push_back(si->allocState());
    hitmap::state_spaces::setPosition(states.back(), p);
  }
  std::size_t k = 0, valid = 0;
  for (auto _ : state) {
    valid += si->isValid(states[k]);
    k = (k + 1) % states.size();
  }
  benchmark::DoNotOptimize(valid);
  state.counters["valid_fraction"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
  for (ob::State* s : states) si->freeState(s);
}

void runCheckMotion(benchmark::State& state, LocalMapSpaceOptions::Checker checker) {
  const auto si = spaceFor(checker);
  const bool lattice = state.range(0) == 0;
  std::vector<std::pair<ob::State*, ob::State*>> motions;
  for (const auto& m : queryMotions(lattice ? 0.8 : 3.0, lattice)) {
    motions.emplace_back(si->allocState(), si->allocState());
    hitmap::state_spaces::setPosition(motions.back().first, m.first);
    hitmap::state_spaces::setPosition(motions.back().second, m.second);
  }
  std::size_t k = 0, valid = 0;
  for (auto _ : state) {
    valid += si->checkMotion(motions[k].first, motions[k].second);
    k = (k + 1) % motions.size();
  }
  benchmark::DoNotOptimize(valid);
  state.counters["valid_fraction"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
  for (auto& m : motions) {
    si->freeState(m.first);
    si->freeState(m.second);
  }
}

void BM_IsValidGrid(benchmark::State& state) { runIsValid(state, LocalMapSpaceOptions::Checker::Grid); }
BENCHMARK(BM_IsValidGrid)->Unit(benchmark::kNanosecond);

void BM_IsValidFcl(benchmark::State& state) { runIsValid(state, LocalMapSpaceOptions::Checker::Fcl); }
BENCHMARK(BM_IsValidFcl)->Unit(benchmark::kNanosecond);

void BM_CheckMotionGrid(benchmark::State& state) { runCheckMotion(state, LocalMapSpaceOptions::Checker::Grid); }
BENCHMARK(BM_CheckMotionGrid)->Arg(0)->Arg(1)->Unit(benchmark::kNanosecond);

void BM_CheckMotionFcl(benchmark::State& state) { runCheckMotion(state, LocalMapSpaceOptions::Checker::Fcl); }
BENCHMARK(BM_CheckMotionFcl)->Arg(0)->Arg(1)->Unit(benchmark::kNanosecond);

// The roadmap's call: map::segmentIsFree on a lattice edge, without OMPL around it.
void BM_SegmentIsFreeLatticeEdge(benchmark::State& state) {
  const OccupancyGrid& map = *benchMap();
  const auto motions = queryMotions(0.8, true);
  std::size_t k = 0, valid = 0;
  for (auto _ : state) {
    valid += hitmap::map::segmentIsFree(map, motions[k].first, motions[k].second);
    k = (k + 1) % motions.size();
  }
  benchmark::DoNotOptimize(valid);
  state.counters["valid_fraction"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SegmentIsFreeLatticeEdge)->Unit(benchmark::kNanosecond);

// Building the FCL boxes and tree, once per map (what switching to the FCL checker costs per frame).
void BM_BuildFclManager(benchmark::State& state) {
  const auto si = spaceFor(LocalMapSpaceOptions::Checker::Grid);
  const auto map = benchMap();
  std::size_t boxes = 0, unknown = 0;
  for (auto _ : state) {
    hitmap::state_spaces::FclValidityChecker checker(si, map, false);
    boxes = checker.obstacleBoxCount();
    unknown = checker.unknownBoxCount();
    benchmark::DoNotOptimize(boxes);
  }
  std::size_t obstacle_cells = 0;
  for (const CellClass c : map->classes) obstacle_cells += c == CellClass::NonTraversable;
  state.counters["obstacle_boxes"] = static_cast<double>(boxes);
  state.counters["unknown_boxes"] = static_cast<double>(unknown);
  state.counters["obstacle_cells"] = static_cast<double>(obstacle_cells);
}
BENCHMARK(BM_BuildFclManager)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
