"""A mission's results as an xarray.Dataset, with coordinates and units (Debian's python3-xarray)."""

import numpy as np


def to_dataset(result, scenario=None):
    """The result of castaway.run as an xarray.Dataset.

    Variables, each with its ``units`` and ``long_name``:

    - ``cumulative_pod``, ``first_detection``, ``no_detection`` over ``time`` (the scans, [s]);
    - ``x``, ``y`` [m] and ``heading`` [rad] over ``searcher`` and ``track_time`` (the start
      and every scan, [s]);
    - ``belief`` (the normalised posterior per cell) over ``snapshot_time`` [s], ``row`` and
      ``column``, with the cells' centres ``cell_x`` (``snapshot_time``, ``column``) and ``cell_y``
      (``snapshot_time``, ``row``) [m]: a grid that follows the drift moves between snapshots.

    The arrays are copies (an xarray.Dataset owns its data). With ``scenario``, its name and
    source become attributes.
    """
    try:
        import xarray as xr
    except ImportError:
        raise ImportError(
            "castaway.to_dataset needs xarray: apt-get install python3-xarray (the package suggests it)"
        ) from None

    dt = float(result.times[0]) if len(result.times) else 0.0
    track_time = np.concatenate([[0.0], np.asarray(result.times)]) if dt else np.zeros(1)
    data = {
        "cumulative_pod": ("time", np.array(result.cumulative_pod), {"units": "1", "long_name": "P_k, Eq. (7)"}),
        "first_detection": ("time", np.array(result.first_detection), {"units": "1", "long_name": "p_k, Eq. (8)"}),
        "no_detection": ("time", np.array(result.no_detection), {"units": "1", "long_name": "q_k, Eq. (5)"}),
    }
    tracks = np.stack([np.array(result.positions(s)) for s in range(len(result.searchers))])
    data["x"] = (("searcher", "track_time"), tracks[:, :, 0], {"units": "m", "long_name": "east"})
    data["y"] = (("searcher", "track_time"), tracks[:, :, 1], {"units": "m", "long_name": "north"})
    data["heading"] = (
        ("searcher", "track_time"),
        tracks[:, :, 2],
        {"units": "rad", "long_name": "direction of travel, counter-clockwise from east"},
    )
    coords = {
        "time": ("time", np.array(result.times), {"units": "s", "long_name": "time of the scan"}),
        "track_time": ("track_time", track_time, {"units": "s", "long_name": "time of the pose"}),
        "searcher": ("searcher", list(result.searchers)),
    }
    snapshots = result.snapshot_times
    if snapshots:
        grids = [result.belief_grid(k) for k in range(len(snapshots))]
        rows, columns = grids[0]["rows"], grids[0]["columns"]
        data["belief"] = (
            ("snapshot_time", "row", "column"),
            np.stack([np.array(result.belief(k)) for k in range(len(snapshots))]),
            {"units": "1", "long_name": "posterior probability per cell"},
        )
        coords["snapshot_time"] = ("snapshot_time", np.array(snapshots), {"units": "s"})
        coords["cell_x"] = (
            ("snapshot_time", "column"),
            np.stack([g["x_min"] + g["cell_size"] * (np.arange(columns) + 0.5) for g in grids]),
            {"units": "m", "long_name": "east of the cell's centre"},
        )
        coords["cell_y"] = (
            ("snapshot_time", "row"),
            np.stack([g["y_min"] + g["cell_size"] * (np.arange(rows) + 0.5) for g in grids]),
            {"units": "m", "long_name": "north of the cell's centre"},
        )
    attrs = {"interrupted": int(result.interrupted), "plans": result.plans}
    if scenario is not None:
        attrs.update({"scenario": scenario.name, "source": scenario.source})
    return xr.Dataset(data, coords=coords, attrs=attrs)
