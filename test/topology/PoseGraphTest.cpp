#include "hitmap/topology/PoseGraph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/common/Options.h"
#include "hitmap/sim/OdometryDrift.h"
#include "hitmap/sim/PlaceRecognizer.h"
#include "hitmap/world/WorldLoader.h"
#include "support/Expect.h"

using hitmap::Pose2;
using hitmap::Vec2;
using hitmap::topology::PoseGraph;

namespace {

double positionError(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

double meanError(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth) {
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) sum += positionError(estimate[i], truth[i]);
  return sum / static_cast<double>(truth.size());
}

struct Loop {
  int from, to;
  Pose2 T_from_to;
};

// A drifted drive through the campus scene (streets between the 3 x 3 blocks, seed 0): east along the
// south street, north up the x = 20.5 street, east, south, west along the central street through the
// crossing met on the way north, and south back to the start. An anchor every 10 m of travel; loop
// candidates from sim::PlaceRecognizer (true relative pose plus noise) queried at each new anchor. The
// route crosses itself once and ends where it started: exactly two loop closures.
struct CampusRun {
  std::vector<Pose2> truth;     // T_W_M per anchor
  std::vector<Pose2> odometry;  // T_O_M per anchor, drifted (O = W at the start)
  std::vector<Loop> loops;
};

CampusRun driveCampus(std::uint64_t seed) {
  const std::vector<Vec2> corners = {{2.0, 2.0},   {20.5, 2.0}, {20.5, 45.5}, {39.5, 45.5},
                                     {39.5, 23.5}, {2.0, 23.5}, {2.0, 2.0}};
  hitmap::sim::OdometryDrift::Params drift_params;
  drift_params.trans_noise_per_m = 0.01;
  drift_params.rot_noise_per_m = 0.002;
  drift_params.yaw_bias_per_m = 0.003;             // 0.49 rad of heading drift over the 162 m route
  hitmap::sim::PlaceRecognizer::Params pr_params;  // 5 m radius, the last 2 submaps excluded
  pr_params.xy_noise_m = 0.05;
  pr_params.yaw_noise_rad = 0.01;

  CampusRun run;
  const Pose2 start(corners[0].x(), corners[0].y(), 0.0);
  hitmap::sim::OdometryDrift drift(drift_params, hitmap::Rng::derive(seed, 1), start);
  hitmap::sim::PlaceRecognizer recognizer(pr_params, hitmap::Rng::derive(seed, 2));
  auto addAnchor = [&](const Pose2& T_W_B) {
    const int id = static_cast<int>(run.truth.size());
    if (auto candidate = recognizer.query(id, T_W_B)) run.loops.push_back({candidate->submap_id, id, candidate->T_K_B});
    run.truth.push_back(T_W_B);
    run.odometry.push_back(drift.estimate());
    recognizer.addKeyframe(id, T_W_B);
  };

  Pose2 truth = start;
  addAnchor(truth);
  double next_anchor_m = 10.0;
  const double step_m = 0.1;
  for (std::size_t c = 1; c < corners.size(); ++c) {
    const Vec2 leg = corners[c] - corners[c - 1];
    // Turn in place towards the next corner, then drive straight.
    const double turn = hitmap::wrapAngle(std::atan2(leg.y(), leg.x()) - truth.yaw);
    truth = truth * Pose2(0.0, 0.0, turn);
    drift.update(Pose2(0.0, 0.0, turn));
    const int steps = static_cast<int>(std::lround(leg.norm() / step_m));
    for (int s = 0; s < steps; ++s) {
      truth = truth * Pose2(step_m, 0.0, 0.0);
      drift.update(Pose2(step_m, 0.0, 0.0));
      if (drift.distance() >= next_anchor_m - 1e-9) {
        addAnchor(truth);
        next_anchor_m += 10.0;
      }
    }
  }
  return run;
}

// Parameters matched to driveCampus(): per 10 m edge, sqrt(10) * 0.01 m of translation noise, and about
// 0.03 rad of heading (bias plus noise), which moves the end of the edge by about 0.15 m sideways.
PoseGraph::Params campusParams() {
  PoseGraph::Params p;
  p.odometry_sigma_xy_m = 0.15;
  p.odometry_sigma_yaw_rad = 0.03;
  p.loop_sigma_xy_m = 0.05;
  p.loop_sigma_yaw_rad = 0.01;
  return p;
}

// The graph a HiTMap run builds: drifted anchors, odometry edges from the drifted estimates, the loops.
PoseGraph buildGraph(const CampusRun& run, const PoseGraph::Params& params, const std::vector<Loop>& loops) {
  PoseGraph graph(params);
  for (const Pose2& T_O_M : run.odometry) graph.addAnchor(T_O_M);
  for (std::size_t i = 1; i < run.odometry.size(); ++i)
    graph.addOdometry(static_cast<int>(i - 1), static_cast<int>(i), run.odometry[i - 1].inverse() * run.odometry[i]);
  for (const Loop& loop : loops) graph.addLoop(loop.from, loop.to, loop.T_from_to);
  return graph;
}

}  // namespace

