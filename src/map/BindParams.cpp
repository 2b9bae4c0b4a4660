#include "hitmap/map/BindParams.h"

namespace hitmap::map {

using NonFinite = io::ParamTable::NonFinite;

void bindParams(io::ParamTable& t, const std::string& prefix, LocalElevationMap::Params& p) {
  HITMAP_PARAM(t, prefix, p, size_m, "window side, a whole number of cells, >= 1 m (paper: sim 5, real 15)");
  HITMAP_PARAM(t, prefix, p, resolution_m, "cell side (paper: sim 0.1, real 0.2)");
  HITMAP_PARAM(t, prefix, p, band_below_m, "points more than this below the robot's base are dropped");
  HITMAP_PARAM(t, prefix, p, band_above_m, "points more than this above the robot's base are dropped");
  HITMAP_PARAM(t, prefix, p, mahalanobis_threshold, "sigmas above a cell that replace it, below that are ignored");
  HITMAP_PARAM(t, prefix, p, min_variance_m2, "variance floor of points and cells");
  HITMAP_PARAM(t, prefix, p, max_variance_m2, "variance ceiling of points and cells");
  HITMAP_PARAM(t, prefix, p, noise_a_m, "point height sigma = a + b * range^2: a");
  HITMAP_PARAM(t, prefix, p, noise_b_per_m, "point height sigma = a + b * range^2: b");
  HITMAP_PARAM(t, prefix, p, vertical_span_m, "a cell whose points of one frame span more is vertical: top kept, refused (0: auto, .inf: off)",
               NonFinite::AllowInfinity);
  HITMAP_PARAM(t, prefix, p, surface_side_m,
               "bin points this far beyond their hit along the ray (1e-6: wall faces on cell boundaries stay on the "
               "wall side; 0: at the hit)");
  HITMAP_PARAM(t, prefix, p, look_over_min_range_m, "cells rays pass over beyond this range are flagged looked over (.inf: off)",
               io::ParamTable::NonFinite::AllowInfinity);
  HITMAP_PARAM(t, prefix, p, look_over_min_height_m, "... and where the ray runs more than this above its hit");
}

void bindParams(io::ParamTable& t, const std::string& prefix, Traversability::Params& p) {
  HITMAP_PARAM(t, prefix, p, window_radius_cells, "k: the feature window is (2k+1)^2 cells (authors: 2)");
  HITMAP_PARAM(t, prefix, p, min_valid, "valid cells needed in the window, centre included (authors: 8)");
  HITMAP_PARAM(t, prefix, p, slope_weight, "score weight of the slope term");
  HITMAP_PARAM(t, prefix, p, slope_crit_rad, "slope at which the slope term reaches 0");
  HITMAP_PARAM(t, prefix, p, roughness_weight, "score weight of the roughness term");
  HITMAP_PARAM(t, prefix, p, roughness_crit_m, "roughness at which the roughness term reaches 0");
  HITMAP_PARAM(t, prefix, p, score_threshold, "traversable when the score is >= this");
  HITMAP_PARAM(t, prefix, p, step_max_m, "robot step limit (slope-compensated jump to a neighbour)");
  HITMAP_PARAM(t, prefix, p, max_variance_m2, "cells with a larger variance count as unknown (.inf: no gate)",
               NonFinite::AllowInfinity);
  HITMAP_PARAM(t, prefix, p, fit_exclude_above_m,
               "fit again without window cells this far above the centre (0: max(step_max_m, res/2), .inf: plain fit only)",
               NonFinite::AllowInfinity);
}

void bindParams(io::ParamTable& t, const std::string& prefix, Inflation::Params& p) {
  HITMAP_PARAM(t, prefix, p, robot_radius_m, "obstacles are grown by this disc");
  HITMAP_PARAM(t, prefix, p, unknown_is_obstacle, "inflate unknown cells too (costmap-style)");
}

}  // namespace hitmap::map
