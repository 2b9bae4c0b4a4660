#pragma once

#include "hitmap/common/Pose2.h"
#include "hitmap/world/World.h"

namespace hitmap::sim {

// A differential-drive robot with a disc footprint moving in the ground-truth world (DESIGN 5.2).
//
// Life cycle: created at a start pose; move() is called once per control period with the commanded
// (v, w). Commands are clamped to the velocity limits and integrated exactly (constant twist arcs) in
// sub-steps no longer than max_substep_m; before each sub-step the footprint is checked against the
// world. A sub-step that would collide is not taken: the robot stops at the last free pose and the
// move reports the collision (an episode ends there as a failure). A start pose in collision is refused.
class DiffDriveRobot {
 public:
  struct Params {
    double radius_m = 0.2;           // disc footprint
    double max_linear_mps = 0.26;    // TurtleBot3-like limits
    double max_angular_rps = 1.8;
    double max_substep_m = 0.02;     // collision check spacing along the arc
    double max_substep_rad = 0.05;
  };

  struct MoveResult {
    Pose2 delta;        // motion actually done, in the body frame at the start of the move
    double distance_m = 0.0;
    bool collided = false;
  };

  DiffDriveRobot(const world::World& world, const Pose2& start, const Params& params);

  const Pose2& pose() const { return pose_; }
  const Params& params() const { return params_; }
  // True if the footprint at pose overlaps a blocked cell of the world.
  bool collidesAt(const Pose2& pose) const;

  MoveResult move(double v_mps, double w_rps, double dt_s);

 private:
  const world::World& world_;
  Params params_;
  Pose2 pose_;
};

}  // namespace hitmap::sim
