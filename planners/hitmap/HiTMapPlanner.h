#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hitmap/io/ParamTable.h"
#include "hitmap/planners/ExplorationPlanner.h"
#include "hitmap/planners/common/GridSearch.h"
#include "hitmap/planners/common/MotionWatch.h"
#include "hitmap/planners/hitmap/AvoidedPlaces.h"
#include "hitmap/planners/hitmap/ObstacleMemory.h"

namespace hitmap::planners {

// HiTMap's two planning modes (the paper's III.F, DESIGN 5.7), on the local-area graph:
// - backtrace: when a node the robot can reach lies within goal_radius_m of the goal, A* to it, then the goal;
// - explore: otherwise the reachable frontier node F minimising U(F) = W_d * dist(F, goal) + W_l * dist(F_last, F)
//   (F_last: the frontier chosen last; the W_l term is 0 before the first), and A* to it.
// The searches start from every node within start_radius_m that the robot reaches in a straight line on the local
// map, each at its distance (LocalArea::shortestPath with several starts); a robot inside an inflated margin steps
// out to the nearest free cell first. Frontier nodes nearer than min_frontier_distance_m are skipped, except the
// one being driven to. The candidates are tried in the order of U until one has a way (a far frontier's route may
// have no exit from the local area this frame). No node or no frontier reachable: an empty plan (the robot turns on
// the spot). Before the first frontier is chosen the robot turns once on the spot (Params::initial_turn_rad).
// Two levels, as the paper's: the local area (current submap, its topological neighbours, the submaps in the
// local map's window, the live roadmap) is searched from the robot's nodes in full; a target beyond it (the goal
// near a vertex of a far submap, a frozen frontier vertex there) is reached through the ComponentGraph - the
// route over the components of the frozen submaps - by driving to the local area's exit that route leaves by,
// re-planned every frame as the local area moves along. The work per frame is bounded by the local area and
// the number of components, never by the explored area's vertices. The paper does not say what becomes of a
// frontier the robot cannot clear; here it is given up (Params: arrived, blocked, stalled, or cut at hidden space),
// and a frontier that drops out of the graph for a few frames is still driven to (hold_frames). Without these the
// robot shuttles between frontiers in the bug trap and at the rooms' doors (issue 5 notes). Whatever the mode, a
// path the robot stalls on leaves its next metre out of the searches for a while (Params::avoid_frames).
// dist(F, goal) is the paper's Euclidean distance (goal_distance = "euclidean") or, with "known_walls", the length
// of the shortest path from the goal to F around the walls seen so far, unknown space counting as free
// (ObstacleMemory: a coarse grid of seen obstacles in the odometry frame; issue 5). Where no such path exists
// for any candidate (the seen walls enclose the goal), the Euclidean distance ranks them.
class HiTMapPlanner : public ExplorationPlanner {
 public:
  // A frozen vertex beyond the local area, reached through the component graph.
  struct FarTarget {
    std::uint32_t component = 0xffffffffu;
    std::uint32_t index = 0;  // the vertex in its submap
    Vec2 position_O = Vec2::Zero();
  };

