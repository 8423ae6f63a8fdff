"""The library as Python objects: searches built in code, planners and sensors written in Python
flown inside the C++ mission, a mission step by step, evaluation, comparison and output files."""
import gc
import json
import math
import pathlib

import numpy as np
import pytest

import castaway

from conftest import EXAMPLES

U_MAX = castaway.Vehicle().max_turn_rate


def paper_problem(motion=None, detection=None, duration=300.0, **options):
    """The paper's search (Sect. 4.4) in code: 160 x 160 cells of 25 m, a Gaussian of sigma 500 m,
    the radar on the paper's aircraft from (-900 m, -900 m)."""
    prior = castaway.prior_belief(castaway.Grid(), castaway.GaussianPrior())
    detection = detection or castaway.DetectionTable(castaway.RadarSensor())
    aircraft = castaway.Searcher("vehicle", castaway.Vehicle(), detection, castaway.Pose(-900.0, -900.0, 0.0))
    return castaway.SearchProblem(prior, motion or castaway.StationaryTarget(), [aircraft], duration=duration, **options)


def drifting_team(duration):
    """The paper's drifting target (10 degrees of direction spread) and two aircraft, the second
    launched 5 s in."""
    drift = castaway.KernelMotion(castaway.WindDrift(direction_sd=math.radians(10.0)))
    radar = castaway.DetectionTable(castaway.RadarSensor())
    team = [
        castaway.Searcher("a", castaway.Vehicle(), radar, castaway.Pose(-900.0, -900.0, 0.0)),
        castaway.Searcher("b", castaway.Vehicle(), radar, castaway.Pose(900.0, 900.0, math.pi), launch_time=5.0),
    ]
    prior = castaway.prior_belief(castaway.Grid(), castaway.GaussianPrior())
    return castaway.SearchProblem(prior, drift, team, duration=duration, snapshot_times=[duration])


def test_the_paper_search_built_from_objects_is_the_scenario_files_to_the_bit(paper_result):
    result = castaway.run_mission(paper_problem(), castaway.GreedyPlanner())
    np.testing.assert_array_equal(result.cumulative_pod, paper_result.cumulative_pod)
    np.testing.assert_array_equal(result.positions(), paper_result.positions())


def test_a_prepared_scenario_flies_as_run_flies_it():
    scenario = castaway.load_scenario(str(EXAMPLES / "paper-drift-greedy.yaml"))
    prepared = castaway.prepare(scenario)
    assert prepared.problem.scans == round(scenario.duration / scenario.dt)
    flown = castaway.run_mission(prepared.problem, prepared.planner)
    np.testing.assert_array_equal(flown.cumulative_pod, castaway.run(scenario).cumulative_pod)


@pytest.mark.parametrize("predict_first", [False, True])
def test_a_mission_stepped_by_hand_is_run_missions_to_the_bit(predict_first):
    problem = drifting_team(30.0)
    flown = castaway.run_mission(problem, castaway.GreedyPlanner())
    mission = castaway.Mission(problem)
    greedy = castaway.GreedyPlanner()
    greedy.reset()
    while not mission.done:
        if mission.needs_plan(greedy):
            plan = mission.plan(greedy)
            assert len(plan.controls) == 2
        if predict_first:
            mission.predict()
        mission.advance()
        if not predict_first:
            mission.predict()
        record = mission.observe()
        assert record.step == mission.step and record.cumulative_pod == mission.cumulative_pod
    result = mission.finish()
    np.testing.assert_array_equal(result.cumulative_pod, flown.cumulative_pod)
    np.testing.assert_array_equal(result.belief(0), flown.belief(0))
    assert result.plans == flown.plans and not result.interrupted


def test_a_mission_flies_the_callers_turn_rates_clamped_to_the_vehicles_limit():
    mission = castaway.Mission(paper_problem(duration=3.0))
    limited = castaway.Mission(paper_problem(duration=3.0))
    mission.advance([10.0])
    limited.advance([U_MAX])
    assert mission.poses[0].heading == limited.poses[0].heading
    assert mission.poses[0].heading == pytest.approx(U_MAX)  # 1 s at the limit


