#!/usr/bin/python3
"""Example 02 (the twin of 02_custom_sensor.cpp): a sensor model written in Python.

An infrared camera's logistic P(D | r) = p_max / (1 + exp((r - r50) / w)): a castaway.SensorModel
subclass, tabulated once by castaway.DetectionTable (the filter and the planners then use the
table, at C++ speed), flown greedily on the paper's search and checked by Monte Carlo trials."""
import math

import castaway
from _common import check, finish, value


class Logistic(castaway.SensorModel):
    def __init__(self, p_max=0.9, r50=150.0, width=30.0):
        super().__init__()
        self.p_max, self.r50, self.width = p_max, r50, width

    def detection_probability(self, ground_range):
        x = (ground_range - self.r50) / self.width
        return 0.0 if x > 700.0 else self.p_max / (1.0 + math.exp(x))  # exp overflows far out

    def range_below(self, threshold):  # where P(D | r) = threshold, in closed form
        if threshold >= self.p_max:
            return 0.0
        return max(0.0, self.r50 + self.width * math.log(self.p_max / threshold - 1.0))

    def name(self):
        return "logistic"


def sweep_area(p):
    """The integral of P(D | r) 2 pi r dr over the plane [m^2] (a Fermi-Dirac integral)."""
    x = p.r50 / p.width
    li2 = sum((-1.0 if k % 2 else 1.0) * math.exp(-k * x) / (k * k) for k in range(1, 201))
    return math.pi * p.p_max * (p.r50**2 + math.pi**2 * p.width**2 / 3.0) + 2 * math.pi * p.p_max * p.width**2 * li2


def paper_problem(detection):
    prior = castaway.prior_belief(castaway.Grid(), castaway.GaussianPrior())
    aircraft = castaway.Searcher("vehicle", castaway.Vehicle(), detection, castaway.Pose(-900.0, -900.0, 0.0))
    return castaway.SearchProblem(prior, castaway.StationaryTarget(), [aircraft])


camera = Logistic()
table = castaway.DetectionTable(camera)
value("window_radius_m", table.window_radius)
value("sweep_area_m2", table.sweep_area)
value("neglected_fraction", table.neglected_fraction)
value("sweep_area_closed_form_m2", sweep_area(camera))
check(abs(table.sweep_area / sweep_area(camera) - 1.0) < 1e-3, "the table's sweep area is the closed form's (1e-3)")

problem = paper_problem(table)
result = castaway.run_mission(problem, castaway.GreedyPlanner())
for t in (25, 60, 120, 180, 300):
    value(f"P_{t}", result.cumulative_pod_at(t))
radar = castaway.run_mission(paper_problem(castaway.DetectionTable(castaway.RadarSensor())), castaway.GreedyPlanner())
value("radar_P_300", radar.cumulative_pod_at(300.0))

# The truth: 4000 trials (seed 1); the filter's P_300 within 4 standard errors (a false alarm with
# probability 6e-5).
evaluation = castaway.evaluate(problem, result, trials=4000, seed=1)
k = evaluation.scan_at(300.0)
value("P_300_predicted", evaluation.predicted[k])
value("P_300_empirical", evaluation.empirical[k])
p = evaluation.predicted[k]
check(abs(evaluation.empirical[k] - p) < 4 * math.sqrt(p * (1 - p) / 4000), "the trials agree with the filter")
finish()
