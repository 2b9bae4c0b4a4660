#include "hitmap/frontier/FrontierDetector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "hitmap/common/Rng.h"
#include "hitmap/map/Inflation.h"
#include "support/Expect.h"

using hitmap::Rng;
using hitmap::Vec2;
using hitmap::frontier::FrontierCluster;
using hitmap::frontier::FrontierDetector;
using hitmap::frontier::FrontierResult;
using hitmap::frontier::FrontierStart;
using hitmap::map::CellClass;
using hitmap::map::Inflation;
using hitmap::map::WindowGrid;
using hitmap::test::errorOf;
using hitmap::test::expectContains;

namespace {

WindowGrid window(int size, double resolution_m, Vec2 origin_O = Vec2(3.25, -7.5)) {
  WindowGrid g;
  g.size = size;
  g.resolution_m = resolution_m;
  g.origin_O = origin_O;
  return g;
}

FrontierDetector::Params params(int min_cluster_cells = 3, bool window_edge_is_frontier = false,
                                double start_search_radius_m = 0.5) {
  FrontierDetector::Params p;
  p.min_cluster_cells = min_cluster_cells;
  p.window_edge_is_frontier = window_edge_is_frontier;
  p.start_search_radius_m = start_search_radius_m;
  return p;
}

// Free = Traversable, no inflation: for hand-made maps where the geometry should be obvious.
std::vector<std::uint8_t> traversableMask(const std::vector<CellClass>& classes) {
  std::vector<std::uint8_t> m(classes.size());
  for (std::size_t i = 0; i < classes.size(); ++i) m[i] = classes[i] == CellClass::Traversable ? 1 : 0;
  return m;
}

void paintDisc(const WindowGrid& g, std::vector<CellClass>& classes, int cx, int cy, int r, CellClass c) {
  for (int iy = cy - r; iy <= cy + r; ++iy)
    for (int ix = cx - r; ix <= cx + r; ++ix)
      if (g.isInside(ix, iy) && (ix - cx) * (ix - cx) + (iy - cy) * (iy - cy) <= r * r) classes[g.index(ix, iy)] = c;
}

// Unknown background, Traversable discs (what the sensor saw), NonTraversable discs and walls on top, and
// Unknown holes (occlusions).
std::vector<CellClass> randomMap(const WindowGrid& g, Rng& rng) {
  std::vector<CellClass> classes(g.cellCount(), CellClass::Unknown);
  const auto cell = [&] { return static_cast<int>(rng.uniformInt(0, g.size - 1)); };
  const int seen = static_cast<int>(rng.uniformInt(2, 8));
  for (int k = 0; k < seen; ++k)
    paintDisc(g, classes, cell(), cell(), static_cast<int>(rng.uniformInt(3, g.size / 3)), CellClass::Traversable);
  const int obstacles = static_cast<int>(rng.uniformInt(0, 10));
  for (int k = 0; k < obstacles; ++k)
    paintDisc(g, classes, cell(), cell(), static_cast<int>(rng.uniformInt(0, 2)), CellClass::NonTraversable);
  const int walls = static_cast<int>(rng.uniformInt(0, 4));
  for (int k = 0; k < walls; ++k) {
    const int x0 = cell();
    const int y0 = cell();
    const bool horizontal = rng.uniform01() < 0.5;
    const int length = static_cast<int>(rng.uniformInt(3, g.size / 2));
    for (int t = 0; t < length; ++t) {
      const int ix = horizontal ? x0 + t : x0;
      const int iy = horizontal ? y0 : y0 + t;
      if (g.isInside(ix, iy)) classes[g.index(ix, iy)] = CellClass::NonTraversable;
    }
  }
  const int holes = static_cast<int>(rng.uniformInt(0, 8));
  for (int k = 0; k < holes; ++k)
    paintDisc(g, classes, cell(), cell(), static_cast<int>(rng.uniformInt(0, 3)), CellClass::Unknown);
  return classes;
}

// The reference, written from the definition (DESIGN 5.4) without the detector's data structures.
struct Brute {
  FrontierStart start = FrontierStart::None;
  std::size_t start_cell = 0;
  std::vector<bool> reached, frontier, kept;
  std::vector<std::vector<std::size_t>> clusters;  // kept, sorted by smallest cell, cells ascending
};

Brute bruteForce(const WindowGrid& g, const std::vector<CellClass>& classes, const std::vector<std::uint8_t>& mask,
                 int rx, int ry, const FrontierDetector::Params& p) {
  const std::size_t n = g.cellCount();
  const auto isFree = [&](int ix, int iy) {
    return g.isInside(ix, iy) && classes[g.index(ix, iy)] == CellClass::Traversable && mask[g.index(ix, iy)] != 0;
  };
  Brute b;
  b.reached.assign(n, false);
  b.frontier.assign(n, false);
  b.kept.assign(n, false);

  // Start: the robot cell, else the nearest free cell within the radius (metres between centres).
  if (isFree(rx, ry)) {
    b.start = FrontierStart::RobotCell;
    b.start_cell = g.index(rx, ry);
  } else {
    double best = 0.0;
    for (int iy = 0; iy < g.size; ++iy)
      for (int ix = 0; ix < g.size; ++ix) {
        const double d = (g.cellCenter(ix, iy) - g.cellCenter(rx, ry)).norm();
        if (!isFree(ix, iy) || d > p.start_search_radius_m + 1e-9) continue;
        if (b.start == FrontierStart::None || d < best - 1e-9) {
          b.start = FrontierStart::NearestFree;
          b.start_cell = g.index(ix, iy);
          best = d;
        }
      }
  }
  if (b.start == FrontierStart::None) return b;

  // Naive flood fill: sweep until nothing changes; a free cell joins when a 4-neighbour is reached.
  b.reached[b.start_cell] = true;
  for (bool changed = true; changed;) {
    changed = false;
    for (int iy = 0; iy < g.size; ++iy)
      for (int ix = 0; ix < g.size; ++ix) {
        if (b.reached[g.index(ix, iy)] || !isFree(ix, iy)) continue;
        const int nx[4] = {ix - 1, ix + 1, ix, ix};
        const int ny[4] = {iy, iy, iy - 1, iy + 1};
        for (int k = 0; k < 4; ++k)
          if (g.isInside(nx[k], ny[k]) && b.reached[g.index(nx[k], ny[k])]) {
            b.reached[g.index(ix, iy)] = true;
            changed = true;
            break;
          }
      }
  }
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) {
      if (!b.reached[g.index(ix, iy)]) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const bool unknown = g.isInside(ix + dx, iy + dy) ? classes[g.index(ix + dx, iy + dy)] == CellClass::Unknown
                                                            : p.window_edge_is_frontier;
          if (unknown) b.frontier[g.index(ix, iy)] = true;
        }
    }

  // Components by label propagation: every frontier cell takes the smallest label among its 8-neighbours
  // until nothing changes; the label ends as the component's smallest cell.
  std::vector<std::size_t> label(n);
  for (std::size_t i = 0; i < n; ++i) label[i] = i;
  for (bool changed = true; changed;) {
    changed = false;
    for (int iy = 0; iy < g.size; ++iy)
      for (int ix = 0; ix < g.size; ++ix) {
        const std::size_t i = g.index(ix, iy);
        if (!b.frontier[i]) continue;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            if (g.isInside(ix + dx, iy + dy) && b.frontier[g.index(ix + dx, iy + dy)] &&
                label[g.index(ix + dx, iy + dy)] < label[i]) {
              label[i] = label[g.index(ix + dx, iy + dy)];
              changed = true;
            }
      }
  }
  std::map<std::size_t, std::vector<std::size_t>> components;
  for (std::size_t i = 0; i < n; ++i)
    if (b.frontier[i]) components[label[i]].push_back(i);
  for (const auto& [smallest, cells] : components) {
    EXPECT_EQ(cells.front(), smallest);
    if (static_cast<int>(cells.size()) < p.min_cluster_cells) continue;
    b.clusters.push_back(cells);
    for (std::size_t i : cells) b.kept[i] = true;
  }
  return b;
}

