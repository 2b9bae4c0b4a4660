#include "hitmap/navigation/RunRecorder.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>

#include "hitmap/common/Statistics.h"
#include "hitmap/io/AtomicFile.h"
#include "hitmap/navigation/BenchmarkLog.h"
#include "hitmap/navigation/GroundTruth.h"

namespace hitmap::navigation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

void addEvent(std::string& events, const char* e) {
  if (!events.empty()) events += '|';
  events += e;
}

// A value of a CSV or log field: full precision, empty for NaN/inf (unknown).
std::string text(double v, int precision = 12) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s << std::setprecision(precision) << v;
  return s.str();
}

std::string oneWord(std::string s) {
  for (char& c : s)
    if (c == ',' || c == ';' || c == '\n' || c == '\r' || c == ' ' || c == '|') c = '_';
  return s;
}

}  // namespace

RunRecorder::RunRecorder(NavigationAgent& agent, const planners::ExplorationPlanner& planner)
    : agent_(agent), planner_(planner) {}

sim::AgentCommand RunRecorder::step(const sim::AgentInput& in) {
  FrameRecord r;
  r.sense_ms = since_step_.elapsedMs();
  const Timer total;
  const sim::AgentCommand cmd = agent_.step(in);
  r.total_ms = total.elapsedMs();
  r.frame = in.frame;
  r.sim_time_s = in.time_s;
  r.true_W = Pose2(kNaN, kNaN, kNaN);
  r.step_m = kNaN;
  r.estimated_O = in.T_O_B;
  r.v_mps = cmd.v_mps;
  r.w_rps = cmd.w_rps;
  const planners::Plan& plan = agent_.lastPlan();
  r.mode = oneWord(plan.mode);
  r.plan_waypoints = plan.waypoints_O.size();
  if (!plan.waypoints_O.empty()) r.plan_end_O = plan.waypoints_O.back();
  HiTMap& map = agent_.map();
  const HiTMapFrame& f = map.lastFrame();
  r.map_ms = f.local.integrate_ms;
  r.traversability_ms = f.local.traversability_ms;
  r.inflation_ms = f.local.inflation_ms;
  r.occupancy_ms = f.occupancy_ms;
  r.frontiers_ms = f.local.frontiers_ms;
  r.roadmap_ms = f.roadmap_ms;
  r.topology_ms = f.topology_ms;
  r.loop_ms = f.loop_ms;
  r.correction_ms = f.correction_ms;
  r.plan_ms = agent_.planningMs();
  r.planner_map_ms = planner_.lastTimes().map_ms;
  r.control_ms = std::max(0.0, r.total_ms - f.total_ms - r.plan_ms);
  r.bytes = map.memory();
  r.planner_bytes = planner_.memoryBytes();
  r.vertices = f.live_vertices + f.frozen_vertices;
  r.submaps = map.topology().submapCount();
  r.frontier_clusters = map.mapper().frontiers().clusters.size();
  if (f.new_submap) addEvent(r.events, "submap");
  if (f.loop) {
    addEvent(r.events, f.loop->accepted ? "loop_accepted" : "loop_rejected");
    if (in.loop_candidate) r.loop_T_K_B = in.loop_candidate->T_K_B;
  }
  if (f.correction) addEvent(r.events, "correction");
  frames_.push_back(std::move(r));
  since_step_.reset();
  return cmd;
}

void RunRecorder::finish(const sim::EpisodeResult& result) {
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    if (i < result.trajectory.size()) frames_[i].true_W = result.trajectory[i];
    if (i < result.move_lengths_m.size()) frames_[i].step_m = result.move_lengths_m[i];
  }
  for (const int f : result.waypoint_frames)
    if (f >= 0 && static_cast<std::size_t>(f) < frames_.size()) addEvent(frames_[static_cast<std::size_t>(f)].events, "waypoint");
  if (result.termination == sim::Termination::Goal && !frames_.empty()) addEvent(frames_.back().events, "goal");
}

void RunRecorder::labelLoops(const world::World& world, double radius_m) {
  navigation::labelLoops(world, frames_, radius_m);
}

void labelLoops(const world::World& world, std::vector<FrameRecord>& frames, double radius_m) {
  for (auto& f : frames) {
    if (!f.loop_T_K_B || !std::isfinite(f.true_W.x)) continue;
    const Vec2 robot = f.true_W.translation();
    const Vec2 keyframe = (f.true_W * f.loop_T_K_B->inverse()).translation();
    const double straight = (keyframe - robot).norm();
    const double driven = shortestGroundTruthPath(world, robot, keyframe, radius_m, 0.3).length_m;
    f.loop_truth = driven <= 1.5 * straight + 1.0 ? 1 : 0;
  }
}

