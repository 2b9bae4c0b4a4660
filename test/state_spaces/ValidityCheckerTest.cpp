#include <gtest/gtest.h>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "hitmap/common/Rng.h"
#include "hitmap/map/Inflation.h"
#include "hitmap/map/OccupancyGrid.h"
#include "hitmap/state_spaces/FclMotionValidator.h"
#include "hitmap/state_spaces/FclValidityChecker.h"
#include "hitmap/state_spaces/GridMotionValidator.h"
#include "hitmap/state_spaces/GridValidityChecker.h"
#include "hitmap/state_spaces/LocalMapSpace.h"
#include "hitmap/state_spaces/TraversableStateSampler.h"
#include "support/Expect.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

using hitmap::Rng;
using hitmap::Vec2;
using hitmap::map::CellClass;
using hitmap::map::Inflation;
using hitmap::map::OccupancyGrid;
using hitmap::map::WindowGrid;
using hitmap::state_spaces::FclMotionValidator;
using hitmap::state_spaces::FclValidityChecker;
using hitmap::state_spaces::GridMotionValidator;
using hitmap::state_spaces::GridValidityChecker;
using hitmap::state_spaces::LocalMapSpaceOptions;
using hitmap::state_spaces::makeLocalMapSpaceInformation;
using hitmap::state_spaces::positionOf;
using hitmap::state_spaces::setPosition;
using hitmap::test::errorOf;
using hitmap::test::expectContains;

