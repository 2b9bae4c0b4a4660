#include "hitmap/topology/Topology.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/topology/ComponentGraph.h"
#include "hitmap/topology/LocalArea.h"
#include "hitmap/topology/LoopValidator.h"
#include "hitmap/topology/Submap.h"
#include "support/OccupancyMaps.h"

using hitmap::Pose2;
using hitmap::Vec2;
using hitmap::Vec2i;
using hitmap::map::CellClass;
using hitmap::roadmap::BinKey;
using hitmap::roadmap::Roadmap;
using hitmap::roadmap::RoadmapEdge;
using hitmap::roadmap::RoadmapUpdate;
using hitmap::roadmap::RoadmapVertex;
using hitmap::topology::ComponentGraph;
using hitmap::topology::LocalArea;
using hitmap::topology::LoopValidator;
using hitmap::topology::Submap;
using hitmap::topology::SubmapEdgeKind;
using hitmap::topology::Topology;
using hitmap::topology::VertexRef;

namespace {

constexpr int kK = 3;  // cells per lattice interval (0.3 m at 0.1 m)
constexpr double kRes = 0.1;

// A live vertex on cell (cx, cy) of bin b (the bin's lattice point is cell (3 b.i, 3 b.j)).
RoadmapVertex vertex(std::uint32_t uid, int cx, int cy, bool frontier = false) {
  RoadmapVertex v;
  v.uid = uid;
  v.cell = Vec2i(cx, cy);
  v.bin = BinKey{static_cast<std::int32_t>(std::floor((cx + 1) / 3.0)), static_cast<std::int32_t>(std::floor((cy + 1) / 3.0))};
  v.position_O = Vec2((cx + 0.5) * kRes, (cy + 0.5) * kRes);
  v.frontier = frontier;
  v.last_seen_frame = 7;
  return v;
}

std::set<std::pair<std::uint32_t, std::uint32_t>> edgeSet(const Submap& s) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  for (auto [a, b] : s.edges()) out.insert(std::minmax(a, b));
  return out;
}

}  // namespace

TEST(Submap, StoresVerticesInEightBytesAndDecodesPositionsAndEdgesExactly) {
  static_assert(sizeof(Submap::Vertex) == 8, "compact vertex");
  const Pose2 anchor(1.3, -0.4, 0.7);
  Submap s(4, anchor, kK, kRes, BinKey{1, -1}, 5);
  // Lattice-point vertices in bins (0,0), (1,0), (1,1) and a snapped one in bin (0,1).
  const std::vector<RoadmapVertex> in = {vertex(1, 0, 0, true), vertex(2, 3, 0), vertex(3, 3, 3), vertex(4, 1, 2)};
  for (std::uint32_t i = 0; i < in.size(); ++i) EXPECT_EQ(s.addVertex(in[i]), i);
  // The window came back over cell (3, 0) while the submap is current: the same vertex, now a frontier.
  RoadmapVertex again = vertex(5, 3, 0, true);
  again.last_seen_frame = 9;
  EXPECT_EQ(s.addVertex(again), 1u);
  EXPECT_EQ(s.vertexCount(), 4u);
  s.addEdge(0, 1);  // lattice bits
  s.addEdge(1, 2);
  s.addEdge(0, 2);
  s.addEdge(0, 3);  // snapped end: explicit
  s.addEdge(0, 1);  // again: stored once, as bits ...
  s.addEdge(3, 0);  // ... and explicitly
  EXPECT_EQ(s.edgeCount(), 4u);
  EXPECT_EQ(edgeSet(s), (std::set<std::pair<std::uint32_t, std::uint32_t>>{{0, 1}, {1, 2}, {0, 2}, {0, 3}}));
  for (std::uint32_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(s.cellAtFreezing(i), in[i].cell);
    EXPECT_LT((s.positionAtFreezing(i) - in[i].position_O).norm(), 1e-12);
    EXPECT_LT((anchor * s.positionInAnchor(i) - in[i].position_O).norm(), 1e-12);
  }
  EXPECT_EQ(s.lastSeenFrame(0), 7u);
  EXPECT_EQ(s.lastSeenFrame(1), 9u);
  EXPECT_TRUE(s.isFrontier(1));
  EXPECT_TRUE(s.isFrontier(0));
  EXPECT_FALSE(s.isFrontier(2));
  s.finish();
  EXPECT_EQ(edgeSet(s).size(), 4u);  // decoding needs no building index
  EXPECT_EQ(s.memoryBytes(), sizeof(Submap) + 4 * 8);  // every edge fits in the lattice bits
  EXPECT_THROW(s.addEdge(0, 9), hitmap::Error);
  EXPECT_THROW(s.addVertex(vertex(9, 3 * 3000, 0)), hitmap::Error);  // beyond the 12-bit bin offset
}

