# A life raft last seen 2.5 km off a (hand-made) coast at 61.00 N, 4.88 E, with a skerry nearby and
# a no-fly zone to the north-west: the prior's mass on land is removed (and reported), and the
# UAV searches around the zone. The coast and no-fly zones: docs/scenario.md, docs/model.md.
name: raft-coast-nofly
description: >-
  Datum point 61.00 N 4.88 E, probable error 1 NM (sigma 1573 m), static. Land from
  coast-61n-5e.geojson (a mainland east of about 4.92 E and a skerry south-west of the datum):
  its prior mass is removed and the rest renormalised. A no-fly zone from the sea to 1500 m
  (61.015-61.03 N, 4.82-4.86 E) that the UAV, flying at its radar's 250 m, must keep out of.
  The paper's UAV and radar from 60.97 N, 4.80 E; greedy planning, 20 min.

geography:
  origin: {latitude: 61.0, longitude: 4.88}   # [deg] the local frame: x east, y north of here [m]

grid:
  center: {latitude: 61.0, longitude: 4.88}   # the datum
  width: 12000         # [m]
  height: 12000        # [m]
  cell_size: 100       # [m]

prior:
  type: datum_point
  position: {latitude: 61.0, longitude: 4.88}
  error_nm: 1          # IAMSAR's probable error E: the 50 % radius

coast:
  file: coast-61n-5e.geojson   # GeoJSON, [longitude, latitude]; relative to this file's folder

no_fly_zones:
  - name: restricted-area
    vertices:                   # [deg] each vertex on the Earth (or [x, y] in metres)
      - {latitude: 61.015, longitude: 4.82}
      - {latitude: 61.015, longitude: 4.86}
      - {latitude: 61.030, longitude: 4.86}
      - {latitude: 61.030, longitude: 4.82}
    floor: 0            # [m] the zone applies to aircraft between its floor and ceiling
    ceiling: 1500       # [m]

sensor:
  type: radar          # the paper's radar, Eq. (19)-(21)
  altitude: 250        # [m]; also the UAV's altitude for the no-fly zones (vehicle.altitude)

target:
  motion: static

vehicle:
  speed: 50            # [m/s]
  max_turn_rate: 1.1607  # [rad/s]
  start: {latitude: 60.97, longitude: 4.80, heading_deg: 45}   # [deg], [deg], [deg]

planner:
  type: greedy

mission:
  duration: 1200       # [s]
  dt: 1                # [s]
  report_times: [300, 600, 1200]   # [s]
  snapshot_times: [300, 1200]      # [s]