namespace {

// OMPL seeds every RNG from one generator, which must be seeded before the first RNG exists (DESIGN 4): here,
// before main. Tests then draw in a fixed order, so each run of this executable is the same.
constexpr std::uint32_t kOmplSeed = 20240607;
const bool kOmplSeeded = [] {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(kOmplSeed);
  return true;
}();

WindowGrid window(int size, double resolution_m, Vec2 origin_O = Vec2(-1.234, 5.678)) {
  WindowGrid g;
  g.size = size;
  g.resolution_m = resolution_m;
  g.origin_O = origin_O;
  return g;
}

std::shared_ptr<const OccupancyGrid> makeMap(const WindowGrid& g, const std::vector<CellClass>& classes,
                                             double robot_radius_m, bool unknown_is_obstacle = false) {
  Inflation::Params p;
  p.robot_radius_m = robot_radius_m;
  p.unknown_is_obstacle = unknown_is_obstacle;
  Inflation inflation(p);
  inflation.update(g, classes);
  auto map = std::make_shared<OccupancyGrid>();
  makeOccupancyGrid(classes, inflation, *map);
  return map;
}

// Mostly Traversable, scattered NonTraversable cells, NonTraversable and Unknown blobs and a few walls.
std::vector<CellClass> randomClasses(const WindowGrid& g, Rng& rng) {
  std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
  for (auto& c : classes)
    if (rng.uniform01() < 0.01) c = CellClass::NonTraversable;
  const auto paint = [&](int ix, int iy, CellClass c) {
    if (g.isInside(ix, iy)) classes[g.index(ix, iy)] = c;
  };
  for (int b = 0; b < 8; ++b) {
    const CellClass c = rng.uniform01() < 0.6 ? CellClass::NonTraversable : CellClass::Unknown;
    const int cx = static_cast<int>(rng.uniformInt(0, g.size - 1)), cy = static_cast<int>(rng.uniformInt(0, g.size - 1));
    const int r = static_cast<int>(rng.uniformInt(0, 4));
    for (int iy = cy - r; iy <= cy + r; ++iy)
      for (int ix = cx - r; ix <= cx + r; ++ix)
        if ((ix - cx) * (ix - cx) + (iy - cy) * (iy - cy) <= r * r) paint(ix, iy, c);
  }
  for (int w = 0; w < 3; ++w) {
    const int cx = static_cast<int>(rng.uniformInt(0, g.size - 1)), cy = static_cast<int>(rng.uniformInt(0, g.size - 1));
    const int len = static_cast<int>(rng.uniformInt(3, g.size / 2));
    const bool horizontal = rng.uniform01() < 0.5;
    for (int k = 0; k < len; ++k) paint(horizontal ? cx + k : cx, horizontal ? cy : cy + k, CellClass::NonTraversable);
  }
  return classes;
}

// The obstacle centres both checkers measure against: NonTraversable cells, plus Unknown ones when the map
// inflates them and the query is not optimistic.
std::vector<Vec2> obstacleCentres(const OccupancyGrid& m, bool optimistic) {
  std::vector<Vec2> out;
  for (int iy = 0; iy < m.grid.size; ++iy)
    for (int ix = 0; ix < m.grid.size; ++ix) {
      const CellClass c = m.classes[m.grid.index(ix, iy)];
      if (c == CellClass::NonTraversable || (c == CellClass::Unknown && m.unknown_inflated && !optimistic))
        out.push_back(m.grid.cellCenter(ix, iy));
    }
  return out;
}

double pointDistance(const Vec2& p, const std::vector<Vec2>& obstacles) {
  double d = std::numeric_limits<double>::infinity();
  for (const Vec2& o : obstacles) d = std::min(d, (p - o).norm());
  return d;
}

double segmentDistance(const Vec2& a, const Vec2& b, const std::vector<Vec2>& obstacles) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  double d = std::numeric_limits<double>::infinity();
  for (const Vec2& o : obstacles) {
    const double t = len2 > 0.0 ? std::clamp((o - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    d = std::min(d, (a + t * ab - o).norm());
  }
  return d;
}

struct Spaces {
  ob::SpaceInformationPtr grid, fcl;
};

Spaces spacesFor(const std::shared_ptr<const OccupancyGrid>& map, bool optimistic) {
  LocalMapSpaceOptions o;
  o.optimistic = optimistic;
  Spaces s;
  s.grid = makeLocalMapSpaceInformation(map, o);
  o.checker = LocalMapSpaceOptions::Checker::Fcl;
  s.fcl = makeLocalMapSpaceInformation(map, o);
  return s;
}

bool isValidAt(const ob::SpaceInformationPtr& si, const Vec2& p) {
  ob::ScopedState<> s(si->getStateSpace());
  setPosition(s.get(), p);
  return si->isValid(s.get());
}

bool motionValid(const ob::SpaceInformationPtr& si, const Vec2& a, const Vec2& b) {
  ob::ScopedState<> s1(si->getStateSpace()), s2(si->getStateSpace());
  setPosition(s1.get(), a);
  setPosition(s2.get(), b);
  return si->checkMotion(s1.get(), s2.get());
}

std::string modeText(double res, double radius, bool optimistic, bool unknown_inflated, std::uint64_t seed) {
  return "res " + std::to_string(res) + " radius " + std::to_string(radius) + (optimistic ? " optimistic" : " strict") +
         (unknown_inflated ? " unknown inflated" : "") + " seed " + std::to_string(seed);
}

}  // namespace

// The two checkers' precise relation (FclValidityChecker.h): with D the distance from the query (a point, or
// the segment) to the nearest obstacle cell centre and r the robot radius, both accept when D > r + res/sqrt2
// and both refuse when D <= r - res/sqrt2. Queries inside that band (plus 1e-5 cell for the supercover's
// tolerance) are excluded; on all others the answers must be identical. The Unknown rule (the centre, or the
// centre's path, in no Unknown cell) is decided exactly by both, up to ties within 1e-6 cell of a cell edge,
// which random queries do not produce.
TEST(ValidityCheckers, GridAndFclAgreeOutsideTheDecisionBand) {
  struct Config {
    double res, radius;
    int size;
  };
  for (const Config cfg : {Config{0.1, 0.2, 40}, Config{0.2, 0.2, 40}, Config{0.05, 0.17, 80}}) {
    for (const bool unknown_inflated : {false, true}) {
      for (const bool optimistic : {false, true}) {
        const std::uint64_t seed = 1000 + static_cast<std::uint64_t>(cfg.res * 1000) + 10 * unknown_inflated + optimistic;
        SCOPED_TRACE(modeText(cfg.res, cfg.radius, optimistic, unknown_inflated, seed));
        Rng rng(seed);
        const WindowGrid g = window(cfg.size, cfg.res);
        const auto map = makeMap(g, randomClasses(g, rng), cfg.radius, unknown_inflated);
        const Spaces s = spacesFor(map, optimistic);
        const std::vector<Vec2> obstacles = obstacleCentres(*map, optimistic);
        const double band = cfg.res / std::sqrt(2.0) + 1e-5 * cfg.res;
        const double side = g.size * g.resolution_m;

        int states = 0, excluded = 0, valid = 0;
        for (int k = 0; k < 5000; ++k) {
          // Some queries just outside the window, too.
          const Vec2 p = g.origin_O + Vec2(rng.uniform(-0.02 * side, 1.02 * side), rng.uniform(-0.02 * side, 1.02 * side));
          if (std::abs(pointDistance(p, obstacles) - cfg.radius) <= band) {
            ++excluded;
            continue;
          }
          const bool grid_valid = isValidAt(s.grid, p);
          ASSERT_EQ(grid_valid, isValidAt(s.fcl, p)) << "state " << k << " at (" << p.x() << ", " << p.y() << ")";
          ++states;
          valid += grid_valid;
        }
        EXPECT_LT(excluded, 0.3 * (states + excluded));
        EXPECT_GT(valid, states / 5);
        EXPECT_LT(valid, states);

        int motions = 0, motions_excluded = 0, motions_valid = 0;
        for (int k = 0; k < 3000; ++k) {
          const Vec2 a = g.origin_O + Vec2(rng.uniform(0.0, side), rng.uniform(0.0, side));
          const double len = rng.uniform(0.0, 0.4 * side), phi = rng.uniform(-M_PI, M_PI);
          const Vec2 b = a + len * Vec2(std::cos(phi), std::sin(phi));
          if (std::abs(segmentDistance(a, b, obstacles) - cfg.radius) <= band) {
            ++motions_excluded;
            continue;
          }
          const bool grid_valid = motionValid(s.grid, a, b);
          ASSERT_EQ(grid_valid, motionValid(s.fcl, a, b))
              << "motion " << k << " (" << a.x() << ", " << a.y() << ") -> (" << b.x() << ", " << b.y() << ")";
          ++motions;
          motions_valid += grid_valid;
        }
        EXPECT_LT(motions_excluded, 0.4 * (motions + motions_excluded));
        std::printf("[agreement] %s: excluded %.1f %% of states, %.1f %% of motions; valid %.1f %% of states, %.1f %% of motions\n",
                    modeText(cfg.res, cfg.radius, optimistic, unknown_inflated, seed).c_str(),
                    100.0 * excluded / (states + excluded), 100.0 * motions_excluded / (motions + motions_excluded),
                    100.0 * valid / states, 100.0 * motions_valid / motions);
        EXPECT_GT(motions_valid, motions / 10);
        EXPECT_LT(motions_valid, motions);
      }
    }
  }
}

TEST(FclValidityChecker, UsesTheTrueGeometryOfTheDiscAndTheCells) {
  const WindowGrid g = window(30, 0.1, Vec2(0.0, 0.0));
  std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
  classes[g.index(15, 15)] = CellClass::NonTraversable;  // square [1.5, 1.6] x [1.5, 1.6]
  const double r = 0.2, d = 1e-3;
  const auto map = makeMap(g, classes, r);
  const Spaces s = spacesFor(map, false);
  const double x1 = 1.6, y0 = 1.5, y1 = 1.6;
  // Beside an edge, and off a corner (diagonally).
  EXPECT_TRUE(isValidAt(s.fcl, Vec2(x1 + r + d, 1.55)));
  EXPECT_FALSE(isValidAt(s.fcl, Vec2(x1 + r - d, 1.55)));
  const Vec2 diag = Vec2(1.0, 1.0).normalized();
  EXPECT_TRUE(isValidAt(s.fcl, Vec2(x1, y1) + (r + d) * diag));
  EXPECT_FALSE(isValidAt(s.fcl, Vec2(x1, y1) + (r - d) * diag));
  // The grid decides by cell centres: x1 + r - d lies in cell 17, whose centre is 0.2 m from the obstacle's.
  EXPECT_FALSE(isValidAt(s.grid, Vec2(x1 + r - d, 1.55)));
  EXPECT_TRUE(isValidAt(s.grid, Vec2(x1 + r + d, 1.55)));
  // Cell (17, 17) is free (centre 0.283 m away), but its corner next to the obstacle is 0.141 m from the square.
  EXPECT_TRUE(isValidAt(s.grid, Vec2(1.7 + d, 1.7 + d)));
  EXPECT_FALSE(isValidAt(s.fcl, Vec2(1.7 + d, 1.7 + d)));

  // Motions: the capsule passes beside the square, in three directions, and ends short of it.
  const Vec2 n = Vec2(1.0, -1.0).normalized(), u = Vec2(1.0, 1.0).normalized();
  for (const double sign : {1.0, -1.0}) {
    const double off = r + sign * d;
    SCOPED_TRACE(sign > 0 ? "just clear" : "just touching");
    EXPECT_EQ(motionValid(s.fcl, Vec2(0.5, y1 + off), Vec2(2.5, y1 + off)), sign > 0);  // along x, above
    EXPECT_EQ(motionValid(s.fcl, Vec2(x1 + off, 0.5), Vec2(x1 + off, 2.5)), sign > 0);  // along y, right
    const Vec2 c = Vec2(x1, y0) + off * n;                                             // diagonal, below right
    EXPECT_EQ(motionValid(s.fcl, c - 0.6 * u, c + 0.6 * u), sign > 0);
    EXPECT_EQ(motionValid(s.fcl, Vec2(0.5, 1.55), Vec2(1.5 - off, 1.55)), sign > 0);  // ends short of the left edge
    EXPECT_EQ(motionValid(s.fcl, Vec2(1.5 - off, 1.55), Vec2(0.5, 1.55)), sign > 0);  // starts there
  }
}

TEST(FclValidityChecker, MergesRowRunsIntoBoxes) {
  const WindowGrid g = window(12, 0.1);
  std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
  for (int ix = 1; ix <= 5; ++ix) classes[g.index(ix, 3)] = CellClass::NonTraversable;  // one run
  classes[g.index(6, 3)] = CellClass::Unknown;                                          // another class: new box
  for (int ix = 7; ix <= 8; ++ix) classes[g.index(ix, 3)] = CellClass::NonTraversable;
  for (int ix = 0; ix < 12; ++ix) classes[g.index(ix, 10)] = CellClass::Unknown;  // a whole row
  classes[g.index(4, 4)] = CellClass::NonTraversable;                              // a run of one, next row
  const auto map = makeMap(g, classes, 0.15);
  const auto si = makeLocalMapSpaceInformation(map, LocalMapSpaceOptions());
  const FclValidityChecker strict(si, map, false), optimistic(si, map, true);
  EXPECT_EQ(strict.obstacleBoxCount(), 3u);
  EXPECT_EQ(strict.unknownBoxCount(), 2u);
  EXPECT_EQ(optimistic.obstacleBoxCount(), 3u);
  EXPECT_EQ(optimistic.unknownBoxCount(), 0u);
}

TEST(ValidityCheckers, UnknownIsInvalidUnlessOptimistic) {
  const WindowGrid g = window(30, 0.1);
  std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 12; ix < 18; ++ix) classes[g.index(ix, iy)] = CellClass::Unknown;  // a strip across the map
  const auto map = makeMap(g, classes, 0.2);
  const Vec2 in_unknown = g.cellCenter(15, 15), left = g.cellCenter(5, 15), right = g.cellCenter(25, 15);
  const Vec2 frontier = g.cellCenter(11, 15);  // free, next to unknown: reachable under the centre rule
  for (const bool optimistic : {false, true}) {
    SCOPED_TRACE(optimistic ? "optimistic" : "strict");
    const Spaces s = spacesFor(map, optimistic);
    for (const auto& si : {s.grid, s.fcl}) {
      EXPECT_EQ(isValidAt(si, in_unknown), optimistic);
      EXPECT_TRUE(isValidAt(si, left));
      EXPECT_TRUE(isValidAt(si, frontier));
      EXPECT_EQ(motionValid(si, left, right), optimistic);
      EXPECT_TRUE(motionValid(si, left, frontier));
    }
  }
  // When the map inflates Unknown cells, the frontier cell is not free, and FCL keeps the disc off them.
  const auto inflated = makeMap(g, classes, 0.2, true);
  const Spaces s = spacesFor(inflated, false);
  for (const auto& si : {s.grid, s.fcl}) {
    EXPECT_FALSE(isValidAt(si, frontier));
    EXPECT_TRUE(isValidAt(si, left));
    EXPECT_FALSE(motionValid(si, left, frontier));
  }
  const Spaces o = spacesFor(inflated, true);
  for (const auto& si : {o.grid, o.fcl}) EXPECT_TRUE(motionValid(si, left, right));
}

