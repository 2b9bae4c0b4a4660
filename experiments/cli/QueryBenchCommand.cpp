// `hitmap query-bench` (DESIGN 8): point-to-point queries in an explored map, HiTMap's backtrace
// (HiTMapBacktrace, an ompl::base::Planner on HiTMap's final roadmap) against OMPL planners, all through
// ompl::tools::Benchmark on ONE SpaceInformation: the explored area as a GlobalCostmap's OccupancyGrid, known
// free space only (strict), with the chosen validity checker.
//
// 1. Explore: one episode of the hitmap planner from the world's default start to its default goal; a
//    GlobalCostmap is fed every frame alongside (the planner is wrapped, so it sees the same frames).
// 2. Queries: start/goal pairs drawn (seeded) among the free cells' centres, kept when HiTMapBacktrace solves
//    them exactly on the final LocalArea graph (so every query lies in the part of the map the roadmap covers).
// 3. Per query one Benchmark (HiTMapBacktrace and the OMPL planners, --runs each, --time each): one log per
//    query in DIR, its first line fixed (OMPL 1.5.2 writes an empty version, DESIGN 7).
// 4. Direct timing (unless --no-direct-timing): per query and planner, --runs solves timed around solve() alone
//    (SolveTiming: no termination-condition or progress thread), on the same SpaceInformation and queries, after
//    --warmup untimed solves for every planner but the length reference (a fresh HiTMapBacktrace took 54, 32, 23,
//    then 20 us on one bug-trap query while caches and branch predictors settled).
//    Benchmark's per-run threads cost 0.1-1 ms, more than HiTMapBacktrace's whole solve, so its "time" column
//    measures the harness; these numbers are the planners' own.
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "CliSupport.h"
#include "Profiles.h"
#include "hitmap/common/Error.h"
#include "hitmap/common/Rng.h"
#include "hitmap/common/Statistics.h"
#include "hitmap/hitmap/BindParams.h"
#include "hitmap/io/AtomicFile.h"
#include "hitmap/navigation/NavigationAgent.h"
#include "hitmap/planners/common/GlobalCostmap.h"
#include "hitmap/planners/hitmap/HiTMapPlanner.h"
#include "hitmap/planners/ompl_query/HiTMapBacktrace.h"
#include "hitmap/planners/ompl_query/OmplReplanner.h"
#include "hitmap/planners/ompl_query/SolveTiming.h"
#include "hitmap/sim/BindParams.h"
#include "hitmap/sim/Episode.h"
#include "hitmap/state_spaces/LocalMapSpace.h"
#include "hitmap/world/WorldLoader.h"