// The route is a real one: it stays clear of the campus buildings, pillars and fence.
TEST(PoseGraph, CampusRouteIsCollisionFree) {
  const hitmap::world::World campus =
      hitmap::world::makeScene("campus", hitmap::Options::parse("resolution=0.1", "scene:campus"));
  const CampusRun run = driveCampus(7);
  for (std::size_t i = 0; i + 1 < run.truth.size(); ++i)
    for (double t = 0.0; t <= 1.0; t += 0.01) {
      const Vec2 p = (1.0 - t) * run.truth[i].translation() + t * run.truth[i + 1].translation();
      ASSERT_FALSE(campus.collidesDisc(p, 0.3)) << "anchor " << i << " at t = " << t;
    }
}

TEST(PoseGraph, RecoversANoiseFreeLoopThatDriftBent) {
  // A 40 x 40 m square, an anchor every 10 m (headings 0, pi/2, pi, -pi/2: the loop crosses +-pi), the
  // last anchor on top of the first. Edges are exact; the initial estimates are bent by a heading drift.
  std::vector<Pose2> truth;
  Pose2 T(0.0, 0.0, 0.0);
  for (int side = 0; side < 4; ++side) {
    for (int k = 0; k < 4; ++k) {
      truth.push_back(T);
      T = T * Pose2(10.0, 0.0, 0.0);
    }
    T = T * Pose2(0.0, 0.0, M_PI / 2.0);
  }
  truth.push_back(T);  // the start again, reached by odometry
  for (const auto loss :
       {PoseGraph::RobustLoss::kNone, PoseGraph::RobustLoss::kHuber, PoseGraph::RobustLoss::kCauchy}) {
    SCOPED_TRACE("loss " + PoseGraph::robustLossName(loss));
    PoseGraph::Params params;
    params.loop_loss = loss;
    PoseGraph graph(params);
    Pose2 bent = truth[0];
    graph.addAnchor(bent);
    for (std::size_t i = 1; i < truth.size(); ++i) {
      const Pose2 T_prev_i = truth[i - 1].inverse() * truth[i];
      bent = bent * Pose2(T_prev_i.x, T_prev_i.y, T_prev_i.yaw + 0.04);
      graph.addAnchor(bent);
      graph.addOdometry(static_cast<int>(i - 1), static_cast<int>(i), T_prev_i);
    }
    const int last = static_cast<int>(truth.size()) - 1;
    graph.addLoop(0, last, Pose2(0.0, 0.0, 0.0));
    const double before = meanError(graph.anchors(), truth);
    const PoseGraph::Summary summary = graph.optimize();
    EXPECT_TRUE(summary.converged) << summary.message;
    EXPECT_GT(summary.initial_cost, 1.0);
    EXPECT_LT(summary.final_cost, 1e-12);
    EXPECT_GT(before, 2.0);
    for (std::size_t i = 0; i < truth.size(); ++i) {
      EXPECT_LT(positionError(graph.anchor(static_cast<int>(i)), truth[i]), 1e-6) << "anchor " << i;
      EXPECT_LT(std::abs(hitmap::wrapAngle(graph.anchor(static_cast<int>(i)).yaw - truth[i].yaw)), 1e-6)
          << "anchor " << i;
    }
  }
}