TEST(ValidityCheckers, OutsideTheWindowIsInvalid) {
  const WindowGrid g = window(20, 0.25, Vec2(-2.0, 1.0));  // exact in binary: the edges are exact
  const auto map = makeMap(g, std::vector<CellClass>(g.cellCount(), CellClass::Traversable), 0.2);
  const Vec2 inside = g.cellCenter(10, 10);
  const Vec2 outside[] = {g.origin_O + Vec2(-0.01, 2.5), g.origin_O + Vec2(2.5, 5.0),  // y on the upper edge
                          g.origin_O + Vec2(5.0, 2.5), g.origin_O + Vec2(50.0, -50.0)};
  for (const bool optimistic : {false, true}) {
    const Spaces s = spacesFor(map, optimistic);
    for (const auto& si : {s.grid, s.fcl}) {
      EXPECT_TRUE(isValidAt(si, inside));
      EXPECT_TRUE(isValidAt(si, g.origin_O));  // the lower-left corner is inside
      for (const Vec2& p : outside) {
        EXPECT_FALSE(isValidAt(si, p)) << "(" << p.x() << ", " << p.y() << ")";
        EXPECT_FALSE(motionValid(si, inside, p));
        EXPECT_FALSE(motionValid(si, p, inside));
      }
    }
  }
}