namespace hitmap::cli {

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ot = ompl::tools;

const char* kQueryBenchUsage =
    "usage: hitmap query-bench --world WORLD [--config FILE.yaml]... [--set key=value]...\n"
    "                          --planners hitmap,PRM,RRT,... [--checker grid|fcl] [--time S] [--runs N]\n"
    "                          [--queries N] [--seed N] [--frames N] [--keep-edge-checks] [--progress-period S]\n"
    "                          [--no-direct-timing] [--warmup N] --out DIR\n"
    "Explores the world first (one hitmap episode from its default start to its default goal, at most --frames\n"
    "frames, default 1500), then benchmarks point-to-point queries in the explored map: --queries (default 5)\n"
    "seeded start/goal pairs among known free cells that HiTMap's roadmap connects, each run --runs times\n"
    "(default 10) per planner for at most --time seconds (default 1) through ompl::tools::Benchmark, on one\n"
    "SpaceInformation (known free space only; --checker grid (default) or fcl).\n"
    "  --planners  'hitmap' (HiTMapBacktrace on the final roadmap) and OMPL planner names (ompl: prefix optional)\n"
    "  --keep-edge-checks  HiTMapBacktrace keeps the roadmap edge checks it made on this SpaceInformation across\n"
    "              runs (a multi-query roadmap; Benchmark's clear() before each run forgets them by default)\n"
    "  --progress-period  Benchmark's progress sampling, seconds (default 0.01): the resolution of first-solution\n"
    "              times read from progress (PRM)\n"
    "  --no-direct-timing  skip the direct timing: after each query's Benchmark, every planner's own solve() is\n"
    "              timed --runs times without Benchmark's threads (their 0.1-1 ms a run exceed HiTMapBacktrace's\n"
    "              solve): a fresh problem, clear() and setup() outside the timer, a time limit that starts no\n"
    "              thread; every planner but RRTstar stops at its first solution (path length with an infinite\n"
    "              cost threshold, or an exact solution in the problem); RRTstar runs --time (the length reference)\n"
    "  --warmup    untimed solves before the timed ones, per query and planner but RRTstar (default 3): a fresh\n"
    "              HiTMapBacktrace's first solves ran up to 2.7x slower while the caches settled\n"
    "Writes DIR/query_<k>.log (OMPL benchmark logs: ompl_benchmark_statistics DIR/*.log -d DIR/q.db) and\n"
    "DIR/query_bench.json, and prints that JSON as the last stdout line: per planner the median time to the\n"
    "first solution, the exact success rate, median path lengths, and HiTMapBacktrace's ratios against\n"
    "PRM/RRT (time) and RRTstar (length); for HiTMapBacktrace also the median time inside its solve() (Benchmark's\n"
    "time also holds its termination-condition thread, which every planner pays); from the direct timing per planner\n"
    "solve_ms_p50/p90, solve_solved, solve_length_m_p50, and \"speedup\": PRM/RRT/RRTConnect's solve_ms_p50 over\n"
    "HiTMapBacktrace's, and HiTMapBacktrace's solve_length_m_p50 over RRTstar's.\n";

// Extra parameters of the queries (key group `query.`).
struct QueryParams {
  double min_distance_m = 2.0;       // start and goal at least this far apart
  int connection_k = 5;              // HiTMapBacktrace
  double connection_radius_m = 1.0;  // HiTMapBacktrace
  int landmarks = 8;                 // HiTMapBacktrace: ALT landmarks (0: Euclidean heuristic only)
  int active_landmarks = 4;          // HiTMapBacktrace: of those, how many each search uses (0: all)
  bool shorten = true;               // HiTMapBacktrace: the graph path shortened by line of sight
  int attempts_per_query = 200;      // pairs drawn per query wanted before giving up
};

// The hitmap planner, with a GlobalCostmap fed from the same frames: the explored area for the queries.
class CostmapFeeder : public planners::ExplorationPlanner {
 public:
  explicit CostmapFeeder(const planners::HiTMapPlanner::Params& p) : planner_(p) {}
  std::string name() const override { return planner_.name(); }
  planners::Plan step(const planners::PlannerInput& in) override {
    if (!costmap_)
      costmap_ = std::make_unique<planners::GlobalCostmap>(planners::GlobalCostmap::fromLocal(in.map->params().mapper));
    costmap_->update(in, {in.goal_O});
    return planner_.step(in);
  }
  const map::OccupancyGrid* globalMap() const override { return costmap_ ? &costmap_->occupancy() : nullptr; }

