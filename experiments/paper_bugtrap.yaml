# The paper's Fig. 5 / Table I simulation: HiTMap against GEM with a costmap in the bug trap (15 x 20 m), depth
# camera 5 m, 5 m local map at 0.1 m, roadmap every 0.3 m, submaps every 5 m, W_d 0.8, W_l 0.2.
# The database shows frames to goal, path length, reversals, and per-frame memory (map bytes; HiTMap's active
# bytes) for both. Deterministic planners in a noise-free world: the three worlds are scene:bugtrap's layouts 0, 1
# and 2 (its seed moves the dividing wall's gap and the goal box's door), not three runs of one.
# hitmap_known_walls is not the paper's: the three-term utility (README "The bug trap, every planner").
# *_rollout: both planners behind the TrajectoryPlannerROS-style local controller, the paper's local planner
# (README "Local controllers"); the others drive with the default pure pursuit.
name: paper_bugtrap
description: HiTMap vs GEM with costmap in the bug trap (paper Fig. 5, Table I simulation)
profile: sim
max_frames: 1500
seeds: [1]
worlds:
  - scene:bugtrap
  - scene:bugtrap?seed=1
  - scene:bugtrap?seed=2
planners:
  - hitmap
  - gem_costmap
  - {name: hitmap, label: hitmap_known_walls,
     set: {hitmap.goal_distance: known_walls, hitmap.w_d: 1.0, hitmap.w_l: 0.2, hitmap.w_r: 0.5}}
  - {name: hitmap, label: hitmap_rollout, set: {controller.type: rollout}}
  - {name: gem_costmap, label: gem_costmap_rollout, set: {controller.type: rollout}}
