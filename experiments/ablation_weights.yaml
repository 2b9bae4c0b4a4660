# W_d and W_l of HiTMap's frontier utility U = W_d * dist(F, goal) + W_l * dist(F_last, F) over a grid, in the
# bug trap, the rooms and the forest: frames to goal, path length, reversals (scripts/plots.py --kind ablation).
# 5 x 6 x 3 = 90 runs (W_d = W_l = 0 leaves no utility: HiTMapPlanner refuses it); about 40 s with --jobs 2.
name: ablation_weights
description: HiTMap's W_d / W_l over a grid
profile: sim
max_frames: 1500
seeds: [1]
worlds:
  - scene:bugtrap
  - scene:rooms
  - scene:forest
planners:
  - hitmap
grid:
  hitmap.w_d: [0.2, 0.4, 0.6, 0.8, 1.0]
  hitmap.w_l: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