TEST(MotionValidators, LastValidIsTheLastStateBeforeTheObstacle) {
  const WindowGrid g = window(40, 0.1, Vec2(0.0, 0.0));
  std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
  for (int iy = 0; iy < g.size; ++iy) classes[g.index(25, iy)] = CellClass::NonTraversable;  // wall x in [2.5, 2.6]
  const auto map = makeMap(g, classes, 0.2);
  const Spaces s = spacesFor(map, false);
  const Vec2 a(0.55, 1.05), b(3.55, 1.05);
  for (const auto& si : {s.grid, s.fcl}) {
    const bool fcl = si == s.fcl;
    SCOPED_TRACE(fcl ? "fcl" : "grid");
    ob::ScopedState<> s1(si->getStateSpace()), s2(si->getStateSpace()), last(si->getStateSpace());
    setPosition(s1.get(), a);
    setPosition(s2.get(), b);
    std::pair<ob::State*, double> lv(last.get(), -1.0);
    ASSERT_FALSE(si->getMotionValidator()->checkMotion(s1.get(), s2.get(), lv));
    // Grid: the first blocked cell is 23 (centre 2.35 m, 0.2 m from the wall's centres at 2.55): contact at
    // x = 2.3 (less the tolerance). FCL: the disc touches the wall's face x = 2.5 when the centre reaches 2.3.
    const double x_contact = fcl ? 2.3 : 2.3 - hitmap::map::kSupercoverTolerance * g.resolution_m;
    EXPECT_NEAR(lv.second, (x_contact - a.x()) / (b.x() - a.x()), 1e-5);
    EXPECT_NEAR(positionOf(last.get()).x(), a.x() + lv.second * (b.x() - a.x()), 1e-12);
    EXPECT_TRUE(si->isValid(last.get()));
    EXPECT_TRUE(si->checkMotion(s1.get(), last.get()));
    std::pair<ob::State*, double> fraction_only(nullptr, -1.0);
    EXPECT_FALSE(si->getMotionValidator()->checkMotion(s1.get(), s2.get(), fraction_only));
    EXPECT_EQ(fraction_only.second, lv.second);
  }
}

