// HiTMapBacktrace (an ompl::base::Planner over HiTMap's roadmap) on a hand-made map and graph: a 4 x 4 m room
// at 0.1 m split by a wall (x 1.9-2.1 m, y 0-3 m) with a gap above it; the graph goes around the wall, plus one
// shortcut edge straight through it that the lazy edge check must refuse. The expected paths and lengths are
// worked out by hand. Shortening by line of sight on a 0.3 m lattice in the same room (the sparse graph has no
// footprint and keeps its path). On seeded random graphs in the same room: the spatial index against a scan of all
// nodes, and the returned path against a brute-force Dijkstra over the edges the motion validator accepts (with
// and without ALT landmarks, all of them or the four that bound the start best), the shortened path no longer.
// Also the OMPL planner factory and the registry's ompl:<Name> entries.
#include "hitmap/planners/ompl_query/HiTMapBacktrace.h"

#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/common/Rng.h"
#include "hitmap/planners/Registry.h"
#include "hitmap/planners/ompl_query/OmplReplanner.h"
#include "hitmap/state_spaces/LocalMapSpace.h"
#include "support/OccupancyMaps.h"
#include "support/WallRoom.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using hitmap::Vec2;
using hitmap::planners::HiTMapBacktrace;
using hitmap::planners::RoadmapGraph;

namespace {

using hitmap::test::wallRoom;

// n0 (1, 1) - n1 (1, 3.5) - n2 (3, 3.5) - n3 (3, 1) around the wall; n1 - n4 (2, 3.8) - n2 a longer way over the
// gap; n0 - n3 straight through the wall (shorter, invalid); n5 (3.5, 2.5) alone.
RoadmapGraph aroundTheWall() {
  RoadmapGraph g;
  g.nodes = {Vec2(1.0, 1.0), Vec2(1.0, 3.5), Vec2(3.0, 3.5), Vec2(3.0, 1.0), Vec2(2.0, 3.8), Vec2(3.5, 2.5)};
  auto edge = [&g](std::uint32_t a, std::uint32_t b) { g.edges.push_back({a, b, (g.nodes[a] - g.nodes[b]).norm()}); };
  edge(0, 1);
  edge(1, 2);
  edge(2, 3);
  edge(1, 4);
  edge(4, 2);
  edge(0, 3);
  return g;
}

std::shared_ptr<ob::ProblemDefinition> query(const ob::SpaceInformationPtr& si, const Vec2& a, const Vec2& b) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(si->getStateSpace()), g(si->getStateSpace());
  hitmap::state_spaces::setPosition(s.get(), a);
  hitmap::state_spaces::setPosition(g.get(), b);
  pdef->setStartAndGoalStates(s, g, 0.05);
  return pdef;
}

struct Outcome {
  ob::PlannerStatus status;
  std::shared_ptr<ob::ProblemDefinition> pdef;
};

Outcome solve(HiTMapBacktrace& planner, const ob::SpaceInformationPtr& si, const Vec2& a, const Vec2& b,
          double time_s = 1.0) {
  Outcome r{ob::PlannerStatus::UNKNOWN, query(si, a, b)};
  planner.clear();
  planner.setProblemDefinition(r.pdef);
  if (!planner.isSetup()) planner.setup();
  r.status = planner.solve(time_s);
  return r;
}

og::PathGeometric& pathOf(const Outcome& r) { return *r.pdef->getSolutionPath()->as<og::PathGeometric>(); }

void expectPath(const og::PathGeometric& path, const std::vector<Vec2>& expected) {
  ASSERT_EQ(path.getStateCount(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const Vec2 p = hitmap::state_spaces::positionOf(path.getState(k));
    EXPECT_NEAR(p.x(), expected[k].x(), 1e-12) << k;
    EXPECT_NEAR(p.y(), expected[k].y(), 1e-12) << k;
  }
}

}  // namespace

TEST(HiTMapBacktrace, FindsTheGraphsShortestValidPath) {
  const auto si = wallRoom();
  const RoadmapGraph g = aroundTheWall();
  HiTMapBacktrace planner(si, g);
  planner.params().setParam("shorten", "0");  // the graph path itself
  EXPECT_FALSE(planner.getShorten());
  const Outcome r = solve(planner, si, Vec2(1.0, 0.5), Vec2(3.0, 0.5));
  ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_FALSE(r.pdef->hasApproximateSolution());
  // The shortcut n0-n3 (2 m) crosses the wall: refused, then n0 n1 n2 n3 (2.5 + 2 + 2.5), not over n4.
  expectPath(pathOf(r), {Vec2(1.0, 0.5), g.nodes[0], g.nodes[1], g.nodes[2], g.nodes[3], Vec2(3.0, 0.5)});
  EXPECT_NEAR(pathOf(r).length(), 0.5 + 2.5 + 2.0 + 2.5 + 0.5, 1e-9);
  EXPECT_TRUE(pathOf(r).check());
  EXPECT_EQ(planner.edgesRefused(), 1u);
}