bool adjacent8(const WindowGrid& g, std::size_t a, std::size_t b) {
  const long ax = static_cast<long>(a % g.size), ay = static_cast<long>(a / g.size);
  const long bx = static_cast<long>(b % g.size), by = static_cast<long>(b / g.size);
  return a != b && std::abs(ax - bx) <= 1 && std::abs(ay - by) <= 1;
}

// Everything the detector reports, against the reference.
void expectMatches(const WindowGrid& g, const FrontierResult& r, const Brute& b) {
  ASSERT_EQ(r.start, b.start);
  if (b.start != FrontierStart::None) {
    EXPECT_EQ(r.start_cell, b.start_cell);
  }
  std::size_t reached = 0, frontier = 0, kept = 0;
  for (std::size_t i = 0; i < g.cellCount(); ++i) {
    ASSERT_EQ(r.isReached(i), b.reached[i]) << "cell " << i;
    ASSERT_EQ(r.isFrontier(i), b.frontier[i]) << "cell " << i;
    ASSERT_EQ(r.isKept(i), b.kept[i]) << "cell " << i;
    ASSERT_EQ(r.flags[i] & ~(FrontierResult::kReached | FrontierResult::kFrontier | FrontierResult::kKept), 0);
    reached += b.reached[i];
    frontier += b.frontier[i];
    kept += b.kept[i];
  }
  EXPECT_EQ(r.reached_count, reached);
  EXPECT_EQ(r.frontier_count, frontier);
  EXPECT_EQ(r.kept_count, kept);
  EXPECT_EQ(r.cluster_cells.size(), kept);

  ASSERT_EQ(r.clusters.size(), b.clusters.size());
  std::size_t size_sum = 0;
  for (std::size_t k = 0; k < r.clusters.size(); ++k) {
    const FrontierCluster& c = r.clusters[k];
    const std::vector<std::uint32_t> cells(r.cellsBegin(c), r.cellsEnd(c));
    EXPECT_EQ(c.id, static_cast<int>(k));
    EXPECT_EQ(c.first, size_sum);
    EXPECT_EQ(c.size, cells.size());
    ASSERT_EQ(cells.size(), b.clusters[k].size());
    for (std::size_t j = 0; j < cells.size(); ++j) ASSERT_EQ(cells[j], b.clusters[k][j]) << "cluster " << k;
    size_sum += c.size;

    // Connected: every cell but the first is reachable from the first through 8-adjacent cluster cells.
    std::vector<bool> in(cells.size(), false);
    in[0] = true;
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t a = 0; a < cells.size(); ++a)
        for (std::size_t z = 0; z < cells.size() && !in[a]; ++z)
          if (in[z] && adjacent8(g, cells[a], cells[z])) in[a] = changed = true;
    }
    EXPECT_EQ(std::count(in.begin(), in.end(), true), static_cast<long>(cells.size())) << "cluster " << k;

    // Centroid: the mean of the cell centres; target: the cell closest to it (ties: the smallest index).
    Vec2 mean = Vec2::Zero();
    for (std::uint32_t i : cells) mean += g.cellCenter(static_cast<int>(i % g.size), static_cast<int>(i / g.size));
    mean /= static_cast<double>(cells.size());
    EXPECT_NEAR((c.centroid_O - mean).norm(), 0.0, 1e-9);
    // Squared distances in m^2: real differences are >= (res / size)^2 (1e-8 here), rounding ~1e-14.
    const auto d2 = [&](std::uint32_t i) {
      return (g.cellCenter(static_cast<int>(i % g.size), static_cast<int>(i / g.size)) - mean).squaredNorm();
    };
    double best = 1e300;
    for (std::uint32_t i : cells) best = std::min(best, d2(i));
    std::uint32_t target = 0;
    for (auto it = cells.rbegin(); it != cells.rend(); ++it)
      if (d2(*it) <= best + 1e-11) target = *it;
    EXPECT_EQ(c.target_cell, target) << "cluster " << k;
    EXPECT_TRUE(r.isKept(c.target_cell));
    EXPECT_NEAR(
        (c.target_O - g.cellCenter(static_cast<int>(target % g.size), static_cast<int>(target / g.size))).norm(), 0.0,
        1e-12);
  }
  EXPECT_EQ(size_sum, r.kept_count);
  // Distinct clusters are not 8-adjacent (else they would be one component).
  for (std::size_t a = 0; a < r.cluster_cells.size(); ++a)
    for (std::size_t z = 0; z < r.cluster_cells.size(); ++z)
      if (adjacent8(g, r.cluster_cells[a], r.cluster_cells[z])) {
        const auto clusterOf = [&](std::size_t pos) {
          std::size_t k = 0;
          while (pos >= r.clusters[k].first + r.clusters[k].size) ++k;
          return k;
        };
        ASSERT_EQ(clusterOf(a), clusterOf(z));
      }
}

}  // namespace