TEST(TraversableStateSampler, DrawsOnlyFreeCellsAndCoversThemUniformly) {
  const WindowGrid g = window(10, 0.1);
  std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
  classes[g.index(2, 2)] = CellClass::NonTraversable;
  classes[g.index(8, 7)] = CellClass::NonTraversable;
  for (int ix = 0; ix < 4; ++ix) classes[g.index(ix, 9)] = CellClass::Unknown;
  const auto map = makeMap(g, classes, 0.1);
  for (const bool optimistic : {false, true}) {
    SCOPED_TRACE(optimistic ? "optimistic" : "strict");
    LocalMapSpaceOptions o;
    o.optimistic = optimistic;
    const auto si = makeLocalMapSpaceInformation(map, o);
    const auto sampler = si->allocValidStateSampler();
    ASSERT_NE(dynamic_cast<hitmap::state_spaces::TraversableStateSampler*>(sampler.get()), nullptr);
    const std::vector<std::uint8_t>& mask = optimistic ? map->free_optimistic : map->free;
    const auto free_cells = static_cast<int>(std::count(mask.begin(), mask.end(), 1));
    ASSERT_GT(free_cells, 50);
    std::vector<int> hits(g.cellCount(), 0);
    ob::ScopedState<> st(si->getStateSpace());
    const int n = 200 * free_cells;
    Vec2 mean_offset = Vec2::Zero();
    for (int k = 0; k < n; ++k) {
      ASSERT_TRUE(sampler->sample(st.get()));
      const Vec2 p = positionOf(st.get());
      int ix = 0, iy = 0;
      ASSERT_TRUE(g.cellOf(p, ix, iy));
      ASSERT_TRUE(mask[g.index(ix, iy)]) << "cell (" << ix << ", " << iy << ")";
      ++hits[g.index(ix, iy)];
      mean_offset += (p - g.origin_O) / g.resolution_m - Vec2(ix, iy);
    }
    // Each free cell expects 200 hits (binomial, sd ~14): all within +-50 %.
    for (std::size_t i = 0; i < hits.size(); ++i)
      if (mask[i]) {
        EXPECT_GT(hits[i], 100) << "cell " << i;
        EXPECT_LT(hits[i], 300) << "cell " << i;
      }
    mean_offset /= n;
    EXPECT_NEAR(mean_offset.x(), 0.5, 0.01);
    EXPECT_NEAR(mean_offset.y(), 0.5, 0.01);

    // Near a state: within the distance, free.
    ob::ScopedState<> near(si->getStateSpace());
    setPosition(near.get(), g.cellCenter(3, 3));
    for (int k = 0; k < 500; ++k) {
      ASSERT_TRUE(sampler->sampleNear(st.get(), near.get(), 0.25));
      EXPECT_LE((positionOf(st.get()) - g.cellCenter(3, 3)).norm(), 0.25 + 1e-12);
      EXPECT_TRUE(map->isFree(positionOf(st.get()), optimistic));
    }
  }
}