TEST(HiTMapBacktrace, ClearForgetsEdgeChecksUnlessTheyAreKept) {
  const auto si = wallRoom();
  const RoadmapGraph g = aroundTheWall();
  // Checks per solve from scratch: start - n0 and n3 - goal (the only nodes within 1 m), then the shortcut n0-n3
  // (refused) and n0-n1, n1-n2, n2-n3.
  HiTMapBacktrace forgets(si, g);
  EXPECT_FALSE(forgets.getKeepEdgeChecks());
  for (int k = 0; k < 2; ++k) {
    const Outcome r = solve(forgets, si, Vec2(1.0, 0.5), Vec2(3.0, 0.5));  // solve() calls clear() first
    ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(forgets.motionsChecked(), 6u) << k;
    EXPECT_EQ(forgets.edgesRefused(), 1u) << k;
  }
  HiTMapBacktrace keeps(si, g);
  keeps.params().setParam("keep_edge_checks", "1");
  EXPECT_TRUE(keeps.getKeepEdgeChecks());
  const Outcome first = solve(keeps, si, Vec2(1.0, 0.5), Vec2(3.0, 0.5));
  EXPECT_EQ(keeps.motionsChecked(), 6u);
  EXPECT_EQ(keeps.edgesRefused(), 1u);
  // After clear(): only the two connections are checked again; the refused shortcut stays out; the same path.
  const Outcome second = solve(keeps, si, Vec2(1.0, 0.5), Vec2(3.0, 0.5));
  ASSERT_EQ(second.status, ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_EQ(keeps.motionsChecked(), 2u);
  EXPECT_EQ(keeps.edgesRefused(), 0u);  // refusals since clear()
  expectPath(pathOf(second), {Vec2(1.0, 0.5), g.nodes[0], g.nodes[1], g.nodes[2], g.nodes[3], Vec2(3.0, 0.5)});
  EXPECT_TRUE(pathOf(second).check());
  // Another query reuses them too: n0-n1-n2 are known valid; only the connections are checked (start - n0; the
  // goal to n2 and to n5, both within 1 m).
  const Outcome third = solve(keeps, si, Vec2(1.0, 0.6), Vec2(3.0, 3.0));
  ASSERT_EQ(third.status, ob::PlannerStatus::EXACT_SOLUTION);
  expectPath(pathOf(third), {Vec2(1.0, 0.6), g.nodes[0], g.nodes[1], g.nodes[2], Vec2(3.0, 3.0)});
  EXPECT_EQ(keeps.motionsChecked(), 3u);
}

TEST(HiTMapBacktrace, LandmarksLieInTheLargestComponent) {
  const auto si = wallRoom();
  HiTMapBacktrace planner(si, aroundTheWall());
  // n5 is alone; the 5 nodes of the other component are all landmarks before the default 8 are reached.
  EXPECT_EQ(planner.getLandmarks(), 5);
  planner.params().setParam("landmarks", "2");
  EXPECT_EQ(planner.getLandmarks(), 2);
  planner.setLandmarks(0);
  EXPECT_EQ(planner.getLandmarks(), 0);
  try {
    planner.setLandmarks(-1);
    FAIL() << "no error";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("HiTMapBacktrace: landmarks must be >= 0, got -1"), std::string::npos)
        << e.what();
  }
}