TEST(FrontierDetector, FrontierCellsAndClustersMatchABruteForceOnRandomMaps) {
  struct Config {
    int size;
    double resolution_m;
  };
  const Config configs[] = {{50, 0.1}, {75, 0.2}};
  int with_clusters = 0, fallbacks = 0, runs = 0;
  for (const Config& cfg : configs) {
    for (std::uint64_t seed = 1; seed <= 60; ++seed) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", " + std::to_string(cfg.size) + " x " + std::to_string(cfg.size));
      Rng rng(seed * 1000 + static_cast<std::uint64_t>(cfg.size));
      const WindowGrid g = window(cfg.size, cfg.resolution_m, Vec2(rng.uniform(-20, 20), rng.uniform(-20, 20)));
      const auto classes = randomMap(g, rng);
      Inflation::Params ip;
      ip.robot_radius_m = 0.2;
      Inflation inflation(ip);
      inflation.update(g, classes);
      // The robot usually stands on a seen cell; sometimes anywhere (not free: the fallback).
      int rx = g.size / 2, ry = g.size / 2;
      if (rng.uniform01() < 0.8) {
        for (int tries = 0; tries < 200; ++tries) {
          rx = static_cast<int>(rng.uniformInt(0, g.size - 1));
          ry = static_cast<int>(rng.uniformInt(0, g.size - 1));
          if (classes[g.index(rx, ry)] == CellClass::Traversable) break;
        }
      } else {
        rx = static_cast<int>(rng.uniformInt(0, g.size - 1));
        ry = static_cast<int>(rng.uniformInt(0, g.size - 1));
      }
      const auto p = params(static_cast<int>(rng.uniformInt(1, 6)), seed % 3 == 0);
      FrontierDetector detector(p);
      FrontierResult result;
      detector.update(g, classes, inflation.freeMask(), rx, ry, result);
      expectMatches(g, result, bruteForce(g, classes, inflation.freeMask(), rx, ry, p));
      ++runs;
      with_clusters += result.clusters.empty() ? 0 : 1;
      fallbacks += result.start == FrontierStart::NearestFree ? 1 : 0;
    }
  }
  // The maps are not degenerate: most have clusters, some need the start fallback.
  EXPECT_GT(with_clusters, runs / 2);
  EXPECT_GT(fallbacks, 3);
}

