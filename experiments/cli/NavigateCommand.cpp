// `hitmap navigate` (DESIGN 8): one episode of a planner on a world, recorded as summary.json, frames.csv,
// map.png and an OMPL benchmark log (run.log).
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>

#include "CliSupport.h"
#include "Profiles.h"
#include "hitmap/common/Error.h"
#include "hitmap/common/Options.h"
#include "hitmap/common/Rng.h"
#include "hitmap/common/Timer.h"
#include "hitmap/io/AtomicFile.h"
#include "hitmap/navigation/EpisodeRenderer.h"
#include "hitmap/navigation/GroundTruth.h"
#include "hitmap/navigation/NavigationAgent.h"
#include "hitmap/navigation/RunConfig.h"
#include "hitmap/navigation/RunRecorder.h"
#include "hitmap/planners/Registry.h"
#include "hitmap/sim/DepthCamera.h"
#include "hitmap/sim/DiffDriveRobot.h"
#include "hitmap/sim/Lidar.h"
#include "hitmap/sim/OdometryDrift.h"
#include "hitmap/sim/PlaceRecognizer.h"
#include "hitmap/world/HeightFieldRayCaster.h"
#include "hitmap/world/WorldLoader.h"

namespace hitmap::cli {

namespace {

const char* kNavigateUsage =
    "usage: hitmap navigate --world WORLD [--start X,Y[,YAW]] [--goal X,Y] [--via X,Y]... [--scen FILE.scen --query K]\n"
    "                       [--planner NAME] [--profile sim|real] [--config FILE.yaml]... [--set key=value]...\n"
    "                       [--seed N] [--max-frames N] --out DIR\n"
    "One episode: the robot explores from the start towards the goal (the scene's default query, or query K of\n"
    "the scenario file, unless --start/--goal give them) until it arrives, collides, times out or is stuck.\n"
    "--via X,Y (repeatable) makes it a patrol: the waypoints in order, then the goal (loops for place recognition).\n"
    "Defaults: --planner hitmap, --profile sim (the paper's Table I), --seed 1, --max-frames 1500.\n"
    "Writes DIR/summary.json, frames.csv (one row per frame), map.png and run.log (an OMPL benchmark log:\n"
    "ompl_benchmark_statistics run.log -d runs.db); the summary, without its config, is the last stdout line.\n"
    "Exit 0 when the episode ran (whether or not it reached the goal), 2 for bad input, 1 when it failed inside.\n";

// X,Y or X,Y,YAW (yaw_allowed) as finite numbers.
std::vector<double> parseNumbers(const std::string& flag, const std::string& s, bool yaw_allowed) {
  std::vector<double> v;
  std::stringstream in(s);
  std::string item;
  const std::string form = yaw_allowed ? "X,Y or X,Y,YAW" : "X,Y";
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x))
      throw UsageError(flag + " '" + s + "' is not " + form + " (finite numbers)");
    v.push_back(x);
  }
  if (v.size() != 2 && !(yaw_allowed && v.size() == 3)) throw UsageError(flag + " '" + s + "' is not " + form);
  return v;
}

std::string describe(const Vec2& p) { return "(" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ")"; }

std::string boundsText(const world::World& w) {
  const Bounds2 b = w.bounds();
  return "x in [" + std::to_string(b.min_x) + ", " + std::to_string(b.max_x) + "], y in [" +
         std::to_string(b.min_y) + ", " + std::to_string(b.max_y) + "]";
}

}  // namespace

