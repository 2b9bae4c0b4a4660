#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/frontier/FrontierDetector.h"
#include "hitmap/map/Inflation.h"
#include "hitmap/map/LocalElevationMap.h"
#include "hitmap/map/SeenMask.h"
#include "hitmap/map/Traversability.h"

namespace hitmap {

// Per-stage wall times of one LocalMapper::update (milliseconds).
struct LocalMappingTimes {
  double integrate_ms = 0.0;  // moveTo + integrate
  double traversability_ms = 0.0;  // unroll + traversability
  double inflation_ms = 0.0;
  double frontiers_ms = 0.0;
  double total_ms = 0.0;
};

// The metric half of a HiTMap frame (DESIGN 3): rolling elevation map -> traversability -> inflation ->
// wave-front frontiers, all in the odometry frame O and in window order.
//
// Life cycle: built once per run from Params (each component validates its own); update() once per frame
// with the frame's cloud and poses; the layers are read between updates. Memory is fixed after the first
// update.
class LocalMapper {
 public:
  struct Params {
    map::LocalElevationMap::Params elevation;
    map::Traversability::Params traversability;
    map::Inflation::Params inflation;
    frontier::FrontierDetector::Params frontiers;
    // At the first update, Unknown cells within this radius of the robot are assumed to be ground at its base
    // height (LocalElevationMap::assumeGround): the robot stands there, and the camera never sees the cells
    // nearer than its minimum range. 0: off.
    double initial_ground_radius_m = 0.0;
    double initial_ground_sigma_m = 0.02;  // the assumed ground's standard deviation (also for the footprint's)
    // Every update, Unknown cells within this radius of the robot are assumed ground at its base height too: its
    // wheels stand there (costmap_2d's footprint clearing). The camera never sees the cells it passes beside within
    // its minimum range, and a robot ringed by such cells could not move. 0: off.
    double footprint_ground_radius_m = 0.0;
    // Remember which cells were ever known (map::SeenMask) so that cells the rolling window forgot make no
    // frontier. false: every Unknown cell in the window does (the window alone, as GEM's local map).
    bool remember_seen = true;
    // The seen mask forgets a 6.4 m tile no update has touched for this many frames (map::SeenMask: in a long
    // drifted run it would grow with the driving). 0 (the default): never. scripts/soak.sh uses 4000, about 1.3
    // laps of its patrol; the experiments' episodes (1500-4000 frames) leave it off.
    int seen_forget_frames = 0;
    // Unknown cells next to an obstacle cell count as hidden for the cautious mask the controller drives on
    // (map::makeOccupancyGrid): a wall seen up to the edge of the camera's field of view goes on beyond it.
    bool hide_unknown_beside_obstacles = true;
  };

  explicit LocalMapper(const Params& params);

  // cloud_S taken at T_O_S by a robot at T_O_B whose base (ground contact) is at height base_z_O.
  LocalMappingTimes update(const pcl::PointCloud<pcl::PointXYZ>& cloud_S, const Iso3& T_O_S, const Pose2& T_O_B,
                           double base_z_O);

  const Params& params() const { return params_; }
  const map::LocalElevationMap& elevation() const { return elevation_; }
  const map::Traversability& traversability() const { return traversability_; }
  const map::Inflation& inflation() const { return inflation_; }
  const frontier::FrontierResult& frontiers() const { return frontiers_; }
  const map::IntegrationStats& lastIntegration() const { return last_integration_; }
  // The elevation map's looked-over flags in window order (for OccupancyGrid::free_cautious).
  const std::vector<std::uint8_t>& lookedOver() const { return looked_over_; }
  // The cells ever known (remember_seen), and of those the window's, as of this update's frontier detection.
  const map::SeenMask& seen() const { return seen_; }
  const std::vector<std::uint8_t>& seenBefore() const { return seen_before_; }
  // Window cell of the robot at the last update.
  int robotIx() const { return robot_ix_; }
  int robotIy() const { return robot_iy_; }

  // The window's layers and buffers: fixed after the first update. The seen mask, which grows with the explored
  // area, is not counted here (seen().memoryBytes(); HiTMapMemory::seen).
  std::size_t memoryBytes() const;

 private:
  Params params_;
  map::LocalElevationMap elevation_;
  map::Traversability traversability_;
  map::Inflation inflation_;
  frontier::FrontierDetector detector_;
  frontier::FrontierResult frontiers_;
  map::IntegrationStats last_integration_;
  std::vector<float> heights_, variances_;
  std::vector<std::uint8_t> vertical_, looked_over_, seen_before_;
  map::SeenMask seen_;
  int robot_ix_ = 0, robot_iy_ = 0;
  bool first_update_ = true;
};

}  // namespace hitmap
