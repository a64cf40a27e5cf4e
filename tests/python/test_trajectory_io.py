"""Trajectory files (legible.trajectory_io): JSON, CSV, MoveIt YAML round trips and errors."""

import numpy as np
import pytest

import legible as lg
from legible import timing, trajectory_io

pytest.importorskip("toppra")
yaml = pytest.importorskip("yaml")


@pytest.fixture(scope="module")
def timed():
    wam = lg.robots.wam7()
    lo, hi = wam.joint_limits
    xi = lg.straight_line(0.3 * lo + 0.7 * hi * 0.2, 0.5 * (lo + hi) + 0.4, 40)
    return timing.time_parameterize(xi, wam, method="topp", dt=0.05)


def _same(a, b, atol):
    assert a.joint_names == b.joint_names
    for name in ("times", "positions", "velocities", "accelerations"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), atol=atol, err_msg=name)


@pytest.mark.parametrize("ext,atol", [(".json", 0.0), (".csv", 0.0), (".yaml", 1e-9)])
def test_round_trip(tmp_path, timed, ext, atol):
    path = str(tmp_path / f"traj{ext}")
    trajectory_io.save(path, timed)
    _same(trajectory_io.load(path), timed, atol)


def test_display_trajectory_round_trip(tmp_path, timed):
    path = str(tmp_path / "display.yaml")
    trajectory_io.save_moveit(path, timed, display=True, model_id="wam7", frame_id="wam_base")
    msg = yaml.safe_load(open(path))
    assert msg["model_id"] == "wam7"
    assert msg["trajectory_start"]["joint_state"]["name"] == timed.joint_names
    pts = msg["trajectory"][0]["joint_trajectory"]["points"]
    assert len(pts) == timed.times.shape[0] and set(pts[1]["time_from_start"]) == {"sec", "nanosec"}
    _same(trajectory_io.load_moveit(path), timed, 1e-9)


def test_ros1_stamps_and_missing_derivatives_are_estimated(tmp_path):
    msg = {"joint_trajectory": {"joint_names": ["a"], "points": [
        {"positions": [0.0], "time_from_start": {"secs": 0, "nsecs": 0}},
        {"positions": [0.5], "time_from_start": {"secs": 0, "nsecs": 500000000}},
        {"positions": [1.0], "time_from_start": {"secs": 1, "nsecs": 0}}]}}
    path = tmp_path / "ros1.yaml"
    path.write_text(yaml.safe_dump(msg))
    tt = trajectory_io.load_moveit(str(path))
    np.testing.assert_allclose(tt.times, [0.0, 0.5, 1.0])
    assert tt.velocities.shape == (3, 1) and tt.velocities[0, 0] == pytest.approx(0.0)


def test_csv_positions_only(tmp_path):
    path = tmp_path / "q.csv"
    path.write_text("time,j1,j2\n0,0,0\n0.5,0.25,0.5\n1,1,1\n")
    tt = trajectory_io.load_csv(str(path))
    assert tt.joint_names == ["j1", "j2"] and tt.positions.shape == (3, 2)


def test_errors_name_file_and_field(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"joint_trajectory": {"joint_names": ["a", "b"], "points": [
        {"positions": [0.0], "time_from_start": {"sec": 0, "nanosec": 0}}]}}))
    with pytest.raises(lg.FileError, match=r"bad\.yaml.*points\[0\]\.positions"):
        trajectory_io.load(str(bad))
    nofield = tmp_path / "no.json"
    nofield.write_text('{"format": "legible.timed_trajectory", "positions": [[0]]}')
    with pytest.raises(lg.FileError, match=r"no\.json.*'times'"):
        trajectory_io.load(str(nofield))
    unordered = tmp_path / "order.csv"
    unordered.write_text("time,j1\n0,0\n0,1\n")
    with pytest.raises(lg.FileError, match=r"order\.csv.*strictly increasing"):
        trajectory_io.load(str(unordered))
    with pytest.raises(lg.FileError, match="cannot read"):
        trajectory_io.load(str(tmp_path / "missing.json"))
    with pytest.raises(lg.InvalidArgumentError, match="format"):
        trajectory_io.load(str(tmp_path / "x.txt"))