void setOutcome(RunInfo& info, const sim::EpisodeResult& r) {
  info.termination = sim::terminationName(r.termination);
  info.frames = r.frames;
  info.sim_time_s = r.time_s;
  info.path_length_m = r.path_length_m;
  info.final_distance_m = r.final_distance_m;
  info.heading_reversals = r.heading_reversals;
  info.velocity_reversals = r.reversals;
  info.waypoints_reached = static_cast<int>(r.waypoint_frames.size());
}

nlohmann::json runSummary(const RunInfo& info, const std::vector<FrameRecord>& frames, const HiTMap& map) {
  std::vector<double> ms;
  std::size_t peak = 0, active_peak = 0;
  for (const auto& f : frames) {
    ms.push_back(f.total_ms);
    peak = std::max(peak, f.totalBytes());
    active_peak = std::max(active_peak, f.bytes.active());
  }
  const std::size_t accepted = map.topology().loopsAccepted(), rejected = map.topology().loopsRejected();
  int false_loops = 0, false_accepted = 0, true_rejected = 0;
  for (const auto& f : frames) {
    if (f.loop_truth < 0) continue;
    const bool was_accepted = f.events.find("loop_accepted") != std::string::npos;
    false_loops += f.loop_truth == 0;
    false_accepted += f.loop_truth == 0 && was_accepted;
    true_rejected += f.loop_truth == 1 && !was_accepted;
  }
  const FrameRecord last = frames.empty() ? FrameRecord{} : frames.back();
  nlohmann::json via = nlohmann::json::array();
  for (const Vec2& w : info.via_W) via.push_back({w.x(), w.y()});
  nlohmann::json j = {
      {"world", info.world},
      {"world_name", info.world_name},
      {"planner", info.planner},
      {"profile", info.profile},
      {"seed", info.seed},
      {"start", {info.start_W.x, info.start_W.y, info.start_W.yaw}},
      {"goal", {info.goal_W.x(), info.goal_W.y()}},
      {"via", via},
      {"waypoints_reached", info.waypoints_reached},
      {"success", info.termination == "goal"},
      {"termination", info.termination},
      {"frames", info.frames},
      {"sim_time_s", info.sim_time_s},
      {"wall_time_s", info.wall_time_s},
      {"real_time_factor", number(info.wall_time_s > 0.0 ? info.sim_time_s / info.wall_time_s : kNaN)},
      {"path_length_m", number(info.path_length_m)},
      {"optimal_length_m", number(info.optimal_length_m)},
      {"final_distance_m", number(info.final_distance_m)},
      {"collisions", info.termination == "collision" ? 1 : 0},
      {"loops_detected", accepted + rejected},
      {"loops_accepted", accepted},
      {"loops_rejected", rejected},
      {"loops_false", false_loops},  // checked candidates the ground truth calls false (labelLoops)
      {"loops_false_accepted", false_accepted},
      {"loops_true_rejected", true_rejected},
      {"loops_skipped", map.skippedLoops()},               // map.loops_per_submap's budget used up, or a retired submap
      {"submaps_retired", map.topology().retiredCount()},  // map.retire_covered
      {"map_bytes_peak", peak},
      {"map_bytes_final", last.totalBytes()},
      {"active_bytes_peak", active_peak},
      {"frame_ms_p50", quantile(ms, 0.5)},
      {"frame_ms_p95", quantile(ms, 0.95)},
      {"frame_ms_max", ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end())},
      {"reversals", info.heading_reversals},
      {"velocity_reversals", info.velocity_reversals},
      {"vertices", last.vertices},
      {"submaps", last.submaps},
  };
  if (info.termination == "error") j["error"] = info.error;
  j["config"] = info.config;
  return j;
}

