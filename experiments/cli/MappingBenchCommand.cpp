// `hitmap mapping-bench` (DESIGN 8): the same recorded frames into the local mapping pipeline (LocalMapper:
// integrate + traversability + inflation + frontiers) and into an octomap::OcTree at the same resolution.
// Frames are recorded first (a seeded, collision-free random walk of the robot), then each map is timed
// on all of them, one after the other, on one thread.
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <utility>

#include "CliSupport.h"
#include "Profiles.h"
#include "hitmap/common/Error.h"
#include "hitmap/common/Rng.h"
#include "hitmap/common/Statistics.h"
#include "hitmap/common/Timer.h"
#include "hitmap/hitmap/LocalMapper.h"
#include "hitmap/io/AtomicFile.h"
#include "hitmap/sim/DepthCamera.h"
#include "hitmap/sim/BindParams.h"
#include "hitmap/sim/DiffDriveRobot.h"
#include "hitmap/sim/Lidar.h"
#include "hitmap/world/HeightFieldRayCaster.h"
#include "hitmap/world/WorldLoader.h"

namespace hitmap::cli {

namespace {

const char* kMappingBenchUsage =
    "usage: hitmap mapping-bench --world WORLD [--profile sim|real] [--config FILE.yaml]... [--set key=value]...\n"
    "                            [--frames N] [--seed N] [--start X,Y[,YAW]] --out DIR\n"
    "Records N frames (default 200) along a seeded, collision-free random walk from the world's default start\n"
    "(or --start), then integrates the same frames into the local map (integrate + traversability + inflation +\n"
    "frontiers) and into an OctoMap OcTree at the same resolution (insertPointCloud, sensor max range).\n"
    "  --profile sim   5 m / 0.1 m window, 160 x 120 depth camera (5 m)   (default)\n"
    "  --profile real  15 m / 0.2 m window, 32 x 1800 lidar (15 m)\n"
    "Besides the profile's keys, robot.* (the walking robot) and walk.* (the random walk) may be set.\n"
    "Writes DIR/mapping_bench.json and prints it as the last stdout line; it echoes the parameters used.\n";

// The random walk that records the frames.
struct WalkParams {
  double frame_period_s = 0.5;  // control period between frames
  double lookahead_s = 1.5;     // the walk turns away when the arc this far ahead would collide
};

Pose2 parseStart(const std::string& s) {
  std::vector<double> v;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw UsageError("--start '" + s + "' is not X,Y or X,Y,YAW");
    }
  }
  if (v.size() != 2 && v.size() != 3) throw UsageError("--start '" + s + "' is not X,Y or X,Y,YAW");
  return Pose2(v[0], v[1], v.size() == 3 ? v[2] : 0.0);
}

// True if the arc driven with (v, w) from pose for t_s seconds crosses a blocked cell (sampled every 2 cm).
bool arcCollides(const sim::DiffDriveRobot& robot, const Pose2& pose, double v, double w, double t_s) {
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(v) * t_s / 0.02)));
  for (int i = 1; i <= steps; ++i) {
    const double t = t_s * i / steps;
    Pose2 p = pose;
    if (std::abs(w) < 1e-9) {
      p.x += v * t * std::cos(pose.yaw);
      p.y += v * t * std::sin(pose.yaw);
    } else {
      const double r = v / w;
      p.x += r * (std::sin(pose.yaw + w * t) - std::sin(pose.yaw));
      p.y -= r * (std::cos(pose.yaw + w * t) - std::cos(pose.yaw));
    }
    if (robot.collidesAt(p)) return true;
  }
  return false;
}

struct Recording {
  std::vector<Pose2> poses;           // true robot pose per frame (odometry = truth here)
  std::vector<sim::SensorFrame> frames;
  std::vector<double> base_z;         // ground under the robot
  double path_length_m = 0.0;
  int turns = 0;                      // frames where the walk turned away from an obstacle ahead
  int collisions = 0;
  std::size_t points_total = 0;
};