TEST(TraversableStateSampler, SamplesAreValidUnderTheFclChecker) {
  Rng rng(99);
  const WindowGrid g = window(30, 0.1);
  const auto map = makeMap(g, randomClasses(g, rng), 0.2);
  LocalMapSpaceOptions o;
  o.checker = LocalMapSpaceOptions::Checker::Fcl;
  const auto si = makeLocalMapSpaceInformation(map, o);
  const auto sampler = si->allocValidStateSampler();
  ob::ScopedState<> st(si->getStateSpace());
  const FclValidityChecker& fcl = dynamic_cast<const FclValidityChecker&>(*si->getStateValidityChecker());
  for (int k = 0; k < 2000; ++k) {
    ASSERT_TRUE(sampler->sample(st.get()));
    EXPECT_TRUE(fcl.isValid(positionOf(st.get())));
    EXPECT_TRUE(map->isFree(positionOf(st.get())));
  }
}

TEST(LocalMapSpace, BuildsTheSpaceOverTheWindowWithTheChosenObjects) {
  const WindowGrid g = window(25, 0.2, Vec2(10.0, -3.0));
  const auto map = makeMap(g, std::vector<CellClass>(g.cellCount(), CellClass::Traversable), 0.2);
  LocalMapSpaceOptions o;
  const auto grid = makeLocalMapSpaceInformation(map, o);
  ASSERT_TRUE(grid->isSetup());
  const auto& bounds = grid->getStateSpace()->as<ob::RealVectorStateSpace>()->getBounds();
  EXPECT_DOUBLE_EQ(bounds.low[0], 10.0);
  EXPECT_DOUBLE_EQ(bounds.high[0], 15.0);
  EXPECT_DOUBLE_EQ(bounds.low[1], -3.0);
  EXPECT_DOUBLE_EQ(bounds.high[1], 2.0);
  EXPECT_NE(dynamic_cast<const GridValidityChecker*>(grid->getStateValidityChecker().get()), nullptr);
  EXPECT_NE(dynamic_cast<const GridMotionValidator*>(grid->getMotionValidator().get()), nullptr);
  EXPECT_NEAR(grid->getStateValidityCheckingResolution() * grid->getMaximumExtent(), 0.1, 1e-12);

  o.checker = hitmap::state_spaces::checkerFromName("fcl");
  o.optimistic = true;
  o.motion_resolution_m = 0.05;
  const auto fcl = makeLocalMapSpaceInformation(map, o);
  const auto* checker = dynamic_cast<const FclValidityChecker*>(fcl->getStateValidityChecker().get());
  ASSERT_NE(checker, nullptr);
  EXPECT_TRUE(checker->optimistic());
  EXPECT_NE(dynamic_cast<const FclMotionValidator*>(fcl->getMotionValidator().get()), nullptr);
  EXPECT_NEAR(fcl->getStateValidityCheckingResolution() * fcl->getMaximumExtent(), 0.05, 1e-12);

  o.exact_motion = false;
  const auto discrete = makeLocalMapSpaceInformation(map, o);
  EXPECT_NE(dynamic_cast<const ob::DiscreteMotionValidator*>(discrete->getMotionValidator().get()), nullptr);
  EXPECT_STREQ(hitmap::state_spaces::checkerName(LocalMapSpaceOptions::Checker::Fcl), "fcl");
  EXPECT_EQ(hitmap::state_spaces::checkerFromName("grid"), LocalMapSpaceOptions::Checker::Grid);
}