namespace {

// n nodes uniform in [0.2, 3.8]^2 and an edge (length: the straight distance) between every pair nearer than
// edge_m; some cross the wall or end in it.
RoadmapGraph randomGraph(hitmap::Rng& rng, int n, double edge_m) {
  RoadmapGraph g;
  for (int i = 0; i < n; ++i) g.nodes.emplace_back(rng.uniform(0.2, 3.8), rng.uniform(0.2, 3.8));
  for (std::uint32_t a = 0; a < g.nodes.size(); ++a)
    for (std::uint32_t b = a + 1; b < g.nodes.size(); ++b) {
      const double d = (g.nodes[a] - g.nodes[b]).norm();
      if (d < edge_m) g.edges.push_back({a, b, d});
    }
  return g;
}

std::vector<std::pair<double, std::uint32_t>> bruteNear(const RoadmapGraph& g, const Vec2& p, double r) {
  std::vector<std::pair<double, std::uint32_t>> out;
  for (std::uint32_t i = 0; i < g.nodes.size(); ++i) {
    const double d = (g.nodes[i] - p).norm();
    if (d <= r) out.emplace_back(d, i);
  }
  std::sort(out.begin(), out.end());
  return out;
}

ob::ScopedState<> stateAt(const ob::SpaceInformationPtr& si, const Vec2& p) {
  ob::ScopedState<> s(si->getStateSpace());
  hitmap::state_spaces::setPosition(s.get(), p);
  return s;
}

using Adjacency = std::vector<std::vector<std::pair<std::uint32_t, double>>>;

// The graph's edges the motion validator accepts.
Adjacency validAdjacency(const ob::SpaceInformationPtr& si, const RoadmapGraph& g) {
  Adjacency adj(g.nodes.size());
  for (const auto& e : g.edges)
    if (si->checkMotion(stateAt(si, g.nodes[e.a]).get(), stateAt(si, g.nodes[e.b]).get())) {
      adj[e.a].emplace_back(e.b, e.length_m);
      adj[e.b].emplace_back(e.a, e.length_m);
    }
  return adj;
}

// The length the planner must find: the k nearest nodes within r each end joins (in distance order, each
// accepted by the motion validator), Dijkstra over the valid edges, or the direct motion.
double bruteLength(const ob::SpaceInformationPtr& si, const RoadmapGraph& g, const Adjacency& adj, const Vec2& a,
                   const Vec2& b, int k, double r) {
  const double inf = std::numeric_limits<double>::infinity();
  auto links = [&](const Vec2& p) {
    std::vector<std::pair<double, std::uint32_t>> out;
    const auto s = stateAt(si, p);
    for (const auto& [d, i] : bruteNear(g, p, r)) {
      if (static_cast<int>(out.size()) >= k) break;
      if (si->checkMotion(s.get(), stateAt(si, g.nodes[i]).get())) out.emplace_back(d, i);
    }
    return out;
  };
  std::vector<double> dist(g.nodes.size(), inf);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  for (const auto& [d, i] : links(a))
    if (d < dist[i]) open.emplace(dist[i] = d, i);
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (d > dist[v]) continue;
    for (const auto& [w, len] : adj[v])
      if (d + len < dist[w]) open.emplace(dist[w] = d + len, w);
  }
  double best = inf;
  for (const auto& [d, j] : links(b)) best = std::min(best, dist[j] + d);
  if ((a - b).norm() <= r && si->checkMotion(stateAt(si, a).get(), stateAt(si, b).get()))
    best = std::min(best, (a - b).norm());
  return best;
}

}  // namespace

TEST(HiTMapBacktrace, SpatialIndexReturnsWhatAScanOfAllNodesReturns) {
  const std::uint64_t seed = 17;
  SCOPED_TRACE("seed " + std::to_string(seed));
  hitmap::Rng rng(seed);
  const auto si = wallRoom();
  const RoadmapGraph g = randomGraph(rng, 400, 0.0);
  HiTMapBacktrace planner(si, g);
  for (const double cell_m : {1.0, 0.25, 3.0}) {  // the index as built for each connection radius
    planner.setConnectionRadius(cell_m);
    planner.setup();
    for (int q = 0; q < 200; ++q) {
      const Vec2 p(rng.uniform(-1.0, 5.0), rng.uniform(-1.0, 5.0));  // some outside the nodes' box
      const double r = rng.uniform(0.0, 2.5);
      EXPECT_EQ(planner.nodesWithin(p, r), bruteNear(g, p, r)) << "cell " << cell_m << " query " << q;
    }
    EXPECT_EQ(planner.nodesWithin(Vec2(2.0, 2.0), 10.0).size(), g.nodes.size());
    EXPECT_EQ(planner.nodesWithin(Vec2(50.0, -40.0), 1.0).size(), 0u);
  }
}