TEST(Topology, StartsASubmapEveryIntervalOfTravelAndJoinsConsecutiveOnes) {
  Topology::Params p;
  p.submap_interval_m = 5.0;
  Topology t(p);
  int started = 0;
  for (int i = 0; i <= 120; ++i) started += t.advance(Pose2(0.1 * i, 0.0, 0.0), i, kK, kRes);  // 12 m
  EXPECT_EQ(started, 3);  // at 0, 5 and 10 m
  EXPECT_EQ(t.submapCount(), 3u);
  EXPECT_NEAR(t.submap(1)->anchorOdometry().x, 5.0, 1e-9);
  EXPECT_EQ(t.neighbours(1), (std::vector<int>{0, 2}));
  EXPECT_EQ(t.within(0, 1), (std::vector<int>{0, 1}));
  EXPECT_EQ(t.within(0, 2), (std::vector<int>{0, 1, 2}));
  std::vector<int> hops;
  EXPECT_EQ(t.within(1, 1, &hops), (std::vector<int>{1, 0, 2}));
  EXPECT_EQ(hops, (std::vector<int>{0, 1, 1}));
  for (int i = 0; i < 3; ++i) EXPECT_LT((t.anchorInOdometry(i).translation() - t.submap(i)->anchorOdometry().translation()).norm(), 1e-12);
  EXPECT_THROW(t.submap(3), hitmap::Error);
  EXPECT_THROW(Topology(Topology::Params{0.0, 3.0, {}}), hitmap::Error);
}

