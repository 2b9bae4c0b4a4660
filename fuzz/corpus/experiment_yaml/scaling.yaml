# The large scene at growing sizes: how per-frame time and memory grow with the explored area. HiTMap's frame time
# should not grow (median of the last tenth of frames within 1.5x of the first tenth); GEM with costmap keeps its
# whole map and its frame time grows (scripts/plots.py --kind scaling --x param_world_size_m).
name: scaling
description: the large scene at growing sizes, HiTMap vs GEM with costmap
profile: sim
max_frames: 4000
seeds: [1]
worlds:
  - scene:large
planners:
  - hitmap
  - gem_costmap
grid:
  world.size_m: [40, 80, 160]