 private:
  planners::HiTMapPlanner planner_;
  std::unique_ptr<planners::GlobalCostmap> costmap_;
};

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

double toDouble(const ot::Benchmark::RunProperties& run, const std::string& key) {
  const auto it = run.find(key);
  if (it == run.end() || it->second.empty()) return std::numeric_limits<double>::quiet_NaN();
  try {
    return std::stod(it->second);
  } catch (const std::exception&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

bool isTrue(const ot::Benchmark::RunProperties& run, const std::string& key) {
  const auto it = run.find(key);
  return it != run.end() && (it->second == "1" || it->second == "true");
}

constexpr double kProgressPeriodS = 0.01;  // Benchmark's progress sampling (default)

// One planner's numbers on one query.
struct QueryStats {
  int runs = 0, exact = 0, approximate = 0;
  std::vector<double> time_s, first_s, length_m, simplified_m;
  std::vector<double> solve_s, overhead_s;  // planners that report "solve time REAL" (HiTMapBacktrace)
};

QueryStats statsOf(const ot::Benchmark::PlannerExperiment& p) {
  QueryStats s;
  for (std::size_t r = 0; r < p.runs.size(); ++r) {
    const auto& run = p.runs[r];
    ++s.runs;
    const bool solved = isTrue(run, "solved BOOLEAN"), approx = isTrue(run, "approximate solution BOOLEAN");
    if (!solved) continue;
    if (approx) {
      ++s.approximate;
      continue;
    }
    ++s.exact;
    const double t = toDouble(run, "time REAL");
    s.time_s.push_back(t);
    // The first solution: when the planner reported it (the ProblemDefinition's intermediate-solution callback:
    // RRTstar, BITstar, ...); else the first progress sample with a finite best cost (PRM and kin, which run to
    // the limit: a sample every kProgressPeriodS); else the run's time (planners that stop at their first).
    double first = toDouble(run, "first solution time REAL");
    if (!std::isfinite(first) && r < p.runsProgressData.size())
      for (const auto& sample : p.runsProgressData[r]) {
        const auto it = std::find_if(sample.begin(), sample.end(),
                                     [](const auto& kv) { return kv.first.rfind("best cost", 0) == 0; });
        if (it == sample.end()) break;
        double cost = std::numeric_limits<double>::infinity();
        try {
          cost = std::stod(it->second);
        } catch (const std::exception&) {
        }
        if (std::isfinite(cost)) {
          first = toDouble(sample, "time REAL");
          break;
        }
      }
    if (!std::isfinite(first)) first = t;
    first = std::min(first, t);
    s.first_s.push_back(first);
    s.length_m.push_back(toDouble(run, "solution length REAL"));
    const double simplified = toDouble(run, "simplified solution length REAL");
    if (std::isfinite(simplified)) s.simplified_m.push_back(simplified);
    const double inside = toDouble(run, "solve time REAL");
    if (std::isfinite(inside)) {
      s.solve_s.push_back(inside);
      s.overhead_s.push_back(t - inside);
    }
  }
  return s;
}

// One planner's direct timing (SolveTiming) on one query: times and lengths of the exact runs.
struct DirectStats {
  int runs = 0, solved = 0;
  std::vector<double> solve_ms, length_m, motion_checks;
};

// The planner that keeps its whole time limit in the direct timing: the path-length reference.
const char* const kLengthReference = "RRTstar";

nlohmann::json quantileOrNull(const std::vector<double>& v, double q) {
  return v.empty() ? nlohmann::json(nullptr) : number(quantile(v, q));
}

// The log as Benchmark writes it, with OMPL 1.5.2's empty version line fixed.
std::string fixedLog(const ot::Benchmark& b) {
  std::ostringstream out;
  b.saveResultsToStream(out);
  std::string text = out.str();
  const std::size_t eol = text.find('\n');
  const std::string version = "OMPL version " + std::to_string(OMPL_MAJOR_VERSION) + "." +
                              std::to_string(OMPL_MINOR_VERSION) + "." + std::to_string(OMPL_PATCH_VERSION);
  if (eol != std::string::npos && text.rfind("OMPL version", 0) == 0) text.replace(0, eol, version);
  return text;
}

// The smallest square window of `in` that holds every known cell plus margin_cells (clamped to `in`): the
// queries' state space. The costmap's window grows in steps and covers the goal, so most of it is unknown, and
// OMPL's samplers draw from the bounds: cropping keeps them on the map the queries are about. Free space is
// known free space, so the crop changes no free cell.
map::OccupancyGrid cropToKnown(const map::OccupancyGrid& in, int margin_cells) {
  const map::WindowGrid& g = in.grid;
  int x0 = g.size, y0 = g.size, x1 = -1, y1 = -1;
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix)
      if (in.classes[g.index(ix, iy)] != map::CellClass::Unknown) {
        x0 = std::min(x0, ix);
        y0 = std::min(y0, iy);
        x1 = std::max(x1, ix);
        y1 = std::max(y1, iy);
      }
  if (x1 < 0) return in;
  const int side = std::min(g.size, std::max(x1 - x0, y1 - y0) + 1 + 2 * margin_cells);
  const int ox = std::clamp(std::min(x0 - margin_cells, x1 + margin_cells + 1 - side), 0, g.size - side);
  const int oy = std::clamp(std::min(y0 - margin_cells, y1 + margin_cells + 1 - side), 0, g.size - side);
  map::OccupancyGrid out;
  out.grid.size = side;
  out.grid.resolution_m = g.resolution_m;
  out.grid.origin_O = g.origin_O + Vec2(ox * g.resolution_m, oy * g.resolution_m);
  out.robot_radius_m = in.robot_radius_m;
  out.unknown_inflated = in.unknown_inflated;
  const std::size_t n = out.grid.cellCount();
  out.classes.resize(n);
  out.free.resize(n);
  out.free_optimistic.resize(n);
  out.free_cautious.resize(n);
  for (int iy = 0; iy < side; ++iy)
    for (int ix = 0; ix < side; ++ix) {
      const std::size_t a = out.grid.index(ix, iy), b = g.index(ox + ix, oy + iy);
      out.classes[a] = in.classes[b];
      out.free[a] = in.free[b];
      out.free_optimistic[a] = in.free_optimistic[b];
      out.free_cautious[a] = in.free_cautious[b];
    }
  return out;
}

}  // namespace

int queryBenchCommand(const std::vector<std::string>& argv) {
  const Args args(argv, {"--help", "--keep-edge-checks", "--no-direct-timing"});
  // The simulation configuration (Table I) as episode tests use it (test/support/NavigationConfig.h).
  navigation::NavigationAgent::Params agent;
  agent.map.mapper.elevation.size_m = 5.0;
  agent.map.mapper.elevation.resolution_m = 0.1;
  agent.map.roadmap.sample_interval_m = 0.3;
  agent.map.topology.submap_interval_m = 5.0;
  agent.map.local_area.hops = 1000;  // the whole topology: the roadmap the queries run on
  agent.map.local_area.max_submaps = 0;
  agent.map.mapper.inflation.robot_radius_m = 0.2 + 0.05 + 0.02;
  planners::HiTMapPlanner::Params planner_params;
  sim::EpisodeParams episode;
  QueryParams query;
  io::ParamTable table;
  bindParams(table, "", agent.map);
  planners::bindParams(table, "planner", planner_params);
  sim::bindParams(table, "camera", episode.camera);
  sim::bindParams(table, "robot", episode.robot);
  HITMAP_PARAM(table, "query", query, min_distance_m, "start and goal at least this far apart");
  HITMAP_PARAM(table, "query", query, connection_k, "HiTMapBacktrace: nodes a start or goal joins (at most)");
  HITMAP_PARAM(table, "query", query, connection_radius_m, "HiTMapBacktrace: how far a start or goal joins nodes");
  HITMAP_PARAM(table, "query", query, landmarks, "HiTMapBacktrace: ALT landmarks of its A* (0: Euclidean only)");
  HITMAP_PARAM(table, "query", query, active_landmarks,
               "HiTMapBacktrace: the landmarks each search uses, those bounding its start best (0: all)");
  HITMAP_PARAM(table, "query", query, shorten,
               "HiTMapBacktrace: shorten the graph path by line of sight (segments checked on the SpaceInformation)");
  HITMAP_PARAM(table, "query", query, attempts_per_query, "pairs drawn per query wanted before giving up");
  if (args.has("--help")) {
    std::cout << kQueryBenchUsage
              << "\nParameters (--config FILE.yaml, --set key=value; values of the simulation configuration):\n\n"
              << table.listing();
    return 0;
  }
  args.requireKnown({"--world", "--config", "--set", "--planners", "--checker", "--time", "--runs", "--queries",
                     "--seed", "--frames", "--keep-edge-checks", "--progress-period", "--no-direct-timing", "--warmup",
                     "--out"});
  if (!args.positionals().empty())
    throw UsageError("unexpected argument '" + args.positionals()[0] + "' (hitmap query-bench --help)");
  const std::string uri = args.require("--world");
  const std::string out = args.require("--out");
  const double time_s = args.getPositive("--time", 1.0);
  const long runs = args.getInteger("--runs", 10, 1);
  const long wanted = args.getInteger("--queries", 5, 1);
  const long frames = args.getInteger("--frames", 1500, 1);
  const auto seed = static_cast<std::uint64_t>(args.getInteger("--seed", 1, 0));
  const bool keep_edge_checks = args.has("--keep-edge-checks");
  const double progress_period_s = args.getPositive("--progress-period", kProgressPeriodS);
  const bool direct_timing = !args.has("--no-direct-timing");
  const long warmup = args.getInteger("--warmup", 3, 0);

  // Planner names: hitmap and OMPL's, checked before anything runs.
  std::vector<std::string> names;  // as benchmarked: HiTMapBacktrace or the OMPL class name
  {
    std::stringstream in(args.require("--planners"));
    std::string item;
    const auto known = planners::omplPlannerNames();
    while (std::getline(in, item, ',')) {
      std::string n = item.rfind("ompl:", 0) == 0 ? item.substr(5) : item;
      if (n == "hitmap") n = "HiTMapBacktrace";
      else if (std::find(known.begin(), known.end(), n) == known.end()) {
        std::string list = "hitmap";
        for (const auto& k : known) list += ", " + k;
        throw UsageError("--planners: unknown planner '" + item + "' (known: " + list + ")");
      }
      if (std::find(names.begin(), names.end(), n) != names.end())
        throw UsageError("--planners: '" + item + "' is given twice");
      names.push_back(n);
    }
    if (names.empty()) throw UsageError("--planners: no planner given");
  }
  applyConfig(args, table);
  const auto checker = state_spaces::checkerFromName(args.get("--checker", "grid"));
  if (!(query.min_distance_m >= 0.0)) throw Error("query.min_distance_m must be >= 0");
  if (query.attempts_per_query < 1) throw Error("query.attempts_per_query must be >= 1");
  if (query.landmarks < 0) throw Error("query.landmarks must be >= 0");
  if (query.active_landmarks < 0) throw Error("query.active_landmarks must be >= 0");

  // Every OMPL RNG created from here on takes its seed from this one, in creation order (single thread).
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(Rng::derive(seed, 0) & 0x7fffffffu));
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

