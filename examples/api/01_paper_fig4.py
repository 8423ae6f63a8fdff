#!/usr/bin/python3
"""Example 01 (the twin of 01_paper_fig4.cpp): the paper's Fig. 4 built in code, no scenario file.

The 4 km square of 25 m cells, a Gaussian prior of sigma 500 m at the origin, a stationary target,
the paper's radar on the aircraft (50 m/s, at most 1.1607 rad/s) from (-900 m, -900 m), heading
east, planned greedily for 300 one-second scans."""
import castaway
from _common import check, finish, value

prior = castaway.prior_belief(castaway.Grid(), castaway.GaussianPrior())  # 160 x 160 cells, sigma 500 m
radar = castaway.DetectionTable(castaway.RadarSensor())  # Eq. (19)-(21), tabulated for the filter
aircraft = castaway.Searcher("vehicle", castaway.Vehicle(), radar, castaway.Pose(-900.0, -900.0, 0.0))
problem = castaway.SearchProblem(prior, castaway.StationaryTarget(), [aircraft], duration=300.0, dt=1.0)
result = castaway.run_mission(problem, castaway.GreedyPlanner())

for t in (25, 60, 120, 180, 300):
    value(f"P_{t}", result.cumulative_pod_at(t))
mttd = result.mean_time_to_detection
value("MTTD_within_search_s", mttd["within_search"])
value("MTTD_lower_bound_s", mttd["lower_bound"])
value("MTTD_estimate_s", mttd["estimate"])

# The paper's P_300 is 0.91; castaway's reproduction (docs/results.md) is 0.925.
p300 = result.cumulative_pod_at(300.0)
check(abs(p300 - 0.925) < 5e-4, "P_300 is docs/results.md's 0.925 (to 5e-4)")
# The same search read from the paper's scenario file flies the same bits.
check(castaway.run(castaway.paper_scenario()).cumulative_pod_at(300.0) == p300,
      "the scenario file's search gives the same P_300 to the bit")
finish()