TEST(FrontierDetector, MinClusterSizeDropsSmallClusters) {
  const WindowGrid g = window(20, 0.1);
  std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
  classes[g.index(0, 0)] = CellClass::Unknown;    // corner: frontier (1, 0), (0, 1), (1, 1)
  classes[g.index(10, 10)] = CellClass::Unknown;  // interior: its ring of 8
  const auto mask = traversableMask(classes);
  FrontierResult r;

  FrontierDetector three(params(3));
  three.update(g, classes, mask, 5, 5, r);
  EXPECT_EQ(r.start, FrontierStart::RobotCell);
  EXPECT_EQ(r.reached_count, g.cellCount() - 2);
  EXPECT_EQ(r.frontier_count, 11u);
  ASSERT_EQ(r.clusters.size(), 2u);
  EXPECT_EQ(r.clusters[0].size, 3u);
  EXPECT_EQ(*r.cellsBegin(r.clusters[0]), g.index(1, 0));
  EXPECT_EQ(r.clusters[1].size, 8u);
  // The ring's centroid is the unknown cell itself; the target is a ring cell next to it (smallest index).
  EXPECT_NEAR((r.clusters[1].centroid_O - g.cellCenter(10, 10)).norm(), 0.0, 1e-9);
  EXPECT_EQ(r.clusters[1].target_cell, g.index(10, 9));
  EXPECT_NEAR((r.clusters[0].centroid_O - (g.cellCenter(1, 0) + g.cellCenter(0, 1) + g.cellCenter(1, 1)) / 3.0).norm(),
              0.0, 1e-9);
  EXPECT_EQ(r.clusters[0].target_cell, g.index(1, 1));  // nearest the centroid (2/3, 2/3)

  FrontierDetector four(params(4));
  four.update(g, classes, mask, 5, 5, r);
  ASSERT_EQ(r.clusters.size(), 1u);
  EXPECT_EQ(r.clusters[0].size, 8u);
  EXPECT_EQ(r.clusters[0].id, 0);
  EXPECT_EQ(r.frontier_count, 11u);
  EXPECT_EQ(r.kept_count, 8u);
  EXPECT_TRUE(r.isFrontier(g.index(1, 1)));
  EXPECT_FALSE(r.isKept(g.index(1, 1)));

  FrontierDetector nine(params(9));
  nine.update(g, classes, mask, 5, 5, r);
  EXPECT_TRUE(r.clusters.empty());
  EXPECT_EQ(r.kept_count, 0u);
  EXPECT_EQ(r.frontier_count, 11u);
}

