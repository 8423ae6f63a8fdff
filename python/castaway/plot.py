"""Pictures of a search (matplotlib, Debian's python3-matplotlib): the belief with the paths
flown, the paths alone, and P_k over time, from a castaway.run result or from the output folder
``castaway run`` wrote (its trajectory.csv). Each function returns a matplotlib Figure (made
without pyplot: no window, no global state); ``figure.savefig("name.png")`` writes it.
"""

import csv
import pathlib

import numpy as np


def _figure():
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise ImportError("castaway.plot needs matplotlib: apt-get install python3-matplotlib") from None

    figure = Figure(figsize=(7.0, 5.5), layout="constrained")
    return figure, figure.add_subplot()


def _flown(source):
    """{searcher: (times [s], x [m], y [m])} and (times [s], P_k) of a result or an output folder."""
    if hasattr(source, "cumulative_pod"):
        track_times = np.concatenate([[0.0], np.asarray(source.times)])
        tracks = {}
        for k, name in enumerate(source.searchers):
            xyh = np.asarray(source.positions(k))
            tracks[name] = (track_times, xyh[:, 0], xyh[:, 1])
        return tracks, (np.asarray(source.times), np.asarray(source.cumulative_pod))
    folder = pathlib.Path(source)
    path = folder / "trajectory.csv"
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no trajectory.csv (is {folder} a folder castaway run wrote?)")
    rows = {}
    pod = {}
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        missing = {"step", "time_s", "vehicle", "x_m", "y_m", "P"} - set(reader.fieldnames or [])
        if missing:
            raise ValueError(f"{path}: no column {', '.join(sorted(missing))} (not a trajectory castaway wrote)")
        for row in reader:
            try:
                t = float(row["time_s"])
                rows.setdefault(row["vehicle"], []).append((t, float(row["x_m"]), float(row["y_m"])))
                if int(row["step"]) > 0:
                    pod[t] = float(row["P"])
            except (TypeError, ValueError) as e:
                raise ValueError(f"{path}:{reader.line_num}: {e}") from None
    tracks = {name: tuple(np.array(c) for c in zip(*points)) for name, points in rows.items()}
    times = np.array(sorted(pod))
    return tracks, (times, np.array([pod[t] for t in times]))


def pod(source, label=None):
    """P_k, the probability that the target was found by each scan, over time [s]."""
    figure, ax = _figure()
    _, (times, values) = _flown(source)
    ax.plot(times, values, label=label)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("cumulative probability of detection P_k")
    ax.set_ylim(0.0, 1.0)
    ax.grid(True, alpha=0.3)
    if label:
        ax.legend()
    return figure


def paths(source):
    """The paths flown, east and north [m], each searcher's start marked."""
    figure, ax = _figure()
    tracks, _ = _flown(source)
    for name, (_, x, y) in tracks.items():
        (line,) = ax.plot(x, y, label=name)
        ax.plot(x[:1], y[:1], "o", color=line.get_color())
    ax.set_xlabel("x east [m]")
    ax.set_ylabel("y north [m]")
    ax.set_aspect("equal")
    ax.legend()
    return figure


def belief(result, index=-1):
    """Snapshot `index` of a result's belief on its grid, with the paths flown up to its time."""
    times = result.snapshot_times
    if not times:
        raise ValueError("the result kept no belief (the scenario's snapshot_times is empty)")
    index = range(len(times))[index]
    grid = result.belief_grid(index)
    x0, y0, c = grid["x_min"], grid["y_min"], grid["cell_size"]
    extent = (x0, x0 + c * grid["columns"], y0, y0 + c * grid["rows"])
    figure, ax = _figure()
    image = ax.imshow(np.asarray(result.belief(index)), origin="lower", extent=extent, cmap="viridis")
    figure.colorbar(image, ax=ax, label="probability per cell")
    tracks, _ = _flown(result)
    for name, (t, x, y) in tracks.items():
        flown = t <= times[index] + 1e-9
        ax.plot(x[flown], y[flown], color="white", linewidth=1.2)
        ax.plot(x[:1], y[:1], "o", color="white")
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_xlabel("x east [m]")
    ax.set_ylabel("y north [m]")
    ax.set_title(f"t = {times[index]:g} s, P = {result.cumulative_pod_at(times[index]):.3f}")
    return figure
