map.roadmap.sample_interval_m: 0.3
episode:
  max_frames: 10
  sensor: lidar
controller.max_speed_mps: .inf