def test_calls_out_of_order_raise_and_change_nothing():
    mission = castaway.Mission(paper_problem(duration=2.0))
    with pytest.raises(RuntimeError, match="needs advance"):
        mission.observe()
    with pytest.raises(RuntimeError, match="no plan"):
        mission.advance()
    with pytest.raises(ValueError, match="team of 1"):
        mission.advance([0.0, 0.0])
    mission.predict()
    with pytest.raises(RuntimeError, match="already predicted"):
        mission.predict()
    with pytest.raises(RuntimeError, match="has begun"):
        mission.plan(castaway.GreedyPlanner())
    assert mission.step == 0
    mission.advance([0.0])
    assert mission.observe().step == 1
    assert mission.time == 1.0
    result = mission.finish()
    assert result.interrupted and len(result.cumulative_pod) == 1
    with pytest.raises(RuntimeError, match="finished"):
        mission.advance([0.0])


def test_a_decentralised_problem_is_refused_by_the_step_by_step_mission():
    scenario = castaway.load_scenario(str(EXAMPLES / "paper-static-team-behind-lossy.yaml"))
    problem = castaway.prepare(scenario).problem
    assert problem.decentralised
    with pytest.raises(ValueError, match="decentralised"):
        castaway.Mission(problem)


class SteadyTurn(castaway.Planner):
    """A planner written in Python: one steady turn rate, replanned every `period` scans."""

    def __init__(self, u, period=1):
        super().__init__()
        self.u, self.period, self.plans, self.problems = u, period, 0, []

    def plan(self, problem):
        self.plans += 1
        self.problems.append(problem)
        assert problem.dt == 1.0 and problem.team_size == 1
        return [[self.u] * self.period]

    def replan_period(self):
        return self.period

    def reset(self):
        self.plans = 0


def test_a_python_planner_flies_inside_the_mission_as_its_commands_flown_by_hand():
    planner = SteadyTurn(0.2, period=7)
    result = castaway.run_mission(paper_problem(duration=60.0), planner)
    assert planner.plans == result.plans == math.ceil(60 / 7)
    mission = castaway.Mission(paper_problem(duration=60.0))
    while not mission.done:
        mission.advance([0.2])
        mission.predict()
        mission.observe()
    np.testing.assert_array_equal(result.cumulative_pod, mission.finish().cumulative_pod)


def test_a_planning_problem_expires_with_its_call():
    planner = SteadyTurn(0.0)
    castaway.run_mission(paper_problem(duration=2.0), planner)
    with pytest.raises(RuntimeError, match="valid only during"):
        planner.problems[0].belief


def test_an_exception_in_a_python_planner_stops_the_mission_and_propagates():
    class Broken(castaway.Planner):
        def __init__(self):
            super().__init__()

        def plan(self, problem):
            raise ZeroDivisionError("no plan today")

    with pytest.raises(ZeroDivisionError, match="no plan today"):
        castaway.run_mission(paper_problem(duration=5.0), Broken())


def test_a_python_greedy_planner_scores_its_candidates_with_exact_rollouts():
    class Greedy(castaway.Planner):
        def __init__(self):
            super().__init__()

        def plan(self, problem):
            u = max(np.linspace(-U_MAX, U_MAX, 9), key=lambda u: problem.rollout([float(u)])[0])
            detected, time_undetected = problem.rollout([float(u)])
            assert 0.0 <= detected <= 1.0 and time_undetected == pytest.approx(problem.dt)
            return castaway.Plan([[float(u)]], detected)

    result = castaway.run_mission(paper_problem(duration=120.0), Greedy())
    reference = castaway.run_mission(paper_problem(duration=120.0), castaway.GreedyPlanner())
    # The same one-step choice over 9 samples without refinement: close to castaway's greedy.
    assert abs(result.cumulative_pod_at(120.0) - reference.cumulative_pod_at(120.0)) < 0.05


class PythonDisc(castaway.SensorModel):
    """DiscSensor's model, written in Python: the same formula and window, so the same table."""

    def __init__(self, p_max=0.9, radius=200.0, edge_width=100.0):
        super().__init__()
        self.p_max, self.radius, self.edge = p_max, radius, edge_width

    def detection_probability(self, r):
        if r <= self.radius:
            return self.p_max
        if r >= self.radius + self.edge:
            return 0.0
        return self.p_max * 0.5 * (1.0 + math.cos(math.pi * (r - self.radius) / self.edge))

    def range_below(self, threshold):
        if threshold >= self.p_max:
            return self.radius
        return self.radius + self.edge * math.acos(2.0 * threshold / self.p_max - 1.0) / math.pi

    def name(self):
        return "python-disc"