TEST(FrontierDetector, TheWaveIsFourConnected) {
  // Two free regions that touch only at a corner: (4, 4) and (5, 5). The right one is not reached.
  const WindowGrid g = window(10, 0.1);
  std::vector<CellClass> classes(g.cellCount(), CellClass::NonTraversable);
  for (int iy = 0; iy <= 4; ++iy)
    for (int ix = 0; ix <= 4; ++ix) classes[g.index(ix, iy)] = CellClass::Traversable;
  for (int iy = 5; iy <= 9; ++iy)
    for (int ix = 5; ix <= 9; ++ix) classes[g.index(ix, iy)] = CellClass::Traversable;
  classes[g.index(9, 9)] = CellClass::Unknown;
  const auto mask = traversableMask(classes);
  FrontierDetector detector(params(1));
  FrontierResult r;
  detector.update(g, classes, mask, 1, 1, r);
  EXPECT_EQ(r.reached_count, 25u);
  EXPECT_FALSE(r.isReached(g.index(5, 5)));
  EXPECT_EQ(r.frontier_count, 0u);
  detector.update(g, classes, mask, 7, 7, r);
  EXPECT_EQ(r.reached_count, 24u);
  EXPECT_EQ(r.frontier_count, 3u);
}

TEST(FrontierDetector, ARobotOnANonFreeCellStartsFromTheNearestFreeCell) {
  // Robot at (10, 10), an obstacle at (11, 10): inflation by 2 cells blocks the robot's cell. The nearest
  // free cells are (9, 9) and (9, 11), sqrt(2) cells away; the smaller index wins.
  const WindowGrid g = window(30, 0.1);
  std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
  classes[g.index(11, 10)] = CellClass::NonTraversable;
  for (int ix = 0; ix < g.size; ++ix) classes[g.index(ix, 29)] = CellClass::Unknown;
  Inflation::Params ip;
  ip.robot_radius_m = 0.2;
  Inflation inflation(ip);
  inflation.update(g, classes);
  ASSERT_FALSE(inflation.isFree(10, 10));
  ASSERT_TRUE(inflation.isFree(9, 9));

  FrontierResult r;
  FrontierDetector detector(params(3, false, 0.5));
  detector.update(g, classes, inflation.freeMask(), 10, 10, r);
  EXPECT_EQ(r.start, FrontierStart::NearestFree);
  EXPECT_EQ(r.start_cell, g.index(9, 9));
  EXPECT_EQ(r.reached_count, inflation.freeCount());
  ASSERT_EQ(r.clusters.size(), 1u);  // the row below the unknown top row
  EXPECT_EQ(r.clusters[0].size, 30u);
  expectMatches(g, r, bruteForce(g, classes, inflation.freeMask(), 10, 10, params(3, false, 0.5)));

  // A radius too small to reach a free cell: no start, nothing reached, no frontiers.
  FrontierDetector near(params(3, false, 0.1));
  near.update(g, classes, inflation.freeMask(), 10, 10, r);
  EXPECT_EQ(r.start, FrontierStart::None);
  EXPECT_EQ(r.reached_count, 0u);
  EXPECT_EQ(r.frontier_count, 0u);
  EXPECT_TRUE(r.clusters.empty());
  for (std::uint8_t f : r.flags) EXPECT_EQ(f, 0);
}

