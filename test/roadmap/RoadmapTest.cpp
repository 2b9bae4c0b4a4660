#include "hitmap/roadmap/Roadmap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/common/Rng.h"
#include "hitmap/map/Inflation.h"
#include "support/OccupancyMaps.h"

using hitmap::Rng;
using hitmap::Vec2;
using hitmap::Vec2i;
using hitmap::map::CellClass;
using hitmap::map::OccupancyGrid;
using hitmap::roadmap::Roadmap;
using hitmap::roadmap::RoadmapEdge;
using hitmap::roadmap::RoadmapVertex;

using hitmap::test::makeMap;

namespace {

// Random obstacles (discs and boxes) and unknown patches over global cells, the same for any window.
struct RandomWorld {
  struct Blob {
    int x, y, r;
    CellClass c;
  };
  std::vector<Blob> blobs;
  RandomWorld(std::uint64_t seed, int extent, int count) {
    Rng rng(seed);
    for (int n = 0; n < count; ++n)
      blobs.push_back({static_cast<int>(rng.uniform(-extent, extent)), static_cast<int>(rng.uniform(-extent, extent)),
                       static_cast<int>(rng.uniform(0, 4)),
                       rng.uniform(0, 1) < 0.7 ? CellClass::NonTraversable : CellClass::Unknown});
  }
  CellClass operator()(int gx, int gy) const {
    for (const Blob& b : blobs)
      if (std::abs(gx - b.x) <= b.r && std::abs(gy - b.y) <= b.r) return b.c;
    return CellClass::Traversable;
  }
};

using PointKey = std::tuple<long, long>;
PointKey keyOf(const Vec2& p) { return {std::lround(p.x() * 1000), std::lround(p.y() * 1000)}; }

// Vertex positions and edges (as position pairs) of a roadmap: what must not depend on its history.
std::pair<std::set<PointKey>, std::set<std::pair<PointKey, PointKey>>> shape(const Roadmap& r) {
  std::set<PointKey> vs;
  std::map<std::uint32_t, PointKey> at;
  for (const RoadmapVertex& v : r.vertices()) {
    vs.insert(keyOf(v.position_O));
    at[v.uid] = keyOf(v.position_O);
  }
  std::set<std::pair<PointKey, PointKey>> es;
  for (const RoadmapEdge& e : r.edges()) {
    auto a = at.at(e.a), b = at.at(e.b);
    es.insert(std::minmax(a, b));
  }
  return {vs, es};
}

// 4-connected components of the free cells (window order).
std::vector<int> freeComponents(const OccupancyGrid& m) {
  const int n = m.grid.size;
  std::vector<int> label(m.grid.cellCount(), -1);
  int next = 0;
  for (int start = 0; start < n * n; ++start) {
    if (!m.free[start] || label[start] >= 0) continue;
    std::vector<int> q{start};
    label[start] = next;
    for (std::size_t h = 0; h < q.size(); ++h) {
      const int c = q[h], x = c % n, y = c / n;
      const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
      for (int d = 0; d < 4; ++d) {
        if (nx[d] < 0 || ny[d] < 0 || nx[d] >= n || ny[d] >= n) continue;
        const int nc = ny[d] * n + nx[d];
        if (m.free[nc] && label[nc] < 0) {
          label[nc] = next;
          q.push_back(nc);
        }
      }
    }
    ++next;
  }
  return label;
}

struct Config {
  int size;
  double res, interval;
};
const Config kConfigs[] = {{50, 0.1, 0.3}, {75, 0.2, 0.8}};  // Table I: simulation and real-world-like

}  // namespace

