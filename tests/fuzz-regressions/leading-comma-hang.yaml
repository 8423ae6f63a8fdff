# The paper's stationary-target search flown as a lawnmower: east-west tracks one sweep width
# apart over the prior's 2-sigma box. A baseline for the Bayesian planners; the rest is
,# examples/paper-static-greedy.yaml. Format: docs/scenario.md.
name: paper-static-pattern-lawnmower
descri# A sensitivity #ase of examptples/pi