TEST(Topology, FreezeKeepsEdgesInsideTheSubmapPendingToLiveVerticesAndCrossingWhenTheyFreezeLater) {
  Topology t(Topology::Params{});
  t.advance(Pose2(), 1, kK, kRes);
  // Frame A: vertices 1, 2 leave (edge 1-2 inside; edge 2-3 to the live vertex 3; edge 1-4 to live 4).
  RoadmapUpdate a;
  a.leaving_vertices = {vertex(1, 0, 0), vertex(2, 3, 0)};
  a.leaving_edges = {{1, 2, 0.3f}, {2, 3, 0.3f}, {1, 4, 0.3f}};
  t.freeze(a);
  EXPECT_EQ(t.submap(0)->vertexCount(), 2u);
  EXPECT_EQ(t.frozenVertexCount(), 2u);
  EXPECT_EQ(t.submap(0)->edgeCount(), 1u);
  EXPECT_EQ(t.pendingEdges().size(), 2u);
  // Vertex 4 vanishes while live; a new submap starts; then 3 leaves into submap 1.
  RoadmapUpdate b;
  b.removed_uids = {4};
  t.freeze(b);
  EXPECT_FALSE(t.hasPending(4));
  EXPECT_TRUE(t.hasPending(3));
  t.advance(Pose2(6.0, 0.0, 0.0), 2, kK, kRes);
  RoadmapUpdate c;
  c.leaving_vertices = {vertex(3, 6, 0)};
  t.freeze(c);
  EXPECT_TRUE(t.pendingEdges().empty());
  EXPECT_EQ(t.frozenVertexCount(), 3u);
  ASSERT_EQ(t.links().size(), 1u);
  EXPECT_EQ(t.crossEdgeCount(), 1u);
  const auto& link = t.links().front();
  EXPECT_EQ(link.a, 0);
  EXPECT_EQ(link.b, 1);
  EXPECT_EQ(link.pairs, (std::vector<std::pair<std::uint16_t, std::uint16_t>>{{1, 0}}));
  EXPECT_EQ(t.linksOf(0), (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(t.linksOf(1), (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(t.neighbours(0), (std::vector<int>{1}));
}

TEST(Topology, ACorrectionMovesOlderSubmapsRigidlyAndKeepsTheCurrentOneWhereTheLiveWindowIs) {
  Topology t(Topology::Params{});
  t.advance(Pose2(), 1, kK, kRes);
  RoadmapUpdate a;
  a.leaving_vertices = {vertex(1, 0, 0), vertex(2, 3, 3)};
  t.freeze(a);
  t.advance(Pose2(5.5, 0.2, 0.1), 2, kK, kRes);
  // A loop from submap 0 saying the current anchor sits 0.5 m further east and turned: the graph moves.
  hitmap::topology::LoopRecord r;
  r.from = 0;
  r.to = 1;
  r.accepted = false;
  t.addLoop(r, Pose2(6.0, 0.2, 0.15), {});
  const Vec2 p0 = t.positionInOdometry(0, 0), p1 = t.positionInOdometry(0, 1);
  const Pose2 before0 = t.anchorInOdometry(0), before1 = t.anchorInOdometry(1);
  const auto summary = t.correct();
  EXPECT_GT(summary.iterations, 0);
  const Pose2 delta = t.anchorInOdometry(0) * before0.inverse();
  EXPECT_GT(delta.translation().norm() + std::abs(delta.yaw), 1e-3) << "submap 0 moved in O";
  EXPECT_LT((t.positionInOdometry(0, 0) - delta * p0).norm(), 1e-9);
  EXPECT_LT((t.positionInOdometry(0, 1) - delta * p1).norm(), 1e-9);
  EXPECT_LT((t.anchorInOdometry(1).translation() - before1.translation()).norm(), 1e-9);
  EXPECT_EQ(t.loops().size(), 1u);
  EXPECT_TRUE(t.edges().size() == 1u && t.edges()[0].kind == SubmapEdgeKind::Sequential)
      << "a rejected loop adds no topology edge";
}

namespace {

// A live roadmap and a topology over one synthetic map, as the HiTMap facade would hold them.
struct Scene {
  hitmap::map::OccupancyGrid map;
  Roadmap roadmap{Roadmap::Params{0.3}};
  Topology topology{Topology::Params{}};
};

// The robot drove east 3 windows' worth in steps of 3 cells over open ground: bins left the window and froze, a
// row of submaps each joined to the one before.
void driveEastStrip(Scene& s) {
  const auto open = [](int, int) { return CellClass::Traversable; };
  s.topology.advance(Pose2(), 1, kK, kRes);
  for (int step = 0; step <= 40; ++step) {
    const Vec2i origin(-25 + 3 * step, -25);
    s.map = hitmap::test::makeMap(50, kRes, origin, open);
    s.topology.advance(Pose2((origin.x() + 25) * kRes, 0.0, 0.0), 2 + step, kK, kRes);
    s.topology.freeze(s.roadmap.update(s.map, nullptr, 2 + step, s.topology.currentId()));
  }
}

// Then back west over the same strip (after driveEastStrip): the way back freezes the same lattice bins again.
void driveBackWestStrip(Scene& s) {
  const auto open = [](int, int) { return CellClass::Traversable; };
  for (int step = 39; step >= 0; --step) {
    const Vec2i origin(-25 + 3 * step, -25);
    s.map = hitmap::test::makeMap(50, kRes, origin, open);
    s.topology.advance(Pose2((origin.x() + 25) * kRes, 0.0, 0.0), 200 - step, kK, kRes);
    s.topology.freeze(s.roadmap.update(s.map, nullptr, 200 - step, s.topology.currentId()));
  }
}

// Open ground: live vertices on the 0.3 m lattice of a 20-cell window at the origin, in one local area.
struct OpenGround {
  Scene s;
  LocalArea area{LocalArea::Params{}};
  OpenGround() {
    s.topology.advance(Pose2(), 1, kK, kRes);
    s.map = hitmap::test::makeMap(20, kRes, Vec2i(-10, -10), [](int, int) { return CellClass::Traversable; });
    s.roadmap.update(s.map, nullptr, 1, s.topology.currentId());
    area.build(s.topology, s.roadmap, &s.map);
  }
  std::uint32_t nodeAt(double x, double y) const {
    for (std::uint32_t n = 0; n < area.nodes().size(); ++n)
      if ((area.nodes()[n].position_O - Vec2(x, y)).norm() < 1e-6) return n;
    ADD_FAILURE() << "no node at " << x << ", " << y;
    return 0u;
  }
};

}  // namespace

TEST(LocalArea, MergesTheLiveRoadmapTheCurrentSubmapAndItsNeighboursAndFindsPaths) {
  Scene s;
  driveEastStrip(s);
  ASSERT_GE(s.topology.submapCount(), 3u);
  LocalArea all(LocalArea::Params{100, false, true, true, 0});
  all.build(s.topology, s.roadmap, &s.map);
  LocalArea near(LocalArea::Params{1, false});
  near.build(s.topology, s.roadmap, &s.map);
  EXPECT_EQ(near.submaps(), s.topology.within(s.topology.currentId(), 1));
  EXPECT_LT(near.nodes().size(), all.nodes().size());
  // The whole explored strip is one connected graph: from the first frozen vertex to a live one.
  std::uint32_t first_frozen = 0, live = 0;
  for (std::uint32_t n = 0; n < all.nodes().size(); ++n) {
    if (all.nodes()[n].ref == (VertexRef{0, 0})) first_frozen = n;
    if (all.nodes()[n].ref.isLive()) live = n;
  }
  double length = 0.0;
  const auto path = all.shortestPath(first_frozen, live, &length);
  ASSERT_FALSE(path.empty());
  const double straight = (all.nodes()[first_frozen].position_O - all.nodes()[live].position_O).norm();
  EXPECT_GE(length, straight - 1e-9);
  EXPECT_LE(length, straight * 1.09);  // 8-connected lattice: at most 1.082 times the straight line
  for (std::size_t i = 1; i < path.size(); ++i)
    EXPECT_LE((all.nodes()[path[i]].position_O - all.nodes()[path[i - 1]].position_O).norm(), 0.3 * std::sqrt(2.0) + 1e-6);
  const auto reach = all.reachableFrom(live);
  EXPECT_EQ(std::count(reach.begin(), reach.end(), 1), static_cast<long>(all.nodes().size()));
}

TEST(LocalArea, ClearsFrozenFrontierVerticesThatTheLiveMapShowsKnown) {
  Scene s;
  s.topology.advance(Pose2(), 1, kK, kRes);
  RoadmapUpdate u;
  u.leaving_vertices = {vertex(1, 0, 0, true), vertex(2, 30, 0, true)};  // one inside the next window, one far
  s.topology.freeze(u);
  EXPECT_EQ(s.topology.frontierCount(), 2u);
  // The live window now covers cell (0, 0) and it is all known; cell 30 lies outside it.
  s.map = hitmap::test::makeMap(20, kRes, Vec2i(-10, -10), [](int, int) { return CellClass::Traversable; });
  LocalArea area(LocalArea::Params{});
  area.build(s.topology, s.roadmap, &s.map);
  EXPECT_EQ(area.frontiersCleared(), 1u);
  EXPECT_FALSE(s.topology.isFrontier(0, 0));
  EXPECT_TRUE(s.topology.isFrontier(0, 1));
  EXPECT_EQ(s.topology.frontierCount(), 1u);
}

TEST(LocalArea, StitchesFrozenVerticesInTheLiveWindowToTheLiveRoadmap) {
  // Two frozen vertices with no pending join to the live roadmap (as after their live partners were re-placed):
  // one inside the live window on free ground, one outside it.
  Scene s;
  s.topology.advance(Pose2(), 1, kK, kRes);
  RoadmapUpdate u;
  u.leaving_vertices = {vertex(1, 1, 1), vertex(2, 40, 0)};
  s.topology.freeze(u);
  s.map = hitmap::test::makeMap(20, kRes, Vec2i(-10, -10), [](int, int) { return CellClass::Traversable; });
  s.roadmap.update(s.map, nullptr, 2, s.topology.currentId());
  auto frozenNode = [](const LocalArea& a, std::uint32_t index) {
    for (std::uint32_t n = 0; n < a.nodes().size(); ++n)
      if (a.nodes()[n].ref == (VertexRef{0, index})) return n;
    return static_cast<std::uint32_t>(a.nodes().size());
  };
  auto liveNode = [](const LocalArea& a) {
    for (std::uint32_t n = 0; n < a.nodes().size(); ++n)
      if (a.nodes()[n].ref.isLive()) return n;
    return static_cast<std::uint32_t>(a.nodes().size());
  };

  LocalArea::Params off;
  off.stitch_live = false;
  LocalArea unstitched(off);
  unstitched.build(s.topology, s.roadmap, &s.map);
  ASSERT_LT(liveNode(unstitched), unstitched.nodes().size());
  EXPECT_FALSE(unstitched.reachableFrom(liveNode(unstitched))[frozenNode(unstitched, 0)]);

  LocalArea area(LocalArea::Params{});
  area.build(s.topology, s.roadmap, &s.map);
  const std::uint32_t inside = frozenNode(area, 0), outside = frozenNode(area, 1);
  int stitches = 0;
  for (const auto& e : area.edges()) {
    if (e.kind != hitmap::topology::LocalAreaEdgeKind::Stitch) continue;
    ++stitches;
    EXPECT_EQ(e.a, inside);  // only the vertex inside the window is stitched
    EXPECT_TRUE(area.nodes()[e.b].ref.isLive());
    EXPECT_LE(e.length_m, 0.3 * std::sqrt(2.0) + 1e-6);
  }
  // The frozen vertex at cell (1, 1) lies within a lattice diagonal of the live lattice points around it.
  EXPECT_GE(stitches, 1);
  const auto reach = area.reachableFrom(liveNode(area));
  EXPECT_TRUE(reach[inside]);
  EXPECT_FALSE(reach[outside]);
}

TEST(LocalArea, SearchesFromSeveralStartsWithTheirCostsAndKeepsTheCheapestTotal) {
  const OpenGround g;
  const LocalArea& area = g.area;
  const std::uint32_t west = g.nodeAt(-0.55, 0.05), mid = g.nodeAt(0.05, 0.05), east = g.nodeAt(0.65, 0.05);
  // From west at no cost or from mid at 0.5 m: mid's 0.5 + 0.6 beats west's 1.2.
  double length = 0.0;
  auto path = area.shortestPath({{west, 0.0}, {mid, 0.5}}, east, &length);
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(path.front(), mid);
  EXPECT_NEAR(length, 0.5 + 0.6, 1e-5);
  // At 0.7 m for mid, west's 1.2 is cheaper than 1.3.
  path = area.shortestPath({{west, 0.0}, {mid, 0.7}}, east, &length);
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(path.front(), west);
  EXPECT_NEAR(length, 1.2, 1e-5);
  // The single-start search is the special case.
  EXPECT_EQ(area.shortestPath(west, east), area.shortestPath({{west, 0.0}}, east));
  const auto all = area.reachableFrom({{west, 0.0}, {east, 0.0}});
  EXPECT_EQ(std::count(all.begin(), all.end(), 1), static_cast<long>(area.nodes().size()));
}

TEST(LocalArea, SearchesLeaveAvoidedNodesOutAndGoRound) {
  // The node halfway between west and east is avoided (HiTMapPlanner's stalled places).
  const OpenGround g;
  const LocalArea& area = g.area;
  const std::uint32_t west = g.nodeAt(-0.55, 0.05), mid = g.nodeAt(0.05, 0.05), east = g.nodeAt(0.65, 0.05);
  std::vector<std::uint8_t> avoid(area.nodes().size(), 0);
  avoid[mid] = 1;
  double length = 0.0;
  const auto path = area.shortestPath({{west, 0.0}}, east, &length, &avoid);
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(std::count(path.begin(), path.end(), mid), 0);
  // Round the avoided node: two diagonal steps for the two straight ones through it (4 x 0.3 m straight in all).
  EXPECT_NEAR(length, 2 * 0.3 + 2 * 0.3 * std::sqrt(2.0), 1e-5);
  std::vector<double> cost;
  area.costsFrom({{west, 0.0}}, cost, &avoid);
  EXPECT_TRUE(std::isinf(cost[mid]));
  EXPECT_NEAR(cost[east], length, 1e-5);
  // An avoided start is not searched from: only the other one starts.
  EXPECT_EQ(area.shortestPath({{mid, 0.0}, {west, 1.0}}, east, nullptr, &avoid).front(), west);
  area.costsFrom({{mid, 0.0}}, cost, &avoid);
  EXPECT_TRUE(std::none_of(cost.begin(), cost.end(), [](double c) { return std::isfinite(c); }));
}

TEST(LocalArea, APinnedSubmapTakesTheLastPlaceUnderTheCap) {
  Scene s;
  driveEastStrip(s);
  const int current = s.topology.currentId();
  ASSERT_GE(current, 2);  // submap 0 is not a neighbour of the current one
  LocalArea::Params capped{100, false, true, false, 2};  // every hop, no window submaps, at most 2 submaps
  LocalArea area(capped);
  area.build(s.topology, s.roadmap, &s.map);
  ASSERT_EQ(area.submaps(), (std::vector<int>{current, current - 1}));
  // Submap 0, left out by the cap, takes the neighbour's place; the current one stays first.
  area.build(s.topology, s.roadmap, &s.map, nullptr, {0});
  EXPECT_EQ(area.submaps(), (std::vector<int>{current, 0}));
  EXPECT_TRUE(area.hasSubmap(0));
  EXPECT_FALSE(area.hasSubmap(current - 1));
  EXPECT_GE(area.nodeOf(0, 0), 0);
  // One merged anyway changes nothing; unknown ids are ignored.
  area.build(s.topology, s.roadmap, &s.map, nullptr, {current - 1, -1, 1000});
  EXPECT_EQ(area.submaps(), (std::vector<int>{current, current - 1}));
  // Where the cap leaves room, pinning changes nothing (the rules chose what they chose; nothing was left out).
  LocalArea::Params one_hop{1, false, true, false, 0};
  LocalArea near(one_hop);
  near.build(s.topology, s.roadmap, &s.map, nullptr, {0});
  EXPECT_EQ(near.submaps(), (std::vector<int>{current, current - 1}));
}

TEST(LocalArea, SkipCoveredLeavesOutTheFirstPassWhereALaterOneCoversItAndKeepsThePath) {
  // Out east 12 m and back over the same open strip, a submap every 1.5 m: the way back freezes the same lattice
  // bins again.
  Topology::Params every_1_5_m;
  every_1_5_m.submap_interval_m = 1.5;
  Scene s{{}, Roadmap{Roadmap::Params{0.3}}, Topology{every_1_5_m}};
  driveEastStrip(s);
  const int turn = s.topology.currentId();  // the way back begins in this submap
  driveBackWestStrip(s);
  const int current = s.topology.currentId();
  ASSERT_GT(current, turn + 2);
  LocalArea::Params all{1000, false, true, false, 0};  // every hop, no window submaps, no cap
  all.skip_covered = 0.0;
  LocalArea full(all);
  full.build(s.topology, s.roadmap, &s.map);
  ASSERT_EQ(full.submaps().size(), s.topology.submapCount());
  EXPECT_EQ(full.submapsSkipped(), 0u);
  // By default a pass covers a submap 120 m of travel after it: none here (12 m out, 12 m back).
  all.skip_covered = 0.9;
  LocalArea by_default(all);
  by_default.build(s.topology, s.roadmap, &s.map);
  EXPECT_EQ(by_default.submapsSkipped(), 0u);
  all.skip_covered_after_m = 0.0;
  LocalArea area(all);
  area.build(s.topology, s.roadmap, &s.map);
  // gap: ceil(5 m window / 1.5 m between submaps) + 1 = 5 ids between a submap and a pass that covers it.
  const int gap = 5;
  ASSERT_GT(area.submapsSkipped(), 0u);
  EXPECT_EQ(area.submaps().size() + area.submapsSkipped(), s.topology.submapCount());
  for (int id = 0; id < static_cast<int>(s.topology.submapCount()); ++id) {
    if (area.hasSubmap(id)) continue;
    // Only the way out is left out, and each of its vertices has one of the way back (or a live one) within
    // a lattice cell and its neighbours, from a submap at least `gap` newer.
    EXPECT_LT(id, turn) << "submap " << id;
    const auto sm = s.topology.submap(id);
    for (std::uint32_t i = 0; i < sm->vertexCount(); ++i) {
      const Vec2 p = s.topology.positionInOdometry(id, i);
      bool near = false;
      for (const hitmap::topology::LocalAreaNode& n : area.nodes())
        near = near ||
               ((n.ref.isLive() || n.ref.submap >= id + gap) && (n.position_O - p).cwiseAbs().maxCoeff() < 2 * 0.3);
      EXPECT_TRUE(near) << "vertex " << i << " of submap " << id << " at " << p.transpose();
    }
  }
  for (int id = turn; id <= current; ++id) EXPECT_TRUE(area.hasSubmap(id)) << "the way back's submap " << id;
  EXPECT_LT(area.nodes().size(), full.nodes().size());
  EXPECT_LT(area.memoryBytes(), full.memoryBytes());
  std::cout << "out and back: " << s.topology.submapCount() << " submaps, " << area.submapsSkipped() << " left out, "
            << area.nodes().size() << " nodes of " << full.nodes().size() << ", " << area.memoryBytes() << " bytes of "
            << full.memoryBytes() << "\n";
  // The robot (back at the start) still reaches the strip's far end, as far as over the full graph.
  const auto far = [](const LocalArea& a) {
    const int from = a.nearestNode(Vec2(0.05, 0.05)), to = a.nearestNode(Vec2(14.0, 0.05));
    double length = -1.0;
    EXPECT_FALSE(a.shortestPath(static_cast<std::uint32_t>(from), static_cast<std::uint32_t>(to), &length).empty());
    return std::make_pair((a.nodes()[to].position_O - Vec2(14.0, 0.05)).norm(), length);
  };
  const auto [end_full, length_full] = far(full);
  const auto [end_skip, length_skip] = far(area);
  EXPECT_NEAR(end_skip, end_full, 0.3);
  EXPECT_NEAR(length_skip, length_full, 0.3);
  // A pinned submap is never left out; 1.0 leaves out only the wholly covered; bad values are refused.
  const std::size_t skipped_at_0_9 = area.submapsSkipped();
  int skipped_id = -1;
  for (int id = 0; id < turn && skipped_id < 0; ++id)
    if (!area.hasSubmap(id)) skipped_id = id;
  area.build(s.topology, s.roadmap, &s.map, nullptr, {skipped_id});
  EXPECT_TRUE(area.hasSubmap(skipped_id));
  EXPECT_EQ(area.submapsSkipped(), skipped_at_0_9 - 1);
  all.skip_covered = 1.0;
  LocalArea strict(all);
  strict.build(s.topology, s.roadmap, &s.map);
  EXPECT_LE(strict.submapsSkipped(), skipped_at_0_9);
  for (double bad : {-0.1, 1.5, std::nan("")}) {
    all.skip_covered = bad;
    EXPECT_THROW(LocalArea{all}, hitmap::Error) << bad;
  }
  all.skip_covered = 0.9;
  for (double bad : {-1.0, std::nan(""), HUGE_VAL}) {
    all.skip_covered_after_m = bad;
    EXPECT_THROW(LocalArea{all}, hitmap::Error) << bad;
  }
}

TEST(Topology, RetiringTheCoveredFirstPassDropsItsRoadmapAndEdgesKeepsItsAnchorsAndLeavesTheGraphAsIfBuiltWithoutIt) {
  Topology::Params every_1_5_m;
  every_1_5_m.submap_interval_m = 1.5;
  Scene s{{}, Roadmap{Roadmap::Params{0.3}}, Topology{every_1_5_m}};
  driveEastStrip(s);
  driveBackWestStrip(s);
  Topology& t = s.topology;
  ComponentGraph graph;
  graph.update(t);
  LocalArea::Params all{1000, false, true, false, 0};  // every hop, no window submaps, no cap
  all.skip_covered_after_m = 0.0;
  LocalArea area(all);
  area.build(t, s.roadmap, &s.map);
  // What HiTMap retires: those left out as covered by frozen submaps alone (the way back is frozen but for the
  // last submaps, where the robot is).
  const std::vector<int> left_out = area.submapsCoveredForGood();
  ASSERT_GT(left_out.size(), 1u);
  for (int id : left_out)
    EXPECT_NE(std::find(area.submapsLeftOut().begin(), area.submapsLeftOut().end(), id), area.submapsLeftOut().end());
  const std::vector<int> merged = area.submaps();
  const std::size_t nodes = area.nodes().size(), skipped = area.submapsSkipped();
  const auto farEnd = [](const LocalArea& a) {
    double length = -1.0;
    a.shortestPath(static_cast<std::uint32_t>(a.nearestNode(Vec2(0.05, 0.05))),
                   static_cast<std::uint32_t>(a.nearestNode(Vec2(14.0, 0.05))), &length);
    return length;
  };
  const double far = farEnd(area);
  ASSERT_GT(far, 10.0);
  // Every submap's anchor, and the hop count from every submap to every other it reaches.
  const auto hopsFrom = [&](int id) {
    std::vector<int> hop;
    const std::vector<int> order = t.within(id, 1000, &hop);
    std::map<int, int> out;
    for (std::size_t k = 0; k < order.size(); ++k) out[order[k]] = hop[k];
    return out;
  };
  std::vector<Pose2> anchors;
  std::vector<std::map<int, int>> hops_before;
  for (int id = 0; id < static_cast<int>(t.submapCount()); ++id) {
    anchors.push_back(t.anchorInOdometry(id));
    hops_before.push_back(hopsFrom(id));
  }
  const std::size_t edges_before = t.edges().size();
  std::size_t dropped = 0;
  for (int id : left_out) dropped += t.submap(id)->vertexCount();
  const std::size_t frozen = t.frozenVertexCount(), bytes = t.memoryBytes(), graph_bytes = graph.memoryBytes();
  const std::size_t components = graph.componentCount();
  ComponentGraph stale;  // taken in before, never told of the retirements
  stale.update(t);
  const std::size_t links = t.links().size();

  for (int id : left_out) {
    t.retire(id);
    graph.retire(id);
  }
  EXPECT_EQ(t.retiredCount(), left_out.size());
  EXPECT_EQ(t.frozenVertexCount(), frozen - dropped);
  EXPECT_LT(t.memoryBytes(), bytes);
  EXPECT_LT(graph.componentCount(), components);
  EXPECT_LE(graph.memoryBytes(), graph_bytes);  // the vectors keep their capacity
  for (int id = 0; id < static_cast<int>(t.submapCount()); ++id) {
    const bool retired = std::find(left_out.begin(), left_out.end(), id) != left_out.end();
    EXPECT_EQ(t.isRetired(id), retired) << "submap " << id;
    // Anchors stay; a retired submap has no roadmap, no topology edge, no link, no pending edge, no component.
    const Pose2 a = t.anchorInOdometry(id);
    EXPECT_TRUE(a.x == anchors[id].x && a.y == anchors[id].y && a.yaw == anchors[id].yaw) << "submap " << id;
    if (!retired) {
      // The others reach each other as before (where only retired ones joined them, through a Bridged edge).
      const std::map<int, int> after = hopsFrom(id);
      for (const auto& reached : hops_before[id]) {
        if (t.isRetired(reached.first)) continue;
        EXPECT_EQ(after.count(reached.first), 1u) << "submap " << id << " lost submap " << reached.first;
      }
      for (const auto& reached : after) EXPECT_FALSE(t.isRetired(reached.first)) << reached.first << " from " << id;
      continue;
    }
    EXPECT_TRUE(t.neighbours(id).empty()) << "submap " << id;
    EXPECT_EQ(t.within(id, 1000), std::vector<int>{id});
    EXPECT_EQ(t.submap(id)->vertexCount(), 0u);
    EXPECT_EQ(t.submap(id), t.submap(left_out.front())) << "one empty submap for every retired id";
    EXPECT_EQ(t.submap(id)->cellsPerInterval(), t.submap(t.currentId())->cellsPerInterval());
    EXPECT_TRUE(t.linksOf(id).empty());
    EXPECT_EQ(graph.componentsOf(id), 0u);
    EXPECT_EQ(graph.componentOf(id, 0), -1);
  }
  std::size_t bridged = 0;
  for (const auto& e : t.edges()) {
    EXPECT_FALSE(t.isRetired(e.a) || t.isRetired(e.b)) << e.a << "-" << e.b;
    const std::vector<int> n = t.neighbours(e.a);
    EXPECT_TRUE(std::binary_search(n.begin(), n.end(), e.b)) << e.a << "-" << e.b;
    bridged += e.kind == hitmap::topology::SubmapEdgeKind::Bridged;
  }
  EXPECT_GT(bridged, 0u);
  EXPECT_LT(t.edges().size(), edges_before);
  // Their links are gone; the others' indices moved down with them.
  EXPECT_LT(t.links().size(), links);
  for (const auto& link : t.links())
    EXPECT_FALSE(t.isRetired(link.a) || t.isRetired(link.b)) << link.a << "-" << link.b;
  std::size_t listed = 0;
  for (int id = 0; id < static_cast<int>(t.submapCount()); ++id)
    for (std::uint32_t l : t.linksOf(id)) {
      ASSERT_LT(l, t.links().size());
      EXPECT_TRUE(t.links()[l].a == id || t.links()[l].b == id) << "link " << l << " listed under submap " << id;
      ++listed;
    }
  EXPECT_EQ(listed, 2 * t.links().size());       // each under both ends
  EXPECT_THROW(stale.update(t), hitmap::Error);  // its links are no longer the topology's
  for (const auto& p : t.pendingEdges()) EXPECT_FALSE(t.isRetired(p.frozen.submap));

  // The component graph retired in place equals one built afresh from the retired topology.
  ComponentGraph fresh;
  fresh.update(t);
  graph.update(t);  // nothing new
  ASSERT_EQ(graph.componentCount(), fresh.componentCount());
  for (std::uint32_t c = 0; c < fresh.componentCount(); ++c) {
    const auto &x = graph.component(c), &y = fresh.component(c);
    EXPECT_EQ(x.submap, y.submap) << "component " << c;
    EXPECT_EQ(x.vertex_count, y.vertex_count) << "component " << c;
    EXPECT_EQ(x.centroid_M, y.centroid_M) << "component " << c;
    EXPECT_EQ(x.frontiers, y.frontiers) << "component " << c;
    EXPECT_EQ(graph.neighbours(c), fresh.neighbours(c)) << "component " << c;
  }
  for (int id = 0; id < static_cast<int>(t.submapCount()); ++id)
    for (std::uint32_t i = 0; i < t.submap(id)->vertexCount(); ++i)
      ASSERT_EQ(graph.componentOf(id, i), fresh.componentOf(id, i)) << "vertex " << i << " of submap " << id;

  // The local area is what it was: the retired ones left out silently, and not counted against a cap.
  area.build(t, s.roadmap, &s.map);
  EXPECT_EQ(area.submapsSkipped(), skipped - left_out.size());
  EXPECT_EQ(area.submaps(), merged);
  EXPECT_EQ(area.nodes().size(), nodes);
  EXPECT_EQ(farEnd(area), far);
  all.max_submaps = static_cast<int>(merged.size());
  LocalArea capped(all);
  capped.build(t, s.roadmap, &s.map);
  EXPECT_EQ(capped.submaps(), merged);

  const std::size_t count = t.retiredCount();
  t.retire(left_out.front());  // again: nothing
  EXPECT_EQ(t.retiredCount(), count);
  EXPECT_THROW(t.retire(t.currentId()), hitmap::Error);
  EXPECT_THROW(t.retire(static_cast<int>(t.submapCount())), hitmap::Error);
  hitmap::topology::LoopRecord r;
  r.from = left_out.front();
  r.to = t.currentId();
  r.accepted = true;
  const std::uint32_t some_live = s.roadmap.vertices().front().uid;
  EXPECT_THROW(t.addLoop(r, Pose2(), {{VertexRef{left_out.front(), 0}, VertexRef{VertexRef::kLive, some_live}}}),
               hitmap::Error);
}

TEST(LoopValidator, AcceptsARevisitAndRejectsACandidateBehindAWallNamingWhy) {
  // Submap 0 was built on the south side of a wall (global rows >= 8 are beyond it); the robot is back there.
  const auto world = [](int, int gy) { return gy == 8 ? CellClass::NonTraversable : CellClass::Traversable; };
  Scene s;
  s.map = hitmap::test::makeMap(50, kRes, Vec2i(-25, -25), world);
  hitmap::frontier::FrontierDetector detector(hitmap::frontier::FrontierDetector::Params{});
  hitmap::frontier::FrontierResult fr;
  detector.update(s.map.grid, s.map.classes, s.map.free, 25, 25, fr);
  s.roadmap.update(s.map, &fr, 1, 0);
  s.topology.advance(Pose2(), 1, kK, kRes);
  Submap south(0, Pose2(), kK, kRes, BinKey{0, 0}, 1), north(1, Pose2(), kK, kRes, BinKey{0, 0}, 1);
  for (int i = -3; i <= 3; ++i) {
    south.addVertex(vertex(10 + i, 3 * i, -6));
    north.addVertex(vertex(20 + i, 3 * i, 15));
  }
  LoopValidator v(LoopValidator::Params{});
  hitmap::roadmap::GridEdgeValidator grid;
  const auto ok = v.validate(south, Pose2(), Vec2(0.05, 0.05), s.roadmap, s.map, grid);
  EXPECT_TRUE(ok.accepted) << ok.reason;
  EXPECT_EQ(ok.connections, 7);
  EXPECT_EQ(ok.links.size(), 7u);
  // The north submap's vertices land on free floor behind the wall: those live vertices are not reachable.
  const auto bad = v.validate(north, Pose2(), Vec2(0.05, 0.05), s.roadmap, s.map, grid);
  EXPECT_FALSE(bad.accepted);
  EXPECT_EQ(bad.connections, 0);
  EXPECT_EQ(bad.on_free, 7);
  EXPECT_NE(bad.reason.find("connect to the robot's roadmap"), std::string::npos) << bad.reason;
  // Placed off the map entirely.
  const auto away = v.validate(south, Pose2(40.0, 0.0, 0.0), Vec2(0.05, 0.05), s.roadmap, s.map, grid);
  EXPECT_FALSE(away.accepted);
  EXPECT_NE(away.reason.find("inside the local map"), std::string::npos) << away.reason;
  EXPECT_THROW(LoopValidator(LoopValidator::Params{0, 0.0, 0.0}), hitmap::Error);
}

TEST(Topology, ARetiredSubmapKeepsOnlyItsSlotAndAnchorSoPassesOverTheSamePlaceKeepTheStoreBounded) {
  // Twelve passes along one strip, east and west in turn, each retiring what the local area finds covered for good,
  // as HiTMap does: the store after the last pass holds about what it held after the third, but the retired ids' slot
  // and anchor (28 bytes each, vectors doubling: at most 2 x 28 per id).
  Topology::Params every_1_5_m;
  every_1_5_m.submap_interval_m = 1.5;
  Scene s{{}, Roadmap{Roadmap::Params{0.3}}, Topology{every_1_5_m}};
  Topology& t = s.topology;
  ComponentGraph graph;
  LocalArea::Params all{1000, false, true, false, 0};
  all.skip_covered_after_m = 0.0;
  LocalArea area(all);
  const auto open = [](int, int) { return CellClass::Traversable; };
  std::uint32_t frame = 1;
  t.advance(Pose2(), frame, kK, kRes);
  std::vector<std::size_t> bytes, ids, retired, edges;
  for (int pass = 0; pass < 12; ++pass) {
    for (int k = 0; k <= 40; ++k) {
      const int step = pass % 2 == 0 ? k : 40 - k;
      const Vec2i origin(-25 + 3 * step, -25);
      s.map = hitmap::test::makeMap(50, kRes, origin, open);
      ++frame;
      t.advance(Pose2((origin.x() + 25) * kRes, 0.0, 0.0), frame, kK, kRes);
      t.freeze(s.roadmap.update(s.map, nullptr, frame, t.currentId()));
      graph.update(t);
      area.build(t, s.roadmap, &s.map);
      for (int id : area.submapsCoveredForGood()) {
        t.retire(id);
        graph.retire(id);
      }
    }
    bytes.push_back(t.memoryBytes());
    ids.push_back(t.submapCount());
    retired.push_back(t.retiredCount());
    edges.push_back(t.edges().size());
  }
  for (std::size_t p = 0; p < bytes.size(); ++p)
    std::cout << "pass " << p + 1 << ": " << ids[p] << " submaps, " << retired[p] << " retired, " << edges[p]
              << " edges, " << bytes[p] << " bytes\n";
  ASSERT_GT(retired.back() - retired[2], 6u * (ids.back() - ids[2]) / 10) << "most of the later passes retire";
  EXPECT_LE(bytes.back(), bytes[2] + 2 * 28 * (ids.back() - ids[2]));
  EXPECT_LE(edges.back(), edges[2] + 2);
}
