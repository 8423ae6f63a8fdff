"""Missions flown from Python: the CLI's numbers to the bit, arrays that view the result."""
import gc
import json
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import castaway

from conftest import EXAMPLES


def test_the_paper_search_finds_what_the_paper_reports(paper_result):
    p = paper_result.cumulative_pod
    assert p.shape == (300,)
    assert abs(p[-1] - 0.925) < 0.005  # the paper: 0.91; castaway's reproduction 0.925
    assert np.all(np.diff(p) >= 0.0)
    assert paper_result.cumulative_pod_at(120.0) == p[119]


def test_the_per_scan_records_hold_together(paper_result):
    q = paper_result.no_detection
    p = paper_result.first_detection
    P = paper_result.cumulative_pod
    np.testing.assert_allclose(1.0 - np.cumprod(q), P, rtol=0, atol=1e-12)  # Eq. (6)-(7)
    np.testing.assert_allclose(np.cumsum(p), P, rtol=0, atol=1e-12)  # Eq. (8)
    np.testing.assert_array_equal(paper_result.times, np.arange(1.0, 301.0))


@pytest.mark.parametrize(
    "example",
    [
        "paper-static-greedy.yaml",
        "paper-drift-receding.yaml",
        "paper-static-120s-piecewise.yaml",
        "paper-static-team-behind.yaml",
        "raft-2h-greedy.yaml",
    ],
)
def test_python_and_the_command_line_give_the_same_bits(cli, tmp_path, example):
    scenario = castaway.load_scenario(str(EXAMPLES / example))
    result = castaway.run(scenario)
    subprocess.run([cli, "run", str(EXAMPLES / example), "--out", str(tmp_path), "--quiet"], check=True)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["result"]["final_cumulative_pod"] == float(result.cumulative_pod[-1])
    for t, p in summary["result"]["cumulative_pod_at"].items():
        assert result.cumulative_pod_at(float(t)) == p
    mine = castaway.summary(scenario, result)
    assert mine["result"] == summary["result"]


def test_arrays_are_read_only_views_that_keep_the_result_alive(paper):
    result = castaway.run(paper)
    pod = result.cumulative_pod
    belief = result.belief(0)
    assert not pod.flags.writeable and not belief.flags.writeable
    assert not pod.flags.owndata
    with pytest.raises(ValueError):
        pod[0] = 1.0
    expected = float(pod[-1])
    del result
    gc.collect()
    assert float(pod[-1]) == expected  # the view still holds the result
    assert belief.shape == (160, 160)


def test_a_snapshot_is_the_normalised_posterior(paper_result):
    # The mass outside the grid (1.3e-4 of the prior) is never scanned: normalised, it is f0 / Q_k
    # after k scans without a detection, and the grid holds the rest.
    times = paper_result.snapshot_times
    assert times == [25.0, 60.0, 180.0, 300.0]
    undetected = [1.0 - paper_result.cumulative_pod_at(t) for t in times]
    f0 = (1.0 - paper_result.belief(0).sum()) * undetected[0]
    assert 1e-4 < f0 < 1.5e-4
    for k, q in enumerate(undetected):
        b = paper_result.belief(k)
        assert np.all(b >= 0.0)
        assert abs(b.sum() - (1.0 - f0 / q)) < 1e-9
    with pytest.raises(IndexError):
        paper_result.belief(4)


def test_the_track_starts_where_the_scenario_says_and_keeps_its_speed(paper_result):
    xyh = paper_result.positions(0)
    assert xyh.shape == (301, 3)
    np.testing.assert_array_equal(xyh[0], [-900.0, -900.0, 0.0])
    steps = np.hypot(np.diff(xyh[:, 0]), np.diff(xyh[:, 1]))
    assert np.all(steps <= 50.0 + 1e-9)  # 50 m/s for 1 s: a chord of the flown arc
    assert np.all(steps > 45.0)
    assert paper_result.searchers == ["aircraft"] or len(paper_result.searchers) == 1
    with pytest.raises(IndexError):
        paper_result.positions(1)


def test_progress_is_called_after_every_scan(paper):
    seen = []
    castaway.run(paper, progress=lambda step, steps, pod: seen.append((step, steps, pod)))
    assert [s for s, _, _ in seen] == list(range(1, 301))
    assert all(steps == 300 for _, steps, _ in seen)
    pods = [p for _, _, p in seen]
    assert pods == sorted(pods)


def test_an_exception_in_progress_stops_the_run_and_propagates(paper):
    def fail(step, steps, pod):
        if step == 10:
            raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        castaway.run(paper, progress=fail)


