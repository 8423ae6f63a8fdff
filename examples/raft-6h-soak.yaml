# Soak case (docs/performance.md): examples/raft-2h-greedy.yaml run for six hours.
# A realistic search: a life raft drifting at 3.7 % leeway in a 15 m/s westerly, searched for two
# hours by the paper's UAV and radar over a 20 km x 20 km area on 100 m cells, greedy planning.
# Format: docs/scenario.md.
name: raft-6h-soak
description: >-
  Life raft, 3.7 % leeway in a 15 m/s wind from the west (Beta(10, 10) on [0, 30] m/s, direction
  sd 15 deg): 0.55 m/s drift, about 4 km in two hours. Last known position uncertain by 1.5 km.
  20 km x 20 km grid of 100 m cells following the drift; the UAV starts 7 km south-west of the
  datum. Greedy planning, 2 h.

grid:
  center: [0, 0]       # [m], the datum at the start; the grid moves with the mean drift
  width: 20000         # [m]
  height: 20000        # [m]
  cell_size: 100       # [m]

prior:
  type: gaussian
  mean: [0, 0]         # [m]
  sigma: 1500          # [m]

sensor:
  type: radar          # the paper's radar, Eq. (19)-(21)
  altitude: 250        # [m]

target:
  motion: wind_drift
  wind_from_deg: 270   # meteorological: the wind blows from the west, the raft drifts east
  direction_sd_deg: 15 # [deg]
  speed_shape_a: 10    # Beta(10, 10) on [0, 30] m/s: mean 15 m/s, sd 3.3 m/s
  speed_shape_b: 10
  max_wind_speed: 30   # [m/s]
  leeway: 0.037        # raft speed / wind speed
  follow_drift: true

vehicle:
  speed: 50            # [m/s]
  max_turn_rate: 1.1607  # [rad/s]
  start: {x: -5000, y: -5000, heading_deg: 45}   # [m], [m], [deg] counter-clockwise from east

planner:
  type: greedy

mission:
  duration: 21600      # [s]: six hours
  dt: 1                # [s]
  report_times: [3600, 7200, 14400, 21600]
  snapshot_times: [21600]
