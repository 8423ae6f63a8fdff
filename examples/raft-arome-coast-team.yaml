# The AROME life raft with a coast nearby, flown by two radar aircraft: issue 12's second case.
# Keys: docs/scenario.md, "Leeway drift through wind and current fields" and "The coast".
name: raft-arome-coast-team
description: >-
  A 4-14 person deep-ballast life raft (LIFE-RAFT-DB-11) last seen at 61.00 N, 4.88 E at
  2016-01-14T00:00:00Z with a 1 NM probable position error, 2.5 km off a (hand-made) coast
  (coast-61n-5e.geojson: a mainland east of about 4.92 E and a skerry), drifting on the
  AROME-MetCoOp 10 m wind of that night plus a constant current of 0.2 m/s towards the north-east
  (our choice). The prior's mass on land is removed; mass the drift takes ashore strands at the
  coast and stays searchable. Two radar aircraft search from 00:30 to 02:00 UTC, team greedy with
  150 m separation; they may overfly land.

geography:
  origin: {latitude: 61.0, longitude: 4.88}   # [deg] the local frame: x east, y north of here [m]

grid:
  center: [0, 2000]    # [m] of the datum: the coast lies 2.5-4 km east
  width: 20000         # [m]
  height: 20000        # [m]
  cell_size: 50        # [m]

prior:
  type: datum_point
  position: {latitude: 61.0, longitude: 4.88}
  error_nm: 1          # IAMSAR's probable error E: the 50 % radius
  time: 2016-01-14T00:00:00Z

sensor:
  type: radar          # the paper's radar, Eq. (19)-(21)
  altitude: 250        # [m]

target:
  motion: leeway
  object_class: LIFE-RAFT-DB-11
  jibing_per_hour: 0.04 # the default: 4 % per hour
  wind:
    # The forecast beside the repository (../shared sits next to it): relative to this file.
    file: ../../shared/data/met/arome-metcoop-20160114-subset.nc
  current:
    constant: {speed: 0.2, towards_deg: 45}   # [m/s], oceanographic: where it flows to

coast:
  file: coast-61n-5e.geojson   # GeoJSON, [longitude, latitude]; relative to this file's folder

vehicles:              # two of the paper's aircraft; each flies the scenario's radar
  - name: radar-1
    speed: 50            # [m/s]
    max_turn_rate: 1.1607  # [rad/s]
    start: {latitude: 60.96, longitude: 4.80, heading_deg: 45}   # [deg], [deg], [deg] from east
  - name: radar-2
    speed: 50            # [m/s]
    max_turn_rate: 1.1607  # [rad/s]
    start: {latitude: 60.96, longitude: 4.90, heading_deg: 135}  # [deg], [deg], [deg] from east

team:
  separation: 150      # least distance between two aircraft at every scan [m]
  planning: centralised  # one shared belief; greedy makes the joint choice of both turn rates

planner:
  type: greedy

mission:
  start_time: 2016-01-14T00:30:00Z   # the mission clock's zero
  duration: 5400       # [s]
  dt: 1                # [s]
  report_times: [600, 1800, 3600, 5400]   # [s]
  snapshot_times: [1800, 5400]            # [s]