TEST(Roadmap, OpenFloorIsTheFullLatticeWithAllEightNeighbourEdges) {
  for (const Config& c : kConfigs) {
    SCOPED_TRACE("res " + std::to_string(c.res));
    const OccupancyGrid m = makeMap(c.size, c.res, Vec2i(-c.size / 2, -c.size / 2),
                                    [](int, int) { return CellClass::Traversable; });
    Roadmap r(Roadmap::Params{c.interval});
    const auto& u = r.update(m, nullptr, 1, 0);
    const int k = r.cellsPerInterval(), h = k / 2;
    // Bins whose k cells per axis lie in [o, o + n - 1].
    const int o = -c.size / 2;
    int b0 = static_cast<int>(std::ceil((o + h) / static_cast<double>(k)));
    int b1 = static_cast<int>(std::floor((o + c.size - k + h) / static_cast<double>(k)));
    const int bins = b1 - b0 + 1;
    EXPECT_EQ(r.vertexCount(), static_cast<std::size_t>(bins * bins));
    EXPECT_EQ(r.edgeCount(), static_cast<std::size_t>(2 * bins * (bins - 1) + 2 * (bins - 1) * (bins - 1)));
    EXPECT_EQ(u.dirty_bins, static_cast<std::size_t>(bins * bins));
    for (const RoadmapVertex& v : r.vertices()) {  // each on its lattice point
      EXPECT_EQ(v.cell.x(), k * v.bin.i);
      EXPECT_EQ(v.cell.y(), k * v.bin.j);
      EXPECT_NEAR(v.position_O.x(), (k * v.bin.i + 0.5) * c.res, 1e-9);
      EXPECT_EQ(v.submap_id, 0);
      EXPECT_FALSE(v.frontier);
    }
    for (const RoadmapEdge& e : r.edges()) {
      EXPECT_LT(e.a, e.b);
      const double len = e.length_m;
      EXPECT_TRUE(std::abs(len - c.interval) < 1e-5 || std::abs(len - c.interval * std::sqrt(2.0)) < 1e-5) << len;
    }
    // Nothing changed: the second frame places nothing and checks nothing.
    const auto& again = r.update(m, nullptr, 2, 0);
    EXPECT_EQ(again.dirty_bins, 0u);
    EXPECT_EQ(again.checked_edges, 0u);
    EXPECT_EQ(r.vertices().front().last_seen_frame, 2u);
  }
}

TEST(Roadmap, EveryFreeCellIsWithinHalfALatticeDiagonalOfAVertexOfItsComponent) {
  for (const Config& c : kConfigs)
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", res " + std::to_string(c.res));
      const RandomWorld world(seed, c.size, 40 + 10 * static_cast<int>(seed));
      const Vec2i origin(-c.size / 2 + static_cast<int>(seed), -c.size / 2 - static_cast<int>(seed));
      const OccupancyGrid m = makeMap(c.size, c.res, origin, world);
      Roadmap r(Roadmap::Params{c.interval});
      r.update(m, nullptr, 1, 0);
      const int k = r.cellsPerInterval(), h = k / 2, n = c.size;
      const std::vector<int> label = freeComponents(m);
      const double radius = k * c.res * std::sqrt(2.0) / 2.0 + 1e-9;
      std::vector<RoadmapVertex> vs = r.vertices();
      std::size_t checked = 0;
      for (const RoadmapVertex& v : vs) {  // vertices stand on free cells
        int ix = 0, iy = 0;
        ASSERT_TRUE(m.grid.cellOf(v.position_O, ix, iy));
        ASSERT_TRUE(m.free[m.grid.index(ix, iy)]);
      }
      for (int iy = 0; iy < n; ++iy)
        for (int ix = 0; ix < n; ++ix) {
          const std::size_t i = m.grid.index(ix, iy);
          if (!m.free[i]) continue;
          // Only cells of live bins (whole bin inside the window) are covered.
          const int gx = origin.x() + ix, gy = origin.y() + iy;
          const int bi = static_cast<int>(std::floor((gx + h) / static_cast<double>(k)));
          const int bj = static_cast<int>(std::floor((gy + h) / static_cast<double>(k)));
          if (k * bi - h < origin.x() || k * bi - h + k - 1 >= origin.x() + n || k * bj - h < origin.y() ||
              k * bj - h + k - 1 >= origin.y() + n)
            continue;
          const Vec2 p = m.grid.cellCenter(ix, iy);
          bool covered = false;
          for (const RoadmapVertex& v : vs) {
            int vx = 0, vy = 0;
            m.grid.cellOf(v.position_O, vx, vy);
            if (label[m.grid.index(vx, vy)] == label[i] && (v.position_O - p).norm() <= radius) {
              covered = true;
              break;
            }
          }
          ASSERT_TRUE(covered) << "free cell " << ix << "," << iy << " has no vertex of its component within "
                               << radius << " m";
          ++checked;
        }
      EXPECT_GT(checked, static_cast<std::size_t>(n * n / 3));
      // Edges never cross a cell that is not free.
      for (const RoadmapEdge& e : r.edges())
        ASSERT_TRUE(hitmap::map::segmentIsFree(m, r.findVertex(e.a)->position_O, r.findVertex(e.b)->position_O));
    }
}