def test_a_sensor_written_in_python_flies_as_the_same_sensor_in_cpp():
    python_table = castaway.DetectionTable(PythonDisc())
    cpp_table = castaway.DetectionTable(castaway.DiscSensor())
    assert python_table.sweep_area == cpp_table.sweep_area
    assert python_table.window_radius == cpp_table.window_radius
    a = castaway.run_mission(paper_problem(detection=python_table, duration=60.0), castaway.GreedyPlanner())
    b = castaway.run_mission(paper_problem(detection=cpp_table, duration=60.0), castaway.GreedyPlanner())
    np.testing.assert_array_equal(a.cumulative_pod, b.cumulative_pod)
    # Its sweep area is the integral of P(D | r) 2 pi r dr (a fine quadrature).
    r = np.linspace(0.0, 300.0, 300001)
    p = np.array([PythonDisc().detection_probability(x) for x in r[::100]])
    closed = np.trapz(p * 2 * np.pi * r[::100], r[::100])
    assert python_table.sweep_area == pytest.approx(closed, rel=2e-3)


def test_the_filter_stepped_by_hand_is_the_missions():
    problem = drifting_team(10.0)
    flown = castaway.run_mission(problem, castaway.RandomWalkPlanner(seed=3, hold=4))
    radar = problem.searchers[0].detection
    kept = castaway.SearchFilter(problem.prior, problem.motion, [radar, radar])
    positions = [flown.positions(0), flown.positions(1)]
    for k in range(1, 11):
        kept.predict(1.0)
        scans = [
            castaway.Scan(float(k), s, castaway.Pose(*positions[s][k]))
            for s in range(2)
            if problem.searchers[s].launch_time <= k - 1
        ]
        record = kept.observe(scans)
        assert record.cumulative_pod == flown.cumulative_pod[k - 1]
    assert kept.belief.total_mass == pytest.approx(1.0)


def test_a_belief_view_keeps_its_belief_alive_and_is_read_only():
    prior = castaway.prior_belief(castaway.Grid(), castaway.GaussianPrior())
    outside = prior.outside_mass
    mass = prior.mass
    del prior
    gc.collect()
    # The 4 km square holds all but the Gaussian's tails beyond 4 sigma (about 1.3e-4).
    assert mass.shape == (160, 160) and mass.sum() + outside == pytest.approx(1.0, abs=1e-12)
    assert 1e-4 < outside < 2e-4
    with pytest.raises(ValueError):
        mass[0, 0] = 1.0
    belief = castaway.Belief(castaway.Grid(columns=2, rows=3), np.arange(6.0).reshape(3, 2), 1.0)
    assert belief.total_mass == 16.0 and belief.mass[2, 1] == 5.0
    with pytest.raises(ValueError, match=r"\(rows, columns\) = \(3, 2\)"):
        castaway.Belief(castaway.Grid(columns=2, rows=3), np.zeros((2, 3)))


def test_bad_values_are_refused_naming_the_field():
    with pytest.raises(ValueError, match="cell_size"):
        castaway.Grid(cell_size=0.0)
    with pytest.raises(ValueError, match="speed"):
        castaway.Vehicle(speed=-1.0)
    with pytest.raises(ValueError, match="'x' is not one of detection_probability, mean_time_to_detection"):
        castaway.PiecewiseConstantPlanner(objective="x")
    with pytest.raises(ValueError, match="must differ"):
        radar = castaway.DetectionTable(castaway.RadarSensor())
        twice = [castaway.Searcher("a", castaway.Vehicle(), radar, castaway.Pose())] * 2
        castaway.SearchProblem(castaway.prior_belief(castaway.Grid(), castaway.GaussianPrior()),
                               castaway.StationaryTarget(), twice)


def test_a_scenario_from_a_dict_is_the_scenario_file():
    yaml = pytest.importorskip("yaml")
    paper = castaway.paper_scenario()
    scenario = castaway.scenario_from_dict(yaml.safe_load(paper.text))
    np.testing.assert_array_equal(castaway.run(scenario).cumulative_pod[:60],
                                  castaway.run(paper).cumulative_pod[:60])


