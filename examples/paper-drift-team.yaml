# The paper's drifting-target search (Bourgault, Furukawa and Durrant-Whyte 2003, Sect. 4.2 and
# 4.4): the static case's prior, radar, aircraft and start, but the life raft drifts with the wind,
# Eq. (18). Greedy (one-step lookahead) planning for 300 s; the paper reports P_300 = 0.71.
# The paper's wind direction parameters (mean and standard deviation) were lost in the text we
# have (docs/scenario.md, target): drift towards the east with a 10 degree spread is our choice.
# Format: docs/scenario.md.
name: paper-drift-team
description: >-
  Paper Sect. 4.5, drifting target, with a second radar aircraft starting on the opposite side of
  the datum heading west. Team greedy (the joint one-step choice).

grid:                  # 4 km x 4 km about the prior mean at the start; it moves with the mean
  x_min: -2000         # drift (target.follow_drift), 26.7 m/s east: 8 km in 300 s
  y_min: -2000         # south edge [m]
  cell_size: 25        # side of a square cell [m]
  columns: 160         # cells west to east
  rows: 160            # cells south to north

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
  motion: wind_drift   # Eq. (18): wind direction Gaussian, wind speed Beta on [0, v_max]
  drift_towards_deg: 90  # compass bearing the raft drifts to: east (our choice; the paper's was lost)
  direction_sd_deg: 10   # standard deviation of the direction [deg] (our choice; the paper's was lost)
  speed_shape_a: 4     # Beta shape a of the wind speed (paper)
  speed_shape_b: 5     # Beta shape b of the wind speed (paper)
  max_wind_speed: 60   # v_max [m/s] (paper): mean wind speed 4/9 x 60 = 26.7 m/s
  leeway: 1.0          # target speed / wind speed: the paper moves the raft at the wind velocity
  convolution: automatic  # how the belief is convolved with the drift kernel
  follow_drift: true   # the grid moves with the mean drift, so it need not span the 8 km drift

vehicles:              # two of the paper's aircraft; each flies the scenario's radar
  - name: radar-1
    speed: 50            # [m/s]
    max_turn_rate: 1.1607  # [rad/s] (a 6 g turn at 50 m/s)
    start: {x: -900, y: -900, heading_deg: 0}    # [m], [m], [deg] counter-clockwise from east
  - name: radar-2
    speed: 50            # [m/s]
    max_turn_rate: 1.1607  # [rad/s] (a 6 g turn at 50 m/s)
    start: {x: 900, y: 900, heading_deg: 180}    # on the opposite side of the datum, heading west

team:
  separation: 150      # least distance between two aircraft at every scan [m]; 0 disables
  planning: centralised  # one shared belief; greedy makes the joint choice of both turn rates

planner:
  type: greedy         # one-step lookahead, Sect. 3.2
  coarse_samples: 9    # turn rates tried evenly over [-max_turn_rate, max_turn_rate] (odd keeps 0)
  turn_rate_tolerance: 5.0e-3  # refinement stops below this bracket width [rad/s]
  planning_threshold: 1.0e-4   # candidates scored neglecting the likelihood below this (0 = sensor.threshold)
  max_evaluations: 0   # objective evaluations per plan; 0 = no limit
  max_seconds: 0       # wall-clock time per plan [s]; 0 = no limit

mission:
  duration: 300        # search time [s]
  dt: 1                # scan period [s]
  report_times: [60, 120, 180, 300]    # cumulative detection probability reported at [s] (Fig. 8)
  snapshot_times: [60, 120, 180, 300]  # belief maps drawn at [s] (Fig. 6)
