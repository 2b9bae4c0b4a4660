#pragma once

#include <cstdint>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Rng.h"

namespace hitmap::sim {

// Wheel/ICP-like odometry that drifts (DESIGN 5.2). Each step's true body motion delta (T_B0_B1) is
// corrupted and composed onto the estimate T_O_B. With d = the step's translation length:
//   x, y of the delta  += N(0, trans_noise_per_m^2 * d)   (independently, in the body frame)
//   yaw of the delta   += N(0, rot_noise_per_m^2 * d) + yaw_bias_per_m * d
// Variances grow with the distance travelled, so the error does not depend on how the path is cut into
// steps: after N metres the translation error per axis has stddev trans_noise_per_m * sqrt(N) (without
// rotation noise) and a pure bias turns the heading by yaw_bias_per_m * N. The noise units are therefore
// m/sqrt(m) and rad/sqrt(m); the names keep the brief's per-metre wording. All zero (the default): the
// estimate is the exact composition of the true deltas and no random number is drawn.
//
// Life cycle: created at the start pose with a seed; update() once per step; reset() restarts it.
class OdometryDrift {
 public:
  struct Params {
    double trans_noise_per_m = 0.0;  // translation noise stddev per sqrt(metre)
    double rot_noise_per_m = 0.0;    // heading noise stddev (rad) per sqrt(metre)
    double yaw_bias_per_m = 0.0;     // systematic heading drift, rad per metre (signed)
  };

  // Throws hitmap::Error naming an invalid parameter.
  OdometryDrift(const Params& params, std::uint64_t seed, const Pose2& T_O_B_start = Pose2());

  const Params& params() const { return params_; }
  // Adds one step of true motion (in the body frame at the step's start); returns the new estimate T_O_B.
  const Pose2& update(const Pose2& true_delta_B);
  const Pose2& estimate() const { return T_O_B_; }
  double distance() const { return distance_m_; }
  void reset(const Pose2& T_O_B);

 private:
  Params params_;
  Rng rng_;
  Pose2 T_O_B_;
  double distance_m_ = 0.0;
};

}  // namespace hitmap::sim
