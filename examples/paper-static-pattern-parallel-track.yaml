# The paper's stationary-target search flown as an IAMSAR parallel track (PS, creeping line):
# tracks one sweep width apart over the prior's 2-sigma area. A baseline for the Bayesian
# planners; the rest is examples/paper-static-greedy.yaml. Format: docs/scenario.md.
name: paper-static-pattern-parallel-track
description: >-
  Paper Sect. 4.4, stationary target, flown as an IAMSAR parallel-track search over the prior's
  2-sigma area, tracks east-west one sweep width apart, 300 s.

grid:                  # 4 km x 4 km centred on the prior mean, holding 99.987 % of the prior
  x_min: -2000         # west edge [m]
  y_min: -2000         # south edge [m]
  cell_size: 25        # side of a square cell [m]
  columns: 160         # cells west to east
  rows: 160            # cells south to north
  # equivalently: center: [0, 0], width: 4000, height: 4000, cell_size: 25

prior:
  type: gaussian
  mean: [0, 0]         # [m] east, north
  sigma: 500           # isotropic standard deviation [m]

sensor:                # downward-looking millimetre-wave radar, Eq. (19)-(21)
  type: radar
  p_std: 0.8           # detection probability at the reference distance
  d_std: 250           # reference slant distance [m]
  altitude: 250        # height above the sea [m]
  alpha: 0.004         # attenuation [1/m] (1/250)
  alpha_std: 0.004     # attenuation at the reference conditions [1/m]
  threshold: 1.0e-5    # detection likelihood neglected below this

target:
  motion: static       # the target does not move

vehicle:
  speed: 50            # constant ground speed [m/s]
  max_turn_rate: 1.1607  # largest turn rate [rad/s] (a 6 g turn at 50 m/s)
  start:
    x: -900            # east [m]
    y: -900            # north [m]
    heading_deg: 0     # direction of travel [deg], counter-clockwise from east

planner:
  type: pattern
  pattern: parallel_track  # IAMSAR PS: tracks along the drift (east for a static target)
  # datum: the prior's mean; half_extent: 2 sigma of the prior along and across the tracks

mission:
  duration: 300        # search time [s]
  dt: 1                # scan period [s]
  report_times: [25, 60, 120, 180, 300]   # cumulative detection probability reported at [s]
  snapshot_times: [25, 60, 180, 300]      # belief maps drawn at [s]