def test_a_bad_dict_is_refused_with_its_key_and_line():
    with pytest.raises(castaway.ScenarioError) as error:
        castaway.scenario_from_dict({"name": "x", "mission": {"duration": -5}}, "my-dict")
    assert error.value.key.startswith("mission.duration") and error.value.file == "my-dict"
    assert error.value.line > 0
    with pytest.raises(TypeError):
        castaway.scenario_from_dict("name: x")


def test_an_evaluation_agrees_with_the_filter_within_its_trials(paper_result):
    evaluation = castaway.evaluate(paper_problem(), paper_result, trials=3000, seed=2)
    k = evaluation.scan_at(300.0)
    assert evaluation.predicted[k] == paper_result.cumulative_pod_at(300.0)
    se = math.sqrt(evaluation.predicted[k] * (1 - evaluation.predicted[k]) / 3000)
    assert abs(evaluation.empirical[k] - evaluation.predicted[k]) < 4 * se  # false alarm 6e-5
    assert evaluation.lower[k] <= evaluation.empirical[k] <= evaluation.upper[k]


def test_planners_compared_give_their_missions_pod_and_a_table():
    scenario = castaway.paper_scenario()
    rows = castaway.compare_planners([scenario], ["greedy", "lawnmower"], trials=400)
    assert [r.planner for r in rows] == ["greedy", "lawnmower"]
    for row in rows:
        assert row.predicted[-1] == row.mission.cumulative_pod_at(row.times[-1])
    table = castaway.comparison_markdown(rows)
    assert "lawnmower" in table and "greedy" in table
    assert set(castaway.planner_names()) >= {"greedy", "receding_horizon", "lawnmower"}


def test_outputs_are_written_as_the_command_line_writes_them_and_not_overwritten(tmp_path):
    scenario = castaway.load_scenario(str(EXAMPLES / "raft-geo-point.yaml"))
    result = castaway.run(scenario)
    folder = tmp_path / "raft"
    written = castaway.write_outputs(scenario, result, str(folder))
    for name in written:
        assert (folder / name).exists(), name
    plans = [n for n in written if n.endswith(".plan")]
    assert plans and json.loads((folder / plans[0]).read_text())["mission"]["items"]
    features = json.loads(castaway.search_geojson(scenario, result))["features"]
    assert any(f["properties"]["kind"] == "flown_path" for f in features)
    before = (folder / "summary.json").read_bytes()
    with pytest.raises(castaway.OutputRefused):
        castaway.write_outputs(scenario, result, str(folder))
    assert (folder / "summary.json").read_bytes() == before
    castaway.write_outputs(scenario, result, str(folder), replace=True)


def test_help_says_what_each_call_does_and_in_what_units():
    assert "seconds" in castaway.run.__doc__ and "metres" in castaway.run.__doc__
    for name in castaway.__all__:
        item = getattr(castaway, name)
        if callable(item):
            assert item.__doc__, f"castaway.{name} has no docstring"


AROME = (EXAMPLES / ".." / ".." / "shared" / "data" / "met" / "arome-metcoop-20160114-subset.nc").resolve()


def test_fields_give_their_vectors_and_refuse_times_outside_their_data():
    steady = castaway.ConstantField((0.3, -0.1), "steady current")
    assert tuple(steady.value(1e5, -3e4, 7200.0)) == (0.3, -0.1) and steady.covers(0.0, 0.0, 1e9)
    series = castaway.TimeSeriesField([0.0, 3600.0], [(0.0, 0.0), (2.0, 4.0)], "two hours of wind")
    assert series.value(0.0, 0.0, 900.0) == pytest.approx((0.5, 1.0))
    with pytest.raises(ValueError, match="two hours of wind"):
        series.value(0.0, 0.0, 4000.0)
    held = castaway.TimeSeriesField([0.0], [(1.0, 1.0)], "one report", fallback=(0.0, 0.0))
    assert tuple(held.value(0.0, 0.0, -50.0)) == (0.0, 0.0)
    with pytest.raises(ValueError, match="strictly increasing|TimeSeriesField"):
        castaway.TimeSeriesField([10.0, 0.0], [(0.0, 0.0), (1.0, 1.0)])