TEST(Roadmap, IncrementalUpdatesEqualARoadmapBuiltFromScratch) {
  for (const Config& c : kConfigs)
    for (std::uint64_t seed = 11; seed <= 14; ++seed) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", res " + std::to_string(c.res));
      Rng rng(seed);
      RandomWorld world(seed, 3 * c.size, 300);
      Roadmap r(Roadmap::Params{c.interval});
      Vec2i origin(-c.size / 2, -c.size / 2);
      std::size_t placed = 0, total = 0;
      for (std::uint32_t frame = 1; frame <= 40; ++frame) {
        // The window moves a few cells at a time, the world changes a little (a blob appears or goes).
        origin += Vec2i(static_cast<int>(rng.uniform(-3, 4)), static_cast<int>(rng.uniform(-3, 4)));
        if (rng.uniform(0, 1) < 0.5) {
          const std::size_t b = static_cast<std::size_t>(rng.uniform(0, world.blobs.size()));
          world.blobs[b].x = origin.x() + static_cast<int>(rng.uniform(0, c.size));
          world.blobs[b].y = origin.y() + static_cast<int>(rng.uniform(0, c.size));
        }
        const OccupancyGrid m = makeMap(c.size, c.res, origin, world);
        const auto& u = r.update(m, nullptr, frame, 0);
        placed += u.dirty_bins;
        Roadmap fresh(Roadmap::Params{c.interval});
        const auto& f = fresh.update(m, nullptr, frame, 0);
        total += f.dirty_bins;
        ASSERT_EQ(shape(r), shape(fresh)) << "frame " << frame;
      }
      // Incremental: far fewer bins placed than a rebuild every frame would place.
      EXPECT_LT(placed, total / 2) << placed << " of " << total;
    }
}

TEST(Roadmap, VerticesKeepTheirUidWhileTheirCellStaysAndLeavingBinsAreHandedOutOnce) {
  const Config c = kConfigs[0];
  const auto floor = [](int gx, int gy) {
    return (gx == 7 && gy >= -3 && gy <= 3) ? CellClass::NonTraversable : CellClass::Traversable;
  };
  Roadmap r(Roadmap::Params{c.interval});
  r.update(makeMap(c.size, c.res, Vec2i(-25, -25), floor), nullptr, 1, 3);
  std::map<PointKey, std::uint32_t> uid_at;
  for (const auto& v : r.vertices()) uid_at[keyOf(v.position_O)] = v.uid;
  const std::size_t before_v = r.vertexCount();
  const std::size_t before_e = r.edgeCount();
  const std::vector<RoadmapEdge> before_edges = r.edges();

  // Move the window 7 cells east: bins of the two westmost columns... leave.
  const auto& u = r.update(makeMap(c.size, c.res, Vec2i(-18, -25), floor), nullptr, 2, 4);
  std::set<std::uint32_t> leaving;
  for (const auto& v : u.leaving_vertices) {
    leaving.insert(v.uid);
    EXPECT_EQ(v.submap_id, 3);
    EXPECT_LT(v.cell.x(), -18 + 1);  // its bin is no longer wholly inside
  }
  EXPECT_FALSE(leaving.empty());
  // Every edge of a leaving vertex, once.
  std::set<std::pair<std::uint32_t, std::uint32_t>> expected, got;
  for (const auto& e : before_edges)
    if (leaving.count(e.a) || leaving.count(e.b)) expected.insert({e.a, e.b});
  for (const auto& e : u.leaving_edges) EXPECT_TRUE(got.insert({e.a, e.b}).second) << "edge handed out twice";
  EXPECT_EQ(got, expected);
  // Staying vertices keep their uids; new ones get new uids and the new submap id.
  std::size_t kept = 0;
  for (const auto& v : r.vertices()) {
    auto it = uid_at.find(keyOf(v.position_O));
    if (it != uid_at.end()) {
      EXPECT_EQ(it->second, v.uid);
      EXPECT_EQ(v.submap_id, 3);
      ++kept;
    } else {
      EXPECT_EQ(v.submap_id, 4);
      EXPECT_EQ(v.created_frame, 2u);
    }
  }
  EXPECT_EQ(kept + leaving.size(), before_v);
  EXPECT_GT(before_e, 0u);
  EXPECT_TRUE(u.removed_uids.empty());
}

