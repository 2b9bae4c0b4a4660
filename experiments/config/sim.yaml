# The paper's simulation configuration (Table I): depth camera (5 m), 5 m local window at 0.1 m.
# Exactly what --profile sim sets (test/cli/ConfigTest checks it), so
#   hitmap snapshot --config experiments/config/sim.yaml ...  ==  hitmap snapshot --profile sim ...
# whatever the --profile. Keys are the fields of the components' Params structs; angles in radians.
# Written from 'hitmap snapshot --help --profile sim'; copy it and change what you need, or --set key=value.

sensor: depth_camera                     # which sensor senses: camera.* or lidar.* (depth_camera | lidar)
camera:
  width: 160                             # image width, pixels
  height: 120                            # image height, pixels
  hfov_rad: 1.3439035240356338           # horizontal field of view (paper: 77 deg)
  vfov_rad: 0.8377580409572781           # vertical field of view (paper: about 48 deg)
  min_range_m: 0.4                       # depth clip, along the optical axis
  max_range_m: 5.0                       # depth clip, along the optical axis
  mount_height_m: 0.12                   # optical centre above the ground under the robot
  pitch_rad: 0.0                         # positive tilts the camera down
  noise_a_m: 0.0                         # depth noise stddev = a + b * depth^2: a (0: off)
  noise_b_per_m: 0.0                     # depth noise stddev = a + b * depth^2: b
lidar:
  beams: 32                              # rays per azimuth (paper's real robot: 32)
  vertical_min_rad: -0.5352924815866609  # lowest beam elevation (paper: -30.67 deg)
  vertical_max_rad: 0.18622663118779495  # highest beam elevation (paper: +10.67 deg)
  horizontal_samples: 1800               # azimuths over 360 deg
  min_range_m: 0.5                       # a closer hit blinds the ray
  max_range_m: 15.0                      # range used (paper: 15 m)
  mount_height_m: 0.5                    # above the ground under the robot
  pitch_rad: 0.0                         # positive tilts the lidar down
  noise_stddev_m: 0.0                    # range noise stddev (0: off)
elevation:
  size_m: 5.0                            # window side, a whole number of cells, >= 1 m (paper: sim 5, real 15)
  resolution_m: 0.1                      # cell side (paper: sim 0.1, real 0.2)
  band_below_m: 5.0                      # points more than this below the robot's base are dropped
  band_above_m: 0.8                      # points more than this above the robot's base are dropped
  mahalanobis_threshold: 3.0             # sigmas above a cell that replace it, below that are ignored
  min_variance_m2: 0.0001                # variance floor of points and cells
  max_variance_m2: 10000.0               # variance ceiling of points and cells
  noise_a_m: 0.018                       # point height sigma = a + b * range^2: a
  noise_b_per_m: 0.0006                  # point height sigma = a + b * range^2: b
  vertical_span_m: 0.0                   # a cell whose points of one frame span more is vertical: top kept, refused (0: auto, .inf: off)
  surface_side_m: 0.0                    # bin points this far beyond their hit along the ray (1e-6: wall faces on cell boundaries stay on the wall side; 0: at the hit)
  look_over_min_range_m: 0.5             # cells rays pass over beyond this range are flagged looked over (.inf: off)
  look_over_min_height_m: 0.15           # ... and where the ray runs more than this above its hit
traversability:
  window_radius_cells: 2                 # k: the feature window is (2k+1)^2 cells (authors: 2)
  min_valid: 8                           # valid cells needed in the window, centre included (authors: 8)
  slope_weight: 0.5                      # score weight of the slope term
  slope_crit_rad: 0.6                    # slope at which the slope term reaches 0
  roughness_weight: 0.5                  # score weight of the roughness term
  roughness_crit_m: 0.2                  # roughness at which the roughness term reaches 0
  score_threshold: 0.7                   # traversable when the score is >= this
  step_max_m: 0.05                       # robot step limit (slope-compensated jump to a neighbour)
  max_variance_m2: .inf                  # cells with a larger variance count as unknown (.inf: no gate)
  fit_exclude_above_m: 0.0               # fit again without window cells this far above the centre (0: max(step_max_m, res/2), .inf: plain fit only)
inflation:
  robot_radius_m: 0.2                    # obstacles are grown by this disc
  unknown_is_obstacle: false             # inflate unknown cells too (costmap-style)
frontiers:
  min_cluster_cells: 3                   # smaller frontier clusters are dropped
  start_search_radius_m: 0.5             # how far from the robot cell the wave may start
  window_edge_is_frontier: false         # cells beyond the window edge count as unknown
initial_ground_radius_m: 0.0             # unknown cells this near the first pose are assumed ground (0: off)
initial_ground_sigma_m: 0.02             # standard deviation of that assumed ground
footprint_ground_radius_m: 0.0           # unknown cells this near the robot are assumed ground every frame (0: off)
remember_seen: true                      # cells the rolling window forgot make no frontier (map::SeenMask)
seen_forget_frames: 0                    # the seen mask forgets tiles untouched this many frames (0: never)
hide_unknown_beside_obstacles: true      # unknown cells next to an obstacle count as hidden for the mask the controller drives on
