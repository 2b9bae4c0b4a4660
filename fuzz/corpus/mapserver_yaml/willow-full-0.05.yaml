image: map.pgm
# this file states that resolution with map_server's default origin and thresholds.
image: willow-full-0.05.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