std::string framesCsv(const std::vector<FrameRecord>& frames) {
  std::ostringstream o;
  o << "frame,sim_time_s,true_x,true_y,true_yaw,est_x,est_y,est_yaw,step_m,v_mps,w_rps,mode,plan_x,plan_y,"
       "plan_waypoints,"
       "sense_ms,map_ms,traversability_ms,inflation_ms,occupancy_ms,frontiers_ms,roadmap_ms,topology_ms,loop_ms,"
       "correction_ms,plan_ms,planner_map_ms,control_ms,total_ms,"
       "elevation_bytes,traversability_bytes,inflation_bytes,frontiers_bytes,occupancy_bytes,roadmap_bytes,"
       "local_area_bytes,topology_bytes,seen_bytes,planner_bytes,total_bytes,vertices,submaps,frontier_clusters,"
       "event\n";
  for (const auto& f : frames) {
    o << f.frame << ',' << text(f.sim_time_s) << ',' << text(f.true_W.x) << ',' << text(f.true_W.y) << ','
      << text(f.true_W.yaw) << ',' << text(f.estimated_O.x) << ',' << text(f.estimated_O.y) << ','
      << text(f.estimated_O.yaw) << ',' << text(f.step_m) << ',' << text(f.v_mps) << ',' << text(f.w_rps) << ','
      << f.mode << ',' << text(f.plan_end_O.x()) << ',' << text(f.plan_end_O.y()) << ',' << f.plan_waypoints;
    for (double ms : {f.sense_ms, f.map_ms, f.traversability_ms, f.inflation_ms, f.occupancy_ms, f.frontiers_ms,
                      f.roadmap_ms, f.topology_ms, f.loop_ms, f.correction_ms, f.plan_ms, f.planner_map_ms,
                      f.control_ms, f.total_ms})
      o << ',' << text(ms, 6);
    const HiTMapMemory& b = f.bytes;
    for (std::size_t n : {b.elevation, b.traversability, b.inflation, b.frontiers, b.occupancy, b.roadmap,
                          b.local_area, b.topology, b.seen, f.planner_bytes, f.totalBytes(), f.vertices, f.submaps,
                          f.frontier_clusters})
      o << ',' << n;
    o << ',' << f.events << '\n';
  }
  return o.str();
}

std::string benchmarkLog(const RunInfo& info, const nlohmann::json& summary, const std::vector<FrameRecord>& frames) {
  LogExperiment e;
  e.name = "navigate_" + info.world;
  e.properties = {{"world TEXT", info.world},
                  {"profile TEXT", info.profile},
                  {"frame_period_s REAL", text(info.frame_period_s)},
                  {"max_frames INTEGER", std::to_string(info.max_frames)}};
  std::ostringstream setup;
  setup << "hitmap navigate: one episode\nworld = " << info.world << "\nplanner = " << info.planner
        << "\nstart = " << info.start_W.x << "," << info.start_W.y << "," << info.start_W.yaw << "\ngoal = "
        << info.goal_W.x() << "," << info.goal_W.y() << "\n";
  e.setup = setup.str();
  e.seed = std::to_string(info.seed);
  e.time_limit_s = info.max_frames * info.frame_period_s;  // simulated
  e.total_time_s = info.wall_time_s;
  e.planners.push_back(benchmarkBlock(info, summary, frames));
  return formatBenchmarkLog(e);
}

LogPlanner benchmarkBlock(const RunInfo& info, const nlohmann::json& summary, const std::vector<FrameRecord>& frames) {
  LogPlanner p;
  p.name = "exploration_" + info.planner;
  p.settings = plannerSettings(info.planner_config);
  p.progress_names = progressNames();
  LogRun run;
  run.columns = runColumns(summary);
  for (const auto& f : frames) {
    auto has = [&](const char* event) { return f.events.find(event) != std::string::npos ? "1" : "0"; };
    run.progress.push_back({text(f.sim_time_s), text(f.total_ms, 6), std::to_string(f.totalBytes()),
                            std::to_string(f.bytes.active()), std::to_string(f.vertices), std::to_string(f.submaps),
                            std::to_string(f.frontier_clusters), has("correction"), has("loop_accepted"),
                            has("loop_rejected")});
  }
  p.runs.push_back(std::move(run));
  return p;
}

void writeRunFiles(const std::string& dir, const RunInfo& info, const nlohmann::json& summary,
                   const std::vector<FrameRecord>& frames) {
  const std::filesystem::path d(dir);
  io::writeFileAtomically((d / "frames.csv").string(), framesCsv(frames));
  io::writeFileAtomically((d / "run.log").string(), benchmarkLog(info, summary, frames));
  // Last: a summary.json present means the run's other files are complete.
  io::writeFileAtomically((d / "summary.json").string(), summary.dump(2) + "\n");
}

}  // namespace hitmap::navigation