  const world::World world = world::loadWorld(uri);
  for (const auto& warning : world.warnings()) std::cerr << "warning: " << warning << "\n";
  if (world.queries().empty()) throw Error(uri + ": the world has no default start and goal to explore with");
  const auto& wq = world.queries().front();

  // 1. Explore.
  auto feeder_owned = std::make_unique<CostmapFeeder>(planner_params);
  CostmapFeeder* feeder = feeder_owned.get();
  navigation::NavigationAgent nav(agent, std::move(feeder_owned));
  episode.seed = seed;
  episode.max_frames = static_cast<int>(frames);
  const sim::EpisodeResult explored =
      sim::runEpisode(world, Pose2(wq.start.x(), wq.start.y(), wq.start_yaw), wq.goal, nav, episode);
  if (feeder->globalMap() == nullptr) throw Error(uri + ": the exploration episode made no frame");

  // 2. One SpaceInformation over the explored area (known free space), and the final roadmap.
  auto grid = std::make_shared<const map::OccupancyGrid>(cropToKnown(*feeder->globalMap(), 5));
  state_spaces::LocalMapSpaceOptions options;
  options.checker = checker;
  options.optimistic = false;
  const ob::SpaceInformationPtr si = state_spaces::makeLocalMapSpaceInformation(grid, options);
  const topology::LocalArea& area = nav.map().localArea();
  const planners::RoadmapGraph graph = planners::RoadmapGraph::fromLocalArea(area);
  const std::size_t submaps_total = nav.map().topology().submapCount();
  auto makeBacktrace = [&](bool keep) {
    auto p = std::make_shared<planners::HiTMapBacktrace>(si, graph);
    p->setConnectionK(query.connection_k);
    p->setConnectionRadius(query.connection_radius_m);
    p->setKeepEdgeChecks(keep);
    if (query.landmarks != p->getLandmarks()) p->setLandmarks(query.landmarks);
    p->setActiveLandmarks(query.active_landmarks);
    p->setShorten(query.shorten);
    return p;
  };

