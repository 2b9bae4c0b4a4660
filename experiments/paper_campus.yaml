# The paper's real-world configuration (Table I): 32-beam lidar 15 m, 15 m local map at 0.2 m, roadmap every
# 0.8 m, submaps every 10 m, in the 60 x 70 m campus with odometry drift and place recognition. A patrol round
# two blocks (the paper's campus run has two loops): the robot comes back to where it has been, place recognition
# proposes loops, the pose graph corrects. The database's progress rows show GEM's per-frame time at loop
# corrections against HiTMap's, and HiTMap's active memory bounded while GEM's map grows with the explored area.
# With drift the robot cannot know where a point truly is: arriving within 1.5 m of each counts.
name: paper_campus
description: HiTMap vs GEM with costmap in campus, real-world-like config with drift and loop closures
profile: real
max_frames: 4000
seeds: [1]
set:
  episode.drift.trans_noise_per_m: 0.01
  episode.drift.rot_noise_per_m: 0.002
  episode.goal_tolerance_m: 1.5
  map.loops_per_submap: 0  # the paper's rule: every candidate handled (the default bounds them at 2 a submap)
worlds:
  - world: scene:campus
    start: [2, 2, 0]
    via: [[20.5, 2], [20.5, 23.5], [2, 23.5], [2, 4], [2, 45.5], [20.5, 45.5]]
    goal: [20.5, 26]
planners:
  - hitmap
  - gem_costmap
