# The unseen door jamb (stop 21): HiTMap with the three-term utility (known_walls, W_d 1) over W_l, W_r and
# min_frontier_distance_m in the bug trap, the controller's rules for unseen space (keep_disc_off_unknown and
# leave_hidden_margin, with the square test of controller.body_radius_m since stop 22) off (the default) and on.
# Collisions: the robot turning into the goal box's door clips its east jamb, a wall end it never had in view
# (Unknown and not looked over, so the cautious mask lets the disc over it). hitmap_look turns the robot to look at
# such cells first (controller.look_before_unknown, stop 29). 27 x 3 = 81 runs, about 45 s with --jobs 2. README
# section "The bug trap, every planner" has the numbers.
name: bugtrap_unseen_jamb
description: HiTMap's three-term utility in the bug trap, the controller keeping its disc off Unknown cells, looking at them first, or neither
profile: sim
max_frames: 1500
seeds: [1]
set:
  hitmap.goal_distance: known_walls
  hitmap.w_d: 1
worlds:
  - scene:bugtrap
planners:
  - hitmap
  - {name: hitmap, label: hitmap_keep_off_unknown,
     set: {controller.keep_disc_off_unknown: true, controller.leave_hidden_margin: true}}
  - {name: hitmap, label: hitmap_look, set: {controller.look_before_unknown: true}}
grid:
  hitmap.w_l: [0.25, 0.5, 1.0]
  hitmap.w_r: [0.0, 0.5, 1.0]
  hitmap.min_frontier_distance_m: [0.5, 1.0, 1.5]
