#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

namespace hitmap::map {

// One elevation cell as the local and the global elevation maps store it (DESIGN 5.3). count == 0 means
// unknown (height and variance are then meaningless); count is the number of points in the current
// estimate, restarted at 1 when a higher point replaces it.
struct HeightCell {
  float height = std::numeric_limits<float>::quiet_NaN();  // m, in the map's frame
  float variance = std::numeric_limits<float>::quiet_NaN();  // m^2
  std::uint32_t count = 0;
};

// What one point did to its cell.
enum class FusionOutcome : std::uint8_t {
  Initialized,  // the cell was unknown and took the point
  Fused,        // 1D Kalman update
  Replaced,     // far above the estimate: the point replaced it (a wall keeps its top)
  Rejected,     // far below the estimate: ignored (the floor seen past a wall's top, a low outlier)
};

// The constants of pointVariance() and fuseHeight(), prepared once from a map's Params (which hold the
// defaults and their sources, see LocalElevationMap::Params).
struct HeightFusionParams {
  float gate_sq = 0.0f;          // mahalanobis_threshold^2
  float min_variance_m2 = 0.0f;
  float max_variance_m2 = 0.0f;
  float noise_a_m = 0.0f;        // point sigma = a + b * range^2
  float noise_b_per_m = 0.0f;
};

// Height variance of a point at range_sq (squared distance from the sensor, m^2): sigma = a + b * range^2,
// clamped to [min, max]. NaN-safe: a NaN range gives max (never reached for filtered points).
inline float pointVariance(float range_sq, const HeightFusionParams& p) {
  const float sigma = p.noise_a_m + p.noise_b_per_m * range_sq;
  const float v = sigma * sigma;
  return v >= p.min_variance_m2 ? (v <= p.max_variance_m2 ? v : p.max_variance_m2) : p.min_variance_m2;
}

// Fuses one point (height z, variance v already clamped by pointVariance) into a cell, GEM-style:
// an unknown cell takes the point; otherwise the innovation d = z - h is gated by its Mahalanobis
// distance d / sqrt(var_cell + v) (GEM divides by the cell's sigma alone, which after a few points is the
// variance floor, so a single noisy point would pass for a wall; the innovation's sigma does not).
// Beyond the gate a higher point replaces the estimate and a lower one is ignored; inside it, a Kalman
// update, with the cell's variance kept >= min_variance_m2.
inline FusionOutcome fuseHeight(HeightCell& cell, float z, float v, const HeightFusionParams& p) {
  if (cell.count == 0) {
    cell.height = z;
    cell.variance = v;
    cell.count = 1;
    return FusionOutcome::Initialized;
  }
  const float d = z - cell.height;
  const float s = cell.variance + v;
  if (d * d > p.gate_sq * s) {
    if (d < 0.0f) return FusionOutcome::Rejected;
    cell.height = z;
    cell.variance = v;
    cell.count = 1;
    return FusionOutcome::Replaced;
  }
  const float k = cell.variance / s;  // Kalman gain
  cell.height += k * d;
  const float var = k * v;  // var_cell * v / (var_cell + v)
  cell.variance = var >= p.min_variance_m2 ? var : p.min_variance_m2;
  if (cell.count != std::numeric_limits<std::uint32_t>::max()) ++cell.count;
  return FusionOutcome::Fused;
}

}  // namespace hitmap::map