def test_the_gil_is_released_while_a_mission_flies():
    scenario = castaway.load_scenario(str(EXAMPLES / "paper-drift-receding.yaml"))
    ticks = 0
    done = threading.Event()

    def fly():
        castaway.run(scenario)
        done.set()

    flight = threading.Thread(target=fly)
    flight.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    flight.join()
    assert ticks > 20  # the receding example flies for about 0.13 s


def long_search():
    """The 12 x 10 s plan with a budget of 10^6 evaluations: a minute of planning before its first scan."""
    text = (EXAMPLES / "paper-static-120s-piecewise.yaml").read_text()
    assert "max_evaluations: 6000" in text
    return castaway.parse_scenario(text.replace("max_evaluations: 6000", "max_evaluations: 1000000"), "long.yaml")


@pytest.mark.parametrize("after", [0.2, 0.6])
def test_ctrl_c_stops_a_run_within_a_second_with_its_partial_result(after):
    scenario = long_search()
    timer = threading.Timer(after, lambda: os.kill(os.getpid(), signal.SIGINT))
    started = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt) as caught:
        castaway.run(scenario)
    elapsed = time.monotonic() - started
    timer.join()
    partial = caught.value.result
    assert partial.interrupted
    assert len(partial.cumulative_pod) < 120
    assert elapsed < after + 1.0  # within a second of the signal
    # Python's own handler is back: Ctrl-C outside a run is a KeyboardInterrupt again.
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_a_run_on_another_thread_leaves_ctrl_c_to_python():
    scenario = castaway.paper_scenario()
    results = []
    flight = threading.Thread(target=lambda: results.append(castaway.run(scenario)))
    flight.start()
    flight.join()
    assert not results[0].interrupted
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_help_says_what_run_does_and_in_what_units():
    doc = castaway.run.__doc__
    assert "castaway run" in doc and "seconds" in doc and "metres" in doc
    assert "KeyboardInterrupt" in doc
    assert castaway.__doc__ and "Units" in castaway.__doc__


def test_the_same_scenario_flies_the_same_bits_twice(paper, paper_result):
    again = castaway.run(paper)
    np.testing.assert_array_equal(again.cumulative_pod, paper_result.cumulative_pod)
    np.testing.assert_array_equal(again.positions(0), paper_result.positions(0))


def test_a_team_has_a_track_and_a_name_per_aircraft():
    scenario = castaway.load_scenario(str(EXAMPLES / "paper-static-team-behind.yaml"))
    result = castaway.run(scenario)
    assert len(result.searchers) == 2
    assert len(set(result.searchers)) == 2
    first, second = result.positions(0), result.positions(1)
    assert first.shape == second.shape == (len(result.times) + 1, 3)
    assert not np.array_equal(first, second)


def test_the_arrays_are_float64_and_index_the_scans(paper_result):
    for a in (paper_result.times, paper_result.cumulative_pod, paper_result.first_detection, paper_result.no_detection):
        assert a.dtype == np.float64
        assert a.shape == (300,)
    assert np.all((paper_result.no_detection > 0.0) & (paper_result.no_detection <= 1.0))


def test_the_summary_names_its_scenario_and_counts_its_work(paper, paper_result):
    s = castaway.summary(paper, paper_result)
    assert s["scenario"]["name"] == "paper-static-greedy"
    assert s["result"]["cumulative_pod_at"]["300"] == float(paper_result.cumulative_pod[-1])
    assert paper_result.plans == 300
    assert paper_result.evaluations > 300
    assert 0.0 < paper_result.planning_seconds <= paper_result.wall_seconds


def test_the_interrupted_result_is_a_mission_result():
    scenario = long_search()
    timer = threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt) as caught:
        castaway.run(scenario)
    timer.join()
    assert isinstance(caught.value.result, castaway.MissionResult)
    # A Ctrl-C outside a run is Python's again.
    timer = threading.Timer(0.05, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        time.sleep(2.0)
    timer.join()


def test_the_package_says_what_it_holds():
    assert set(castaway.__all__) >= {"run", "load_scenario", "parse_scenario", "paper_scenario", "summary"}
    for name in castaway.__all__:
        assert getattr(castaway, name).__doc__, name


def test_a_stop_from_another_thread_ends_a_run_with_its_partial_result():
    scenario = long_search()
    stop = castaway.Stop()
    results = []
    flight = threading.Thread(target=lambda: results.append(castaway.run(scenario, stop=stop)))
    started = time.monotonic()
    flight.start()
    time.sleep(0.2)
    assert not stop.is_set()
    stop.set()
    flight.join(timeout=5.0)
    assert not flight.is_alive()
    assert time.monotonic() - started < 0.2 + 1.0
    assert stop.is_set()
    assert results[0].interrupted
    assert len(results[0].cumulative_pod) < 120
