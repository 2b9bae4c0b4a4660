#pragma once

#include <cmath>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Types.h"
#include "hitmap/map/OccupancyGrid.h"
#include "hitmap/planners/controller/LocalController.h"

namespace hitmap::planners {

// The local controller every planner shares (DESIGN 5.7): pure pursuit along a waypoint polyline in the
// odometry frame O, with the commanded arc checked against the local map before it is sent.
//
// Safety against what the map does not show: the path is first cut where, farther than near_radius_m from the
// robot, it enters a cell inside the window that is not cautious-free (map::FreeMask::Cautious: within the
// robot radius plus a cell of hidden space, where a drop may hide; the camera's blind zone near the robot is not
// hidden, see map::OccupancyGrid). A planner may thus plan optimistically through unknown space; the robot
// drives only as far as the map shows room for its disc. Nearer than near_radius_m (default 0) only the strict
// mask applies. Parts of the path outside the window are not cut (the map cannot judge them; the robot never
// gets there without the window following it).
//
// Each call: the lookahead point is the first point of the path, from the point nearest to the robot on, that
// lies lookahead_m away (else the path's end). With heading error alpha to it, |alpha| > rotate_in_place_rad
// turns on the spot (w = clamp(turn_gain alpha)) unless a nearer point (below) is within that angle and free to
// drive to (a path bending within the lookahead), or, with seek_free_heading, the straight arc at half speed
// facing the point is not free or ends no nearer (then the rules for no free arc below decide: turning to face the
// path and away to a free heading again rocked the robot for good); otherwise v = max_linear_mps (slowed to reach
// the goal within one slow_down_s), w = v * curvature (2 y / d^2 of the point in the body frame), both within the
// limits (w clamped scales v down to keep the arc). The arc is then checked: the robot's centre at every
// check_step_m along v * horizon_s must stay on free cells (strict within near_radius_m, cautious beyond);
// if it does not, v is halved up to three times. If no
// speed is free, the same is tried towards the point at half and a quarter of the lookahead (a path that bends
// round a door jamb: the far lookahead point cuts the corner). Then arcs at half speed over nine turn rates are
// tried, the free one ending nearest the lookahead point taken when it ends nearer than the robot stands (a
// narrow passage the pursuit arcs clip). With seek_free_heading, next the straight arc at that speed is driven if it
// is free and ends nearer at all; else the robot turns on the spot (status Blocked) to the nearest of 36 headings
// from which it would be: a robot that stopped at a narrow door's margin, a centimetre from the margin cell ahead,
// may have to face across the door to leave its cell, and those headings depend on where it stands, not on its
// heading, so the turn keeps its sense. Failing that (or without the rule) the robot turns on the spot towards the
// nearest of the points tried at blocked_turn_rps (slowly: a disc turning in place cannot collide; the sensor looks
// around, and a heading between the near and the far point may free an arc) and the status says Blocked, for the
// planner to re-plan.
// With keep_body_off_obstacles every judged point must also keep the robot's disc off the obstacle cells' squares
// (the mask alone misses a corner, Params::body_radius_m).
// The robot's own cell is judged on the strict mask alone, by the arcs and by the cut: the disc covers what it
// covers there already, and a hidden cell beside a robot standing still (in the camera's blind zone it stays hidden)
// would otherwise cut every path at the robot.
// When the robot's own cell is not strictly free, or its disc overlaps an obstacle cell (it stopped inside the
// inflated margin of an obstacle, or the map changed around it), the arc's first start_free_radius_m are not
// checked, so that it can move out instead of being stranded; on free space every point is checked.
//
// Three rules for unseen space (README section Navigation):
// - leave_hidden_margin (on by default since stop 25): when the robot's cell is strictly but not cautiously free (a
//   hidden cell turned up beside it after it arrived), its first start_free_radius_m are checked against the strict
//   mask only, the arc must end cautious-free, and the path is not cut within them. Without it such a robot's path
//   is cut at the robot, which reports Reached there; a planner that plans the same path again stands for good
//   (`frontier` in a `rooms` door whose jambs turned hidden, HiddenMarginTest).
// - keep_disc_off_unknown (off: with both rules on, 4 of the 176 conformance runs failed at stop 22, and with it
//   `frontier` ends `stuck` in slopes and in bug-trap and rooms layouts 2 at stop 25): the arc may not bring the disc
//   (map.robot_radius_m over cell centres, or body_radius_m over cell squares) over an Unknown cell that it does not
//   cover where the robot stands, gaps of at most three cells in the floor hits excepted. The cautious mask ignores
//   Unknown cells no ray looked over, and a wall end beside the camera's field of view is such a cell until seen: a
//   robot turning into a door past it hit the jamb (bug trap, goal box door).
// - look_before_unknown (off: it removes those collisions, but turns the view planners' runs elsewhere, README): before
//   anything is driven, when the disc along the next look_path_m of the path would cover Unknown cells (holes
//   excepted) that it does not cover now, lying outside the sensor's view about the heading and no nearer than the
//   sensor's near limit, the robot turns on the spot towards the first such cell, to a tenth of a radian inside the
//   view: the camera then sees the wall end before the robot turns into the door past it. Cells nearer than the
//   near limit are left to the rules above (turning would not show them).
//
// Life cycle: stateless apart from Params; compute() once per frame.
class PurePursuitController : public LocalController {
 public:
  struct Params {
    double max_linear_mps = 0.26;  // DESIGN 5.2 robot limits
    double max_angular_rps = 1.8;
    double lookahead_m = 0.5;
    double goal_tolerance_m = 0.15;
    double rotate_in_place_rad = 0.8;
    double turn_gain = 2.0;          // w = turn_gain * alpha when turning on the spot
    double slow_down_s = 1.0;        // v <= distance to the goal / slow_down_s
    double horizon_s = 1.0;          // the commanded arc is checked this far ahead
    double check_step_m = 0.05;
    double start_free_radius_m = 0.15;
    double near_radius_m = 0.0;      // the strict mask applies nearer than this; the cautious one beyond
    double blocked_turn_rps = 0.5;   // the least turn rate when blocked (to look around)
    // true: with no arc free, a straight arc at half speed that ends nearer the lookahead point is driven, else the
    // robot turns to the heading nearest its own from which one would (class comment; false: the slow blocked turn
    // alone, the behaviour before stop 27).
    bool seek_free_heading = true;
    bool cautious = true;            // false: the strict mask everywhere (no cut at unknown space)
    // true: a robot inside the hidden cells' margin may leave it (class comment; false: the behaviour before stop 25).
    bool leave_hidden_margin = true;
    // true: the disc along the arc covers no Unknown cell it does not cover where the robot stands (class comment).
    bool keep_disc_off_unknown = false;
    // The robot's body, a disc, for the two square tests (0: none; `hitmap navigate` sets the robot's radius). The
    // masks test cell centres: a cell diagonal to an obstacle cell's corner passes (on 0.1 m cells with 0.27 m,
    // centres 0.283 m apart) where a 0.2 m disc still reaches 0.06 m into the obstacle's square (the bug trap's door
    // jamb). With body_radius_m > 0, keep_disc_off_unknown also counts an Unknown cell whose square the body
    // overlaps, and:
    double body_radius_m = 0.0;
    // true: wherever the arc is judged, the body also overlaps no NonTraversable cell's square. Off by default: the
    // planners' paths are planned on the centre masks, and a controller that refuses what they plan ends in
    // deadlocks at door jambs (a rooms episode `stuck`, StallRuleTest's).
    bool keep_body_off_obstacles = false;
    // true: when the disc along the next look_path_m of the path would cover Unknown cells it does not cover now,
    // lying outside the sensor's view (view_half_angle_rad about the heading) and no nearer than view_min_range_m,
    // the robot first turns on the spot towards them (class comment). The view is the sensor's: `hitmap navigate`
    // sets it from the camera (a half angle of pi, a sensor that sees all round, leaves the rule nothing to do).
    bool look_before_unknown = false;
    double look_path_m = 0.8;
    double view_half_angle_rad = M_PI;
    double view_min_range_m = 0.0;
  };

