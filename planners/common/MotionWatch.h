#pragma once

#include "hitmap/common/Types.h"

namespace hitmap::planners {

// Watches a robot following a path: stalled() once it has stayed within radius_m of one spot for more than
// max_frames frames (turning back and forth where the controller cuts the path at unknown space, say).
class MotionWatch {
 public:
  void reset(const Vec2& robot_O) {
    spot_O_ = robot_O;
    frames_ = 0;
  }
  bool stalled(const Vec2& robot_O, double radius_m, int max_frames) {
    if ((robot_O - spot_O_).norm() > radius_m) reset(robot_O);
    return ++frames_ > max_frames;
  }
  int frames() const { return frames_; }  // counted at this spot (1: the first since a reset or a move)

 private:
  Vec2 spot_O_ = Vec2::Zero();
  int frames_ = 0;
};

}  // namespace hitmap::planners
