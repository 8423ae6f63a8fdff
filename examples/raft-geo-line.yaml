# A fishing vessel overdue on its intended track 60.95 N 3.85 E -> 61.00 N 4.00 E -> 61.05 N 4.10 E,
# its last report at 00:00 UTC on 14 January 2016, with a 2 NM probable cross-track error; it drifts
# as the raft of raft-geo-point.yaml, and the paper's UAV and radar search for 30 min from 00:30
# UTC. The line datum and positions on the Earth: docs/scenario.md.
name: raft-geo-line
description: >-
  Datum line 60.95 N 3.85 E - 61.00 N 4.00 E - 61.05 N 4.10 E (9.8 km and 7.8 km legs),
  2016-01-14T00:00:00Z, probable cross-track error 2 NM (sigma = E / 1.1774 = 3146 m), uniform
  along the track. 3.7 % leeway in a 15 m/s wind from the west: 0.55 m/s drift, about 1 km east
  before the search starts at 00:30Z. The UAV starts on the first leg; greedy planning, 30 min.

geography:
  origin: {latitude: 61.0, longitude: 4.0}   # [deg] the local frame: x east, y north of here [m]

grid:
  center: {latitude: 61.0, longitude: 4.0}   # the middle waypoint; the grid follows the mean drift
  width: 34000         # [m] the track's 17 km and 2.5 sigma either side
  height: 28000        # [m]
  cell_size: 100       # [m]

prior:
  type: datum_line
  waypoints:
    - {latitude: 60.95, longitude: 3.85}
    - {latitude: 61.00, longitude: 4.00}
    - {latitude: 61.05, longitude: 4.10}
  error_nm: 2          # IAMSAR's probable cross-track error E: the 50 % radius
  time: 2016-01-14T00:00:00Z

sensor:
  type: radar          # the paper's radar, Eq. (19)-(21)
  altitude: 250        # [m]

target:
  motion: wind_drift
  wind_from_deg: 270   # the wind blows from the west, the vessel drifts east
  direction_sd_deg: 15 # [deg]
  speed_shape_a: 10    # Beta(10, 10) on [0, 30] m/s: mean 15 m/s
  speed_shape_b: 10
  max_wind_speed: 30   # [m/s]
  leeway: 0.037        # drift speed / wind speed
  follow_drift: true

vehicle:
  speed: 50            # [m/s]
  max_turn_rate: 1.1607  # [rad/s]
  start: {latitude: 60.97, longitude: 3.92, heading_deg: 45}   # [deg], [deg], [deg]

planner:
  type: greedy

mission:
  start_time: 2016-01-14T00:30:00Z   # the mission clock's zero
  duration: 1800       # [s]
  dt: 1                # [s]
  report_times: [600, 1200, 1800]    # [s]
  snapshot_times: [600, 1800]        # [s]
