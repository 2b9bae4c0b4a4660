#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hitmap/io/ParamTable.h"
#include "hitmap/planners/ExplorationPlanner.h"
#include "hitmap/planners/common/MotionWatch.h"
#include "hitmap/planners/hitmap/ObstacleMemory.h"

namespace hitmap::planners {

// HiTMap's two planning modes (the paper's III.F, DESIGN 5.7), on the local-area graph:
// - backtrace: when a node the robot can reach lies within goal_radius_m of the goal, A* to it, then the goal;
// - explore: otherwise the reachable frontier node F minimising U(F) = W_d * dist(F, goal) + W_l * dist(F_last, F)
//   (F_last: the frontier chosen last; the W_l term is 0 before the first), and A* to it.
// The searches start from every node within start_radius_m that the robot reaches in a straight line on the local
// map, each at its distance (LocalArea::shortestPath with several starts); a robot inside an inflated margin steps
// out to the nearest free cell first. Frontier nodes nearer than min_frontier_distance_m are skipped, except the
// one being driven to. No node or no frontier reachable: an empty plan (the robot turns on the spot).
// Where it differs from the paper: the A* runs over the merged local area (current submap and its neighbours
// within the local area's hops) rather than over the topology first and the local area second; with hops large
// enough to hold the explored submaps the two give the same path. The paper does not say what becomes of a
// frontier the robot cannot clear; here it is given up (Params: arrived, blocked, stalled, or cut at hidden space),
// and a frontier that drops out of the graph for a few frames is still driven to (hold_frames). Without these the
// robot shuttles between frontiers in the bug trap and at the rooms' doors (issue 5 notes).
// dist(F, goal) is the paper's Euclidean distance (goal_distance = "euclidean") or, with "known_walls", the length
// of the shortest path from the goal to F around the walls seen so far, unknown space counting as free
// (ObstacleMemory: a coarse grid of seen obstacles in the odometry frame; issue 5). Where no such path exists
// for any candidate (the seen walls enclose the goal), the Euclidean distance ranks them.
class HiTMapPlanner : public ExplorationPlanner {
 public:
  struct Params {
    double w_d = 0.8;              // paper
    double w_l = 0.2;              // paper
    double goal_radius_m = 0.45;   // a node this close to the goal makes it known (about one lattice diagonal)
    double start_radius_m = 0.6;   // how far the robot's node may be
    // Frontier nodes nearer than this are not candidates: the cells around and under the robot stay unknown to a
    // forward camera that sees nothing nearer than 0.4 m, so a frontier there never clears by going to it.
    double min_frontier_distance_m = 1.0;
    // A frontier the robot cannot get to - the controller blocked for blocked_frames frames in a row, or it stopped
    // where the plan was cut at hidden space - is given up: no frontier node within give_up_radius_m of it is
    // chosen again in this episode.
    int blocked_frames = 6;
    double give_up_radius_m = 0.6;
    // The chosen frontier is kept as a candidate while the robot drives to it, however near (min_frontier_distance_m
    // applies to the others), and given up once the robot is within arrive_radius_m of it: what the robot could
    // see there it has seen. A flag that remains (or comes back) is unknown space the robot cannot clear from there,
    // often cells the rolling window forgot when the robot drove away: chasing them makes the robot shuttle
    // between two such places for ever.
    double arrive_radius_m = 0.5;
    // The chosen frontier is also given up when the robot stays within 0.3 m of one spot for stall_frames frames
    // while exploring; a backtrace that stalls so pauses for stall_frames frames (the robot explores meanwhile) (the controller turning back and forth at a door jamb, Following and Blocked by turns).
    int stall_frames = 20;
    // When the chosen frontier drops out of the reachable graph, the last path is kept for up to hold_frames frames
    // (the controller still checks every arc on the local map).
    int hold_frames = 10;
    // dist(F, goal): "euclidean" (paper) or "known_walls" (around the walls seen so far, ObstacleMemory).
    std::string goal_distance = "euclidean";
    double known_walls_cell_m = 0.3;        // ObstacleMemory's coarse cell
    double known_walls_min_fraction = 0.5;  // ... of its side a line of obstacle cells must cover to block it
  };

  explicit HiTMapPlanner(const Params& params);
  std::string name() const override { return "hitmap"; }
  Plan step(const PlannerInput& input) override;
  void clear() override {
    last_frontier_.reset();
    given_up_.clear();
    blocked_ = 0;
    watch_ = MotionWatch();
    last_path_.clear();
    held_ = 0;
    backtrace_watch_ = MotionWatch();
    backtracing_ = false;
    backtrace_pause_ = 0;
    walls_.clear();
  }
  std::size_t memoryBytes() const override { return known_walls_ ? walls_.memoryBytes() : 0; }
  PlannerTimes lastTimes() const override { return times_; }
  const std::vector<Vec2>& givenUp() const { return given_up_; }
  const ObstacleMemory& knownWalls() const { return walls_; }

 private:
  Params params_;
  std::optional<Vec2> last_frontier_;
  std::vector<Vec2> given_up_;
  int blocked_ = 0;
  MotionWatch watch_;  // restarted when the robot moves or a frontier is given up
  std::vector<Vec2> last_path_;  // the last exploration path, for hold_frames
  int held_ = 0;
  MotionWatch backtrace_watch_;  // stalls while backtracing
  bool backtracing_ = false;     // the last plan was a backtrace
  int backtrace_pause_ = 0;      // frames left without backtrace after a stall
  bool known_walls_ = false;     // goal_distance == "known_walls"
  ObstacleMemory walls_;
  PlannerTimes times_;
  std::vector<std::uint32_t> candidates_;  // scratch: this frame's frontier candidates
  std::vector<Vec2> candidate_points_;
  std::vector<double> goal_distances_;
};

void bindParams(io::ParamTable& table, const std::string& prefix, HiTMapPlanner::Params& p);

}  // namespace hitmap::planners