TEST(FrontierDetector, AnAllKnownMapHasNoFrontiersUnlessTheWindowEdgeCounts) {
  const WindowGrid g = window(40, 0.1);
  std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
  for (int iy = 5; iy < 35; ++iy) classes[g.index(20, iy)] = CellClass::NonTraversable;
  Inflation::Params ip;
  Inflation inflation(ip);
  inflation.update(g, classes);
  FrontierResult r;
  FrontierDetector detector(params(3));
  detector.update(g, classes, inflation.freeMask(), 10, 20, r);
  EXPECT_EQ(r.start, FrontierStart::RobotCell);
  EXPECT_EQ(r.reached_count, inflation.freeCount());
  EXPECT_EQ(r.frontier_count, 0u);
  EXPECT_TRUE(r.clusters.empty());

  // With the window edge as unknown: the border ring of free cells is one cluster.
  FrontierDetector edge(params(3, true));
  edge.update(g, classes, inflation.freeMask(), 10, 20, r);
  EXPECT_EQ(r.frontier_count, 4u * 39u);
  ASSERT_EQ(r.clusters.size(), 1u);
  EXPECT_EQ(r.clusters[0].size, 4u * 39u);
  expectMatches(g, r, bruteForce(g, classes, inflation.freeMask(), 10, 20, params(3, true)));
}

TEST(FrontierDetector, UnknownCellsSeenBeforeMakeNoFrontier) {
  // A known 20 x 40 strip beside an unknown one; half of the unknown strip's rows were known once (forgotten).
  const WindowGrid g = window(40, 0.1);
  std::vector<CellClass> classes(g.cellCount(), CellClass::Unknown);
  std::vector<std::uint8_t> seen(g.cellCount(), 0);
  for (int iy = 0; iy < 40; ++iy)
    for (int ix = 0; ix < 40; ++ix) {
      if (ix < 20) classes[g.index(ix, iy)] = CellClass::Traversable;
      else if (iy < 20) seen[g.index(ix, iy)] = 1;
    }
  const auto free = traversableMask(classes);
  FrontierDetector detector(params(3));
  FrontierResult all, fresh;
  detector.update(g, classes, free, 5, 20, all);
  detector.update(g, classes, free, 5, 20, fresh, &seen);
  // Without the mask: the whole column ix = 19 borders unknown cells. With it: only the rows that see a never-known
  // neighbour (iy >= 19: row 19's diagonal neighbour (20, 20) was never known).
  EXPECT_EQ(all.frontier_count, 40u);
  EXPECT_EQ(fresh.frontier_count, 21u);
  for (int iy = 0; iy < 40; ++iy) EXPECT_EQ(fresh.isFrontier(g.index(19, iy)), iy >= 19) << "row " << iy;
  EXPECT_EQ(fresh.reached_count, all.reached_count);  // the wave is the same
  std::vector<std::uint8_t> short_mask(10, 0);
  expectContains(errorOf([&] { detector.update(g, classes, free, 5, 20, fresh, &short_mask); }),
                 {"FrontierDetector: seen_before has 10 cells, the 40 x 40 window 1600"});
}

TEST(FrontierDetector, AnEmptyMapGivesOneFrontierCellAndNoCluster) {
  // Nothing seen but the robot's own cell: it is the only frontier cell, a cluster of 1, dropped at the
  // default minimum size; kept with min_cluster_cells 1.
  const WindowGrid g = window(50, 0.1);
  std::vector<CellClass> classes(g.cellCount(), CellClass::Unknown);
  classes[g.index(25, 25)] = CellClass::Traversable;
  Inflation inflation(Inflation::Params{});
  inflation.update(g, classes);
  ASSERT_TRUE(inflation.isFree(25, 25));
  FrontierResult r;
  FrontierDetector detector(FrontierDetector::Params{});
  detector.update(g, classes, inflation.freeMask(), 25, 25, r);
  EXPECT_EQ(r.start, FrontierStart::RobotCell);
  EXPECT_EQ(r.reached_count, 1u);
  EXPECT_EQ(r.frontier_count, 1u);
  EXPECT_TRUE(r.clusters.empty());

  FrontierDetector one(params(1));
  one.update(g, classes, inflation.freeMask(), 25, 25, r);
  ASSERT_EQ(r.clusters.size(), 1u);
  EXPECT_EQ(r.clusters[0].size, 1u);
  EXPECT_EQ(r.clusters[0].target_cell, g.index(25, 25));
  EXPECT_NEAR((r.clusters[0].centroid_O - g.cellCenter(25, 25)).norm(), 0.0, 1e-12);

  // Not even the robot's cell seen: no start.
  classes[g.index(25, 25)] = CellClass::Unknown;
  inflation.update(g, classes);
  detector.update(g, classes, inflation.freeMask(), 25, 25, r);
  EXPECT_EQ(r.start, FrontierStart::None);
  EXPECT_EQ(r.frontier_count, 0u);
  EXPECT_TRUE(r.clusters.empty());
}

