#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Types.h"
#include "hitmap/sim/DepthCamera.h"
#include "hitmap/sim/DiffDriveRobot.h"
#include "hitmap/sim/Lidar.h"
#include "hitmap/sim/OdometryDrift.h"
#include "hitmap/sim/PlaceRecognizer.h"
#include "hitmap/sim/SensorFrame.h"
#include "hitmap/world/World.h"

namespace hitmap::sim {

// What the robot's software receives each frame: only what a robot has (DESIGN 2) - the cloud in the sensor
// frame, the sensor and body poses in the odometry frame O, the goal in O, and a loop candidate if place
// recognition fired. O coincides with the world frame at the start pose, then drifts.
struct AgentInput {
  std::uint32_t frame = 0;
  double time_s = 0.0;
  const pcl::PointCloud<pcl::PointXYZ>* cloud_S = nullptr;
  Iso3 T_O_S = Iso3::Identity();
  Pose2 T_O_B;
  double base_z_O = 0.0;  // height of the ground under the robot (a robot knows its own wheels' height)
  Vec2 goal_O = Vec2::Zero();
  std::optional<PlaceRecognizer::Candidate> loop_candidate;
};

struct AgentCommand {
  double v_mps = 0.0;
  double w_rps = 0.0;
  bool give_up = false;  // the agent declares the goal unreachable
};

// The robot's software: mapping, planning and control, one call per frame. A new planner plugs in here from
// above (sim may not see planners); tests use small scripted agents.
class Agent {
 public:
  virtual ~Agent() = default;
  // Called once per frame after sensing; onNewSubmap() tells the simulator to add a place-recognition keyframe.
  virtual AgentCommand step(const AgentInput& input) = 0;
  // The submap id the agent is in after the last step (-1: none), and whether it started one in that step:
  // the simulator keeps a place-recognition keyframe per submap.
  virtual int currentSubmap() const { return -1; }
  virtual bool startedSubmap() const { return false; }
  // Submaps the agent's map retired in the last step (HiTMap::Params::retire_covered): the simulator drops their
  // keyframes, as a robot's place recognition forgets the places its map no longer holds.
  virtual std::vector<int> retiredSubmaps() const { return {}; }
};

enum class Termination { Goal, Collision, Timeout, Stuck, GaveUp };
const char* terminationName(Termination t);  // "goal", "collision", "timeout", "stuck", "gave_up"

// The episode loop (DESIGN 3): sense, hand to the agent, move the true robot, record; until the goal (true
// distance within goal_tolerance_m), a collision with the ground truth (the robot stops at the contact), max
// frames, no progress (the robot stayed within stuck_radius_m of one spot for stuck_window_s), or the agent
// giving up. Progress is movement, not the distance to the goal: leaving a bug trap means driving away from
// the goal for a long time.
struct EpisodeParams {
  double frame_period_s = 0.5;
  int max_frames = 2000;
  double goal_tolerance_m = 0.3;
  double stuck_window_s = 60.0;
  double stuck_radius_m = 0.5;
  bool lidar = false;  // false: the depth camera
  DepthCamera::Params camera;
  Lidar::Params lidar_params;
  DiffDriveRobot::Params robot;
  OdometryDrift::Params drift;
  bool place_recognition = false;
  PlaceRecognizer::Params recognizer;
  std::uint64_t seed = 1;
};

struct EpisodeResult {
  Termination termination = Termination::Timeout;
  int frames = 0;
  double time_s = 0.0;
  double path_length_m = 0.0;
  int reversals = 0;              // sign changes of the commanded linear velocity (ignoring stops)
  int heading_reversals = 0;      // the paper's back-and-forth: headingReversals(trajectory)
  double final_distance_m = 0.0;  // true distance to the goal (or the waypoint it was heading for) at the end
  std::vector<int> waypoint_frames;  // the frame each waypoint was reached (a patrol: runEpisode with goals)
  std::vector<Pose2> trajectory;  // true poses, one per frame, the start first
  std::vector<double> move_lengths_m;  // arc length driven by each move: trajectory[i] -> trajectory[i + 1]
};

// How often the direction of travel reverses along a path (the paper's back-and-forth). The robot never backs
// up, so this looks at where it goes, not at the sign of v: the path's positions are resampled by arc length
// every 0.1 m; the travel direction at s is the chord from the point at s to the point at s + 0.5 m; a reversal
// is counted where the directions at s and at s + 1.0 m differ by more than 120 degrees, and counting then
// skips 1.0 m of path, so one U-turn counts once. Turning on the spot does not move: it adds no samples.
// A circle of radius r turns the direction by 1/r rad per metre: it counts only when r < 1 / (2 pi / 3), about
// 0.48 m (a circle of 1 m counts 0). Out 3 m and back 3 m counts 1, out-back-out-back counts 3.
int headingReversals(const std::vector<Pose2>& path);

// Throws hitmap::Error for bad parameters, a start in collision or off the map, or a goal off the map.
EpisodeResult runEpisode(const world::World& world, const Pose2& start_W, const Vec2& goal_W, Agent& agent,
                         const EpisodeParams& params);
// A patrol: the waypoints in order, then the goal (the last one). The agent's goal_O is the next one; a point
// counts as reached within goal_tolerance_m. Drives loops for place recognition (paper_campus).
EpisodeResult runEpisode(const world::World& world, const Pose2& start_W, const std::vector<Vec2>& goals_W,
                         Agent& agent, const EpisodeParams& params);

}  // namespace hitmap::sim
