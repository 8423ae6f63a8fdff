"""castaway.plot: figures from a result and from an output folder, written as PNG."""
import subprocess

import numpy as np
import pytest

import castaway
from castaway import plot

from conftest import EXAMPLES

PNG = b"\x89PNG\r\n\x1a\n"


def test_pod_draws_p_k_over_time(paper_result, tmp_path):
    figure = plot.pod(paper_result, label="greedy")
    (line,) = figure.axes[0].get_lines()
    np.testing.assert_array_equal(line.get_ydata(), paper_result.cumulative_pod)
    np.testing.assert_array_equal(line.get_xdata(), paper_result.times)
    figure.savefig(tmp_path / "pod.png")
    assert (tmp_path / "pod.png").read_bytes()[:8] == PNG


def test_an_output_folder_gives_the_same_curve_and_paths(cli, tmp_path, paper_result):
    subprocess.run([cli, "run", "--out", str(tmp_path / "out"), "--quiet"], check=True)
    (line,) = plot.pod(tmp_path / "out").axes[0].get_lines()
    np.testing.assert_allclose(line.get_ydata(), paper_result.cumulative_pod, rtol=0, atol=1e-9)
    from_folder = plot.paths(tmp_path / "out").axes[0].get_lines()[0]
    from_result = plot.paths(paper_result).axes[0].get_lines()[0]
    np.testing.assert_allclose(from_folder.get_xdata(), from_result.get_xdata(), rtol=0, atol=1e-6)
    np.testing.assert_allclose(from_folder.get_ydata(), from_result.get_ydata(), rtol=0, atol=1e-6)


def test_paths_draw_every_searcher_from_its_start():
    result = castaway.run(castaway.load_scenario(str(EXAMPLES / "paper-static-team-behind.yaml")))
    lines = plot.paths(result).axes[0].get_lines()
    tracks = lines[0::2]
    assert len(tracks) == 2
    for k, line in enumerate(tracks):
        assert line.get_xdata()[0] == result.positions(k)[0, 0]
        assert len(line.get_xdata()) == len(result.times) + 1


def test_belief_draws_the_snapshot_on_its_grid_with_the_path_so_far(paper_result, tmp_path):
    figure = plot.belief(paper_result, 1)  # t = 60 s
    ax = figure.axes[0]
    (image,) = ax.get_images()
    np.testing.assert_array_equal(image.get_array(), paper_result.belief(1))
    assert tuple(image.get_extent()) == (-2000.0, 2000.0, -2000.0, 2000.0)
    path = ax.get_lines()[0]
    assert len(path.get_xdata()) == 61  # the start and 60 scans
    assert "t = 60 s" in ax.get_title()
    figure.savefig(tmp_path / "belief.png")
    assert (tmp_path / "belief.png").read_bytes()[:8] == PNG


def test_a_folder_without_a_trajectory_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="trajectory.csv"):
        plot.pod(tmp_path)


def test_a_trajectory_castaway_did_not_write_is_refused_naming_file_and_line(tmp_path):
    (tmp_path / "trajectory.csv").write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match=r"trajectory.csv: no column P, step, time_s, vehicle, x_m, y_m"):
        plot.pod(tmp_path)
    (tmp_path / "trajectory.csv").write_text("step,time_s,vehicle,x_m,y_m,P\n0,0,a,0,0,0\n1,x,a,1,1,0.1\n")
    with pytest.raises(ValueError, match=r"trajectory.csv:3: could not convert"):
        plot.paths(tmp_path)
