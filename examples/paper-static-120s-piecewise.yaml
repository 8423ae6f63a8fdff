# The paper's 120 s comparison on the stationary target (Sect. 4.4), the optimised side:
# 12 piecewise-constant turn rates, each held 10 s, chosen once for the whole 120 s (open loop).
# The paper reports P_120 = 0.77 for this plan against 0.59 for greedy
# (examples/paper-static-120s-greedy.yaml). Format: docs/scenario.md.
name: paper-static-120s-piecewise
description: >-
  Paper Sect. 4.4, stationary target, 120 s: 12 piecewise-constant turn rates held 10 s each,
  optimised over the whole horizon for the probability of detection (paper: P_120 = 0.77).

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
  # The filter reads the likelihood down to 1e-9, so that P_120 is the plan's worth in the full
  # model: the 1e-5 window of the other examples leaves out 2.9e-5 of P_120, more than the best
  # plans differ by (docs/results.md, Fig. 5). The planner's rollouts keep their own window.
  threshold: 1.0e-9

target:
  motion: static

vehicle:
  speed: 50            # [m/s]
  max_turn_rate: 1.1607  # [rad/s]
  start: {x: -900, y: -900, heading_deg: 0}   # [m], [m], [deg] counter-clockwise from east

planner:
  type: piecewise_constant   # Sect. 3.1
  parameters: 12             # turn rates in the plan
  steps_per_parameter: 10    # scans each turn rate is held (10 s at dt = 1 s)
  objective: detection_probability   # J_P of Eq. (11)
  replan_period: 0           # 0 = fly the whole 120-step plan without re-optimising
  global: cross_entropy      # global stage before the local (L-BFGS) refinement
  seed: 1                    # random seed: the same seed gives the same plan
  max_evaluations: 6000      # objective evaluations per plan
  # population, elite_fraction, global_share, restarts, local_tolerance, planning_threshold
  # and max_seconds keep their defaults (docs/scenario.md).

mission:
  duration: 120        # [s]
  dt: 1                # [s]
  report_times: [30, 60, 90, 120]   # [s]
  snapshot_times: [60, 120]         # [s]