def test_a_local_frame_maps_the_earth_to_metres_and_back():
    frame = castaway.LocalFrame(61.0, 4.0)
    x, y = frame.to_local(61.0, 4.1)
    assert x == pytest.approx(5405.0, rel=2e-3) and abs(y) < 30.0  # 0.1 deg of longitude at 61 N
    assert frame.to_geographic(x, y) == pytest.approx((61.0, 4.1), abs=1e-9)
    with pytest.raises(ValueError, match="latitude"):
        castaway.LocalFrame(95.0, 0.0)


@pytest.mark.skipif(not AROME.exists(), reason="the AROME forecast of ../shared/data is not beside the repository")
def test_a_leeway_target_built_from_objects_drifts_as_the_scenario_files():
    scenario = castaway.load_scenario(str(EXAMPLES / "raft-arome-leeway.yaml"))
    prepared = castaway.prepare(scenario).problem
    frame = castaway.LocalFrame(61.0, 4.0)
    wind = castaway.read_netcdf_field(str(AROME), "wind", frame, "2016-01-14T00:30:00Z")
    east, north = wind.value(0.0, 0.0, -1800.0)  # at the datum, 00:00 UTC: 8-9 m/s from the south
    assert 7.0 < math.hypot(east, north) < 10.0 and north > 7.0
    towards = math.radians(45.0)
    current = castaway.ConstantField((0.2 * math.sin(towards), 0.2 * math.cos(towards)))
    raft = castaway.LeewayDrift("life-raft-db-11", wind, current, drift_start=-prepared.prior_age)
    assert "LIFE-RAFT-DB-11" in [key for key, _ in castaway.leeway_classes()]
    flights = []
    for motion in (prepared.motion, raft):
        problem = castaway.SearchProblem(prepared.prior, motion, prepared.searchers, duration=900.0,
                                         prior_age=prepared.prior_age)
        mission = castaway.Mission(problem)
        while not mission.done:
            mission.advance([0.02])
            mission.predict()
            mission.observe()
        flights.append(mission.finish())
    np.testing.assert_allclose(flights[1].cumulative_pod, flights[0].cumulative_pod, rtol=1e-12, atol=0)
    assert flights[0].cumulative_pod[-1] > 5e-4  # a straight pass south-west of the drifting raft
    with pytest.raises(ValueError, match="object_class"):
        castaway.LeewayDrift("NO-SUCH-RAFT", wind)
    with pytest.raises(ValueError, match="nowhere.nc"):
        castaway.read_netcdf_field("nowhere.nc", "wind", frame, "2016-01-14T00:30:00Z")


def test_a_route_on_its_own_is_the_plan_file_write_outputs_writes(tmp_path):
    scenario = castaway.load_scenario(str(EXAMPLES / "raft-geo-point.yaml"))
    problem = castaway.prepare(scenario).problem
    result = castaway.run(scenario)
    written = castaway.write_outputs(scenario, result, str(tmp_path))
    frame = castaway.LocalFrame(*scenario.origin)
    routes = [castaway.route(problem, result, s) for s in range(len(problem.searchers))]
    for aircraft, route in zip(problem.searchers, routes):
        assert route.timed_deviation <= route.tolerance == 25.0
        assert route.waypoints[0, 0] == 0.0 and np.all(np.diff(route.waypoints[:, 0]) > 0)
        plan = castaway.qgc_plan(route, aircraft, frame)
        assert f"route_{aircraft.name}.plan" in written
        assert plan == (tmp_path / f"route_{aircraft.name}.plan").read_text()
        assert castaway.waypoint_list(route, aircraft, frame) == (tmp_path / f"route_{aircraft.name}.waypoints").read_text()
    planned, flown = castaway.route_pod(problem, result, routes)
    assert planned == result.cumulative_pod[-1] and 0.0 <= planned - flown < 0.005
    kml = castaway.search_kml(scenario, result)
    assert kml.startswith("<?xml") and "<kml" in kml
    assert castaway.paper_scenario().origin is None


def test_a_mission_with_a_python_planner_stops_on_request_with_its_partial_result():
    stop = castaway.Stop()
    seen = []

    def progress(step, steps, pod):
        seen.append(step)
        if step == 10:
            stop.set()  # as another thread would

    result = castaway.run_mission(paper_problem(duration=60.0), SteadyTurn(0.1), progress=progress, stop=stop)
    assert result.interrupted and len(result.cumulative_pod) == 10 and seen == list(range(1, 11))
    flown = castaway.run_mission(paper_problem(duration=10.0), SteadyTurn(0.1))
    np.testing.assert_array_equal(result.cumulative_pod, flown.cumulative_pod)