TEST(HiTMapBacktrace, ReturnsTheShortestPathOverTheEdgesTheValidatorAccepts) {
  const std::uint64_t seed = 5;
  SCOPED_TRACE("seed " + std::to_string(seed));
  hitmap::Rng rng(seed);
  const auto si = wallRoom();
  const RoadmapGraph g = randomGraph(rng, 250, 0.5);
  HiTMapBacktrace with_landmarks(si, g), all_landmarks(si, g), euclid_only(si, g), shortened(si, g);
  all_landmarks.setActiveLandmarks(0);
  euclid_only.setLandmarks(0);
  for (HiTMapBacktrace* planner : {&with_landmarks, &all_landmarks, &euclid_only}) planner->setShorten(false);
  const Adjacency adj = validAdjacency(si, g);
  EXPECT_EQ(with_landmarks.getLandmarks(), 8);
  EXPECT_EQ(with_landmarks.getActiveLandmarks(), 4);
  int compared = 0;
  for (int q = 0; q < 60; ++q) {
    Vec2 a, b;
    do {
      a = Vec2(rng.uniform(0.0, 4.0), rng.uniform(0.0, 4.0));
      b = Vec2(rng.uniform(0.0, 4.0), rng.uniform(0.0, 4.0));
    } while (!si->isValid(stateAt(si, a).get()) || !si->isValid(stateAt(si, b).get()));
    const double expected = bruteLength(si, g, adj, a, b, 5, 1.0);
    if (!std::isfinite(expected)) continue;
    ++compared;
    for (HiTMapBacktrace* planner : {&with_landmarks, &all_landmarks, &euclid_only}) {
      const Outcome r = solve(*planner, si, a, b);
      ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION) << "query " << q;
      EXPECT_NEAR(pathOf(r).length(), expected, 1e-9)
          << "query " << q << " landmarks " << planner->getLandmarks() << " active " << planner->getActiveLandmarks();
      EXPECT_TRUE(pathOf(r).check()) << "query " << q;
    }
    // The landmark bound is at least the straight distance: never more nodes closed (the four landmarks and all
    // eight are not ordered so: their ties differ).
    EXPECT_LE(with_landmarks.nodesExpanded(), euclid_only.nodesExpanded()) << "query " << q;
    EXPECT_LE(all_landmarks.nodesExpanded(), euclid_only.nodesExpanded()) << "query " << q;
    // Shortened (where the random graph's nodes of degree 8 make a footprint): valid and never longer.
    const Outcome r = solve(shortened, si, a, b);
    ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION) << "query " << q;
    EXPECT_LE(pathOf(r).length(), expected + 1e-9) << "query " << q;
    EXPECT_TRUE(pathOf(r).check()) << "query " << q;
  }
  EXPECT_GE(compared, 40);
}

TEST(HiTMapBacktrace, WithoutEdgeValidationTheShortcutMakesAPathOmplRefuses) {
  const auto si = wallRoom();
  const RoadmapGraph g = aroundTheWall();
  HiTMapBacktrace planner(si, g);
  planner.params().setParam("validate_edges", "0");
  EXPECT_FALSE(planner.getValidateEdges());
  const Outcome r = solve(planner, si, Vec2(1.0, 0.5), Vec2(3.0, 0.5));
  ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
  expectPath(pathOf(r), {Vec2(1.0, 0.5), g.nodes[0], g.nodes[3], Vec2(3.0, 0.5)});
  EXPECT_FALSE(pathOf(r).check());
}

TEST(HiTMapBacktrace, DirectMotionWhenStartAndGoalAreNear) {
  const auto si = wallRoom();
  HiTMapBacktrace planner(si, aroundTheWall());
  const Outcome r = solve(planner, si, Vec2(1.0, 0.6), Vec2(1.2, 1.4));
  ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
  expectPath(pathOf(r), {Vec2(1.0, 0.6), Vec2(1.2, 1.4)});  // 0.82 m straight; via n0 0.4 + 0.45 m
  EXPECT_TRUE(pathOf(r).check());
}

TEST(HiTMapBacktrace, ApproximatesWhenTheGoalJoinsNoReachableNode) {
  const auto si = wallRoom();
  const RoadmapGraph g = aroundTheWall();
  HiTMapBacktrace planner(si, g);
  planner.setShorten(false);
  // The goal joins only n5, which no edge reaches: the path ends at the reachable node nearest to the goal, n3
  // (1.3 m from it; n2 is 1.39 m), around the wall.
  const Vec2 goal(3.5, 2.2);
  const Outcome r = solve(planner, si, Vec2(1.0, 0.5), goal);
  ASSERT_EQ(r.status, ob::PlannerStatus::APPROXIMATE_SOLUTION);
  EXPECT_TRUE(r.pdef->hasApproximateSolution());
  expectPath(pathOf(r), {Vec2(1.0, 0.5), g.nodes[0], g.nodes[1], g.nodes[2], g.nodes[3]});
  EXPECT_NEAR(r.pdef->getSolutionDifference(), (g.nodes[3] - goal).norm(), 1e-9);
  EXPECT_TRUE(pathOf(r).check());

  // A goal no node is near enough to: the same approximation.
  const Outcome far = solve(planner, si, Vec2(1.0, 0.5), Vec2(0.5, 2.3));  // n0 1.39 m, n1 1.30 m away
  ASSERT_EQ(far.status, ob::PlannerStatus::APPROXIMATE_SOLUTION);
  expectPath(pathOf(far), {Vec2(1.0, 0.5), g.nodes[0], g.nodes[1]});
}