  // Query pairs: free cell centres, kept when the roadmap connects them exactly.
  std::vector<std::uint32_t> free_cells;
  for (std::uint32_t i = 0; i < grid->free.size(); ++i)
    if (grid->free[i]) free_cells.push_back(i);
  struct Query {
    Vec2 start, goal;
  };
  std::vector<Query> queries;
  Rng rng(Rng::derive(seed, 11));
  auto probe = makeBacktrace(false);  // each probe pays its checks: the benchmark's planner starts afresh
  const auto cellCentre = [&](std::uint32_t c) {
    return grid->grid.cellCenter(static_cast<int>(c % grid->grid.size), static_cast<int>(c / grid->grid.size));
  };
  long attempts = 0;
  const long max_attempts = wanted * query.attempts_per_query;
  while (!free_cells.empty() && static_cast<long>(queries.size()) < wanted && attempts < max_attempts) {
    ++attempts;
    const Vec2 a = cellCentre(free_cells[static_cast<std::size_t>(rng.uniformInt(0, static_cast<std::int64_t>(free_cells.size()) - 1))]);
    const Vec2 b = cellCentre(free_cells[static_cast<std::size_t>(rng.uniformInt(0, static_cast<std::int64_t>(free_cells.size()) - 1))]);
    if ((a - b).norm() < query.min_distance_m) continue;
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> s(si->getStateSpace()), g(si->getStateSpace());
    state_spaces::setPosition(s.get(), a);
    state_spaces::setPosition(g.get(), b);
    if (!si->isValid(s.get()) || !si->isValid(g.get())) continue;
    pdef->setStartAndGoalStates(s, g, 0.5 * grid->grid.resolution_m);
    probe->clear();
    probe->setProblemDefinition(pdef);
    if (!probe->isSetup()) probe->setup();
    if (probe->solve(10.0) == ob::PlannerStatus::EXACT_SOLUTION) queries.push_back({a, b});
  }
  if (queries.empty())
    throw Error(uri + ": no start/goal pair in the explored area that the roadmap connects (" +
                std::to_string(free_cells.size()) + " free cells, " + std::to_string(graph.nodes.size()) +
                " roadmap nodes, " + std::to_string(attempts) + " pairs drawn)");

