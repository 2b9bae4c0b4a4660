#include "hitmap/sim/Episode.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "hitmap/common/Error.h"
#include "hitmap/common/Rng.h"
#include "hitmap/world/HeightFieldRayCaster.h"

namespace hitmap::sim {

const char* terminationName(Termination t) {
  switch (t) {
    case Termination::Goal: return "goal";
    case Termination::Collision: return "collision";
    case Termination::Timeout: return "timeout";
    case Termination::Stuck: return "stuck";
    case Termination::GaveUp: return "gave_up";
  }
  return "unknown";
}

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw Error("episode: " + what);
}

// The loop of runEpisode() without the reversal count (filled in from the trajectory afterwards).
EpisodeResult runLoop(const world::World& world, const Pose2& start_W, const std::vector<Vec2>& goals_W,
                      Agent& agent, const EpisodeParams& p);

}  // namespace

int headingReversals(const std::vector<Pose2>& path) {
  constexpr double kSampleM = 0.1;
  constexpr int kChord = 5;    // 0.5 m
  constexpr int kCompare = 10;  // 1.0 m, also the skip after a reversal
  const double cos_limit = std::cos(120.0 * M_PI / 180.0);
  // Positions without repeats (turning on the spot) and their arc lengths.
  std::vector<Vec2> points;
  std::vector<double> arc;
  for (const Pose2& pose : path) {
    const Vec2 q = pose.translation();
    if (!points.empty() && (q - points.back()).norm() <= 1e-12) continue;
    arc.push_back(points.empty() ? 0.0 : arc.back() + (q - points.back()).norm());
    points.push_back(q);
  }
  if (points.size() < 2) return 0;
  // Samples every kSampleM of arc length (index math on integers so the 0.5 / 1.0 m offsets are exact).
  std::vector<Vec2> samples;
  std::size_t seg = 0;
  for (int k = 0;; ++k) {
    const double s = k * kSampleM;
    if (s > arc.back() + 1e-9) break;
    while (seg + 2 < points.size() && arc[seg + 1] < s) ++seg;
    const double len = arc[seg + 1] - arc[seg];
    const double t = len > 0.0 ? std::clamp((s - arc[seg]) / len, 0.0, 1.0) : 0.0;
    samples.push_back(points[seg] + t * (points[seg + 1] - points[seg]));
  }
  const int n = static_cast<int>(samples.size());
  auto direction = [&](int k, Vec2& d) {
    d = samples[static_cast<std::size_t>(k + kChord)] - samples[static_cast<std::size_t>(k)];
    const double len = d.norm();
    if (len < 1e-6) return false;  // the chord's ends meet (the tip of a U-turn): no direction
    d /= len;
    return true;
  };
  int count = 0;
  for (int k = 0; k + kCompare + kChord < n;) {
    Vec2 a, b;
    if (direction(k, a) && direction(k + kCompare, b) && a.dot(b) < cos_limit) {
      ++count;
      k += kCompare;
    } else {
      ++k;
    }
  }
  return count;
}

EpisodeResult runEpisode(const world::World& world, const Pose2& start_W, const Vec2& goal_W, Agent& agent,
                         const EpisodeParams& p) {
  return runEpisode(world, start_W, std::vector<Vec2>{goal_W}, agent, p);
}

EpisodeResult runEpisode(const world::World& world, const Pose2& start_W, const std::vector<Vec2>& goals_W,
                         Agent& agent, const EpisodeParams& p) {
  require(!goals_W.empty(), "an episode needs a goal");
  EpisodeResult r = runLoop(world, start_W, goals_W, agent, p);
  r.heading_reversals = headingReversals(r.trajectory);
  return r;
}

