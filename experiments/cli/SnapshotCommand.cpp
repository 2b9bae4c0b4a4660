// `hitmap snapshot`: one sensing at a pose, the local mapping layers as PNG, counts and per-stage times.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "CliSupport.h"
#include "Profiles.h"
#include "hitmap/common/Error.h"
#include "hitmap/common/Rng.h"
#include "hitmap/common/Timer.h"
#include "hitmap/hitmap/LocalMapRenderer.h"
#include "hitmap/hitmap/LocalMapper.h"
#include "hitmap/io/AtomicFile.h"
#include "hitmap/sim/DepthCamera.h"
#include "hitmap/sim/Lidar.h"
#include "hitmap/world/HeightFieldRayCaster.h"
#include "hitmap/world/WorldLoader.h"

namespace hitmap::cli {

namespace {

const char* kSnapshotUsage =
    "usage: hitmap snapshot --world WORLD --pose X,Y,YAW [--profile sim|real] [--config FILE.yaml]...\n"
    "                       [--set key=value]... [--seed N] --out DIR\n"
    "Senses once at the pose and builds the local map. Profiles (the paper's Table I): sim = depth camera,\n"
    "5 m window at 0.1 m; real = 32-beam lidar, 15 m window at 0.2 m (experiments/config/{sim,real}.yaml hold\n"
    "the same values). Writes elevation.png, traversability.png, inflation.png, frontiers.png and\n"
    "snapshot.json to DIR; the JSON, printed as the last stdout line, echoes the parameters used.\n";

Pose2 parsePose(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x))
      throw UsageError("--pose must be X,Y,YAW (finite numbers), got '" + text + "'");
    v.push_back(x);
  }
  if (v.size() != 3) throw UsageError("--pose must be X,Y,YAW (three numbers), got '" + text + "'");
  return {v[0], v[1], v[2]};
}

}  // namespace

int snapshotCommand(const std::vector<std::string>& argv) {
  const Args args(argv, {"--help"});
  SensingProfile profile = sensingProfile(args.get("--profile", "sim"));
  io::ParamTable table;
  bindParams(table, profile);
  if (args.has("--help")) {
    std::cout << kSnapshotUsage << parameterHelp(table, profile.name);
    return 0;
  }
  args.requireKnown({"--world", "--pose", "--profile", "--seed", "--out", "--config", "--set"});
  if (!args.positionals().empty()) throw UsageError("unexpected argument '" + args.positionals()[0] + "'");
  const std::string out = args.require("--out");
  const Pose2 pose = parsePose(args.require("--pose"));
  const double seed = args.getDouble("--seed", 0.0);
  if (seed < 0 || seed != std::floor(seed)) throw UsageError("--seed must be a whole number >= 0");
  applyConfig(args, table);
  // Built before the world loads, so a bad value is reported first (the components name the field).
  LocalMapper mapper(profile.mapper);

  const world::World w = world::loadWorld(args.require("--world"));
  const LocalMapper::Params& params = mapper.params();
  if (w.collidesDisc(pose.translation(), params.inflation.robot_radius_m))
    throw Error(w.source() + ": pose (" + std::to_string(pose.x) + ", " + std::to_string(pose.y) +
                ") is in collision or off the map for a robot of radius " +
                std::to_string(params.inflation.robot_radius_m) + " m");
  io::makeDirectories(out);

  const world::HeightFieldRayCaster caster(w);
  Rng rng(static_cast<std::uint64_t>(seed));
  Timer sense_timer;
  sim::SensorFrame frame;
  if (profile.usesLidar()) {
    sim::Lidar(caster, profile.lidar).capture(pose, rng, frame);
  } else {
    sim::DepthCamera(caster, profile.camera).capture(pose, rng, frame);
  }
  const double sense_ms = sense_timer.elapsedMs();

  // The odometry frame is the world frame for a single snapshot (no drift).
  const LocalMappingTimes t = mapper.update(frame.cloud, frame.T_W_S, pose, w.groundHeight(pose.x, pose.y));

  writeElevationPng(mapper, pose, out + "/elevation.png");
  writeTraversabilityPng(mapper, pose, out + "/traversability.png");
  writeInflationPng(mapper, pose, out + "/inflation.png");
  writeFrontiersPng(mapper, pose, out + "/frontiers.png");

  const auto& counts = mapper.traversability().counts();
  const auto& stats = mapper.lastIntegration();
  std::size_t known = 0, free_cells = 0, frontier_cells = 0;
  const map::WindowGrid g = mapper.elevation().grid();
  for (std::size_t i = 0; i < g.cellCount(); ++i) {
    known += mapper.elevation().isKnown(static_cast<int>(i % g.size), static_cast<int>(i / g.size));
    free_cells += mapper.inflation().freeMask()[i];
    frontier_cells += mapper.frontiers().isKept(i);
  }
  nlohmann::json clusters = nlohmann::json::array();
  for (const auto& c : mapper.frontiers().clusters)
    clusters.push_back({{"size", c.size}, {"centroid", {c.centroid_O.x(), c.centroid_O.y()}},
                        {"target", {c.target_O.x(), c.target_O.y()}}});
  const nlohmann::json j = {
      {"world", w.name()},
      {"profile", profile.name},
      {"config_files", args.all("--config")},
      {"set", args.all("--set")},
      {"params", table.toJson()},
      {"pose", {pose.x, pose.y, pose.yaw}},
      {"seed", static_cast<std::uint64_t>(seed)},
      {"window", {{"size_cells", g.size}, {"resolution_m", g.resolution_m}, {"origin", {g.origin_O.x(), g.origin_O.y()}}}},
      {"points", frame.cloud.size()},
      {"integration",
       {{"points_in", stats.points_in}, {"non_finite", stats.non_finite}, {"outside_window", stats.outside_window},
        {"outside_band", stats.outside_band}, {"initialized", stats.initialized}, {"fused", stats.fused},
        {"replaced", stats.replaced}, {"rejected", stats.rejected}}},
      {"known_cells", known},
      {"traversable_cells", counts.traversable},
      {"non_traversable_cells", counts.non_traversable},
      {"step_refused_cells", counts.step_refused},
      {"sparse_cells", counts.sparse},
      {"unknown_cells", counts.unknown},
      {"free_cells", free_cells},
      {"frontier_cells", frontier_cells},
      {"clusters", mapper.frontiers().clusters.size()},
      {"frontier_clusters", clusters},
      {"map_bytes", mapper.memoryBytes()},
      {"ms",
       {{"sense", sense_ms}, {"integrate", t.integrate_ms}, {"traversability", t.traversability_ms},
        {"inflation", t.inflation_ms}, {"frontiers", t.frontiers_ms}, {"total", t.total_ms}}}};
  io::writeFileAtomically(out + "/snapshot.json", j.dump(2) + "\n");
  printJson(j);
  return 0;
}

}  // namespace hitmap::cli
