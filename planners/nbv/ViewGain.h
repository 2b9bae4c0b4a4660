#pragma once

#include <cstddef>
#include <vector>

#include "hitmap/common/Types.h"
#include "hitmap/map/OccupancyGrid.h"

namespace hitmap::planners {

// The information gain of a view in 2.5D, shared by the nbv and aep planners: the area of Unknown cells a
// sensor at a position would see, in cells. Rays fan out in the plane from the position; each ray is sampled
// every step_m from min_range_m to range_m and adds the area element r * dr * dtheta wherever the sample lies in
// an Unknown cell (outside the map's window everything is unknown). A NonTraversable cell stops the ray (an
// obstacle occludes what lies behind it); Unknown cells do not (as in NBVP, a ray passes through unknown space).
// Summing the elements over a fan gives the unknown area inside the sector, which divided by the cell area is a
// cell count (exact up to the discretisation of the fan and the radial steps).
//
// Where it differs from a 3D frustum / cubature: no vertical field of view and no heights - a low obstacle the
// sensor sees over (a kerb, the lowwall) occludes as a wall does.
struct ViewGainParams {
  double range_m = 5.0;       // the depth camera's maximum range (DESIGN 5.2)
  double min_range_m = 0.4;   // ... and its minimum: cells nearer are never seen
  double hfov_rad = 1.3439;   // 77 deg, the depth camera's horizontal field of view
  double ray_step_rad = 0.0087266;  // 0.5 deg between rays: 4.4 cm apart at 5 m
  double step_m = 0.025;      // radial sample step (a quarter of the simulation map's 0.1 m cells)
};

// Throws hitmap::Error naming the first invalid field; `who` starts the message.
void checkViewGainParams(const ViewGainParams& p, const char* who);

// Unknown area (cells) seen from p_O looking along yaw_rad within +-hfov/2.
double viewGain(const map::OccupancyGrid& map, const Vec2& p_O, double yaw_rad, const ViewGainParams& p);

// Unknown area (cells) along each of `bins` azimuth sectors of width 2 pi / bins around p_O (sector k is centred on
// (k + 0.5) * 2 pi / bins), each sampled by rays ray_step_rad apart (at least one per sector). out has `bins` values.
void azimuthGains(const map::OccupancyGrid& map, const Vec2& p_O, int bins, const ViewGainParams& p,
                  std::vector<double>& out);

// The best window of `window` consecutive sectors (circular) of azimuthGains: its sum, and its centre yaw in
// (-pi, pi]. The AEP gain (a yaw chosen to see most).
struct BestYaw {
  double gain = 0.0;
  double yaw_rad = 0.0;
};
BestYaw bestYawWindow(const std::vector<double>& sector_gains, int window);

}  // namespace hitmap::planners
