#include "hitmap/topology/ComponentGraph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/topology/LocalArea.h"
#include "hitmap/topology/Topology.h"
#include "support/OccupancyMaps.h"

using hitmap::Pose2;
using hitmap::Vec2;
using hitmap::Vec2i;
using hitmap::map::CellClass;
using hitmap::roadmap::Roadmap;
using hitmap::topology::ComponentGraph;
using hitmap::topology::LocalArea;
using hitmap::topology::Topology;

namespace {

constexpr int kK = 3;  // cells per lattice interval (0.3 m at 0.1 m)
constexpr double kRes = 0.1;
constexpr int kWindow = 50;  // cells: a 5 m window

struct Drive {
  hitmap::map::OccupancyGrid map;
  Roadmap roadmap{Roadmap::Params{0.3}};
  Topology topology{Topology::Params{}};  // a submap every 5 m
  ComponentGraph components;
  int frame = 1;

  // One frame with the window centred on global cell (cx, cy); classOf(gx, gy) gives the truth.
  template <typename F>
  void step(int cx, int cy, F classOf) {
    map = hitmap::test::makeMap(kWindow, kRes, Vec2i(cx - kWindow / 2, cy - kWindow / 2), classOf);
    topology.advance(Pose2((cx + 0.5) * kRes, (cy + 0.5) * kRes, 0.0), frame, kK, kRes);
    topology.freeze(roadmap.update(map, nullptr, frame, topology.currentId()));
    components.update(topology);
    ++frame;
  }
};

// Two corridors along x, 1.5 m wide, split by a wall along y = 0 (cells -2 .. 1): no roadmap edge crosses it.
CellClass twoCorridors(int, int gy) {
  if (gy >= -2 && gy <= 1) return CellClass::NonTraversable;
  return std::abs(gy) <= 20 ? CellClass::Traversable : CellClass::NonTraversable;
}

}  // namespace

TEST(ComponentGraph, SplitsEachFrozenSubmapIntoItsConnectedPartsAndJoinsThemOnlyWhereTheRoadmapDoes) {
  Drive d;
  for (int step = 0; step <= 60; ++step) d.step(3 * step, 0, twoCorridors);  // 18 m east
  const int frozen = d.topology.currentId();
  ASSERT_GE(frozen, 3);
  // Every frozen submap: a north and a south part, nothing else (the window sees both corridors).
  ASSERT_EQ(d.components.componentCount(), static_cast<std::size_t>(2 * frozen));
  std::size_t vertices = 0;
  for (int s = 0; s < frozen; ++s) {
    ASSERT_EQ(d.components.componentsOf(s), 2u) << "submap " << s;
    const auto submap = d.topology.submap(s);
    for (std::uint32_t i = 0; i < submap->vertexCount(); ++i) {
      const auto c = d.components.componentOf(s, i);
      ASSERT_GE(c, 0);
      const bool north = submap->positionAtFreezing(i).y() > 0.0;
      const bool centroid_north = d.components.component(static_cast<std::uint32_t>(c)).centroid_M.y() > 0.0;
      EXPECT_EQ(north, centroid_north) << "submap " << s << " vertex " << i;
      ++vertices;
    }
  }
  std::uint32_t counted = 0;
  for (std::uint32_t c = 0; c < d.components.componentCount(); ++c) counted += d.components.component(c).vertex_count;
  EXPECT_EQ(counted, vertices);
  EXPECT_EQ(d.components.componentOf(frozen, 0), -1);  // the current submap is not in the graph

  // From submap 0's north part the search reaches every north part, in order along x, and no south part.
  std::vector<Vec2> centroids;
  d.components.centroidsInOdometry(d.topology, centroids);
  const std::uint32_t north0 = centroids[0].y() > 0.0 ? 0 : 1;
  std::vector<double> cost;
  std::vector<std::uint32_t> parent;
  d.components.search({{north0, 0.0}}, centroids, cost, parent);
  for (std::uint32_t c = 0; c < d.components.componentCount(); ++c) {
    EXPECT_EQ(std::isfinite(cost[c]), centroids[c].y() > 0.0) << "component " << c;
    if (!std::isfinite(cost[c]) || c == north0) continue;
    // Along a straight corridor the route's cost is the centroids' spread in x (they lie on one line).
    EXPECT_NEAR(cost[c], std::abs(centroids[c].x() - centroids[north0].x()), 0.3) << "component " << c;
    EXPECT_LT(centroids[parent[c]].x(), centroids[c].x());
  }
}