TEST(LocalMapSpace, RefusesBadInputNamingWhatIsWrong) {
  expectContains(errorOf([] { makeLocalMapSpaceInformation(nullptr, LocalMapSpaceOptions()); }),
                 {"makeLocalMapSpaceInformation", "no occupancy grid"});
  expectContains(errorOf([] { makeLocalMapSpaceInformation(std::make_shared<OccupancyGrid>(), LocalMapSpaceOptions()); }),
                 {"makeLocalMapSpaceInformation", "empty map"});
  const WindowGrid g = window(10, 0.1);
  const auto map = makeMap(g, std::vector<CellClass>(g.cellCount(), CellClass::Traversable), 0.2);
  LocalMapSpaceOptions o;
  o.motion_resolution_m = std::numeric_limits<double>::quiet_NaN();
  expectContains(errorOf([&] { makeLocalMapSpaceInformation(map, o); }),
                 {"makeLocalMapSpaceInformation", "motion_resolution_m"});
  expectContains(errorOf([] { hitmap::state_spaces::checkerFromName("octree"); }),
                 {"checker", "'octree'", "grid or fcl"});
  auto broken = std::make_shared<OccupancyGrid>(*map);
  broken->free.resize(99);
  expectContains(errorOf([&] { makeLocalMapSpaceInformation(broken, LocalMapSpaceOptions()); }),
                 {"makeLocalMapSpaceInformation", "free has 99 cells", "window 100 cells"});
  const auto pointRobot = makeMap(g, std::vector<CellClass>(g.cellCount(), CellClass::Traversable), 0.0);
  LocalMapSpaceOptions f;
  f.checker = LocalMapSpaceOptions::Checker::Fcl;
  expectContains(errorOf([&] { makeLocalMapSpaceInformation(pointRobot, f); }),
                 {"FclValidityChecker", "robot_radius_m must be finite and positive"});
  const auto si = makeLocalMapSpaceInformation(map, LocalMapSpaceOptions());
  expectContains(errorOf([&] { GridValidityChecker c(si, nullptr); }), {"GridValidityChecker", "no occupancy grid"});
  expectContains(errorOf([&] { GridMotionValidator m(si, nullptr); }), {"GridMotionValidator", "no occupancy grid"});
  expectContains(errorOf([&] { FclMotionValidator m(si, nullptr); }), {"FclMotionValidator", "no FclValidityChecker"});
}

