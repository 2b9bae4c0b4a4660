#include "hitmap/sim/PlaceRecognizer.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hitmap/common/Error.h"

namespace hitmap::sim {

namespace {

void require(bool ok, const std::string& key, const std::string& what, double value) {
  if (!ok) throw Error("PlaceRecognizer: " + key + " " + what + ", got " + std::to_string(value));
}

bool finitePose(const Pose2& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw); }

}  // namespace

PlaceRecognizer::PlaceRecognizer(const Params& params, std::uint64_t seed) : params_(params), rng_(seed) {
  require(params.radius_m > 0.0 && std::isfinite(params.radius_m), "radius_m", "must be finite and positive",
          params.radius_m);
  require(params.exclude_recent >= 0, "exclude_recent", "must be >= 0", params.exclude_recent);
  require(params.xy_noise_m >= 0.0 && std::isfinite(params.xy_noise_m), "xy_noise_m", "must be finite and >= 0",
          params.xy_noise_m);
  require(params.yaw_noise_rad >= 0.0 && std::isfinite(params.yaw_noise_rad), "yaw_noise_rad",
          "must be finite and >= 0", params.yaw_noise_rad);
}

void PlaceRecognizer::addKeyframe(int submap_id, const Pose2& T_W_K) {
  if (!finitePose(T_W_K))
    throw Error("PlaceRecognizer: keyframe pose of submap " + std::to_string(submap_id) + " is not finite");
  keyframes_.push_back({submap_id, T_W_K});
}

void PlaceRecognizer::removeKeyframes(int submap_id) {
  keyframes_.erase(
      std::remove_if(keyframes_.begin(), keyframes_.end(), [&](const Keyframe& k) { return k.submap_id == submap_id; }),
      keyframes_.end());
}

std::optional<PlaceRecognizer::Candidate> PlaceRecognizer::query(int current_submap_id, const Pose2& T_W_B) {
  if (!finitePose(T_W_B)) throw Error("PlaceRecognizer: query pose is not finite");
  // In 64 bits so that extreme ids cannot overflow the eligibility bound.
  const long long newest_eligible = static_cast<long long>(current_submap_id) - params_.exclude_recent;
  const Keyframe* best = nullptr;
  double best_distance = params_.radius_m;
  for (const Keyframe& k : keyframes_) {
    if (k.submap_id > newest_eligible) continue;
    const double distance = std::hypot(T_W_B.x - k.T_W_K.x, T_W_B.y - k.T_W_K.y);
    if (distance < best_distance || (best == nullptr && distance == best_distance)) {
      best = &k;
      best_distance = distance;
    }
  }
  if (best == nullptr) return std::nullopt;
  Candidate c;
  c.submap_id = best->submap_id;
  c.distance_m = best_distance;
  c.T_K_B = best->T_W_K.inverse() * T_W_B;
  if (params_.xy_noise_m > 0.0) {
    c.T_K_B.x += rng_.gaussian(0.0, params_.xy_noise_m);
    c.T_K_B.y += rng_.gaussian(0.0, params_.xy_noise_m);
  }
  if (params_.yaw_noise_rad > 0.0) c.T_K_B.yaw = wrapAngle(c.T_K_B.yaw + rng_.gaussian(0.0, params_.yaw_noise_rad));
  return c;
}

}  // namespace hitmap::sim