int navigateCommand(const std::vector<std::string>& argv) {
  const Args args(argv, {"--help"});
  const std::string profile = args.get("--profile", "sim");
  if (profile != "sim" && profile != "real")
    throw UsageError("--profile '" + profile + "' is not a profile (expected sim or real)");
  navigation::RunConfig config = navigation::runProfile(profile);
  const std::string planner_name = args.get("--planner", "hitmap");
  auto factory = planners::plannerFactory(planner_name);  // names the known planners when unknown
  const std::string planner_prefix = navigation::plannerKeyPrefix(planner_name);
  io::ParamTable table;
  navigation::RunConfigBinding binding(table, config);  // holds episode.sensor: lives as long as the table
  factory->bind(table, planner_prefix);
  if (args.has("--help")) {
    std::cout << kNavigateUsage << "Planners: ";
    for (const auto& n : planners::plannerNames()) std::cout << n << " ";
    std::cout << "(and ompl:<any OMPL planner>); a planner's keys are under its name (ompl:RRT -> ompl_rrt).\n"
              << parameterHelp(table, profile);
    return 0;
  }
  args.requireKnown({"--world", "--start", "--goal", "--via", "--scen", "--query", "--planner", "--profile", "--config",
                     "--set", "--seed", "--max-frames", "--out"});
  if (!args.positionals().empty())
    throw UsageError("unexpected argument '" + args.positionals()[0] + "' (hitmap navigate --help)");
  const std::string uri = args.require("--world");
  const std::string out = args.require("--out");
  const auto seed = static_cast<std::uint64_t>(args.getInteger("--seed", 1, 0));
  // A planner with its own random numbers (nbv, aep, ompl:*) takes the episode's seed unless a config file or
  // --set gives it one: else a sweep over seeds would run the same tree for every seed.
  if (table.has(planner_prefix + ".seed")) table.set(planner_prefix + ".seed=" + std::to_string(seed));
  applyConfig(args, table);
  if (args.has("--max-frames")) config.episode.max_frames = static_cast<int>(args.getInteger("--max-frames", 1500, 1));
  binding.applyTo(config);
  config.episode.seed = seed;

  // Every OMPL RNG created from here on draws from this seed, in creation order (one thread).
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(Rng::derive(seed, 0) & 0x7fffffffu));
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  // The agent (and with it each component) validates its parameters before the world loads.
  auto planner = factory->make();
  const planners::ExplorationPlanner* planner_view = planner.get();  // the agent owns it from here
  navigation::NavigationAgent agent(config.agent, std::move(planner));

  const world::World world = loadWorldWithQueries(args, uri);
  for (const auto& warning : world.warnings()) std::cerr << "warning: " << warning << "\n";
  const world::WorldQuery* query = world.queries().empty() ? nullptr : &world.queries().front();
  if (!query && !(args.has("--start") && args.has("--goal")))
    throw UsageError(uri + ": the world has no default start and goal; give --start X,Y[,YAW] and --goal X,Y");
  Pose2 start = query ? Pose2(query->start.x(), query->start.y(), query->start_yaw) : Pose2();
  Vec2 goal = query ? query->goal : Vec2::Zero();
  if (args.has("--start")) {
    const auto v = parseNumbers("--start", args.get("--start"), true);
    start = Pose2(v[0], v[1], v.size() == 3 ? v[2] : 0.0);
  }
  if (args.has("--goal")) {
    const auto v = parseNumbers("--goal", args.get("--goal"), false);
    goal = Vec2(v[0], v[1]);
  }
  std::vector<Vec2> via;
  for (const auto& text : args.all("--via")) {
    const auto v = parseNumbers("--via", text, false);
    via.emplace_back(v[0], v[1]);
  }
  int ix = 0, iy = 0;
  for (const Vec2& w : via)
    if (!world.cellOf(w.x(), w.y(), ix, iy) || !std::isfinite(world.groundHeight(w.x(), w.y())))
      throw Error(uri + ": waypoint " + describe(w) + " is outside the world (" + boundsText(world) +
                  ") or over a void cell");
  if (!world.cellOf(start.x, start.y, ix, iy) || !std::isfinite(world.groundHeight(start.x, start.y)))
    throw Error(uri + ": start " + describe(start.translation()) + " is outside the world (" + boundsText(world) +
                ") or over a void cell");
  if (!world.cellOf(goal.x(), goal.y(), ix, iy) || !std::isfinite(world.groundHeight(goal.x(), goal.y())))
    throw Error(uri + ": goal " + describe(goal) + " is outside the world (" + boundsText(world) +
                ") or over a void cell");
  if (world.collidesDisc(start.translation(), config.episode.robot.radius_m))
    throw Error(uri + ": start " + describe(start.translation()) + " is inside an obstacle for a robot of radius " +
                std::to_string(config.episode.robot.radius_m) + " m");

  // The episode's own checks, made here so that a bad value is bad input (exit 2), not a failed run.
  {
    const sim::EpisodeParams& e = config.episode;
    auto require = [](bool ok, const std::string& key, double v, const char* what) {
      if (!ok) throw Error(key + " must be " + what + " (got " + std::to_string(v) + ")");
    };
    require(std::isfinite(e.frame_period_s) && e.frame_period_s > 0.0, "episode.frame_period_s", e.frame_period_s, "finite and > 0");
    require(e.max_frames >= 1, "episode.max_frames", e.max_frames, ">= 1");
    require(std::isfinite(e.goal_tolerance_m) && e.goal_tolerance_m > 0.0, "episode.goal_tolerance_m", e.goal_tolerance_m, "finite and > 0");
    require(std::isfinite(e.stuck_window_s) && e.stuck_window_s > 0.0, "episode.stuck_window_s", e.stuck_window_s, "finite and > 0");
    require(std::isfinite(e.stuck_radius_m) && e.stuck_radius_m >= 0.0, "episode.stuck_radius_m", e.stuck_radius_m, "finite and >= 0");
    const world::HeightFieldRayCaster caster(world);
    if (e.lidar)
      sim::Lidar(caster, e.lidar_params);
    else
      sim::DepthCamera(caster, e.camera);
    sim::OdometryDrift(e.drift, 0, start);
    sim::PlaceRecognizer(e.recognizer, 0);
    sim::DiffDriveRobot(world, start, e.robot);
  }

  navigation::RunInfo info;
  info.world = uri;
  info.world_name = world.name();
  info.planner = planner_name;
  info.profile = profile;
  info.seed = seed;
  info.start_W = start;
  info.goal_W = goal;
  info.via_W = via;
  info.frame_period_s = config.episode.frame_period_s;
  info.max_frames = config.episode.max_frames;
  info.config = table.toJson();
  info.planner_config = info.config.contains(planner_prefix) ? info.config[planner_prefix] : nlohmann::json::object();
  // The optimal patrol: the shortest leg from each point to the next.
  std::vector<Vec2> targets = via;
  targets.push_back(goal);
  info.optimal_length_m = 0.0;
  Vec2 from = start.translation();
  for (const Vec2& to : targets) {
    info.optimal_length_m += navigation::shortestGroundTruthPath(world, from, to,
                                                                 config.agent.map.mapper.inflation.robot_radius_m,
                                                                 config.episode.goal_tolerance_m)
                                 .length_m;
    from = to;
  }
  io::makeDirectories(out);

  navigation::RunRecorder recorder(agent, *planner_view);
  sim::EpisodeResult result;
  const Timer wall;
  try {
    result = sim::runEpisode(world, start, targets, recorder, config.episode);
    info.wall_time_s = wall.elapsedMs() / 1000.0;
    recorder.finish(result);
    recorder.labelLoops(world, config.agent.map.mapper.inflation.robot_radius_m);
    navigation::setOutcome(info, result);
  } catch (const std::exception& e) {
    // A run that fails inside still leaves its record: what was recorded up to the failure.
    info.wall_time_s = wall.elapsedMs() / 1000.0;
    info.termination = "error";
    info.error = e.what();
    info.frames = static_cast<int>(recorder.frames().size());
    info.sim_time_s = info.frames * config.episode.frame_period_s;
    info.path_length_m = std::numeric_limits<double>::quiet_NaN();
    info.final_distance_m = std::numeric_limits<double>::quiet_NaN();
  }
  nlohmann::json summary = navigation::runSummary(info, recorder.frames(), agent.map());
  navigation::writeRunFiles(out, info, summary, recorder.frames());
  try {
    navigation::EpisodeDrawing drawing;
    drawing.trajectory_W = result.trajectory.empty() ? std::vector<Pose2>{start} : result.trajectory;
    drawing.start_W = start.translation();
    drawing.goal_W = goal;
    drawing.plan_O = agent.lastPlan().waypoints_O;
    // No title: drawEpisode() writes it over drawWorld()'s own (the two overlap; see the report).
    const Bounds2 b = world.bounds();
    const double ppm = std::clamp(3000.0 / std::max(b.sizeX(), b.max_y - b.min_y), 2.0, 40.0);
    navigation::writeEpisodePng(world, agent.map(), drawing, (std::filesystem::path(out) / "map.png").string(), ppm);
  } catch (const std::exception&) {
    if (info.termination != "error") throw;  // a picture that fails after a good run is an error of its own
  }
  summary.erase("config");
  printJson(summary);
  if (info.termination == "error") {
    std::cerr << "hitmap navigate: internal error during the episode: " << info.error << "\n";
    return 1;
  }
  return 0;
}

}  // namespace hitmap::cli
