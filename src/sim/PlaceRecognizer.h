#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Rng.h"

namespace hitmap::sim {

// Simulated place recognition (DESIGN 5.2), an oracle on true poses: a query returns a loop candidate
// when the robot's true position lies within radius_m of the keyframe of an older submap. Submaps whose
// id is within exclude_recent of the current one (current - exclude_recent < id, the current included)
// are never candidates. The relative pose T_K_B comes with Gaussian noise (x, y: xy_noise_m; yaw:
// yaw_noise_rad). Walls are ignored on purpose: appearance-based recognition fires through thin and low
// walls, and the robot's loop validation has to cope with that.
//
// Life cycle: created with a seed; addKeyframe() when a submap is started; query() once per frame.
class PlaceRecognizer {
 public:
  struct Params {
    double radius_m = 5.0;      // authors' value
    int exclude_recent = 2;     // the last k submap ids (the current one included) are never candidates
    double xy_noise_m = 0.0;    // stddev of the measured relative translation, per axis
    double yaw_noise_rad = 0.0; // stddev of the measured relative heading
  };

  struct Candidate {
    int submap_id = -1;
    Pose2 T_K_B;              // measured pose of the robot in the keyframe frame (true + noise)
    double distance_m = 0.0;  // true distance between the keyframe and the robot
  };

  // Throws hitmap::Error naming an invalid parameter.
  PlaceRecognizer(const Params& params, std::uint64_t seed);

  const Params& params() const { return params_; }
  std::size_t keyframeCount() const { return keyframes_.size(); }
  // A submap may have several keyframes; each is a candidate on its own.
  void addKeyframe(int submap_id, const Pose2& T_W_K);
  // Forgets the keyframes of a submap (its map retired it); unknown ids are ignored.
  void removeKeyframes(int submap_id);
  // The nearest eligible keyframe within radius_m (ties: the one added first), or nothing.
  std::optional<Candidate> query(int current_submap_id, const Pose2& T_W_B);

 private:
  struct Keyframe {
    int submap_id;
    Pose2 T_W_K;
  };

  Params params_;
  Rng rng_;
  std::vector<Keyframe> keyframes_;
};

}  // namespace hitmap::sim