def test_land_takes_its_share_of_the_prior_and_no_searcher_enters_a_no_fly_zone():
    prior = castaway.prior_belief(castaway.Grid(), castaway.GaussianPrior())
    # Land over the south-west quadrant, beyond the grid: a quarter of the Gaussian about its mean.
    land = castaway.Area([[[(-5000.0, -5000.0), (0.0, -5000.0), (0.0, 0.0), (-5000.0, 0.0)]]])
    zone = castaway.NoFlyZone("range", castaway.Area([[[(200.0, -300.0), (700.0, -300.0), (700.0, 300.0),
                                                        (200.0, 300.0)]]]))
    radar = castaway.DetectionTable(castaway.RadarSensor())
    uav = castaway.Searcher("uav", castaway.Vehicle(), radar, castaway.Pose(900.0, -900.0, math.pi / 2))
    problem = castaway.SearchProblem(prior, castaway.StationaryTarget(), [uav], duration=120.0, land=land,
                                     no_fly=[zone])
    # The quadrant's mass is a quarter of the grid's mass (the grid is symmetric about the mean).
    assert problem.prior_on_land == pytest.approx(0.25 * prior.grid_mass / prior.total_mass, rel=1e-9)
    assert problem.prior.mass[:80, :80].sum() == 0.0 and problem.no_fly[0].name == "range"
    result = castaway.run_mission(problem, castaway.GreedyPlanner())
    assert not any(200.0 <= x <= 700.0 and -300.0 <= y <= 300.0 for x, y, _ in result.positions())
    assert result.cumulative_pod[-1] > 0.3


def test_a_python_sensor_or_planner_that_gives_no_probability_or_no_turn_rate_is_refused():
    class Odd(castaway.SensorModel):
        def __init__(self, p):
            super().__init__()
            self.p = p

        def detection_probability(self, r):
            return self.p if r < 100.0 else 0.0

        def name(self):
            return "odd"

    for p in (float("nan"), 1.5, -0.2):
        with pytest.raises(ValueError, match="the odd sensor gives P"):
            castaway.DetectionTable(Odd(p))

    class Lost(castaway.Planner):
        def plan(self, problem):
            return [float("nan")]

    with pytest.raises(RuntimeError, match="not finite"):
        castaway.run_mission(paper_problem(duration=5.0), Lost())
    mission = castaway.Mission(paper_problem(duration=5.0))
    with pytest.raises(ValueError, match="not finite"):
        mission.advance([float("inf")])
    mission.advance([0.0])  # nothing flew: the step is still there to fly
    assert mission.poses[0].x == pytest.approx(-850.0)


def test_a_decentralised_team_built_from_objects_is_the_scenario_files():
    scenario = castaway.load_scenario(str(EXAMPLES / "paper-static-team-behind-lossy.yaml"))
    prepared = castaway.prepare(scenario)
    prior = castaway.prior_belief(castaway.Grid(), castaway.GaussianPrior())
    radar = castaway.DetectionTable(castaway.RadarSensor())
    team = [
        castaway.Searcher("radar-1", castaway.Vehicle(), radar, castaway.Pose(-900.0, -900.0, 0.0)),
        castaway.Searcher("radar-2", castaway.Vehicle(), radar, castaway.Pose(-1100.0, -900.0, 0.0)),
    ]
    links = castaway.Communication(loss=0.5, latency=2, seed=1, plans="joint")
    problem = castaway.SearchProblem(prior, castaway.StationaryTarget(), team, duration=scenario.duration,
                                     snapshot_times=scenario.snapshot_times, communication=links)
    assert problem.decentralised and links.plans == "joint" and links.latency == 2
    mine = castaway.run_mission(problem, prepared.planner)
    np.testing.assert_array_equal(mine.cumulative_pod, castaway.run(scenario).cumulative_pod)
    with pytest.raises(ValueError, match="Communication.plans"):
        castaway.Communication(plans="gossip")
    with pytest.raises(ValueError, match="loss"):
        castaway.Communication(loss=1.5)
