# The paper's Fig. 5 / Table I simulation: HiTMap against GEM with a costmap in the bug trap (15 x 20 m), depth
# camera 5 m, 5 m local map at 0.1 m, roadmap every 0.3 m, submaps every 5 m, W_d 0.8, W_l 0.2.
# The database shows frames to goal, path length, reversals, and per-frame memory (map bytes; HiTMap's active
# bytes) for both. Deterministic planners in a noise-free world: the three scene seeds vary the trap's layout
# details that scene:bugtrap draws from its seed, not the run.
name: paper_bugtrap
description: HiTMap vs GEM with costmap in the bug trap (paper Fig. 5, Table I simulation)
profile: sim
max_frames: 1500
seeds: [1]
worlds:
  - scene:bugtrap
planners:
  - hitmap
  - gem_costmap
