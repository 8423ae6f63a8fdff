# The paper's 120 s comparison on the stationary target (Sect. 4.4), the greedy side:
# one-step lookahead for 120 s. The paper reports P_120 = 0.59 for this path against 0.77 for
# the piecewise-constant plan (examples/paper-static-120s-piecewise.yaml). Format: docs/scenario.md.
name: paper-static-120s-greedy
description: >-
  Paper Sect. 4.4, stationary target, 120 s: greedy one-step lookahead (paper: P_120 = 0.59).

grid:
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
  motion: static

vehicle:
  speed: 50            # [m/s]
  max_turn_rate: 1.1607  # [rad/s]
  start: {x: -900, y: -900, heading_deg: 0}   # [m], [m], [deg] counter-clockwise from east

planner:
  type: greedy
  coarse_samples: 9
  turn_rate_tolerance: 5.0e-3  # [rad/s]
  planning_threshold: 1.0e-4
  max_evaluations: 0   # 0 = no limit
  max_seconds: 0       # [s]; 0 = no limit

mission:
  duration: 120        # [s]
  dt: 1                # [s]
  report_times: [30, 60, 90, 120]   # [s]
  snapshot_times: [60, 120]         # [s]
