# The paper's false loop: place recognition proposes candidates across a 0.09 m wall the robot cannot cross
# (above its step limit, below the camera). With the connectivity check HiTMap rejects them; without it
# (map.check_loops false) every candidate becomes a loop edge. loops_accepted / loops_rejected in the database.
name: paper_lowwall
description: the false-loop scene, HiTMap with and without the loop connectivity check
profile: sim
max_frames: 1500
seeds: [1]
set:
  episode.place_recognition: true
  map.loops_per_submap: 0  # the paper's rule: every candidate handled (the default bounds them at 2 a submap)
worlds:
  - scene:lowwall
planners:
  - hitmap
  - {name: hitmap, label: hitmap_nocheck, set: {map.check_loops: false}}