  // 3. One Benchmark per query.
  io::makeDirectories(out);
  std::vector<std::map<std::string, QueryStats>> stats(queries.size());
  std::vector<std::map<std::string, DirectStats>> direct(queries.size());
  std::vector<std::string> logs;
  nlohmann::json query_list = nlohmann::json::array();
  for (std::size_t k = 0; k < queries.size(); ++k) {
    og::SimpleSetup ss(si);
    ob::ScopedState<> s(si->getStateSpace()), g(si->getStateSpace());
    state_spaces::setPosition(s.get(), queries[k].start);
    state_spaces::setPosition(g.get(), queries[k].goal);
    ss.setStartAndGoalStates(s, g, 0.5 * grid->grid.resolution_m);
    ss.getProblemDefinition()->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
    ot::Benchmark b(ss, "query-bench " + uri + " query " + std::to_string(k));
    b.addExperimentParameter("query", "INTEGER", std::to_string(k));
    b.addExperimentParameter("start_x", "REAL", std::to_string(queries[k].start.x()));
    b.addExperimentParameter("start_y", "REAL", std::to_string(queries[k].start.y()));
    b.addExperimentParameter("goal_x", "REAL", std::to_string(queries[k].goal.x()));
    b.addExperimentParameter("goal_y", "REAL", std::to_string(queries[k].goal.y()));
    b.addExperimentParameter("seed", "INTEGER", std::to_string(seed));
    b.addExperimentParameter("checker", "TEXT", state_spaces::checkerName(checker));
    b.addExperimentParameter("roadmap_nodes", "INTEGER", std::to_string(graph.nodes.size()));
    for (const auto& n : names) b.addPlanner(n == "HiTMapBacktrace" ? makeBacktrace(keep_edge_checks) : planners::makeOmplPlanner(n, si));
    // The time of the first solution a planner reports through the ProblemDefinition (a run column).
    struct FirstSolution {
      ompl::time::point start;
      double first_s = std::numeric_limits<double>::quiet_NaN();
    };
    auto first = std::make_shared<FirstSolution>();
    ss.getProblemDefinition()->setIntermediateSolutionCallback(
        [first](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost&) {
          if (std::isnan(first->first_s)) first->first_s = ompl::time::seconds(ompl::time::now() - first->start);
        });
    b.setPreRunEvent([first](const ob::PlannerPtr&) {
      first->first_s = std::numeric_limits<double>::quiet_NaN();
      first->start = ompl::time::now();
    });
    b.setPostRunEvent([first](const ob::PlannerPtr&, ot::Benchmark::RunProperties& run) {
      run["first solution time REAL"] = std::isnan(first->first_s) ? "" : std::to_string(first->first_s);
    });
    ot::Benchmark::Request req(time_s, 4096.0, static_cast<unsigned>(runs), progress_period_s, /*displayProgress=*/false,
                               /*saveConsoleOutput=*/false, /*simplify=*/true);
    b.benchmark(req);
    const auto path = (std::filesystem::path(out) / ("query_" + std::to_string(k) + ".log")).string();
    io::writeFileAtomically(path, fixedLog(b));
    logs.push_back(path);
    const auto& exp = b.getRecordedExperimentData();
    for (std::size_t p = 0; p < exp.planners.size() && p < names.size(); ++p) stats[k][names[p]] = statsOf(exp.planners[p]);
    // 4. The same query, each planner's own solve() timed: a fresh planner per (query, planner), as Benchmark has.
    if (direct_timing)
      for (const auto& n : names) {
        planners::SolveTiming::Params tp;
        tp.time_limit_s = time_s;
        tp.first_solution = n != kLengthReference;
        const planners::SolveTiming timing(si, tp);
        const ob::PlannerPtr planner =
            n == "HiTMapBacktrace" ? makeBacktrace(keep_edge_checks) : planners::makeOmplPlanner(n, si);
        DirectStats& d = direct[k][n];
        for (long r = 0; tp.first_solution && r < warmup; ++r)
          timing.run(*planner, queries[k].start, queries[k].goal, 0.5 * grid->grid.resolution_m);
        for (long r = 0; r < runs; ++r) {
          const planners::SolveTiming::Run run =
              timing.run(*planner, queries[k].start, queries[k].goal, 0.5 * grid->grid.resolution_m);
          ++d.runs;
          if (!run.exact) continue;
          ++d.solved;
          d.solve_ms.push_back(run.solve_ms);
          d.length_m.push_back(run.length_m);
          d.motion_checks.push_back(static_cast<double>(run.motion_checks));
        }
      }
    query_list.push_back({{"start", {queries[k].start.x(), queries[k].start.y()}},
                          {"goal", {queries[k].goal.x(), queries[k].goal.y()}},
                          {"distance_m", (queries[k].goal - queries[k].start).norm()}});
  }

