#include "hitmap/navigation/RunConfig.h"

#include <cctype>
#include <cmath>

#include "hitmap/common/Error.h"
#include "hitmap/hitmap/BindParams.h"
#include "hitmap/sim/BindParams.h"

namespace hitmap::navigation {

namespace {
// The controller's view (look_before_unknown) is the sensor's: the camera's field of view and near limit; the lidar
// sees all round.
void setControllerView(RunConfig& c) {
  auto& ctl = c.agent.controller;
  ctl.view_half_angle_rad = c.episode.lidar ? M_PI : 0.5 * c.episode.camera.hfov_rad;
  ctl.view_min_range_m = c.episode.lidar ? 0.0 : c.episode.camera.min_range_m;
}
}  // namespace

RunConfig runProfile(const std::string& name) {
  RunConfig c;
  auto& m = c.agent.map;
  if (name == "sim") {
    m.mapper.elevation.size_m = 5.0;
    m.mapper.elevation.resolution_m = 0.1;
    m.roadmap.sample_interval_m = 0.3;
    m.topology.submap_interval_m = 5.0;
  } else if (name == "real") {
    m.mapper.elevation.size_m = 15.0;
    m.mapper.elevation.resolution_m = 0.2;
    m.roadmap.sample_interval_m = 0.8;
    m.topology.submap_interval_m = 10.0;
    // The lidar's lowest beam first sees the ground about 0.84 m away (cli Profiles: the same value).
    m.mapper.frontiers.start_search_radius_m = 1.0;
    // ... and the controller needs ground under and around the robot to move: the blind disc is assumed ground
    // (obstacles there stand above the lowest beam and are seen; 0.2 m left the robot turning on the spot).
    m.mapper.footprint_ground_radius_m = 0.7;
    c.episode.lidar = true;
    c.episode.place_recognition = true;
  } else {
    throw Error("--profile '" + name + "' is not a profile (expected sim or real)");
  }
  m.mapper.inflation.robot_radius_m = c.episode.robot.radius_m + 0.5 * m.mapper.elevation.resolution_m + 0.02;
  // The inflation is over cell centres; the controller's square tests take the robot's disc, 0.02 m wider: they
  // judge the arc every check_step_m, and between two samples a curved arc passes nearer to a cell's corner than at
  // either (the bug trap's unseen jamb: 0.201 m at the samples, a collision in between; stop 23). They are off by
  // default (controller.keep_disc_off_unknown, keep_body_off_obstacles).
  c.agent.controller.body_radius_m = c.episode.robot.radius_m + 0.02;
  setControllerView(c);
  c.episode.max_frames = 1500;
  return c;
}

RunConfigBinding::RunConfigBinding(io::ParamTable& t, RunConfig& c) : sensor_(c.episode.lidar ? "lidar" : "depth_camera") {
  bindParams(t, "map", c.agent.map);
  auto& pc = c.agent.controller;
  const std::string ctl = "controller";
  HITMAP_PARAM(t, ctl, pc, max_linear_mps, "controller's speed limit");
  HITMAP_PARAM(t, ctl, pc, max_angular_rps, "controller's turn rate limit");
  HITMAP_PARAM(t, ctl, pc, lookahead_m, "pure pursuit lookahead distance");
  HITMAP_PARAM(t, ctl, pc, goal_tolerance_m, "the path's end counts as reached this near");
  HITMAP_PARAM(t, ctl, pc, rotate_in_place_rad, "heading error above which the robot turns on the spot");
  HITMAP_PARAM(t, ctl, pc, turn_gain, "w = turn_gain * alpha when turning on the spot");
  HITMAP_PARAM(t, ctl, pc, slow_down_s, "v <= distance to the path's end / slow_down_s");
  HITMAP_PARAM(t, ctl, pc, horizon_s, "the commanded arc is checked this far ahead");
  HITMAP_PARAM(t, ctl, pc, check_step_m, "spacing of the arc check");
  HITMAP_PARAM(t, ctl, pc, start_free_radius_m, "unchecked start of the arc when the robot stands in the margin");
  HITMAP_PARAM(t, ctl, pc, near_radius_m, "the strict free mask applies nearer than this, the cautious one beyond");
  HITMAP_PARAM(t, ctl, pc, blocked_turn_rps, "least turn rate when blocked");
  HITMAP_PARAM(t, ctl, pc, seek_free_heading,
               "no arc free: drive a straight one that gets nearer, or turn to the nearest heading with one");
  HITMAP_PARAM(t, ctl, pc, cautious, "false: the strict mask everywhere (no cut at unknown space)");
  HITMAP_PARAM(t, ctl, pc, leave_hidden_margin, "a robot inside the hidden cells' margin may leave it");
  HITMAP_PARAM(t, ctl, pc, keep_disc_off_unknown, "the arc may not bring the disc over Unknown cells it is not over");
  HITMAP_PARAM(t, ctl, pc, body_radius_m,
               "the robot's disc for the square tests (keep_disc_off_unknown, keep_body_off_obstacles)");
  HITMAP_PARAM(t, ctl, pc, look_before_unknown,
               "Unknown cells the path's disc covers out of the sensor's view: turn on the spot to them first");
  HITMAP_PARAM(t, ctl, pc, look_path_m, "... along this much of the path");
  HITMAP_PARAM(t, ctl, pc, keep_body_off_obstacles,
               "the arc keeps the body off the obstacle cells' squares, not only the centre off the mask");
  t.addChoice("controller.type", &c.agent.controller_type, {"pure_pursuit", "rollout"},
              "local controller: pure pursuit, or TrajectoryPlannerROS-style rollouts (controller.rollout.*)");
  auto& ro = c.agent.rollout;
  const std::string rol = "controller.rollout";
  HITMAP_PARAM(t, rol, ro, sim_time_s, "each sampled (v, w) is rolled out this long");
  HITMAP_PARAM(t, rol, ro, vx_samples, "forward speeds sampled, from min_vel_x_mps to controller.max_linear_mps");
  HITMAP_PARAM(t, rol, ro, vtheta_samples, "turn rates sampled over [-max, max] (and 0)");
  HITMAP_PARAM(t, rol, ro, min_vel_x_mps, "slowest forward speed sampled");
  HITMAP_PARAM(t, rol, ro, min_in_place_vel_theta_rps, "slowest turn on the spot");
  HITMAP_PARAM(t, rol, ro, pdist_scale, "weight of the end cell's grid distance to the path");
  HITMAP_PARAM(t, rol, ro, gdist_scale, "weight of the end cell's grid distance to the local goal");
  HITMAP_PARAM(t, rol, ro, occdist_scale, "weight of the highest inflated obstacle cost along the rollout");
  HITMAP_PARAM(t, rol, ro, heading_samples, "headings a turn on the spot may aim at (the best forward rollout's)");
  HITMAP_PARAM(t, rol, ro, escape_vel_mps, "speed backing up when nothing is free (<= 0; 0: never back up)");
  HITMAP_PARAM(t, rol, ro, inflation_radius_m, "obstacle cost reaches this far (costmap_2d inflation_radius)");
  HITMAP_PARAM(t, rol, ro, cost_scaling_factor, "decay of the obstacle cost (costmap_2d cost_scaling_factor)");
  HITMAP_PARAM(t, ctl, c.agent, look_around_rps, "turn rate when the planner has no plan (NavigationAgent)");
  HITMAP_PARAM(t, ctl, c.agent, goal_follows_corrections,
               "the goal moves with submap 0's anchor when loop corrections move it (NavigationAgent)");
  auto& e = c.episode;
  const std::string ep = "episode";
  HITMAP_PARAM(t, ep, e, frame_period_s, "simulated time between frames");
  HITMAP_PARAM(t, ep, e, max_frames, "the episode times out after this many frames (--max-frames sets it too)");
  HITMAP_PARAM(t, ep, e, goal_tolerance_m, "success: the true position this near the goal");
  HITMAP_PARAM(t, ep, e, stuck_window_s, "stuck: no move beyond stuck_radius_m for this long");
  HITMAP_PARAM(t, ep, e, stuck_radius_m, "stuck: the radius of no progress");
  t.addChoice("episode.sensor", &sensor_, {"depth_camera", "lidar"}, "which sensor senses: camera.* or lidar.*");
  HITMAP_PARAM(t, ep, e, place_recognition, "simulate place recognition (loop candidates, recognizer.*)");
  sim::bindParams(t, "episode.camera", e.camera);
  sim::bindParams(t, "episode.lidar", e.lidar_params);
  sim::bindParams(t, "episode.robot", e.robot);
  sim::bindParams(t, "episode.drift", e.drift);
  sim::bindParams(t, "episode.recognizer", e.recognizer);
}

void RunConfigBinding::applyTo(RunConfig& config) const {
  config.episode.lidar = sensor_ == "lidar";
  setControllerView(config);  // after the sensor and the camera's keys were set
}

std::string plannerKeyPrefix(const std::string& planner) {
  std::string key;
  for (char ch : planner) {
    const auto u = static_cast<unsigned char>(ch);
    key += std::isalnum(u) ? static_cast<char>(std::tolower(u)) : '_';
  }
  return key;
}

}  // namespace hitmap::navigation
