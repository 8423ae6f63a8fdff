# The paper's drifting-target search with anticipation (Bourgault, Furukawa and Durrant-Whyte
# 2003, Sect. 4.4): as examples/paper-drift-greedy.yaml, but planned over a 30 s horizon of 3
# piecewise-constant turn rates held 10 s each, re-planned every 10 s (receding horizon). The
# paper reports P_300 = 0.87 for this against 0.71 for greedy, at about 25 times the computation.
# The paper's wind direction parameters were lost: drift towards the east with a 10 degree spread
# is our choice. Format: docs/scenario.md.
name: paper-drift-receding
description: >-
  Paper Sect. 4.4, drifting target: wind drift towards the east (our choice of direction, 10 deg
  spread), Beta(4, 5) speed on [0, 60] m/s, leeway 1; 3 piecewise-constant turn rates held 10 s,
  re-planned every 10 s, 300 s (paper: P_300 = 0.87).

grid:                  # 4 km x 4 km at the start, moving with the mean drift (target.follow_drift)
  x_min: -2000         # west edge [m]
  y_min: -2000         # south edge [m]
  cell_size: 25        # [m]
  columns: 160
  rows: 160

prior:
  type: gaussian
  mean: [0, 0]         # [m]
  sigma: 500           # [m]

sensor:
  type: radar
  p_std: 0.8
  d_std: 250           # [m]
  altitude: 250        # [m]
  alpha: 0.004         # [1/m]
  alpha_std: 0.004     # [1/m]
  threshold: 1.0e-5

target:
  motion: wind_drift   # Eq. (18)
  drift_towards_deg: 90  # compass bearing the raft drifts to: east (our choice; the paper's was lost)
  direction_sd_deg: 10   # [deg] (our choice; the paper's was lost)
  speed_shape_a: 4     # Beta shape a of the wind speed (paper)
  speed_shape_b: 5     # Beta shape b (paper)
  max_wind_speed: 60   # v_max [m/s] (paper)
  leeway: 1.0          # target speed / wind speed (the paper: the raft moves at the wind velocity)
  follow_drift: true   # the grid moves with the mean drift (26.7 m/s east, 8 km in 300 s)

vehicle:
  speed: 50            # [m/s]
  max_turn_rate: 1.1607  # [rad/s]
  start: {x: -900, y: -900, heading_deg: 0}   # [m], [m], [deg] counter-clockwise from east

planner:
  type: piecewise_constant   # Sect. 3.1
  parameters: 3              # turn rates in the plan
  steps_per_parameter: 10    # scans each turn rate is held: a 30 s horizon at dt = 1 s
  replan_period: 10          # re-optimise every 10 scans, warm-started (receding horizon)
  seed: 1                    # random seed: the same seed gives the same plan
  max_evaluations: 150       # objective evaluations per plan (most plans stop sooner, at local_tolerance)
  local_tolerance: 0.03      # [rad/s] BOBYQA stops when a step changes a turn rate by less
  restarts: 1                # one round of global search from a random start besides the seeds'
  greedy_seed_on_replan: false  # replans start from the previous plan; greedy seeds the first only
  planning_cell_factor: 2    # rollouts on 50 m cells: 3x cheaper (P_300 0.897; 0.885 on 25 m cells)
  # objective, global, population, elite_fraction, global_share, planning_threshold and
  # max_seconds keep their defaults (docs/scenario.md). The flown path is scored on the 25 m grid.
  # Until issue 14's receding-horizon round: 300 evaluations, local_tolerance 1e-4, restarts 2 and
  # a greedy seed on every plan, P_300 = 0.89659 with 8582 evaluations (now 0.89665 with 2828).

mission:
  duration: 300        # [s]
  dt: 1                # [s]
  report_times: [60, 120, 180, 300]    # [s] (Fig. 8)
  snapshot_times: [60, 120, 180, 300]  # [s] (Fig. 7)
