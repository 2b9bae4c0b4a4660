#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "hitmap/common/Types.h"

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

// Checks the fusion fields that LocalElevationMap::Params and GlobalElevationMap::Params share (height band,
// gate, variance clamps, noise model, vertical span) and returns the per-point constants. `require(ok, key, what, value)` is
// the caller's reporter, which throws hitmap::Error naming the map and the key.
template <typename MapParams, typename Require>
HeightFusionParams makeFusionParams(const MapParams& p, Require&& require) {
  require(std::isfinite(p.band_below_m) && p.band_below_m >= 0.0, "band_below_m", "must be finite and >= 0",
          p.band_below_m);
  require(std::isfinite(p.band_above_m) && p.band_above_m >= 0.0, "band_above_m", "must be finite and >= 0",
          p.band_above_m);
  require(std::isfinite(p.mahalanobis_threshold) && p.mahalanobis_threshold > 0.0, "mahalanobis_threshold",
          "must be finite and > 0", p.mahalanobis_threshold);
  // A float floor: a zero cell variance would make the Kalman gain 0 / 0.
  require(std::isfinite(p.min_variance_m2) && p.min_variance_m2 >= 1e-12, "min_variance_m2",
          "must be finite and >= 1e-12 (> 0 in float)", p.min_variance_m2);
  require(std::isfinite(p.max_variance_m2) && p.max_variance_m2 >= p.min_variance_m2 &&
              p.max_variance_m2 <= std::numeric_limits<float>::max(),
          "max_variance_m2", "must be finite, a float and >= min_variance_m2", p.max_variance_m2);
  require(std::isfinite(p.noise_a_m) && p.noise_a_m >= 0.0, "noise_a_m", "must be finite and >= 0", p.noise_a_m);
  require(std::isfinite(p.noise_b_per_m) && p.noise_b_per_m >= 0.0, "noise_b_per_m", "must be finite and >= 0",
          p.noise_b_per_m);
  require(!std::isnan(p.vertical_span_m) && p.vertical_span_m >= 0.0, "vertical_span_m",
          "must be >= 0 (0: automatic, infinity: off)", p.vertical_span_m);
  HeightFusionParams f;
  f.gate_sq = static_cast<float>(p.mahalanobis_threshold * p.mahalanobis_threshold);
  f.min_variance_m2 = static_cast<float>(p.min_variance_m2);
  f.max_variance_m2 = static_cast<float>(p.max_variance_m2);
  f.noise_a_m = static_cast<float>(p.noise_a_m);
  f.noise_b_per_m = static_cast<float>(p.noise_b_per_m);
  return f;
}

// The vertical-span threshold of a map (LocalElevationMap::Params::vertical_span_m): the parameter, or for 0
// max(0.04, 0.4 resolution) - above the height a 15 deg ramp spans in one cell, diagonally (0.38 resolution).
inline float verticalSpanThreshold(double vertical_span_m, double resolution_m) {
  return static_cast<float>(vertical_span_m > 0.0 ? vertical_span_m : std::max(0.04, 0.4 * resolution_m));
}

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

// The point filter both elevation maps apply before fusing: each point of cloud_S goes to the map frame
// (p_O = T_O_S * p_S); a non-finite point, one that locate(p_O, key) cannot place in the map, and one whose
// height lies outside [z_lo, z_hi] are dropped and counted, in that order of tests; every other point is
// handed to fuse(key, p_O, p_S), which does (and counts) the fusion. Key is the map's cell address.
struct DroppedPoints {
  std::size_t non_finite = 0;
  std::size_t outside_map = 0;
  std::size_t outside_band = 0;
};

template <typename Key, typename Locate, typename Fuse>
DroppedPoints forEachPointInBand(const pcl::PointCloud<pcl::PointXYZ>& cloud_S, const Iso3& T_O_S, double z_lo,
                                 double z_hi, Locate&& locate, Fuse&& fuse) {
  const Eigen::Matrix3d R = T_O_S.linear();
  const Vec3 t = T_O_S.translation();
  // Counters as locals (kept in registers), returned at the end.
  std::size_t non_finite = 0, outside_map = 0, outside_band = 0;
  for (const pcl::PointXYZ& pt : cloud_S.points) {
    if (!(std::isfinite(pt.x) && std::isfinite(pt.y) && std::isfinite(pt.z))) {
      ++non_finite;
      continue;
    }
    const Vec3 p_S(pt.x, pt.y, pt.z);
    const Vec3 p_O = R * p_S + t;
    Key key;
    if (!locate(p_O, key)) {
      ++outside_map;
      continue;
    }
    if (!(p_O.z() >= z_lo && p_O.z() <= z_hi)) {
      ++outside_band;
      continue;
    }
    fuse(key, p_O, p_S);
  }
  return {non_finite, outside_map, outside_band};
}

}  // namespace hitmap::map