namespace {

EpisodeResult runLoop(const world::World& world, const Pose2& start_W, const std::vector<Vec2>& goals_W,
                      Agent& agent, const EpisodeParams& p) {
  require(std::isfinite(p.frame_period_s) && p.frame_period_s > 0.0, "frame_period_s must be finite and > 0");
  require(p.max_frames >= 1, "max_frames must be >= 1");
  require(std::isfinite(p.goal_tolerance_m) && p.goal_tolerance_m > 0.0, "goal_tolerance_m must be finite and > 0");
  require(std::isfinite(p.stuck_window_s) && p.stuck_window_s > 0.0, "stuck_window_s must be finite and > 0");
  require(std::isfinite(p.stuck_radius_m) && p.stuck_radius_m >= 0.0, "stuck_radius_m must be finite and >= 0");
  for (const Vec2& g : goals_W)
    require(g.allFinite() && std::isfinite(world.groundHeight(g.x(), g.y())),
            std::string(&g == &goals_W.back() ? "goal" : "waypoint") + " (" + std::to_string(g.x()) + ", " +
                std::to_string(g.y()) + ") is off the map or over a void cell");

  DiffDriveRobot robot(world, start_W, p.robot);  // refuses a start in collision, naming the world
  const world::HeightFieldRayCaster caster(world);
  std::unique_ptr<DepthCamera> camera;
  std::unique_ptr<Lidar> lidar;
  if (p.lidar)
    lidar = std::make_unique<Lidar>(caster, p.lidar_params);
  else
    camera = std::make_unique<DepthCamera>(caster, p.camera);
  Rng sensor_rng(Rng::derive(p.seed, 1));
  OdometryDrift odometry(p.drift, Rng::derive(p.seed, 2), start_W);
  PlaceRecognizer recognizer(p.recognizer, Rng::derive(p.seed, 3));

  EpisodeResult r;
  r.trajectory.push_back(start_W);
  SensorFrame frame;
  // Goal in O: O is W at the start (the drift starts from the true start pose). Waypoints come first, in order.
  std::size_t target = 0;
  Vec2 spot = start_W.translation();  // where the robot was when the stuck window began
  double spot_time = 0.0;
  int last_sign = 0;
  for (int f = 0;; ++f) {
    const Pose2 T_W_B = robot.pose();
    r.frames = f;
    r.time_s = f * p.frame_period_s;
    while (target + 1 < goals_W.size() && (T_W_B.translation() - goals_W[target]).norm() <= p.goal_tolerance_m) {
      r.waypoint_frames.push_back(f);
      ++target;
    }
    const double distance = (T_W_B.translation() - goals_W[target]).norm();
    r.final_distance_m = distance;
    if (distance <= p.goal_tolerance_m) {
      r.termination = Termination::Goal;
      return r;
    }
    if (f >= p.max_frames) {
      r.termination = Termination::Timeout;
      return r;
    }
    if ((T_W_B.translation() - spot).norm() > p.stuck_radius_m) {
      spot = T_W_B.translation();
      spot_time = r.time_s;
    } else if (r.time_s - spot_time > p.stuck_window_s) {
      r.termination = Termination::Stuck;
      return r;
    }

    if (lidar)
      lidar->capture(T_W_B, sensor_rng, frame);
    else
      camera->capture(T_W_B, sensor_rng, frame);
    AgentInput in;
    in.frame = static_cast<std::uint32_t>(f);
    in.time_s = r.time_s;
    in.cloud_S = &frame.cloud;
    in.T_O_B = odometry.estimate();
    in.T_O_S = (in.T_O_B * T_W_B.inverse()).toIso3(0.0) * frame.T_W_S;
    in.base_z_O = world.groundHeight(T_W_B.x, T_W_B.y);
    in.goal_O = goals_W[target];
    if (p.place_recognition && agent.currentSubmap() >= 0) in.loop_candidate = recognizer.query(agent.currentSubmap(), T_W_B);
    const AgentCommand cmd = agent.step(in);
    if (agent.startedSubmap()) recognizer.addKeyframe(agent.currentSubmap(), T_W_B);
    for (int id : agent.retiredSubmaps()) recognizer.removeKeyframes(id);
    if (cmd.give_up) {
      r.termination = Termination::GaveUp;
      return r;
    }
    require(std::isfinite(cmd.v_mps) && std::isfinite(cmd.w_rps), "the agent commanded a non-finite velocity");
    const int sign = cmd.v_mps > 1e-6 ? 1 : cmd.v_mps < -1e-6 ? -1 : 0;
    if (sign != 0) {
      if (last_sign != 0 && sign != last_sign) ++r.reversals;
      last_sign = sign;
    }
    const DiffDriveRobot::MoveResult m = robot.move(cmd.v_mps, cmd.w_rps, p.frame_period_s);
    odometry.update(m.delta);
    r.path_length_m += m.distance_m;
    r.move_lengths_m.push_back(m.distance_m);
    r.trajectory.push_back(robot.pose());
    if (m.collided) {
      r.frames = f + 1;
      r.time_s = r.frames * p.frame_period_s;
      r.final_distance_m = (robot.pose().translation() - goals_W[target]).norm();
      r.termination = Termination::Collision;
      return r;
    }
  }
}

}  // namespace

}  // namespace hitmap::sim