TEST(PoseGraph, TwoCampusLoopsShrinkAnchorErrorsFivefold) {
  const std::uint64_t seed = 7;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const CampusRun run = driveCampus(seed);
  ASSERT_EQ(run.truth.size(), 17u);
  ASSERT_EQ(run.loops.size(), 2u);
  EXPECT_EQ(run.loops[0].from, 4);  // the crossing at (20.5, 23.5), met going north and going west
  EXPECT_EQ(run.loops[0].to, 12);
  EXPECT_EQ(run.loops[1].from, 0);  // back at the start
  EXPECT_EQ(run.loops[1].to, 16);

  for (const auto loss :
       {PoseGraph::RobustLoss::kCauchy, PoseGraph::RobustLoss::kHuber, PoseGraph::RobustLoss::kNone}) {
    SCOPED_TRACE("loss " + PoseGraph::robustLossName(loss));
    PoseGraph::Params params = campusParams();
    params.loop_loss = loss;
    PoseGraph graph = buildGraph(run, params, run.loops);
    const double before = meanError(graph.anchors(), run.truth);
    double max_before = 0.0;
    for (std::size_t i = 0; i < run.truth.size(); ++i)
      max_before = std::max(max_before, positionError(run.odometry[i], run.truth[i]));
    const Pose2 anchor0 = graph.anchor(0);
    const PoseGraph::Summary summary = graph.optimize();
    const double after = meanError(graph.anchors(), run.truth);
    double max_after = 0.0;
    for (std::size_t i = 0; i < run.truth.size(); ++i)
      max_after = std::max(max_after, positionError(graph.anchor(static_cast<int>(i)), run.truth[i]));
    std::cout << "[ campus, " << PoseGraph::robustLossName(loss) << " ] mean anchor error before " << before
              << " m (max " << max_before << "), after " << after << " m (max " << max_after << "), ratio "
              << before / after << ", " << summary.iterations << " iterations in " << summary.stages << " stages, "
              << summary.solve_time_ms << " ms\n";
    EXPECT_TRUE(summary.converged) << summary.message;
    EXPECT_LT(summary.final_cost, summary.initial_cost);
    EXPECT_GT(before, 1.0);  // the drift is real
    EXPECT_LT(5.0 * after, before);
    // Anchor 0 defines the frame: bit for bit unchanged.
    EXPECT_EQ(graph.anchor(0).x, anchor0.x);
    EXPECT_EQ(graph.anchor(0).y, anchor0.y);
    EXPECT_EQ(graph.anchor(0).yaw, anchor0.yaw);
  }
}

// Why loop edges go through a robust loss: one wrong place recognition (a relative pose 10 m off) among
// the two true loops, tried at 15 anchor pairs and both signs. With Cauchy every result is as good as with
// the true loops alone; without a robust loss the wrong loop bends the graph; Huber only bounds its pull.
TEST(PoseGraph, RobustLossResistsAWrongLoop) {
  const std::uint64_t seed = 7;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const CampusRun run = driveCampus(seed);
  auto errorAfter = [&](PoseGraph::RobustLoss loss, const std::vector<Loop>& loops) {
    PoseGraph::Params params = campusParams();
    params.loop_loss = loss;
    PoseGraph graph = buildGraph(run, params, loops);
    const PoseGraph::Summary summary = graph.optimize();
    EXPECT_TRUE(summary.converged) << PoseGraph::robustLossName(loss) << ": " << summary.message;
    return meanError(graph.anchors(), run.truth);
  };
  const double before = meanError(run.odometry, run.truth);
  const double good_only = errorAfter(PoseGraph::RobustLoss::kCauchy, run.loops);
  const std::vector<std::pair<int, int>> pairs = {{8, 2},  {6, 14}, {14, 6}, {2, 10}, {10, 2},
                                                  {3, 15}, {16, 8}, {8, 16}, {12, 1}, {13, 5},
                                                  {11, 3}, {15, 7}, {16, 9}, {12, 5}, {10, 16}};
  double sum_cauchy = 0.0, sum_huber = 0.0, sum_none = 0.0, worst_cauchy = 0.0;
  int count = 0;
  for (const auto& [i, j] : pairs)
    for (const double offset_m : {10.0, -10.0}) {
      SCOPED_TRACE("wrong loop " + std::to_string(i) + " -> " + std::to_string(j) + " off by " +
                   std::to_string(offset_m));
      std::vector<Loop> loops = run.loops;
      const Pose2 T_i_j = run.truth[static_cast<std::size_t>(i)].inverse() * run.truth[static_cast<std::size_t>(j)];
      loops.push_back({i, j, Pose2(T_i_j.x + offset_m, T_i_j.y, T_i_j.yaw)});
      const double cauchy = errorAfter(PoseGraph::RobustLoss::kCauchy, loops);
      EXPECT_LT(cauchy, 1.2 * good_only + 0.01);
      worst_cauchy = std::max(worst_cauchy, cauchy);
      sum_cauchy += cauchy;
      sum_huber += errorAfter(PoseGraph::RobustLoss::kHuber, loops);
      sum_none += errorAfter(PoseGraph::RobustLoss::kNone, loops);
      ++count;
    }
  const double n = static_cast<double>(count);
  std::cout << "[ campus + one wrong loop, " << count << " cases ] mean anchor error: odometry " << before
            << " m, true loops only " << good_only << " m; with the wrong loop: cauchy " << sum_cauchy / n
            << " m (worst " << worst_cauchy << "), huber " << sum_huber / n << " m, none " << sum_none / n << " m\n";
  EXPECT_LT(5.0 * worst_cauchy, before);
  EXPECT_GT(sum_none / n, 4.0 * sum_cauchy / n);
  EXPECT_GT(sum_huber / n, 2.0 * sum_cauchy / n);
}