// The seeded random walk: each frame draws (v, w); when the arc ahead would collide the robot turns on the
// spot (a disc footprint cannot collide by turning) in a direction kept until the way ahead is free.
Recording record(const world::World& world, const SensingProfile& profile,
                 const sim::DiffDriveRobot::Params& robot_params, const WalkParams& walk_params, const Pose2& start,
                 long frames, std::uint64_t seed) {
  const world::HeightFieldRayCaster caster(world);
  std::unique_ptr<sim::DepthCamera> camera;
  std::unique_ptr<sim::Lidar> lidar;
  if (profile.usesLidar())
    lidar = std::make_unique<sim::Lidar>(caster, profile.lidar);
  else
    camera = std::make_unique<sim::DepthCamera>(caster, profile.camera);
  sim::DiffDriveRobot robot(world, start, robot_params);
  const double v_max = robot.params().max_linear_mps, w_max = robot.params().max_angular_rps;
  Rng walk(Rng::derive(seed, 1)), noise(Rng::derive(seed, 2));
  Recording rec;
  rec.frames.resize(static_cast<std::size_t>(frames));
  int turn_sign = 0;
  for (long k = 0; k < frames; ++k) {
    if (k > 0) {
      double v = walk.uniform(0.5 * v_max, v_max), w = walk.uniform(-0.5 * w_max, 0.5 * w_max);
      if (arcCollides(robot, robot.pose(), v, w, walk_params.lookahead_s)) {
        if (turn_sign == 0) turn_sign = walk.uniform01() < 0.5 ? -1 : 1;
        v = 0.0;
        w = turn_sign * w_max;
        ++rec.turns;
      } else {
        turn_sign = 0;
      }
      const auto moved = robot.move(v, w, walk_params.frame_period_s);
      rec.path_length_m += moved.distance_m;
      rec.collisions += moved.collided ? 1 : 0;
    }
    const Pose2 pose = robot.pose();
    auto& frame = rec.frames[static_cast<std::size_t>(k)];
    if (lidar)
      lidar->capture(pose, noise, frame);
    else
      camera->capture(pose, noise, frame);
    rec.poses.push_back(pose);
    rec.base_z.push_back(world.groundHeight(pose.x, pose.y));
    rec.points_total += frame.cloud.size();
  }
  return rec;
}

// The farthest range a hit can have: a lidar's max range; a camera clips depth, so its corner ray is longer.
double sensorMaxRange(const SensingProfile& p) {
  if (p.usesLidar()) return p.lidar.max_range_m;
  const double ty = std::tan(p.camera.hfov_rad / 2), tz = std::tan(p.camera.vfov_rad / 2);
  return p.camera.max_range_m * std::sqrt(1.0 + ty * ty + tz * tz);
}

}  // namespace

