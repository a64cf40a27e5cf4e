"""Experience datasets: the process pool, Ray and the serial backend give the same rows; files
resume and merge; rows become Situations."""

import importlib.util
import os

import numpy as np
import pytest

import legible as lg
from legible.learning import dataset as D

SPEC = D.DatasetSpec(split="train", levels=("medium",), n_goals=8, limit=2, n_waypoints=30)
_TIMING = ("time_s",)


def _comparable(rows):
    return [{k: v for k, v in r.items() if k not in _TIMING} for r in rows]


@pytest.fixture(scope="module")
def serial_rows(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("ds") / "serial.parquet")
    return path, D.build_dataset(SPEC, path, backend="serial", progress=False)


def test_rows_hold_features_cost_status_seed_and_versions(serial_rows):
    path, rows = serial_rows
    assert len(rows) >= 4 and os.path.exists(path)
    r = rows[0]
    for key in ("f_distance", "f_goal_cost", "f_line_cost", "f_goal_radius", "f_elbow_room",
                "f_target_collision", "cost", "status", "success", "seed", "versions", "goal", "descriptor"):
        assert key in r
    assert all(np.isfinite(r["cost"]) for r in rows)
    assert {r["situation_index"] for r in rows} == {0, 1}
    # The cost is the final U = smoothness + obstacle_weight * obstacle of the returned trajectory.
    assert r["cost"] == pytest.approx(r["smoothness"] + 10.0 * r["obstacle"])


def test_process_pool_gives_the_same_rows_as_serial(serial_rows, tmp_path):
    _, rows = serial_rows
    pool = D.build_dataset(SPEC, str(tmp_path / "pool.parquet"), backend="process", workers=2, batch=3,
                           progress=False)
    assert _comparable(pool) == _comparable(rows)


def test_ray_local_gives_the_same_rows_as_the_process_pool(serial_rows, tmp_path):
    if importlib.util.find_spec("ray") is None:
        pytest.skip("ray is not installed (pip install 'legible[ray]'); the Ray backend is untested here")
    _, rows = serial_rows
    got = D.build_dataset(SPEC, str(tmp_path / "ray.parquet"), backend="ray", workers=1, batch=4, progress=False)
    assert _comparable(got) == _comparable(rows)


def test_resume_and_merge(serial_rows, tmp_path):
    path, rows = serial_rows
    part = str(tmp_path / "part.parquet")
    D._write(rows[:3], part)
    resumed = D.build_dataset(SPEC, part, backend="serial", progress=False)
    assert _comparable(resumed) == _comparable(rows)
    assert [r["time_s"] for r in resumed[:3]] == [r["time_s"] for r in rows[:3]]  # kept, not re-run
    other = str(tmp_path / "other.parquet")
    D._write(rows[3:], other)
    merged = str(tmp_path / "merged.parquet")
    assert D.merge_datasets([part, other], merged) == len(rows)
    situations = D.load_situations(D.read_dataset(merged))
    assert len(situations) == 2
    assert sum(len(s.costs) for s in situations) == len(rows)


def test_failed_runs_are_charged_and_bad_backends_rejected(serial_rows):
    _, rows = serial_rows
    rows = [dict(r) for r in rows]
    first = [r for r in rows if r["situation_index"] == 0]
    first[0]["success"] = False
    s = D.load_situations(rows, failure_factor=3.0)[0]
    ok = max(r["cost"] for r in first[1:])
    assert s.costs[0] == pytest.approx(max(first[0]["cost"], 3.0 * ok))
    with pytest.raises(lg.InvalidArgumentError, match="backend"):
        D.build_dataset(SPEC, None, backend="dask")