TEST(ComponentGraph, SearchFromALocalAreaFollowsNoEdgeFromAStartToAnotherLocalComponentButMayComeBackIntoOne) {
  // The north corridor's parts form a chain along x, one per submap. A planner's local area holds some submaps: it
  // answers for the edges between their components, so a start (a component the local area reaches) does not
  // reach another local component through the component graph, while a route out of the local components may
  // come back into one (round a loop longer than the area).
  Drive d;
  for (int step = 0; step <= 90; ++step) d.step(3 * step, 0, twoCorridors);  // 27 m east
  ASSERT_GE(d.topology.currentId(), 4);
  std::vector<Vec2> centroids;
  d.components.centroidsInOdometry(d.topology, centroids);
  auto northOf = [&](int submap) {
    for (std::uint32_t c = 0; c < d.components.componentCount(); ++c)
      if (d.components.component(c).submap == submap && centroids[c].y() > 0.0) return c;
    ADD_FAILURE() << "no north part in submap " << submap;
    return 0u;
  };
  const std::uint32_t n0 = northOf(0), n1 = northOf(1), n2 = northOf(2), n3 = northOf(3);
  auto localSubmaps = [&](std::set<int> submaps) {
    std::vector<std::uint8_t> local(d.components.componentCount(), 0);
    for (std::uint32_t c = 0; c < d.components.componentCount(); ++c)
      local[c] = submaps.count(d.components.component(c).submap) ? 1 : 0;
    return local;
  };
  std::vector<double> cost;
  std::vector<std::uint32_t> parent;
  // Submaps 0 and 1 local, the robot reaching only submap 0's part: n1 is not reached, nor anything beyond it.
  const auto local01 = localSubmaps({0, 1});
  d.components.search({{n0, 0.0}}, centroids, cost, parent, &local01);
  EXPECT_TRUE(std::isfinite(cost[n0]));
  EXPECT_FALSE(std::isfinite(cost[n1]));
  EXPECT_FALSE(std::isfinite(cost[n2]));
  // Both reached there (two starts): the route goes on from n1, at its own start cost.
  d.components.search({{n0, 0.0}, {n1, 2.0}}, centroids, cost, parent, &local01);
  ASSERT_TRUE(std::isfinite(cost[n2]));
  EXPECT_EQ(parent[n2], n1);
  EXPECT_NEAR(cost[n2], 2.0 + (centroids[n2] - centroids[n1]).norm(), 1e-9);
  // Submaps 0 and 2 local: from n0 out through n1 and back into n2, and on to n3.
  const auto local02 = localSubmaps({0, 2});
  d.components.search({{n0, 0.0}}, centroids, cost, parent, &local02);
  ASSERT_TRUE(std::isfinite(cost[n3]));
  EXPECT_EQ(parent[n2], n1);
  EXPECT_EQ(parent[n3], n2);
  // Without a local area the chain is reached whole, as before.
  d.components.search({{n0, 0.0}}, centroids, cost, parent);
  EXPECT_TRUE(std::isfinite(cost[n1]));
  EXPECT_EQ(parent[n1], n0);
}

TEST(LocalArea, MergesAFarSubmapThatReachesIntoTheWindowWhenTheRobotComesBack) {
  Drive d;
  const auto open = [](int gx, int gy) { return std::abs(gy) <= 20 && gx >= -30 ? CellClass::Traversable : CellClass::NonTraversable; };
  for (int step = 0; step <= 50; ++step) d.step(3 * step, 0, open);  // 15 m east
  for (int step = 50; step >= 0; --step) d.step(3 * step, 0, open);  // and back
  ASSERT_GE(d.topology.currentId(), 5);
  // Submap 0 is many hops away in the topology (a chain) but under the window again.
  EXPECT_EQ(d.topology.within(d.topology.currentId(), 1).size(), 2u);
  LocalArea hops_only(LocalArea::Params{1, true, true, false});
  hops_only.build(d.topology, d.roadmap, &d.map, &d.components);
  EXPECT_FALSE(hops_only.hasSubmap(0));
  LocalArea with_window(LocalArea::Params{1, true, true, true});
  with_window.build(d.topology, d.roadmap, &d.map, &d.components);
  EXPECT_TRUE(with_window.hasSubmap(0));
  // ... and beyond the topological neighbours only submaps with parts reaching into the window: not the far end.
  std::set<int> merged(with_window.submaps().begin(), with_window.submaps().end());
  const auto neighbours = d.topology.within(d.topology.currentId(), 1);
  for (int s : merged) {
    if (std::find(neighbours.begin(), neighbours.end(), s) != neighbours.end()) continue;
    bool some_vertex_near = false;
    const auto submap = d.topology.submap(s);
    for (std::uint32_t i = 0; i < submap->vertexCount(); ++i)
      some_vertex_near = some_vertex_near || d.topology.positionInOdometry(s, i).x() < 2.5 + 3.0;
    EXPECT_TRUE(some_vertex_near) << "submap " << s;
  }
  EXPECT_LT(merged.size(), d.topology.submapCount());
  // Every vertex of a merged submap is a node, found by nodeOf.
  for (int s : merged) {
    const auto submap = d.topology.submap(s);
    for (std::uint32_t i = 0; i < submap->vertexCount(); ++i) {
      const auto n = with_window.nodeOf(s, i);
      ASSERT_GE(n, 0);
      EXPECT_LT((with_window.nodes()[static_cast<std::size_t>(n)].position_O - d.topology.positionInOdometry(s, i)).norm(), 1e-9);
    }
  }
  EXPECT_EQ(with_window.nodeOf(static_cast<int>(d.topology.submapCount()) + 3, 0), -1);

  // A cap keeps the current submap, then the newest of the rest: its neighbour first, then the window's.
  ASSERT_GE(merged.size(), 4u);
  LocalArea capped(LocalArea::Params{1, true, true, true, 3});
  capped.build(d.topology, d.roadmap, &d.map, &d.components);
  ASSERT_EQ(capped.submaps().size(), 3u);
  EXPECT_EQ(capped.submaps()[0], d.topology.currentId());
  EXPECT_EQ(capped.submaps()[1], d.topology.currentId() - 1);
  std::vector<int> window_newest;
  for (int s : with_window.submaps())
    if (s < d.topology.currentId() - 1) window_newest.push_back(s);
  ASSERT_FALSE(window_newest.empty());
  EXPECT_EQ(capped.submaps()[2], *std::max_element(window_newest.begin(), window_newest.end()));
  EXPECT_FALSE(capped.hasSubmap(0));
  EXPECT_THROW(LocalArea(LocalArea::Params{1, true, true, true, -1}), hitmap::Error);
}
