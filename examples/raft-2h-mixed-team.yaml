# A realistic search: a life raft drifting at 3.7 % leeway in a 15 m/s westerly, searched for two
# hours by the paper's UAV and radar over a 20 km x 20 km area on 100 m cells, greedy planning.
# Format: docs/scenario.md.
name: raft-2h-mixed-team
description: >-
  The 2-hour raft search of raft-2h-greedy by a mixed team: the 50 m/s radar aircraft from the
  south-west and a 30 m/s helicopter with a short-range sensor from the south-east, team greedy.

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

vehicles:              # a mixed team
  - name: radar-aircraft
    speed: 50            # [m/s]
    max_turn_rate: 1.1607  # [rad/s]
    start: {x: -5000, y: -5000, heading_deg: 45}   # flies the scenario's radar
  - name: helicopter
    speed: 30            # [m/s]
    max_turn_rate: 0.5   # [rad/s]: a rate-one turn is 0.05 rad/s; a search helicopter turns far harder
    start: {x: 5000, y: -5000, heading_deg: 135}
    sensor:              # eyes and a short-range sensor: full detection to 300 m, gone by 500 m
      type: disc
      p_max: 0.9
      radius: 300        # [m]
      edge_width: 200    # [m]

team:
  separation: 150      # [m]

planner:
  type: greedy

mission:
  duration: 7200       # [s]
  dt: 1                # [s]
  report_times: [600, 1800, 3600, 5400, 7200]   # [s]
  snapshot_times: [1800, 3600, 7200]            # [s]
