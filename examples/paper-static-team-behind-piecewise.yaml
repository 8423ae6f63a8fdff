# The paper's stationary-target search (Bourgault, Furukawa and Durrant-Whyte 2003, Sect. 4.4):
# a Gaussian prior at the origin, one radar-carrying aircraft starting south-west of it, greedy
# (one-step lookahead) planning for 300 s. The paper reports P_300 ~ 0.91.
# Every key is written out with its default value; the format is described in docs/scenario.md.
# This file is embedded in the library as castaway::paper_scenario().
name: paper-static-team-behind-piecewise
description: >-
  Paper Sect. 4.4, stationary target, the two aircraft of paper-static-team-behind planned together
  open loop: 2 x 12 turn rates held 10 s each (24 parameters), maximising P_120.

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

vehicles:              # two of the paper's aircraft; each flies the scenario's radar
  - name: radar-1
    speed: 50            # [m/s]
    max_turn_rate: 1.1607  # [rad/s] (a 6 g turn at 50 m/s)
    start: {x: -900, y: -900, heading_deg: 0}    # [m], [m], [deg] counter-clockwise from east
  - name: radar-2
    speed: 50            # [m/s]
    max_turn_rate: 1.1607  # [rad/s] (a 6 g turn at 50 m/s)
    start: {x: -1100, y: -900, heading_deg: 0}   # launched from the same base, 200 m behind

team:
  separation: 150      # least distance between two aircraft at every scan [m]; 0 disables
  planning: centralised  # one shared belief; both aircraft's parameters optimised together

planner:
  type: piecewise_constant   # Sect. 3.1, both aircraft's parameters optimised together
  parameters: 12       # turn rates per aircraft
  steps_per_parameter: 10    # each held 10 scans
  max_evaluations: 6000      # objective rollouts

mission:
  duration: 120        # search time [s]
  dt: 1                # scan period [s]
  report_times: [25, 60, 120]   # cumulative detection probability reported at [s]
  snapshot_times: [25, 60, 120]   # belief maps drawn at [s]