// Why the loss is annealed: solved once at its final 1-sigma scale, Cauchy sees the true loops, hundreds
// of sigmas off at the drifted start, as outliers and leaves them open.
TEST(PoseGraph, CauchyNeedsAnnealingFromADriftedStart) {
  const std::uint64_t seed = 7;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const CampusRun run = driveCampus(seed);
  PoseGraph::Params params = campusParams();
  params.loss_annealing_stages = 1;
  PoseGraph once = buildGraph(run, params, run.loops);
  once.optimize();
  PoseGraph annealed = buildGraph(run, campusParams(), run.loops);
  annealed.optimize();
  const double before = meanError(run.odometry, run.truth);
  const double e_once = meanError(once.anchors(), run.truth), e_annealed = meanError(annealed.anchors(), run.truth);
  std::cout << "[ campus, cauchy ] mean anchor error before " << before << " m, one stage " << e_once << " m, annealed "
            << e_annealed << " m\n";
  EXPECT_GT(e_once, 0.5 * before);
  EXPECT_GT(e_once, 4.0 * e_annealed);
}

TEST(PoseGraph, AnchorZeroNeverMoves) {
  // Anchor 0 away from the origin; a loop says it should be elsewhere relative to anchor 2.
  PoseGraph::Params params;
  params.loop_loss = PoseGraph::RobustLoss::kNone;
  PoseGraph graph(params);
  const Pose2 first(3.0, -2.0, 0.7);
  graph.addAnchor(first);
  graph.addAnchorAfter(0, Pose2(5.0, 0.0, 0.3));
  graph.addAnchorAfter(1, Pose2(5.0, 1.0, 0.2));
  graph.addLoop(2, 0, Pose2(-7.0, 3.0, -0.4));
  const PoseGraph::Summary summary = graph.optimize();
  EXPECT_TRUE(summary.converged) << summary.message;
  EXPECT_EQ(graph.anchor(0).x, first.x);
  EXPECT_EQ(graph.anchor(0).y, first.y);
  EXPECT_EQ(graph.anchor(0).yaw, first.yaw);
  EXPECT_GT(positionError(graph.anchor(2), first * Pose2(5.0, 0.0, 0.3) * Pose2(5.0, 1.0, 0.2)), 0.01);
}

TEST(PoseGraph, WithoutLoopsOdometryAnchorsStayPut) {
  const CampusRun run = driveCampus(11);
  SCOPED_TRACE("seed 11");
  PoseGraph graph = buildGraph(run, campusParams(), {});
  const PoseGraph::Summary summary = graph.optimize();
  EXPECT_TRUE(summary.converged) << summary.message;
  EXPECT_LT(summary.final_cost, 1e-20);
  for (std::size_t i = 0; i < run.odometry.size(); ++i) {
    EXPECT_NEAR(graph.anchor(static_cast<int>(i)).x, run.odometry[i].x, 1e-12) << "anchor " << i;
    EXPECT_NEAR(graph.anchor(static_cast<int>(i)).y, run.odometry[i].y, 1e-12) << "anchor " << i;
    EXPECT_NEAR(hitmap::wrapAngle(graph.anchor(static_cast<int>(i)).yaw - run.odometry[i].yaw), 0.0, 1e-12);
  }
  // An empty graph, or anchors without edges: nothing to do.
  PoseGraph empty;
  EXPECT_TRUE(empty.optimize().converged);
  EXPECT_EQ(empty.optimize().stages, 0);
  PoseGraph lonely;
  lonely.addAnchor(Pose2(1.0, 2.0, 3.0));
  lonely.addAnchor(Pose2(4.0, 5.0, 6.0));
  EXPECT_EQ(lonely.optimize().iterations, 0);
  EXPECT_EQ(lonely.anchor(1).x, 4.0);
}