  struct Params {
    double w_d = 0.8;              // paper
    double w_l = 0.2;              // paper
    // Not the paper's: a third term W_r * (path length from the robot to F); with goal_distance = known_walls and
    // W_d = W_r = 1 the first two terms estimate the whole way to the goal through F (README: "The bug trap").
    double w_r = 0.0;
    double goal_radius_m = 0.45;   // a node this close to the goal makes it known (about one lattice diagonal)
    double start_radius_m = 0.6;   // how far the robot's node may be (twice that when no node is this near)
    // A start node whose straight segment from the robot is free only on the optimistic mask (it crosses cells the
    // cautious mask hides) costs this much more: the controller would cut that path at the robot.
    double hidden_start_penalty_m = 1.0;
    // Frontier nodes nearer than this are not candidates: the cells around and under the robot stay unknown to a
    // forward camera that sees nothing nearer than 0.4 m, so a frontier there never clears by going to it.
    double min_frontier_distance_m = 1.0;
    // A frontier the robot cannot get to - the controller blocked for blocked_frames frames in a row, or it stopped
    // where the plan was cut at hidden space - is given up: no frontier node within give_up_radius_m of it is
    // chosen again, until no candidate is left (then the given-up ones are tried again: the map may have changed
    // where each was given up).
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
    // Whatever the plan, a robot that stays within 0.3 m of one spot for stall_frames frames while following it
    // leaves the plan's next avoid_ahead_m (its waypoints, and every local-area node within avoid_radius_m of
    // them) out of the searches for avoid_frames frames (0: never), so that the next path goes round: stalls
    // the rules above do not name - a corner the controller turns Blocked and Following by turns, hidden cells
    // nearer than the camera sees, an old lap's vertex off the current map, a route's exit into a submap left
    // out of the local area - would otherwise get the same path frame after frame (the soak's stalls). Every
    // path given while the robot stood counts; the start nodes are never left out (the robot is there already).
    int avoid_frames = 100;
    double avoid_ahead_m = 1.0;
    double avoid_radius_m = 0.2;
    // A route to a target beyond the local area leaves by an exit into the next submap, which the local area's
    // cap may leave out (filled by the laps of a patrol): that submap is pinned (LocalArea::build) for the next
    // pin_frames frames, so that the robot at the exit finds the route going on.
    int pin_frames = 20;
    // When the chosen frontier drops out of the reachable graph, the last path is kept for up to hold_frames frames
    // (the controller still checks every arc on the local map).
    int hold_frames = 10;
    // When the controller cut the path at hidden cells right beside the robot, it first turns on the spot (an empty
    // plan) for up to look_frames frames to see them, then gives the frontier up - at once where the cut lies at
    // looked-over cells (a drop's edge: what hides them is the drop, and turning does not show them; along the slopes
    // plateau's cliff edge the robot looked 16 frames at each frontier there, 701 frames to the goal instead of 399).
    int look_frames = 8;
    bool look_at_drop_edges = false;  // true: look there too (the behaviour before stop 29)
    // Not the paper's: before its first choice of a frontier the robot turns on the spot (empty plans) until its
    // heading has turned this much in all (0: off), or a frame in which it did not turn; a goal known meanwhile
    // (backtrace) ends the turn, and a first frame whose points lie all round the robot (a lidar) skips it. A
    // forward camera sees only its field of view: the frontiers beside and behind the start would otherwise be
    // cleared one drive at a time (in the bug trap's pocket the robot crossed the pocket twice before it left).
    // One turn is 2 pi.
    double initial_turn_rad = 2.0 * M_PI;
    // Before that: when the cut lies right beside the robot, the plans of the next detour_frames frames (0: off)
    // begin with a path over the local map's cells (cautious mask) to their first waypoint detour_m on. A frozen
    // roadmap edge through a door two cells wide on the current map clips a jamb's margin as the map draws it now,
    // and the controller cuts it there; looking does not change that, and each frontier given up meets the same
    // door. Only a plan cut beside the robot while detouring turns the robot to look.
    int detour_frames = 20;
    double detour_m = 1.0;
    // Not the paper's, a recovery as move_base has them: when the planner has had nothing to drive to for
    // retreat_after_frames frames in a row (one turn on the spot at the agent's 0.9 rad/s; 0: off), the robot
    // drives back the way it came, retreat_m along its own trail, and plans again from there (and goes further back
    // if it still finds nothing). The window moves with it, and what the roadmap lost where the robot stands (the
    // edge through a door beyond the window's edge) is in the searches again. Without it the robot turned on the
    // spot until the episode ended `stuck` (a room of `rooms` whose door lay just beyond the window), or for 78
    // frames until a frontier turned up (RetreatTest).
    int retreat_after_frames = 14;
    double retreat_m = 2.5;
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
    last_chosen_.reset();
    given_up_.clear();
    blocked_ = 0;
    watch_ = MotionWatch();
    last_path_.clear();
    pins_.clear();
    last_plan_.clear();
    progress_watch_ = MotionWatch();
    avoided_.clear();
    held_ = 0;
    backtrace_watch_ = MotionWatch();
    backtracing_ = false;
    backtrace_pause_ = 0;
    looked_ = 0;
    look_spot_ = Vec2::Zero();
    detour_until_ = 0;
    detoured_ = false;
    walls_.clear();
    initial_turned_rad_ = 0.0;
    initial_turn_done_ = false;
    initial_yaw_.reset();
    trail_.clear();
    retreat_.clear();
    nothing_frames_ = 0;
  }
  std::size_t memoryBytes() const override {
    return (known_walls_ ? walls_.memoryBytes() : 0) + (trail_.capacity() + retreat_.capacity()) * sizeof(Vec2);
  }
  PlannerTimes lastTimes() const override { return times_; }
  const std::vector<Vec2>& givenUp() const { return given_up_; }
  // The frontier being driven to (none right after it was given up) and F_last, the utility's last chosen one.
  const std::optional<Vec2>& drivingTo() const { return last_frontier_; }
  const std::optional<Vec2>& lastChosen() const { return last_chosen_; }
  const ObstacleMemory& knownWalls() const { return walls_; }
  const AvoidedPlaces& avoided() const { return avoided_; }

