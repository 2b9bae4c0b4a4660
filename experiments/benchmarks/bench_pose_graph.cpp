// Pose graph micro-benchmark (DESIGN 5.5, pose correction): optimise drifted anchor chains with loops.
//   bin/bench_pose_graph [--benchmark_filter=...]
// The chain is a serpentine over a lattice of anchors 10 m apart (rows of about sqrt(N) anchors), driven
// with a fixed seed: odometry edges carry translation and heading noise plus a heading bias, and every
// second anchor of a row has a loop to the anchor beside it in the previous row (true relative pose plus
// small noise). Times optimize() on one thread, from the drifted odometry and as an increment (one new
// anchor and loop on a graph corrected before, warm-started). Counters: anchors, loops,
// solver iterations, mean anchor error (m) before and after. Keep the generator fixed so that numbers
// stay comparable across commits.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Rng.h"
#include "hitmap/topology/PoseGraph.h"

using hitmap::Pose2;
using hitmap::topology::PoseGraph;

namespace {

constexpr std::uint64_t kSeed = 20240601;
constexpr double kSpacingM = 10.0;

struct Measurement {
  int from, to;
  Pose2 T_from_to;
};

// The fixed scene: true anchors, drifted odometry measurements (k-1 -> k) and loops (previous row -> k).
struct Chain {
  std::vector<Pose2> truth;
  std::vector<Measurement> odometry;
  std::vector<Measurement> loops;
  int row = 0;
};

// The anchor in the previous row beside anchor k, or -1 in the first row.
int besideInPreviousRow(int k, int row) {
  const int r = k / row, i = k % row;
  if (r == 0) return -1;
  const int c = r % 2 == 0 ? i : row - 1 - i;
  return (r - 1) * row + ((r - 1) % 2 == 0 ? c : row - 1 - c);
}

Chain makeChain(int anchors) {
  Chain chain;
  hitmap::Rng rng(kSeed);
  chain.row = std::max(3, static_cast<int>(std::lround(std::sqrt(anchors))));
  for (int k = 0; k < anchors; ++k) {
    const int r = k / chain.row, i = k % chain.row;
    const int c = r % 2 == 0 ? i : chain.row - 1 - i;  // serpentine
    chain.truth.emplace_back(kSpacingM * c, kSpacingM * r, r % 2 == 0 ? 0.0 : M_PI);
  }
  auto noisy = [&rng](const Pose2& T, double sigma_xy, double sigma_yaw, double bias_yaw) {
    return Pose2(T.x + rng.gaussian(0.0, sigma_xy), T.y + rng.gaussian(0.0, sigma_xy),
                 T.yaw + rng.gaussian(0.0, sigma_yaw) + bias_yaw);
  };
  for (int k = 1; k < anchors; ++k)
    chain.odometry.push_back({k - 1, k, noisy(chain.truth[k - 1].inverse() * chain.truth[k], 0.03, 0.005, 0.002)});
  for (int k = 0; k < anchors; ++k) {
    const int j = besideInPreviousRow(k, chain.row);
    const int c = (k / chain.row) % 2 == 0 ? k % chain.row : chain.row - 1 - k % chain.row;
    if (j >= 0 && c % 2 == 0)
      chain.loops.push_back({j, k, noisy(chain.truth[j].inverse() * chain.truth[k], 0.05, 0.01, 0.0)});
  }
  return chain;
}

PoseGraph::Params benchParams(PoseGraph::RobustLoss loss) {
  PoseGraph::Params params;
  params.odometry_sigma_xy_m = 0.1;
  params.odometry_sigma_yaw_rad = 0.03;
  params.loop_sigma_xy_m = 0.05;
  params.loop_sigma_yaw_rad = 0.01;
  params.loop_loss = loss;
  return params;
}

// The graph over the first `anchors` anchors, at the drifted odometry estimates.
PoseGraph buildGraph(const Chain& chain, int anchors, PoseGraph::RobustLoss loss) {
  PoseGraph graph(benchParams(loss));
  graph.addAnchor(chain.truth[0]);
  for (int k = 1; k < anchors; ++k)
    graph.addAnchorAfter(k - 1, chain.odometry[static_cast<std::size_t>(k - 1)].T_from_to);
  for (const Measurement& loop : chain.loops)
    if (loop.to < anchors) graph.addLoop(loop.from, loop.to, loop.T_from_to);
  return graph;
}

double meanError(const PoseGraph& graph, const std::vector<Pose2>& truth) {
  double sum = 0.0;
  for (std::size_t i = 0; i < graph.anchorCount(); ++i)
    sum += std::hypot(graph.anchors()[i].x - truth[i].x, graph.anchors()[i].y - truth[i].y);
  return sum / static_cast<double>(graph.anchorCount());
}

void report(benchmark::State& state, const PoseGraph& graph, const PoseGraph::Summary& summary, double before,
            double after) {
  state.counters["anchors"] = static_cast<double>(graph.anchorCount());
  state.counters["loops"] = static_cast<double>(graph.loopCount());
  state.counters["iterations"] = summary.iterations;
  state.counters["err_before_m"] = before;
  state.counters["err_after_m"] = after;
  state.counters["converged"] = summary.converged ? 1.0 : 0.0;
}

// One correction from the raw drifted odometry (the worst case: the first loop after a long run).
void optimiseFromOdometry(benchmark::State& state, PoseGraph::RobustLoss loss) {
  const int n = static_cast<int>(state.range(0));
  const Chain chain = makeChain(n);
  const PoseGraph drifted = buildGraph(chain, n, loss);
  PoseGraph::Summary summary;
  PoseGraph graph = drifted;
  for (auto _ : state) {
    state.PauseTiming();
    graph = drifted;
    state.ResumeTiming();
    summary = graph.optimize();
    benchmark::DoNotOptimize(summary);
  }
  report(state, graph, summary, meanError(drifted, chain.truth), meanError(graph, chain.truth));
}

// The usual event during a run: the graph was corrected before, one new anchor arrives with a loop to
// the previous row, and optimize() is warm-started from the previous solution.
void optimiseIncrement(benchmark::State& state, PoseGraph::RobustLoss loss) {
  const int n = static_cast<int>(state.range(0));
  const Chain chain = makeChain(n + 1);
  PoseGraph corrected = buildGraph(chain, n, loss);
  corrected.optimize();
  const int j = std::max(0, besideInPreviousRow(n, chain.row));
  const Pose2 T_j_n = chain.truth[static_cast<std::size_t>(j)].inverse() * chain.truth[static_cast<std::size_t>(n)];
  PoseGraph::Summary summary;
  PoseGraph graph = corrected;
  for (auto _ : state) {
    state.PauseTiming();
    graph = corrected;
    graph.addAnchorAfter(n - 1, chain.odometry[static_cast<std::size_t>(n - 1)].T_from_to);
    graph.addLoop(j, n, Pose2(T_j_n.x + 0.03, T_j_n.y - 0.02, T_j_n.yaw + 0.005));
    state.ResumeTiming();
    summary = graph.optimize();
    benchmark::DoNotOptimize(summary);
  }
  report(state, graph, summary, meanError(corrected, chain.truth), meanError(graph, chain.truth));
}

void BM_PoseGraphFromOdometryCauchy(benchmark::State& state) {
  optimiseFromOdometry(state, PoseGraph::RobustLoss::kCauchy);
}
void BM_PoseGraphFromOdometryQuadratic(benchmark::State& state) {
  optimiseFromOdometry(state, PoseGraph::RobustLoss::kNone);
}
void BM_PoseGraphIncrementCauchy(benchmark::State& state) { optimiseIncrement(state, PoseGraph::RobustLoss::kCauchy); }

}  // namespace

BENCHMARK(BM_PoseGraphFromOdometryCauchy)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PoseGraphFromOdometryQuadratic)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PoseGraphIncrementCauchy)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