  // Summary per planner over all queries, and HiTMapBacktrace's per-query ratios (median over queries).
  nlohmann::json results = nlohmann::json::object();
  for (const auto& n : names) {
    QueryStats all;
    for (const auto& q : stats) {
      const QueryStats& s = q.at(n);
      all.runs += s.runs;
      all.exact += s.exact;
      all.approximate += s.approximate;
      all.time_s.insert(all.time_s.end(), s.time_s.begin(), s.time_s.end());
      all.first_s.insert(all.first_s.end(), s.first_s.begin(), s.first_s.end());
      all.length_m.insert(all.length_m.end(), s.length_m.begin(), s.length_m.end());
      all.simplified_m.insert(all.simplified_m.end(), s.simplified_m.begin(), s.simplified_m.end());
      all.solve_s.insert(all.solve_s.end(), s.solve_s.begin(), s.solve_s.end());
      all.overhead_s.insert(all.overhead_s.end(), s.overhead_s.begin(), s.overhead_s.end());
    }
    results[n] = {{"runs", all.runs},
                  {"exact", all.exact},
                  {"approximate", all.approximate},
                  {"success_rate", all.runs > 0 ? static_cast<double>(all.exact) / all.runs : 0.0},
                  {"first_solution_s_median", number(median(all.first_s))},
                  {"time_s_median", number(median(all.time_s))},
                  {"length_m_median", number(median(all.length_m))},
                  {"simplified_length_m_median", number(median(all.simplified_m))}};
    if (!all.solve_s.empty()) {
      results[n]["solve_s_median"] = number(median(all.solve_s));
      results[n]["benchmark_overhead_s_median"] = number(median(all.overhead_s));
    }
    if (direct_timing) {
      DirectStats d;
      for (const auto& q : direct) {
        const DirectStats& x = q.at(n);
        d.runs += x.runs;
        d.solved += x.solved;
        d.solve_ms.insert(d.solve_ms.end(), x.solve_ms.begin(), x.solve_ms.end());
        d.length_m.insert(d.length_m.end(), x.length_m.begin(), x.length_m.end());
        d.motion_checks.insert(d.motion_checks.end(), x.motion_checks.begin(), x.motion_checks.end());
      }
      results[n]["solve_mode"] = n == kLengthReference ? "time_limit" : "first_solution";
      results[n]["solve_runs"] = d.runs;
      results[n]["solve_solved"] = d.solved;
      results[n]["solve_ms_p50"] = quantileOrNull(d.solve_ms, 0.5);
      results[n]["solve_ms_p90"] = quantileOrNull(d.solve_ms, 0.9);
      results[n]["solve_length_m_p50"] = quantileOrNull(d.length_m, 0.5);
      results[n]["solve_motion_checks_p50"] = quantileOrNull(d.motion_checks, 0.5);
    }
  }
  // Direct timing: the ratios of the pooled p50s above (the headline), and per query (p50 over that query's
  // runs) so that the worst query shows.
  nlohmann::json speedup = nullptr;
  const bool has_hitmap = std::find(names.begin(), names.end(), "HiTMapBacktrace") != names.end();
  if (direct_timing && has_hitmap) {
    speedup = nlohmann::json::object();
    nlohmann::json per_query = nlohmann::json::object();
    auto p50 = [](const std::vector<double>& v) {
      return v.empty() ? std::numeric_limits<double>::quiet_NaN() : quantile(v, 0.5);
    };
    auto ratioOf = [](double a, double b) {
      return std::isfinite(a) && std::isfinite(b) && b > 0.0 ? a / b : std::numeric_limits<double>::quiet_NaN();
    };
    auto pooled = [&](const std::string& n, bool length) {
      const auto& r = results[n][length ? "solve_length_m_p50" : "solve_ms_p50"];
      return r.is_number() ? r.get<double>() : std::numeric_limits<double>::quiet_NaN();
    };
    for (const std::string other : {"PRM", "RRT", "RRTConnect"}) {
      if (std::find(names.begin(), names.end(), other) == names.end()) continue;
      speedup[other] = number(ratioOf(pooled(other, false), pooled("HiTMapBacktrace", false)));
      nlohmann::json list = nlohmann::json::array();
      for (const auto& q : direct)
        list.push_back(number(ratioOf(p50(q.at(other).solve_ms), p50(q.at("HiTMapBacktrace").solve_ms))));
      per_query[other] = list;
    }
    if (std::find(names.begin(), names.end(), kLengthReference) != names.end()) {
      speedup["path_ratio_RRTstar"] = number(ratioOf(pooled("HiTMapBacktrace", true), pooled(kLengthReference, true)));
      nlohmann::json list = nlohmann::json::array();
      for (const auto& q : direct)
        list.push_back(number(ratioOf(p50(q.at("HiTMapBacktrace").length_m), p50(q.at(kLengthReference).length_m))));
      per_query["path_ratio_RRTstar"] = list;
    }
    nlohmann::json per_query_median = nlohmann::json::object();
    for (const auto& [key, list] : per_query.items()) {
      std::vector<double> v;
      for (const auto& x : list)
        if (x.is_number()) v.push_back(x.get<double>());
      per_query_median[key] = number(median(v));
    }
    speedup["per_query"] = per_query;
    speedup["per_query_median"] = per_query_median;
  }
  enum class Metric { FirstSolution, Length, SimplifiedLength };
  auto ratio = [&](const std::string& other, Metric m) -> nlohmann::json {
    if (std::find(names.begin(), names.end(), "HiTMapBacktrace") == names.end() ||
        std::find(names.begin(), names.end(), other) == names.end())
      return nullptr;
    std::vector<double> r;
    for (const auto& q : stats) {
      const QueryStats &h = q.at("HiTMapBacktrace"), &o = q.at(other);
      auto of = [m](const QueryStats& x) {
        return median(m == Metric::Length ? x.length_m : m == Metric::SimplifiedLength ? x.simplified_m : x.first_s);
      };
      const double a = of(h), c = of(o);
      if (std::isfinite(a) && std::isfinite(c) && c > 0.0) r.push_back(a / c);
    }
    return number(median(r));
  };
  const nlohmann::json j = {
      {"world", uri},
      {"seed", seed},
      {"checker", state_spaces::checkerName(checker)},
      {"time_s", time_s},
      {"runs", runs},
      {"keep_edge_checks", keep_edge_checks},
      {"direct_timing", direct_timing},
      {"warmup", direct_timing ? warmup : 0},
      {"progress_period_s", progress_period_s},
      {"queries_wanted", wanted},
      {"queries", query_list},
      {"pairs_drawn", attempts},
      {"planners", names},
      {"config_files", args.all("--config")},
      {"set", args.all("--set")},
      {"params", table.toJson()},
      {"exploration",
       {{"termination", sim::terminationName(explored.termination)},
        {"frames", explored.frames},
        {"path_length_m", explored.path_length_m},
        {"submaps", submaps_total},
        {"local_area_submaps", area.submaps().size()},
        {"roadmap_nodes", graph.nodes.size()},
        {"roadmap_edges", graph.edges.size()},
        {"free_cells", free_cells.size()},
        {"traversable_cells", std::count(grid->classes.begin(), grid->classes.end(), map::CellClass::Traversable)},
        {"known_cells", std::count_if(grid->classes.begin(), grid->classes.end(),
                                      [](map::CellClass c) { return c != map::CellClass::Unknown; })},
        {"window_cells", grid->grid.cellCount()},
        {"window",
         {{"min_x", grid->grid.origin_O.x()},
          {"min_y", grid->grid.origin_O.y()},
          {"side_m", grid->grid.size * grid->grid.resolution_m}}}}},
      {"logs", logs},
      {"results", results},
      {"ratios",
       {{"hitmap_vs_PRM_time", ratio("PRM", Metric::FirstSolution)},
        {"hitmap_vs_RRT_time", ratio("RRT", Metric::FirstSolution)},
        {"hitmap_vs_RRTstar_length", ratio("RRTstar", Metric::Length)},
        {"hitmap_vs_RRTstar_simplified_length", ratio("RRTstar", Metric::SimplifiedLength)}}},
      {"speedup", speedup},
      {"note",
       "times: first solution (reported through the ProblemDefinition's callback, else the first progress sample "
       "with a finite best cost (progress_period_s steps; PRM), else the run's time); "
       "solve_s: time inside HiTMapBacktrace's solve(), benchmark_overhead_s: the rest of the run's time; "
       "success: exact solutions; ratios: median over queries of the per-query median ratio; "
       "solve_*: direct timing of solve() alone (no Benchmark threads), exact runs only, first solution except "
       "RRTstar (solve_mode); speedup: other planner's solve_ms_p50 / HiTMapBacktrace's, path_ratio_RRTstar: "
       "HiTMapBacktrace's solve_length_m_p50 / RRTstar's; per_query: the same per query (p50 over its runs), "
       "per_query_median: their median"},
  };
  io::writeFileAtomically((std::filesystem::path(out) / "query_bench.json").string(), j.dump(2) + "\n");
  printJson(j);
  return 0;
}

}  // namespace hitmap::cli
