"""Scenarios from files, from text and built in; errors with the command line's messages."""
import pytest

import castaway

from conftest import EXAMPLES


def test_the_paper_scenario_is_the_papers(paper):
    assert paper.name == "paper-static-greedy"
    assert paper.duration == 300.0
    assert paper.dt == 1.0
    assert paper.report_times == [25.0, 60.0, 120.0, 180.0, 300.0]


def test_a_file_loads_with_its_source_and_text():
    s = castaway.load_scenario(str(EXAMPLES / "paper-drift-receding.yaml"))
    assert s.name == "paper-drift-receding"
    assert s.source.endswith("paper-drift-receding.yaml")
    assert "receding" in s.text
    assert "paper-drift-receding" in repr(s)


def test_text_parses_like_the_file_it_came_from():
    path = EXAMPLES / "paper-static-120s-greedy.yaml"
    from_file = castaway.load_scenario(str(path))
    from_text = castaway.parse_scenario(path.read_text(), "copy.yaml")
    assert from_text.source == "copy.yaml"
    assert (from_text.name, from_text.duration, from_text.report_times) == (
        from_file.name,
        from_file.duration,
        from_file.report_times,
    )


def test_a_bad_value_names_file_line_key_and_constraint():
    with pytest.raises(castaway.ScenarioError) as caught:
        castaway.parse_scenario("grid:\n  cell_size: -3\n", "bad.yaml")
    e = caught.value
    assert str(e).startswith("bad.yaml:2: grid.cell_size: ")
    assert (e.file, e.line, e.key) == ("bad.yaml", 2, "grid.cell_size")
    assert "100000" in e.constraint
    assert isinstance(e, ValueError)


def test_an_unknown_key_is_refused():
    with pytest.raises(castaway.ScenarioError, match="colour"):
        castaway.parse_scenario("grid:\n  colour: blue\n", "bad.yaml")


def test_a_missing_file_is_named(tmp_path):
    missing = tmp_path / "nowhere.yaml"
    with pytest.raises(castaway.ScenarioError, match="nowhere.yaml"):
        castaway.load_scenario(str(missing))


def test_broken_yaml_is_a_scenario_error_not_a_crash():
    with pytest.raises(castaway.ScenarioError):
        castaway.parse_scenario("grid: [1, 2\n", "broken.yaml")