// After a correction, anchors added with addAnchorAfter start in the corrected frame.
TEST(PoseGraph, AnchorsAddedAfterACorrectionFollowIt) {
  const CampusRun run = driveCampus(7);
  PoseGraph graph = buildGraph(run, campusParams(), run.loops);
  graph.optimize();
  const int last = static_cast<int>(graph.anchorCount()) - 1;
  const Pose2 delta(10.0, 0.5, 0.1);
  const int id = graph.addAnchorAfter(last, delta);
  EXPECT_EQ(id, last + 1);
  const Pose2 expected = graph.anchor(last) * delta;
  EXPECT_NEAR(graph.anchor(id).x, expected.x, 1e-12);
  EXPECT_NEAR(graph.anchor(id).y, expected.y, 1e-12);
  EXPECT_EQ(graph.edges().back().kind, PoseGraph::EdgeKind::kOdometry);
  EXPECT_EQ(graph.edges().back().from, last);
  EXPECT_EQ(graph.loopCount(), 2u);
  EXPECT_GE(graph.memoryBytes(), graph.anchorCount() * sizeof(Pose2) + graph.edges().size() * sizeof(PoseGraph::Edge));
}

TEST(PoseGraph, BadInputThrowsNamingTheArgument) {
  using hitmap::test::errorOf;
  using hitmap::test::expectContains;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  PoseGraph graph;
  graph.addAnchor(Pose2());
  graph.addAnchor(Pose2(1.0, 0.0, 0.0));

  expectContains(errorOf([&] { graph.addOdometry(0, 2, Pose2()); }),
                 {"PoseGraph::addOdometry", "to anchor id 2 does not exist", "2 anchors"});
  expectContains(errorOf([&] { graph.addLoop(-1, 1, Pose2()); }), {"PoseGraph::addLoop", "from anchor id -1"});
  expectContains(errorOf([&] { graph.addLoop(1, 1, Pose2()); }), {"addLoop", "same anchor"});
  expectContains(errorOf([&] { graph.anchor(5); }), {"anchor id 5 does not exist"});
  expectContains(errorOf([&] { graph.addAnchorAfter(3, Pose2()); }), {"addAnchorAfter", "from anchor id 3"});
  expectContains(errorOf([&] { graph.addAnchor(Pose2(nan, 0.0, 0.0)); }), {"addAnchor", "T_O_M_initial", "not finite"});
  expectContains(errorOf([&] { graph.addLoop(0, 1, Pose2(0.0, 0.0, nan)); }), {"addLoop", "T_from_to", "not finite"});
  expectContains(errorOf([&] { graph.setAnchor(1, Pose2(0.0, INFINITY, 0.0)); }), {"setAnchor", "T_O_M", "not finite"});
  expectContains(errorOf([&] { graph.addOdometry(0, 1, Pose2(), 0.0); }), {"addOdometry", "sigma_scale", "> 0"});
  expectContains(errorOf([&] { graph.addLoop(0, 1, Pose2(), -2.0); }), {"addLoop", "sigma_scale", "-2"});
  EXPECT_EQ(graph.edges().size(), 0u);  // nothing half-added
  EXPECT_EQ(graph.loopCount(), 0u);

  auto paramsError = [](auto mutate) {
    PoseGraph::Params p;
    mutate(p);
    return errorOf([&] { PoseGraph bad(p); });
  };
  expectContains(paramsError([](PoseGraph::Params& p) { p.odometry_sigma_xy_m = 0.0; }),
                 {"odometry_sigma_xy_m", "> 0"});
  expectContains(paramsError([](PoseGraph::Params& p) { p.odometry_sigma_yaw_rad = -1.0; }),
                 {"odometry_sigma_yaw_rad"});
  expectContains(paramsError([](PoseGraph::Params& p) { p.loop_sigma_xy_m = nan; }), {"loop_sigma_xy_m"});
  expectContains(paramsError([](PoseGraph::Params& p) { p.loop_sigma_yaw_rad = 0.0; }), {"loop_sigma_yaw_rad"});
  expectContains(paramsError([](PoseGraph::Params& p) { p.loop_loss_scale = 0.0; }), {"loop_loss_scale"});
  expectContains(paramsError([](PoseGraph::Params& p) { p.loss_annealing_stages = 0; }),
                 {"loss_annealing_stages", ">= 1"});
  expectContains(paramsError([](PoseGraph::Params& p) { p.loss_annealing_factor = 1.0; }),
                 {"loss_annealing_factor", "> 1"});
  expectContains(paramsError([](PoseGraph::Params& p) { p.max_iterations = 0; }), {"max_iterations"});
  expectContains(errorOf([] { PoseGraph::parseRobustLoss("tukey"); }),
                 {"loop_loss", "none, huber or cauchy", "'tukey'"});
  EXPECT_EQ(PoseGraph::parseRobustLoss("huber"), PoseGraph::RobustLoss::kHuber);
  EXPECT_EQ(PoseGraph::robustLossName(PoseGraph::parseRobustLoss("cauchy")), "cauchy");
}

