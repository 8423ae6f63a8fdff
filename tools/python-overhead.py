#!/usr/bin/python3
"""The Python module's costs (docs/performance.md, "Issue 15"): castaway.run against its own mission
and the CLI's (and an older CLI, CASTAWAY_OLD, when given), run_mission against a Mission stepped by
hand, and a planner written in Python. Run from the repository root after a build."""
import json, os, statistics, subprocess, sys, time
OLD = os.environ.get("CASTAWAY_OLD", "build/castaway")
sys.path.insert(0, "build/python"); import castaway
import numpy as np
s = castaway.paper_scenario(); py, cli, old, inner = [], [], [], []
for i in range(9):
    t0 = time.perf_counter(); r = castaway.run(s); py.append(time.perf_counter() - t0); inner.append(r.wall_seconds)
    subprocess.run(["build/castaway", "run", "--out", "/tmp/ovh", "--force", "--quiet"], check=True)
    cli.append(json.load(open("/tmp/ovh/summary.json"))["timing_s"]["wall"])
    subprocess.run([OLD, "run", "--out", "/tmp/ovh-old", "--force", "--quiet"], check=True)
    old.append(json.load(open("/tmp/ovh-old/summary.json"))["timing_s"]["wall"])
print("run() call %.4f (fastest %.4f), its mission %.4f, CLI mission %.4f (fastest %.4f), older CLI mission %.4f (fastest %.4f)" % (
    statistics.median(py), min(py), statistics.median(inner), statistics.median(cli), min(cli), statistics.median(old), min(old)))
# The same search from objects, flown whole and step by step; a planner written in Python.
prior = castaway.prior_belief(castaway.Grid(), castaway.GaussianPrior())
radar = castaway.DetectionTable(castaway.RadarSensor())
uav = castaway.Searcher("vehicle", castaway.Vehicle(), radar, castaway.Pose(-900, -900, 0))
problem = castaway.SearchProblem(prior, castaway.StationaryTarget(), [uav], duration=300)
class Greedy9(castaway.Planner):
    def plan(self, problem):
        u = max(np.linspace(-1.1607, 1.1607, 9), key=lambda u: problem.rollout([float(u)])[0])
        return [[float(u)]]
whole, steps, python_planner = [], [], []
for i in range(9):
    t0 = time.perf_counter(); a = castaway.run_mission(problem, castaway.GreedyPlanner()); whole.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    m = castaway.Mission(problem); g = castaway.GreedyPlanner(); g.reset()
    while not m.done:
        if m.needs_plan(g): m.plan(g)
        m.advance(); m.predict(); m.observe()
    b = m.finish(); steps.append(time.perf_counter() - t0)
    assert np.array_equal(a.cumulative_pod, b.cumulative_pod)
    t0 = time.perf_counter(); c = castaway.run_mission(problem, Greedy9()); python_planner.append(time.perf_counter() - t0)
print("run_mission greedy %.4f, Mission by hand %.4f (%.0f us a step more), Python greedy (9 exact rollouts a scan) %.4f, P_300 %.4f" % (
    statistics.median(whole), statistics.median(steps), 1e6 * (statistics.median(steps) - statistics.median(whole)) / 300,
    statistics.median(python_planner), c.cumulative_pod[-1]))
