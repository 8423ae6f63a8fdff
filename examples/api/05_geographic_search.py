#!/usr/bin/python3
"""Example 05 (the twin of 05_geographic_search.cpp): a life raft at 61 N 4 E searched on the
clock, and the files the team loads written as `castaway run` writes them: summary, figures,
GeoJSON, KML, NetCDF and each aircraft's QGroundControl .plan and .waypoints route.

Usage: 05_geographic_search.py OUTPUT_FOLDER [SCENARIO]"""
import json
import pathlib
import sys

import castaway
from _common import check, finish, value

here = pathlib.Path(__file__).resolve().parent
folder = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out/05_geographic_search_py")
scenario = castaway.load_scenario(sys.argv[2] if len(sys.argv) > 2 else str(here.parent / "raft-geo-point.yaml"))
result = castaway.run(scenario)
for t in scenario.report_times:
    value(f"P_{int(t)}", result.cumulative_pod_at(t))
value("MTTD_lower_bound_s", result.mean_time_to_detection["lower_bound"])

written = castaway.write_outputs(scenario, result, str(folder), replace=True)
print("wrote:", " ".join(sorted(written)))
check(all((folder / name).stat().st_size > 0 for name in written), "every file is there and not empty")
for name in written:
    if name.endswith(".plan"):
        items = json.loads((folder / name).read_text())["mission"]["items"]
        value(f"route_waypoints_{name[len('route_'):-len('.plan')]}", len(items))
features = json.loads((folder / "search.geojson").read_text())["features"]
check(sum(f["properties"]["kind"] == "flown_path" for f in features) == len(result.searchers),
      "the GeoJSON has a flown path per aircraft")
finish()