// A roadmap as HiTMap makes one: nodes on a 0.3 m lattice over the room's valid states, 8-connected by the valid
// motions between them.
RoadmapGraph latticeGraph(const ob::SpaceInformationPtr& si) {
  RoadmapGraph g;
  constexpr int kSide = 13;  // 0.15 ... 3.75 m
  std::vector<int> id(kSide * kSide, -1);
  for (int j = 0; j < kSide; ++j)
    for (int i = 0; i < kSide; ++i) {
      const Vec2 p(0.15 + 0.3 * i, 0.15 + 0.3 * j);
      if (!si->isValid(stateAt(si, p).get())) continue;
      id[j * kSide + i] = static_cast<int>(g.nodes.size());
      g.nodes.push_back(p);
    }
  for (int j = 0; j < kSide; ++j)
    for (int i = 0; i < kSide; ++i)
      for (const auto& [di, dj] : {std::pair<int, int>{1, 0}, {0, 1}, {1, 1}, {1, -1}}) {
        const int a = id[j * kSide + i];
        if (a < 0 || i + di >= kSide || j + dj < 0 || j + dj >= kSide) continue;
        const int b = id[(j + dj) * kSide + i + di];
        if (b < 0) continue;
        const Vec2 pa = g.nodes[a], pb = g.nodes[b];
        if (si->checkMotion(stateAt(si, pa).get(), stateAt(si, pb).get()))
          g.edges.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), (pa - pb).norm()});
      }
  return g;
}