 private:
  Plan decide(const PlannerInput& input);  // step() less remembering the plan it returns
  // Params::retreat_after_frames: notes the robot's trail; replaces an empty plan of mode "none" by the way back
  // once there has been nothing to drive to for that long.
  void retreatIfStuck(const Vec2& robot, Plan& plan);
  bool initialTurn(const PlannerInput& in);  // Params::initial_turn_rad: counts the turn; true while not done
  struct Candidate {
    Vec2 position_O = Vec2::Zero();
    std::uint32_t node = 0;  // in the local area, or LocalArea::kNoNode for a far one
    FarTarget far;
    // The path length from the robot: the local area's Dijkstra cost; for a far one the component route's cost to
    // the component's centroid plus the straight line from there.
    double robot_cost = 0.0;
  };
  // The component graph searched from the components the robot reaches in the local area (cost_ set).
  void searchBeyond(const HiTMap& map, const topology::LocalArea& area);
  // Component c is reached and lies outside the local area.
  bool beyond(const HiTMap& map, const topology::LocalArea& area, std::uint32_t c) const;
  std::optional<FarTarget> farGoal(const HiTMap& map, const topology::LocalArea& area, const Vec2& goal_O) const;
  // The frontier vertices of component c not cleared.
  std::vector<FarTarget> farFrontiers(const HiTMap& map, std::uint32_t c) const;
  // The local-area node the route to target leaves by, the vertex across its edge and that vertex's submap (false:
  // no way).
  bool routeExit(const HiTMap& map, const topology::LocalArea& area, const FarTarget& target, std::uint32_t& exit,
                 Vec2& across_O, int& across_submap) const;
  void pin(int submap, std::uint32_t frame);  // Params::pin_frames
  // Params::detour_frames: replaces the path's start, up to its first waypoint detour_m on (or its last) that is
  // cautious-free, by a grid path on the cautious mask; false (path unchanged) when there is none.
  bool detourNearRobot(const map::OccupancyGrid& occupancy, std::vector<Vec2>& path);
  // The second pass's starts (decide()): adds to starts every node not a start yet (is_start) nor avoided (the
  // search mask, may be null) whose cell the robot reaches over the strictly free cells, at the grid distance, and
  // sets cells[n] to that cell (-1 elsewhere): the grid path from the robot to it is traced from grid_starts_ only
  // for the path that begins there. False when none is added.
  bool gridStarts(const map::OccupancyGrid& occupancy, const Vec2& robot,
                  const std::vector<topology::LocalAreaNode>& nodes, const std::vector<std::uint8_t>& is_start,
                  const std::vector<std::uint8_t>* avoid, std::vector<topology::LocalArea::Start>& starts,
                  std::vector<std::int64_t>& cells);

  Params params_;
  std::optional<Vec2> last_frontier_;  // the frontier being driven to (reset when it is given up)
  // F_last of the utility, the paper's "last chosen position": kept when that frontier is given up or reached, so
  // that the next choice stays near it instead of ranking by the goal distance alone.
  std::optional<Vec2> last_chosen_;
  std::vector<Vec2> given_up_;
  int blocked_ = 0;
  MotionWatch watch_;  // restarted when the robot moves or a frontier is given up
  std::vector<Vec2> last_path_;  // the last exploration path, for hold_frames
  int held_ = 0;
  MotionWatch backtrace_watch_;  // stalls while backtracing
  bool backtracing_ = false;     // the last plan was a backtrace
  int backtrace_pause_ = 0;      // frames left without backtrace after a stall
  int looked_ = 0;               // frames turned to look at look_spot_ (where a path was cut at the robot)
  std::uint32_t detour_until_ = 0;  // plans begin with a grid path while frame < detour_until_
  bool detoured_ = false;           // the last plan was given while detouring
  GridSearch detour_search_;
  GridSearch grid_starts_;  // the second pass's distance field, valid for the rest of decide()
  Vec2 look_spot_ = Vec2::Zero();
  // Params::initial_turn_rad: the heading's turn so far, done, and the last frame's heading.
  double initial_turned_rad_ = 0.0;
  bool initial_turn_done_ = false;
  std::optional<double> initial_yaw_;
  // Params::retreat_after_frames: the robot's positions every kTrailSpacingM (the newest last), the way back being
  // driven (empty when none), and the frames in a row with nothing to drive to.
  std::vector<Vec2> trail_;
  std::vector<Vec2> retreat_;
  int nothing_frames_ = 0;
  bool known_walls_ = false;     // goal_distance == "known_walls"
  ObstacleMemory walls_;
  PlannerTimes times_;
  // Scratch of one step: the local area's costs from the robot, the component graph's costs and parents, the
  // components' centroids in O, this frame's frontier candidates.
  std::vector<double> cost_;
  std::vector<double> component_cost_;
  std::vector<std::uint32_t> component_parent_;
  std::vector<std::uint8_t> in_area_;  // per component: its submap is in the local area
  std::vector<Vec2> centroids_O_;
  std::vector<Candidate> candidates_;
  std::vector<std::pair<double, std::uint32_t>> ranked_;     // (utility, candidate), best first
  std::vector<std::pair<double, std::uint32_t>> far_order_;  // (utility bound, component)
  std::vector<Vec2> last_plan_;  // the plan returned last, whatever its mode
  MotionWatch progress_watch_;   // stalls on any plan (avoid_frames)
  AvoidedPlaces avoided_;
  std::vector<std::uint8_t> avoid_mask_;  // per local-area node: in an avoided place
  std::vector<std::pair<int, std::uint32_t>> pins_;  // (submap a route beyond the local area led into, until frame)
  std::vector<int> pinned_ids_;
  std::vector<Vec2> candidate_points_;
  std::vector<double> goal_distances_;
};

void bindParams(io::ParamTable& table, const std::string& prefix, HiTMapPlanner::Params& p);

}  // namespace hitmap::planners