TEST(Roadmap, FrontierFlagMarksTheVertexNearestToAKeptFrontierCellOfItsBin) {
  const Config c = kConfigs[0];
  // Known floor in the west half, unknown in the east: a frontier along the border column.
  const int border = 0;
  const auto world = [&](int gx, int) { return gx < border ? CellClass::Traversable : CellClass::Unknown; };
  const OccupancyGrid m = makeMap(c.size, c.res, Vec2i(-25, -25), world);
  hitmap::frontier::FrontierDetector detector(hitmap::frontier::FrontierDetector::Params{});
  hitmap::frontier::FrontierResult fr;
  // The frontier detector needs the robot's cell: the window centre (global cell 0 is Unknown; -5 is known).
  hitmap::map::Inflation::Params ip;
  ip.robot_radius_m = 0.2;
  hitmap::map::Inflation inflation(ip);
  inflation.update(m.grid, m.classes);
  detector.update(m.grid, m.classes, inflation.freeMask(), 20, 25, fr);
  ASSERT_GT(fr.kept_count, 0u);
  Roadmap r(Roadmap::Params{c.interval});
  r.update(m, &fr, 1, 0);
  std::size_t flagged = 0;
  for (const auto& v : r.vertices()) {
    // The frontier cells are the column just west of the border; their bins' vertices are flagged.
    const int k = r.cellsPerInterval(), h = k / 2;
    const bool bin_has_frontier = k * v.bin.i - h <= border - 1 && border - 1 <= k * v.bin.i - h + k - 1;
    EXPECT_EQ(v.frontier, bin_has_frontier) << v.cell.transpose();
    flagged += v.frontier;
  }
  EXPECT_GT(flagged, 5u);
}

TEST(Roadmap, RefusesAnIntervalThatIsNotAWholeNumberOfCellsAndAResolutionChange) {
  EXPECT_THROW(Roadmap(Roadmap::Params{0.0}), hitmap::Error);
  EXPECT_THROW(Roadmap(Roadmap::Params{std::nan("")}), hitmap::Error);
  const auto open = [](int, int) { return CellClass::Traversable; };
  Roadmap r(Roadmap::Params{0.25});
  try {
    r.update(makeMap(50, 0.1, Vec2i(0, 0), open), nullptr, 1, 0);
    FAIL() << "0.25 m at 0.1 m accepted";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("sample_interval_m"), std::string::npos) << e.what();
  }
  Roadmap ok(Roadmap::Params{0.4});
  ok.update(makeMap(50, 0.1, Vec2i(0, 0), open), nullptr, 1, 0);
  try {
    ok.update(makeMap(50, 0.2, Vec2i(0, 0), open), nullptr, 2, 0);
    FAIL() << "resolution change accepted";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos) << e.what();
  }
  ok.reset();
  EXPECT_NO_THROW(ok.update(makeMap(50, 0.2, Vec2i(0, 0), open), nullptr, 3, 0));
}

TEST(Roadmap, WithAFrontierResultVerticesStandOnlyWhereTheWaveReachedFromTheRobot) {
  const Config c = kConfigs[0];
  // A wall across the window at global x = 5: the robot (window centre, x = 0) is west of it.
  const auto world = [](int gx, int) { return gx == 5 ? CellClass::NonTraversable : CellClass::Traversable; };
  const OccupancyGrid m = makeMap(c.size, c.res, Vec2i(-25, -25), world);
  hitmap::frontier::FrontierDetector detector(hitmap::frontier::FrontierDetector::Params{});
  hitmap::frontier::FrontierResult fr;
  detector.update(m.grid, m.classes, m.free, 25, 25, fr);
  Roadmap reach(Roadmap::Params{c.interval});
  reach.update(m, &fr, 1, 0);
  Roadmap::Params all_params{c.interval};
  all_params.reachable_only = false;
  Roadmap all(all_params);
  all.update(m, &fr, 1, 0);
  std::size_t east = 0;
  for (const auto& v : reach.vertices()) EXPECT_LT(v.cell.x(), 5) << v.cell.transpose();
  for (const auto& v : all.vertices()) east += v.cell.x() > 5;
  EXPECT_GT(east, 20u) << "the far side has vertices when reachability is off";
  EXPECT_EQ(all.vertexCount(), reach.vertexCount() + east);
}