TEST(HiTMapBacktrace, ShortensThePathByLineOfSight) {
  const auto si = wallRoom();
  const RoadmapGraph g = latticeGraph(si);
  HiTMapBacktrace planner(si, g), graph_path(si, g);
  EXPECT_TRUE(planner.getShorten());  // the default
  graph_path.setShorten(false);
  // Open space left of the wall, between two lattice nodes: the straight segment (1.90 m; the lattice's octile path
  // is 2 x 0.42 + 4 x 0.3 = 2.05 m).
  const Vec2 a(0.75, 0.75), b(1.35, 2.55);
  const Outcome open = solve(planner, si, a, b);
  ASSERT_EQ(open.status, ob::PlannerStatus::EXACT_SOLUTION);
  expectPath(pathOf(open), {a, b});
  EXPECT_TRUE(pathOf(open).check());
  // (the start and the goal join their own node and its four nearest; the graph path is the lattice's)
  EXPECT_NEAR(pathOf(solve(graph_path, si, a, b)).length(), 2.0 * 0.3 * std::sqrt(2.0) + 4.0 * 0.3, 1e-9);
  // Round the wall: valid, shorter than the graph path, and no shorter than the geometry allows - up to the wall's
  // top (y 3.0) at x 1.9 and from x 2.1 down again: 2 x 2.53 + 0.2 m.
  const Vec2 c(3.25, 0.75);
  const Outcome round = solve(planner, si, a, c);
  const Outcome lattice = solve(graph_path, si, a, c);
  ASSERT_EQ(round.status, ob::PlannerStatus::EXACT_SOLUTION);
  ASSERT_EQ(lattice.status, ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_TRUE(pathOf(round).check());
  // The footprint keeps a lattice step off the wall's margin, so the path follows the lattice over the wall's top
  // (6.17 m against 6.41 m, 10 states against 19).
  EXPECT_LT(pathOf(round).length(), pathOf(lattice).length() - 0.2);
  EXPECT_GE(pathOf(round).length(), 2.0 * (Vec2(1.9, 3.0) - a).norm() + 0.2);
  EXPECT_LT(pathOf(round).getStateCount(), pathOf(lattice).getStateCount());
  // A graph that is no lattice (no node with eight neighbours) has no footprint: its path is kept as found.
  const RoadmapGraph sparse = aroundTheWall();
  HiTMapBacktrace kept(si, sparse);
  const Outcome r = solve(kept, si, Vec2(1.0, 0.5), Vec2(3.0, 0.5));
  ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
  expectPath(pathOf(r),
             {Vec2(1.0, 0.5), sparse.nodes[0], sparse.nodes[1], sparse.nodes[2], sparse.nodes[3], Vec2(3.0, 0.5)});
}

TEST(HiTMapBacktrace, RefusesWhatItCannotStartFrom) {
  const auto si = wallRoom();
  HiTMapBacktrace planner(si, aroundTheWall());
  // A start no node is within the connection radius of: nothing to go on.
  const Outcome lost = solve(planner, si, Vec2(0.3, 2.2), Vec2(3.0, 0.5));
  EXPECT_EQ(lost.status, ob::PlannerStatus::TIMEOUT);
  EXPECT_FALSE(lost.pdef->hasSolution());
  // A start or a goal in the wall: invalid (OMPL waits for a valid goal sample until the time is up).
  EXPECT_EQ(solve(planner, si, Vec2(2.0, 1.0), Vec2(3.0, 0.5)).status, ob::PlannerStatus::INVALID_START);
  EXPECT_EQ(solve(planner, si, Vec2(1.0, 0.5), Vec2(2.0, 1.0), 0.05).status, ob::PlannerStatus::INVALID_GOAL);
  // A smaller radius leaves the goal (0.5 m from n3) unconnected: approximate.
  planner.setConnectionRadius(0.4);
  EXPECT_EQ(solve(planner, si, Vec2(1.0, 0.7), Vec2(3.0, 0.5)).status, ob::PlannerStatus::APPROXIMATE_SOLUTION);
}

TEST(HiTMapBacktrace, ExportsTheGraphAsPlannerData) {
  const auto si = wallRoom();
  const RoadmapGraph g = aroundTheWall();
  HiTMapBacktrace planner(si, g);
  solve(planner, si, Vec2(1.0, 0.5), Vec2(3.0, 0.5));
  ob::PlannerData pd(si);
  planner.getPlannerData(pd);
  ASSERT_EQ(pd.numVertices(), g.nodes.size());
  EXPECT_EQ(pd.numEdges(), 2 * g.edges.size());
  for (std::size_t i = 0; i < g.nodes.size(); ++i)
    EXPECT_EQ(hitmap::state_spaces::positionOf(pd.getVertex(static_cast<unsigned>(i)).getState()), g.nodes[i]);
  ob::Cost w;
  ASSERT_TRUE(pd.getEdgeWeight(0, 1, &w));
  EXPECT_DOUBLE_EQ(w.value(), 2.5);
  EXPECT_EQ(pd.properties.at("graph nodes INTEGER"), "6");
  EXPECT_EQ(pd.properties.at("edges refused INTEGER"), "1");
}

TEST(HiTMapBacktrace, RefusesABadGraph) {
  const auto si = wallRoom();
  RoadmapGraph g = aroundTheWall();
  g.edges.push_back({0, 9, 1.0});
  try {
    HiTMapBacktrace planner(si, g);
    FAIL() << "no error";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("HiTMapBacktrace: graph edge 0-9"), std::string::npos) << e.what();
  }
}

TEST(OmplPlanners, FactoryKnowsTheGeometricPlannersAndRefusesOthers) {
  const auto si = wallRoom();
  for (const char* n : {"RRT", "RRTConnect", "RRTstar", "PRM", "PRMstar", "LazyPRM", "BITstar", "KPIECE1", "EST", "SBL"})
    EXPECT_NE(hitmap::planners::makeOmplPlanner(n, si), nullptr) << n;
  try {
    hitmap::planners::makeOmplPlanner("RTT", si);
    FAIL() << "no error";
  } catch (const hitmap::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unknown OMPL planner 'RTT'"), std::string::npos) << m;
    EXPECT_NE(m.find("RRTConnect"), std::string::npos) << m;
  }
  const auto names = hitmap::planners::plannerNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "ompl:RRT"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "ompl:RRTConnect"), names.end());
  EXPECT_EQ(hitmap::planners::makePlanner("ompl:PRMstar")->name(), "ompl:PRMstar");  // any name, not just listed
  try {
    hitmap::planners::makePlanner("ompl:Nope");
    FAIL() << "no error";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown OMPL planner 'Nope'"), std::string::npos) << e.what();
  }
}
