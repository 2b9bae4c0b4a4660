# Every exploration planner on every procedural scene (but large: see scaling.yaml), the real maps in
# ../shared/data and Moving AI scenario queries, two seeds (the planners that sample use them).
name: planners
description: hitmap, gem_costmap, frontier, nbv, aep and ompl:RRT replanning across worlds
profile: sim
max_frames: 3000
seeds: [1, 2]
worlds:
  - scene:bugtrap
  - scene:lowwall
  - scene:rooms
  - scene:campus
  - scene:forest
  - scene:slopes
  - {world: ../../shared/data/sdf/turtlebot3_dqn_stages/worlds/turtlebot3_dqn_stage1.world, name: stage1, start: [-1.5, -1.5, 0], goal: [1.5, 1.5]}
  - {world: "../../shared/data/movingai/arena/arena.map?cell_size=0.5", scen: ../../shared/data/movingai/arena/arena.map.scen, queries: [100, 150]}
planners:
  - hitmap
  - gem_costmap
  - frontier
  - nbv
  - aep
  - ompl:RRT
