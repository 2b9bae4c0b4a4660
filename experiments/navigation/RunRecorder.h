#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Timer.h"
#include "hitmap/hitmap/HiTMap.h"
#include "hitmap/navigation/BenchmarkLog.h"
#include "hitmap/navigation/NavigationAgent.h"
#include "hitmap/planners/ExplorationPlanner.h"
#include "hitmap/sim/Episode.h"
#include "hitmap/world/World.h"

namespace hitmap::navigation {

// One frame of a run (a row of frames.csv, DESIGN 8). Times are wall milliseconds.
struct FrameRecord {
  std::uint32_t frame = 0;
  double sim_time_s = 0.0;
  Pose2 true_W;       // where the robot sensed this frame (filled by RunRecorder::finish; NaN if never known)
  Pose2 estimated_O;  // the odometry pose the agent got
  double step_m = 0.0;  // arc length this frame's command drove (finish)
  double v_mps = 0.0, w_rps = 0.0;  // commanded
  std::string mode;   // the planner's Plan::mode
  // Where the plan goes: its last waypoint in O (NaN for an empty plan) and its number of waypoints.
  Vec2 plan_end_O = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  std::size_t plan_waypoints = 0;
  // Stages: sense = the simulator's time since the last step (moving the robot, then sensing: outside the
  // agent); map .. correction = HiTMap::update's stages; plan = the planner's step (its own map included:
  // planner_map); control = the rest of the agent's step (controller); total = the agent's step.
  double sense_ms = 0.0, map_ms = 0.0, traversability_ms = 0.0, inflation_ms = 0.0, occupancy_ms = 0.0,
         frontiers_ms = 0.0, roadmap_ms = 0.0, topology_ms = 0.0, loop_ms = 0.0, correction_ms = 0.0, plan_ms = 0.0,
         planner_map_ms = 0.0, control_ms = 0.0, total_ms = 0.0;
  HiTMapMemory bytes;
  std::size_t planner_bytes = 0;  // the planner's own representation (a global map), ExplorationPlanner::memoryBytes
  std::size_t totalBytes() const { return bytes.total() + planner_bytes; }
  std::size_t vertices = 0;       // live + frozen roadmap vertices
  std::size_t submaps = 0, frontier_clusters = 0;
  std::string events;             // '|'-joined: submap, loop_accepted, loop_rejected, correction, goal
  // A loop candidate the map checked this frame: the measured robot pose in the keyframe, and whether the
  // ground truth calls it a true revisit (labelLoops: 1 true, 0 false - recognised through a wall; -1 unknown).
  std::optional<Pose2> loop_T_K_B;
  int loop_truth = -1;
};

// Wraps the navigation agent for an episode and records one FrameRecord per step (what the agent got and did,
// the HiTMap's per-stage times and bytes, the planner's times and mode). planner is the agent's planner (the
// agent owns it; the caller keeps a pointer from before handing it over).
//
// Life cycle: built before runEpisode(), passed to it as the agent; finish() with the result adds the true
// poses, the driven distances and the goal event. frames() may be read at any time (after an exception too).
class RunRecorder : public sim::Agent {
 public:
  RunRecorder(NavigationAgent& agent, const planners::ExplorationPlanner& planner);

  sim::AgentCommand step(const sim::AgentInput& input) override;
  int currentSubmap() const override { return agent_.currentSubmap(); }
  bool startedSubmap() const override { return agent_.startedSubmap(); }
  std::vector<int> retiredSubmaps() const override { return agent_.retiredSubmaps(); }

  void finish(const sim::EpisodeResult& result);
  const std::vector<FrameRecord>& frames() const { return frames_; }
  // After finish(): labels the loop candidates (navigation::labelLoops).
  void labelLoops(const world::World& world, double radius_m);

 private:
  NavigationAgent& agent_;
  const planners::ExplorationPlanner& planner_;
  std::vector<FrameRecord> frames_;
  Timer since_step_;
};

// Labels each checked loop candidate of the run (frames after RunRecorder::finish) against the ground truth: the
// keyframe's true position is the robot's true pose times the measured T_K_B inverse; the candidate is a true
// revisit when the robot (a disc of radius_m) can drive there on the true map within 1.5 x the straight distance
// + 1 m, false otherwise (the recogniser fired through a wall).
void labelLoops(const world::World& world, std::vector<FrameRecord>& frames, double radius_m);

// What a run was and how it ended, beside its frames (the summary's scalar fields).
struct RunInfo {
  std::string world;          // as given (URI)
  std::string world_name;
  std::string planner;
  std::string profile;
  std::uint64_t seed = 1;
  Pose2 start_W;
  Vec2 goal_W = Vec2::Zero();
  std::vector<Vec2> via_W;    // a patrol's waypoints before the goal
  int waypoints_reached = 0;
  std::string termination;    // goal, collision, timeout, stuck, gave_up, error
  std::string error;          // the message, for termination error
  int frames = 0;
  double sim_time_s = 0.0, wall_time_s = 0.0;
  double path_length_m = 0.0;  // NaN when unknown (error)
  double optimal_length_m = 0.0;  // +inf when unreachable
  double final_distance_m = 0.0;  // NaN when unknown
  int heading_reversals = 0, velocity_reversals = 0;
  double frame_period_s = 0.5;
  int max_frames = 0;
  nlohmann::json config;      // the full resolved parameter table
  nlohmann::json planner_config;  // the planner's part of it (run.log's planner settings)
};

// Fills the run's outcome from an episode's result (termination, frames, times, path, reversals).
void setOutcome(RunInfo& info, const sim::EpisodeResult& result);

// summary.json (DESIGN 8): every field of the design, and start, goal, profile, final_distance_m, error,
// velocity_reversals, real_time_factor, sim_time_s. Non-finite numbers are null. loops_* come from the map's
// topology; map_bytes_* = HiTMap's layers + the planner's own; active_bytes = HiTMap's active layers (the local
// map and the local area); frame_ms_* over the agent's step (FrameRecord::total_ms).
nlohmann::json runSummary(const RunInfo& info, const std::vector<FrameRecord>& frames, const HiTMap& map);

// The CSV columns (header row first, then one row per frame; numbers at full precision, '' for unknown).
std::string framesCsv(const std::vector<FrameRecord>& frames);

// The run as an OMPL benchmark log with one experiment and one planner block (benchmarkBlock).
// ompl_benchmark_statistics run.log -d x.db reads it; `hitmap bench` merges the blocks of many runs.
std::string benchmarkLog(const RunInfo& info, const nlohmann::json& summary, const std::vector<FrameRecord>& frames);

// The run as a planner block: "exploration_<planner>", its parameters as common properties, one run with
// runColumns(summary) and one progress row per frame (progressNames(); time = simulated seconds).
LogPlanner benchmarkBlock(const RunInfo& info, const nlohmann::json& summary, const std::vector<FrameRecord>& frames);

// Writes summary.json, frames.csv and run.log into dir, each atomically (temp file, then rename).
void writeRunFiles(const std::string& dir, const RunInfo& info, const nlohmann::json& summary,
                   const std::vector<FrameRecord>& frames);

}  // namespace hitmap::navigation
