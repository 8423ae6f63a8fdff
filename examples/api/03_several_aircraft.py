#!/usr/bin/python3
"""Example 03 (the twin of 03_several_aircraft.cpp): two aircraft from opposite sides of the datum
on one shared belief, greedy's joint choice of both turn rates, kept 150 m apart."""
import math

import numpy as np

import castaway
from _common import check, finish, value

prior = castaway.prior_belief(castaway.Grid(), castaway.GaussianPrior())
radar = castaway.DetectionTable(castaway.RadarSensor())
team = [
    castaway.Searcher("radar-1", castaway.Vehicle(), radar, castaway.Pose(-900.0, -900.0, 0.0)),  # heading east
    castaway.Searcher("radar-2", castaway.Vehicle(), radar, castaway.Pose(900.0, 900.0, math.pi)),  # west
]
problem = castaway.SearchProblem(prior, castaway.StationaryTarget(), team, separation=150.0)
result = castaway.run_mission(problem, castaway.GreedyPlanner())
for t in (60, 120, 300):
    value(f"P_{t}", result.cumulative_pod_at(t))
alone = castaway.SearchProblem(prior, castaway.StationaryTarget(), team[:1])
value("one_aircraft_P_120", castaway.run_mission(alone, castaway.GreedyPlanner()).cumulative_pod_at(120.0))



def total(values):
    """The sum in scan order (as Track::detected_total adds them)."""
    t = 0.0
    for v in values:
        t += float(v)
    return t


shares = [result.detected(s) for s in range(2)]  # each scan's p_k split between the aircraft
for s, name in enumerate(result.searchers):
    key = name.replace("-", "_")
    value(f"share_120_{key}", total(shares[s][:120]))
    value(f"share_300_{key}", total(shares[s]))
value("least_separation_m", result.least_separation)
check(abs(sum(np.sum(x) for x in shares) - result.cumulative_pod_at(300.0)) < 1e-12, "the shares sum to P_300")
check(result.least_separation >= 150.0, "the aircraft kept at least 150 m apart")
finish()