  // Throws hitmap::Error naming the first invalid parameter.
  explicit PurePursuitController(const Params& params);

  const Params& params() const { return params_; }

  Command compute(const Pose2& T_O_B, const std::vector<Vec2>& path_O, const map::OccupancyGrid& map) const override;

  // True when the robot's centre stays on free cells along the arc (v, w) for duration_s from T_O_B (see the
  // class comment for a start inside the inflated margin).
  bool arcIsFree(const Pose2& T_O_B, double v_mps, double w_rps, double duration_s, const map::OccupancyGrid& map) const;

  // True when the disc at p_O covers an Unknown cell that the disc at from_O does not cover (holes excepted, class
  // comment), or p_O lies outside the window. Covered: the cell's centre within map.robot_radius_m, or, with
  // body_radius_m > 0, its square nearer than body_radius_m (what the centres miss at a cell's corner).
  static bool sweepsUnknown(const map::OccupancyGrid& map, const Vec2& from_O, const Vec2& p_O,
                            double body_radius_m = 0.0);

  // The bearing from `yaw` (signed) of the first Unknown cell that the disc along path_O's next look_path_m, from
  // the point nearest to `robot` on, covers and does not cover at `robot` (holes excepted, as sweepsUnknown), lying
  // outside view_half_angle_rad and at least view_min_range_m from the robot; 0 when there is none.
  double unseenAlongPath(const Vec2& robot, double yaw, const std::vector<Vec2>& path_O,
                         const map::OccupancyGrid& map) const;

  // True when the disc of radius_m at p_O comes nearer than radius_m to the square of a NonTraversable cell of the
  // window (cells off the window are not looked at).
  static bool discOverlapsObstacle(const map::OccupancyGrid& map, const Vec2& p_O, double radius_m);

  // The walk cutAtUnknown makes along one segment a-b: n = ceil(|b - a| / half a cell) points a + (b - a) k / n,
  // k = 1 .. n; returns the first k whose point is judged and not cautious-free, 0 when none is (samples: n).
  // Judged: inside the window, farther than unjudged_m from `robot`, and not in the robot's own cell. For planners
  // that must know whether the controller would cut a straight segment from the robot.
  static int firstCut(const map::OccupancyGrid& map, const Vec2& robot, double unjudged_m, const Vec2& a, const Vec2& b,
                      int* samples = nullptr);

  // The path from its start up to where it first enters a cell, inside the window and farther than near_radius_m
  // from `robot`, that is not cautious-free (the last point kept lies on a cautious-free cell); the whole path when
  // it never does. Sets *cut when it cut.
  std::vector<Vec2> cutAtUnknown(const Vec2& robot, const std::vector<Vec2>& path_O, const map::OccupancyGrid& map,
                                 bool* cut = nullptr) const;

 private:
  Params params_;
};

// The pose reached after driving (v, w) for t seconds from `from` (exact arc).
Pose2 driveArc(const Pose2& from, double v_mps, double w_rps, double t_s);

}  // namespace hitmap::planners
