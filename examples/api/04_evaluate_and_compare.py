#!/usr/bin/python3
"""Example 04 (the twin of 04_evaluate_and_compare.cpp): the paper's search evaluated against the
truth, then greedy, receding horizon and lawnmower compared with 2000 trials each (seed 1), the
table printed and plotted."""
import math
import pathlib
import sys

import castaway
from _common import check, finish, value

scenario = castaway.paper_scenario()
prepared = castaway.prepare(scenario)
mission = castaway.run_mission(prepared.problem, prepared.planner)
evaluation = castaway.evaluate(prepared.problem, mission, trials=2000, seed=1)
k = evaluation.scan_at(300.0)
value("evaluation_P_300_predicted", evaluation.predicted[k])
value("evaluation_P_300_empirical", evaluation.empirical[k])
value("evaluation_detected", evaluation.detected)

rows = castaway.compare_planners([scenario], ["greedy", "receding_horizon", "lawnmower"], trials=2000, seed=1)
print(castaway.comparison_markdown(rows))
for row in rows:
    value(f"P_300_predicted_{row.planner}", row.predicted[-1])
    value(f"P_300_empirical_{row.planner}", row.empirical[-1])
    p = row.predicted[-1]
    check(abs(row.empirical[-1] - p) < 4 * math.sqrt(p * (1 - p) / 2000), f"{row.planner}: the trials agree")

# The table as a picture: each planner's P_t and its trials' band at the report times.
folder = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else None
if folder is not None:
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot

    figure, axes = pyplot.subplots(figsize=(6, 4))
    for row in rows:
        axes.plot(row.times, row.predicted, marker="o", label=f"{row.planner} (filter)")
        axes.fill_between(row.times, row.lower, row.upper, alpha=0.2)
    axes.set_xlabel("time [s]")
    axes.set_ylabel("P(found by t)")
    axes.legend()
    folder.mkdir(parents=True, exist_ok=True)
    picture = folder / "comparison.png"
    try:
        with open(picture, "xb") as out:  # a new file: nothing already there is replaced
            figure.savefig(out, format="png", dpi=100)
    except FileExistsError:
        print(f"{picture}: already there; remove it or choose another folder", file=sys.stderr)
        sys.exit(2)
    print("wrote", picture)
finish()