// Retiring submaps takes their anchors out (PoseGraph::removeAnchor): after the campus run's correction, anchors
// 1-5 go, among them 4, the crossing's loop end. Edges between two removed anchors go; the rest stay, the removed
// end held fixed, so solving again leaves every anchor where it was.
TEST(PoseGraph, RemovedAnchorsAreHeldWhereTheCorrectionPutThem) {
  const std::uint64_t seed = 7;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const CampusRun run = driveCampus(seed);
  ASSERT_EQ(run.loops.size(), 2u);  // 4 -> 12 and 0 -> 16
  PoseGraph graph = buildGraph(run, campusParams(), run.loops);
  ASSERT_TRUE(graph.optimize().converged);
  const std::vector<Pose2> solved = graph.anchors();
  const auto edgeList = [&] {
    std::vector<std::pair<int, int>> list;
    for (const PoseGraph::Edge& e : graph.edges()) list.emplace_back(e.from, e.to);
    return list;
  };

  for (int id = 1; id <= 5; ++id) graph.removeAnchor(id);
  graph.removeAnchor(3);  // twice: nothing
  for (int id = 0; id < static_cast<int>(graph.anchorCount()); ++id)
    EXPECT_EQ(graph.isRemoved(id), id >= 1 && id <= 5) << "anchor " << id;
  std::vector<std::pair<int, int>> expected = {{0, 1}, {5, 6}};
  for (int id = 6; id < 16; ++id) expected.emplace_back(id, id + 1);
  expected.emplace_back(4, 12);
  expected.emplace_back(0, 16);
  EXPECT_EQ(edgeList(), expected);  // in the order they were added
  EXPECT_EQ(graph.loopCount(), 2u);
  EXPECT_THROW(graph.addLoop(3, 16, Pose2()), hitmap::Error);
  EXPECT_THROW(graph.addOdometry(16, 2, Pose2()), hitmap::Error);

  // Solved again: nothing moves (the removed anchors are held where the first solution put them, and the others
  // were at their best given those).
  ASSERT_TRUE(graph.optimize().converged);
  double moved = 0.0;
  for (int id = 0; id < static_cast<int>(graph.anchorCount()); ++id)
    moved = std::max(moved, positionError(graph.anchor(id), solved[id]));
  EXPECT_LT(moved, 1e-4);
  for (int id = 1; id <= 5; ++id) EXPECT_EQ(graph.anchor(id).x, solved[id].x) << "a removed anchor is not solved";

  // A new loop still moves the anchors left: 16 is told to sit 0.15 m (3 loop sigmas) off where it is relative to
  // 12 (the loop from 0 holds it back).
  graph.addLoop(12, 16, solved[12].inverse() * solved[16] * Pose2(0.15, 0.0, 0.0));
  ASSERT_TRUE(graph.optimize().converged);
  EXPECT_GT(positionError(graph.anchor(16), solved[16]), 0.02);
  for (int id = 1; id <= 5; ++id) EXPECT_EQ(graph.anchor(id).x, solved[id].x) << "a removed anchor is not solved";

  // Anchor 0 may go too; the edges then left all have an end not removed.
  for (int id = 6; id <= 11; ++id) graph.removeAnchor(id);
  graph.removeAnchor(0);
  expected = {{11, 12}, {12, 13}, {13, 14}, {14, 15}, {15, 16}, {4, 12}, {0, 16}, {12, 16}};
  EXPECT_EQ(edgeList(), expected);
  EXPECT_EQ(graph.loopCount(), 3u);
}