int mappingBenchCommand(const std::vector<std::string>& argv) {
  const Args args(argv, {"--help"});
  SensingProfile profile = sensingProfile(args.get("--profile", "sim"));
  sim::DiffDriveRobot::Params robot_params;
  WalkParams walk_params;
  io::ParamTable table;
  bindParams(table, profile);
  sim::bindParams(table, "robot", robot_params);
  HITMAP_PARAM(table, "walk", walk_params, frame_period_s, "control period between frames");
  HITMAP_PARAM(table, "walk", walk_params, lookahead_s, "turn away when the arc this far ahead would collide");
  if (args.has("--help")) {
    std::cout << kMappingBenchUsage << parameterHelp(table, profile.name);
    return 0;
  }
  args.requireKnown({"--world", "--profile", "--frames", "--seed", "--start", "--out", "--config", "--set"});
  if (!args.positionals().empty())
    throw UsageError("unexpected argument '" + args.positionals()[0] + "' (hitmap mapping-bench --help)");
  const std::string uri = args.require("--world");
  const std::string out = args.require("--out");
  const long frames = args.getInteger("--frames", 200, 1);
  const auto seed = static_cast<std::uint64_t>(args.getInteger("--seed", 1, 0));
  applyConfig(args, table);
  for (const auto& [key, v] : {std::pair<const char*, double>{"walk.frame_period_s", walk_params.frame_period_s},
                               {"walk.lookahead_s", walk_params.lookahead_s}})
    if (!(std::isfinite(v) && v > 0.0 && v <= 3600.0))
      throw Error(std::string(key) + " must be in (0, 3600] s, got " + table.value(key));
  // Built before the world loads, so a bad value is reported first (the components name the field).
  LocalMapper mapper(profile.mapper);

  const world::World world = world::loadWorld(uri);
  for (const auto& warning : world.warnings()) std::cerr << "warning: " << warning << "\n";
  Pose2 start;
  if (args.has("--start")) {
    start = parseStart(args.get("--start"));
  } else {
    if (world.queries().empty())
      throw UsageError(uri + ": the world has no default start; give --start X,Y[,YAW]");
    const auto& q = world.queries().front();
    start = Pose2(q.start.x(), q.start.y(), q.start_yaw);
  }
  if (!std::isfinite(world.groundHeight(start.x, start.y)))
    throw Error(uri + ": start (" + std::to_string(start.x) + ", " + std::to_string(start.y) +
                ") is outside the world or over a void cell");
  try {
    const sim::DiffDriveRobot at_start(world, start, robot_params);  // refuses a start in collision
  } catch (const Error& e) {
    throw Error(uri + ": " + e.what());
  }
  const Recording rec = record(world, profile, robot_params, walk_params, start, frames, seed);

  // Local mapping pipeline; odometry is the truth here, so O = W.
  std::vector<double> total_ms, integrate_ms, trav_ms, infl_ms, front_ms, reached, frontier_cells;
  int no_wave_frames = 0;  // frames whose wave found no free start (their frontier stage is nearly free)
  std::size_t hitmap_bytes_first = 0;
  for (std::size_t k = 0; k < rec.frames.size(); ++k) {
    const auto t = mapper.update(rec.frames[k].cloud, rec.frames[k].T_W_S, rec.poses[k], rec.base_z[k]);
    total_ms.push_back(t.total_ms);
    integrate_ms.push_back(t.integrate_ms);
    trav_ms.push_back(t.traversability_ms);
    infl_ms.push_back(t.inflation_ms);
    front_ms.push_back(t.frontiers_ms);
    reached.push_back(static_cast<double>(mapper.frontiers().reached_count));
    frontier_cells.push_back(static_cast<double>(mapper.frontiers().frontier_count));
    no_wave_frames += mapper.frontiers().start == frontier::FrontierStart::None ? 1 : 0;
    if (k == 0) hitmap_bytes_first = mapper.memoryBytes();
  }
  const std::size_t hitmap_bytes = mapper.memoryBytes();

  // OctoMap: the cloud in W and the sensor origin, converted outside the timed call.
  const double resolution = profile.mapper.elevation.resolution_m;
  const double max_range = sensorMaxRange(profile);
  octomap::OcTree tree(resolution);
  std::vector<double> octo_ms;
  octomap::Pointcloud scan;
  for (const auto& f : rec.frames) {
    scan.clear();
    scan.reserve(f.cloud.size());
    for (const auto& p : f.cloud.points) {
      const Vec3 w = f.T_W_S * Vec3(p.x, p.y, p.z);
      scan.push_back(static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z()));
    }
    const Vec3 o = f.T_W_S.translation();
    const octomap::point3d origin(static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z()));
    Timer timer;
    tree.insertPointCloud(scan, origin, max_range);
    octo_ms.push_back(timer.elapsedMs());
  }

  const double hitmap_p50 = quantile(total_ms, 0.5), octomap_p50 = quantile(octo_ms, 0.5);
  nlohmann::json sensor;
  if (profile.usesLidar())
    sensor = {{"type", "lidar"}, {"beams", profile.lidar.beams},
              {"horizontal_samples", profile.lidar.horizontal_samples},
              {"max_range_m", profile.lidar.max_range_m}};
  else
    sensor = {{"type", "depth_camera"}, {"width", profile.camera.width}, {"height", profile.camera.height},
              {"max_range_m", profile.camera.max_range_m}};
  const nlohmann::json j = {
      {"world", uri},
      {"profile", profile.name},
      {"config_files", args.all("--config")},
      {"set", args.all("--set")},
      {"params", table.toJson()},
      {"seed", seed},
      {"frames", rec.frames.size()},
      {"window_m", profile.mapper.elevation.size_m},
      {"resolution_m", resolution},
      {"sensor", sensor},
      {"octomap_max_range_m", max_range},
      {"start", {start.x, start.y, start.yaw}},
      {"path_length_m", rec.path_length_m},
      {"turns", rec.turns},
      {"collisions", rec.collisions},
      {"points_total", rec.points_total},
      {"points_per_frame", static_cast<double>(rec.points_total) / static_cast<double>(rec.frames.size())},
      {"hitmap_ms_p50", hitmap_p50},
      {"hitmap_ms_p95", quantile(total_ms, 0.95)},
      {"hitmap_stage_ms_p50",
       {{"integrate", quantile(integrate_ms, 0.5)},
        {"traversability", quantile(trav_ms, 0.5)},
        {"inflation", quantile(infl_ms, 0.5)},
        {"frontiers", quantile(front_ms, 0.5)}}},
      {"hitmap_target_ms", profile.target_ms},
      {"reached_cells_p50", quantile(reached, 0.5)},
      {"frontier_cells_p50", quantile(frontier_cells, 0.5)},
      {"no_wave_frames", no_wave_frames},
      {"octomap_ms_p50", octomap_p50},
      {"octomap_ms_p95", quantile(octo_ms, 0.95)},
      {"ratio", hitmap_p50 > 0.0 ? octomap_p50 / hitmap_p50 : 0.0},
      {"hitmap_bytes", hitmap_bytes},
      {"hitmap_bytes_constant", hitmap_bytes == hitmap_bytes_first},
      {"octomap_bytes", tree.memoryUsage()},
      {"octomap_leaves", tree.getNumLeafNodes()},
      {"octomap_nodes", tree.size()},
  };
  io::makeDirectories(out);
  io::writeFileAtomically((std::filesystem::path(out) / "mapping_bench.json").string(), j.dump(2) + "\n");
  printJson(j);
  return 0;
}

}  // namespace hitmap::cli