TEST(FrontierDetector, IsDeterministicAndReusesItsBuffers) {
  const WindowGrid g = window(75, 0.2);
  Inflation::Params ip;
  Inflation inflation(ip);
  FrontierDetector detector(FrontierDetector::Params{});
  FrontierResult r, again;
  Rng rng(11);
  auto classes = randomMap(g, rng);
  inflation.update(g, classes);
  detector.update(g, classes, inflation.freeMask(), 37, 37, r);
  const auto* flags = r.flags.data();
  const auto* clusters = r.clusters.data();
  const auto* cells = r.cluster_cells.data();
  const std::size_t bytes = r.memoryBytes() + detector.memoryBytes();
  for (int frame = 0; frame < 30; ++frame) {
    SCOPED_TRACE("frame " + std::to_string(frame));
    classes = randomMap(g, rng);
    inflation.update(g, classes);
    detector.update(g, classes, inflation.freeMask(), 37, 37, r);
    EXPECT_EQ(r.flags.data(), flags);
    EXPECT_EQ(r.clusters.data(), clusters);
    EXPECT_EQ(r.cluster_cells.data(), cells);
    EXPECT_EQ(r.memoryBytes() + detector.memoryBytes(), bytes);

    FrontierDetector other(FrontierDetector::Params{});
    other.update(g, classes, inflation.freeMask(), 37, 37, again);
    EXPECT_EQ(again.flags, r.flags);
    EXPECT_EQ(again.cluster_cells, r.cluster_cells);
    ASSERT_EQ(again.clusters.size(), r.clusters.size());
    for (std::size_t k = 0; k < r.clusters.size(); ++k) {
      EXPECT_EQ(again.clusters[k].first, r.clusters[k].first);
      EXPECT_EQ(again.clusters[k].target_cell, r.clusters[k].target_cell);
      EXPECT_EQ(again.clusters[k].centroid_O, r.clusters[k].centroid_O);
    }
  }
}

TEST(FrontierDetector, ADenseLatticeOfClustersFitsTheReservedBuffers) {
  // Unknown cells every 4 cells: each has its own ring of 8 frontier cells (clipped at the window edge),
  // nearly the most clusters a window can hold. The buffers sized on the first (empty) update must hold them.
  for (int size : {50, 75}) {
    for (int m : {1, 3, 8}) {
      SCOPED_TRACE(std::to_string(size) + " x " + std::to_string(size) + ", min_cluster_cells " + std::to_string(m));
      const WindowGrid g = window(size, 0.1);
      std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
      FrontierDetector detector(params(m));
      FrontierResult r;
      detector.update(g, classes, traversableMask(classes), 2, 2, r);
      EXPECT_TRUE(r.clusters.empty());
      const auto* clusters = r.clusters.data();
      const auto* cells = r.cluster_cells.data();
      const std::size_t bytes = r.memoryBytes() + detector.memoryBytes();
      for (int iy = 0; iy < size; iy += 4)
        for (int ix = 0; ix < size; ix += 4) classes[g.index(ix, iy)] = CellClass::Unknown;
      const auto mask = traversableMask(classes);
      detector.update(g, classes, mask, 2, 2, r);
      const std::size_t per_side = static_cast<std::size_t>((size + 3) / 4);
      EXPECT_GT(r.frontier_count, 0u);
      if (m <= 3) {
        EXPECT_EQ(r.clusters.size(), per_side * per_side);
      } else {
        EXPECT_GE(r.clusters.size(), (per_side - 2) * (per_side - 2));
      }
      EXPECT_EQ(r.clusters.data(), clusters);
      EXPECT_EQ(r.cluster_cells.data(), cells);
      EXPECT_EQ(r.memoryBytes() + detector.memoryBytes(), bytes);
      expectMatches(g, r, bruteForce(g, classes, mask, 2, 2, params(m)));
    }
  }
}

