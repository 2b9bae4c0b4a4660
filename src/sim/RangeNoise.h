#pragma once

#include "hitmap/common/Rng.h"

namespace hitmap::sim {

// Range noise of a ray sensor, along the ray: the measured range is the true one plus N(0, stddev^2).
// A zero stddev draws nothing, so a noise-free sensor leaves the Rng untouched.
inline double noisyRange(double range_m, double stddev_m, Rng& rng) {
  return stddev_m > 0.0 ? range_m + rng.gaussian(0.0, stddev_m) : range_m;
}

}  // namespace hitmap::sim