// RRTConnect around a wall, on the factory's SpaceInformation with either checker. The planning map's robot
// radius carries a margin that covers the checkers' disagreement band (grid: 1.5 cells, since a valid cell
// centre may be res/sqrt2 from the state and the obstacle square reaches res/sqrt2 from its centre; FCL: one
// cell), so the path must be valid under both checkers at the nominal radius.
TEST(LocalMapSpace, RrtConnectPlansAroundAWallAndBothCheckersAcceptThePath) {
  SCOPED_TRACE("ompl seed " + std::to_string(kOmplSeed));
  ASSERT_TRUE(kOmplSeeded);
  const WindowGrid g = window(40, 0.1, Vec2(0.0, 0.0));
  std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
  for (int iy = 0; iy < 28; ++iy) classes[g.index(20, iy)] = CellClass::NonTraversable;  // wall x ~ 2.05, y < 2.8
  const double r = 0.2;
  const auto nominal = makeMap(g, classes, r);
  const Spaces check = spacesFor(nominal, false);
  const Vec2 start(0.5, 0.5), goal(3.5, 0.5);

  struct Plan {
    LocalMapSpaceOptions::Checker checker;
    double radius_m;
  };
  for (const Plan plan : {Plan{LocalMapSpaceOptions::Checker::Grid, r + 1.5 * g.resolution_m},
                          Plan{LocalMapSpaceOptions::Checker::Fcl, r + g.resolution_m}}) {
    SCOPED_TRACE(hitmap::state_spaces::checkerName(plan.checker));
    LocalMapSpaceOptions o;
    o.checker = plan.checker;
    const auto si = makeLocalMapSpaceInformation(makeMap(g, classes, plan.radius_m), o);
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> s(si->getStateSpace()), t(si->getStateSpace());
    setPosition(s.get(), start);
    setPosition(t.get(), goal);
    pdef->setStartAndGoalStates(s, t);
    auto planner = std::make_shared<og::RRTConnect>(si);
    planner->setProblemDefinition(pdef);
    planner->setup();
    // The time limit only bounds a broken run; RRTConnect solves this in milliseconds.
    const ob::PlannerStatus status = planner->solve(ob::timedPlannerTerminationCondition(30.0));
    ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
    const auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
    ASSERT_GE(path.getStateCount(), 2u);
    EXPECT_EQ(positionOf(path.getState(0)), start);
    EXPECT_EQ(positionOf(path.getState(path.getStateCount() - 1)), goal);
    double max_y = 0.0;
    for (std::size_t i = 0; i < path.getStateCount(); ++i) {
      const Vec2 p = positionOf(path.getState(i));
      max_y = std::max(max_y, p.y());
      EXPECT_TRUE(isValidAt(check.grid, p)) << "state " << i;
      EXPECT_TRUE(isValidAt(check.fcl, p)) << "state " << i;
      if (i + 1 < path.getStateCount()) {
        const Vec2 q = positionOf(path.getState(i + 1));
        EXPECT_TRUE(motionValid(check.grid, p, q)) << "segment " << i;
        EXPECT_TRUE(motionValid(check.fcl, p, q)) << "segment " << i;
      }
    }
    EXPECT_GT(max_y, 2.8 + r);  // it went around the wall's end
    EXPECT_GT(path.length(), (goal - start).norm());
  }
}