TEST(FrontierDetector, RefusesBadParametersAndInput) {
  expectContains(errorOf([] { FrontierDetector bad(params(0)); }), {"FrontierDetector", "min_cluster_cells", ">= 1"});
  expectContains(errorOf([] { FrontierDetector bad(params(3, false, -1.0)); }),
                 {"FrontierDetector", "start_search_radius_m"});

  FrontierDetector detector(FrontierDetector::Params{});
  FrontierResult r;
  const WindowGrid g = window(10, 0.1);
  const std::vector<CellClass> classes(100, CellClass::Traversable);
  const std::vector<std::uint8_t> mask(100, 1);
  expectContains(errorOf([&] { detector.update(g, std::vector<CellClass>(50), mask, 1, 1, r); }),
                 {"FrontierDetector", "classes has 50 cells", "10 x 10 window", "100"});
  expectContains(errorOf([&] { detector.update(g, classes, std::vector<std::uint8_t>(101), 1, 1, r); }),
                 {"FrontierDetector", "free mask has 101 cells"});
  expectContains(errorOf([&] { detector.update(g, classes, mask, 10, 3, r); }),
                 {"FrontierDetector", "robot cell (10, 3)", "outside"});
  expectContains(errorOf([&] { detector.update(window(10, -0.1), classes, mask, 1, 1, r); }),
                 {"FrontierDetector", "resolution_m"});
}

// A window wider than 1024 cells (a baseline's global costmap over the 200 m large scene is about 2000) with a
// cluster big enough that the exact centroid arithmetic leaves int64: 3100 x 3100 cells, every even row free and
// column 0 free, the rest unknown, so every free cell is a frontier cell of one cluster of about 4.8 million cells
// (T * ix - X reaches 7.5e9, its square 5.6e19: int64 squares wrap, and a corner cell would win). Its target is the
// cell nearest to the centroid, found by brute force.
TEST(FrontierDetector, WideWindowsAndHugeClustersKeepTheExactTarget) {
  const int s = 3100;
  const WindowGrid g = window(s, 0.1, Vec2(0.0, 0.0));
  std::vector<CellClass> classes(g.cellCount(), CellClass::Unknown);
  for (int iy = 0; iy < s; ++iy)
    for (int ix = 0; ix < s; ++ix)
      if (iy % 2 == 0 || ix == 0) classes[g.index(ix, iy)] = CellClass::Traversable;
  FrontierResult r;
  FrontierDetector detector(params());
  detector.update(g, classes, traversableMask(classes), 0, 0, r);
  ASSERT_EQ(r.clusters.size(), 1u);
  const FrontierCluster& c = r.clusters[0];
  const std::size_t free_cells = static_cast<std::size_t>(s / 2) * s + s / 2;
  EXPECT_EQ(c.size, free_cells);
  double sx = 0.0, sy = 0.0;
  for (int iy = 0; iy < s; ++iy)
    for (int ix = 0; ix < s; ++ix)
      if (classes[g.index(ix, iy)] == CellClass::Traversable) {
        sx += ix;
        sy += iy;
      }
  const double mx = sx / free_cells, my = sy / free_cells;
  std::size_t best = 0;
  double best_d2 = 1e300;
  for (int iy = 0; iy < s; ++iy)
    for (int ix = 0; ix < s; ++ix)
      if (classes[g.index(ix, iy)] == CellClass::Traversable) {
        const double d2 = (ix - mx) * (ix - mx) + (iy - my) * (iy - my);
        if (d2 < best_d2) {
          best_d2 = d2;
          best = g.index(ix, iy);
        }
      }
  EXPECT_EQ(c.target_cell, best) << "target (" << c.target_cell % s << ", " << c.target_cell / s << "), expected ("
                                 << best % s << ", " << best / s << ")";
}
