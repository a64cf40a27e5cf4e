"""The `legible` command run as a user runs it: a subprocess over files, exit codes, messages."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(*args, timeout=120):
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, "-m", "legible.cli", *args], capture_output=True, text=True,
                          timeout=timeout, env=env)


def test_help_lists_examples_and_exit_codes():
    top = run("--help")
    assert top.returncode == 0 and "Exit codes" in top.stdout and "legible plan" in top.stdout
    plan = run("plan", "--help")
    assert plan.returncode == 0 and "examples:" in plan.stdout and "--trust-region" in plan.stdout


def test_existing_subcommands_still_work():
    assert "wam7()" in run("robots").stdout
    assert run("info").stdout.startswith("legible ")


def test_plan_point_robot_writes_result_plot_and_timed_trajectory(tmp_path):
    out, png = tmp_path / "p.json", tmp_path / "p.png"
    r = run("plan", "--robot", "point2", "--start", "0,0", "--goals", "0.4,1", "-0.4,1", "--mode", "predictable",
            "legible", "--trust-region", "1.5", "--out", str(out), "--plot", str(png))
    assert r.returncode == 0, r.stderr
    data = json.loads(out.read_text())
    assert data["format"] == "legible.plan_result" and [e["label"] for e in data["results"]] == ["predictable", "legible"]
    pred, leg = data["results"]
    assert leg["scores"]["legibility"] > pred["scores"]["legibility"]   # Eq. 3.19 improves (Fig. 6.1)
    assert leg["timed"]["format"] == "legible.timed_trajectory" and len(leg["timed"]["times"]) > 10
    np.testing.assert_allclose(leg["trajectory"][-1], [0.4, 1.0], atol=1e-9)
    assert png.stat().st_size > 10_000


def test_plan_wam_over_a_scene_file(tmp_path):
    scene = tmp_path / "table.yaml"
    assert run("scenes", "--write", "table", str(scene)).returncode == 0
    out = tmp_path / "wam.json"
    r = run("plan", "--robot", "wam7", "--scene", str(scene), "--start", "0,-0.5,0,2,0,0.5,0",
            "--goals", "0.669,0.251,0.08", "0.669,-0.251,0.08", "--observer", "end_effector",
            "--mode", "predictable", "functional", "--out", str(out))
    assert r.returncode == 0, r.stderr
    data = json.loads(out.read_text())
    assert all(e["success"] and e["collision_free"] for e in data["results"])
    assert {o["id"] for o in data["scene"]["world"]["collision_objects"]} >= {"table", "bottle0", "bottle1"}
    view = run("view", str(out), "--timeout", "1")
    assert view.returncode == 0 and "http://127.0.0.1:" in view.stdout, view.stderr
    page = tmp_path / "wam.html"
    assert run("view", str(out), "--html", str(page)).returncode == 0
    assert "__VISER_EMBED_DATA__" in page.read_text()


@pytest.mark.parametrize("observer", ["configuration", "end_effector", "camera"])
def test_plan_over_observer_spaces(tmp_path, observer):
    out = tmp_path / "o.json"
    args = ["plan", "--robot", "point3", "--start", "0,0,0", "--goals", "0.4,1,0.2", "-0.4,1,0.2",
            "--observer", observer, "--mode", "predictable", "legible", "--trust-region", "1.5", "--out", str(out)]
    if observer == "camera":
        args += ["--camera", "0,-2,0.5", "0,0.5,0"]
    r = run(*args)
    assert r.returncode == 0, r.stderr
    data = json.loads(out.read_text())
    pred, leg = data["results"]
    assert data["observer"] == observer and leg["success"]
    assert leg["scores"]["legibility"] >= pred["scores"]["legibility"] - 1e-9


def _mbm_panda():
    from legible.cli import mbm_dir
    root = mbm_dir()
    folder = os.path.join(root, "panda") if root else ""
    return folder if os.path.isfile(os.path.join(folder, "panda.urdf")) else None


@pytest.mark.skipif(_mbm_panda() is None, reason="MotionBenchMaker data absent (`make bench-data`)")
def test_plan_panda_urdf_with_mbm_scene_and_request(tmp_path):
    d = _mbm_panda()
    out = tmp_path / "panda.json"
    problem = os.path.join(d, "problems", "table_pick_panda")
    r = run("plan", "--robot", os.path.join(d, "panda.urdf"), "--srdf", os.path.join(d, "panda.srdf"),
            "--group", "panda_arm", "--package-dir", d, "--scene", os.path.join(problem, "scene0001.yaml"),
            "--request", os.path.join(problem, "request0001.yaml"), "--mode", "functional", "--time-limit", "2",
            "--out", str(out))
    assert r.returncode in (0, 1), r.stderr
    data = json.loads(out.read_text())
    assert data["results"][0]["status"]
    assert "table_pick" in run("scenes").stdout


def test_errors_name_the_file_and_field(tmp_path):
    r = run("plan", "--robot", "point2", "--start", "0,0", "--goal", "1,1", "--scene", str(tmp_path / "nope.yaml"),
            "--out", str(tmp_path / "x.json"))
    assert r.returncode == 3 and "nope.yaml" in r.stderr
    bad = tmp_path / "bad.yaml"
    bad.write_text("world:\n  collision_objects:\n    - id: box\n      primitives:\n        - type: box\n"
                   "          dimensions: [1, 2]\n      primitive_poses:\n        - position: [0, 0, 0]\n"
                   "          orientation: [0, 0, 0, 1]\n")
    r = run("plan", "--robot", "point2", "--start", "0,0", "--goal", "1,1", "--scene", str(bad), "--out",
            str(tmp_path / "x.json"))
    assert r.returncode == 3 and "bad.yaml" in r.stderr and "dimensions" in r.stderr, r.stderr
    r = run("plan", "--robot", "wam7", "--start", "0,0", "--goal", "1,1,1,1,1,1,1", "--out", str(tmp_path / "x.json"))
    assert r.returncode == 2 and "--start" in r.stderr and "7 joints" in r.stderr
    r = run("plan", "--robot", "point2", "--start", "0,zero", "--goal", "1,1", "--out", str(tmp_path / "x.json"))
    assert r.returncode == 2 and "--start" in r.stderr
    r = run("plan", "--robot", "point2", "--start", "0,0", "--goals", "1,1", "-1,1", "--goal-index", "2",
            "--out", str(tmp_path / "x.json"))
    assert r.returncode == 2 and "--goal-index" in r.stderr
    notresult = tmp_path / "other.json"
    notresult.write_text('{"format": "something"}')
    r = run("view", str(notresult), "--timeout", "0")
    assert r.returncode == 3 and "other.json" in r.stderr and "format" in r.stderr
    r = run("plan", "--robot", "point2", "--start", "0,0", "--goals", "1,1,0", "1,-1,0", "--observer", "camera",
            "--out", str(tmp_path / "x.json"))
    assert r.returncode == 2 and "--camera" in r.stderr
    r = run("plan", "--robot", "point2", "--mode", "fast", "--out", "x.json")
    assert r.returncode == 2 and "--mode" in r.stderr


def test_scenes_and_bench_lists():
    r = run("scenes")
    assert r.returncode == 0 and "grasp_in_clutter" in r.stdout and "MotionBenchMaker" in r.stdout
    r = run("bench", "list")
    assert r.returncode == 0 and "timing" in r.stdout
    assert run("bench", "no_such").returncode == 2


def test_bench_runs_a_benchmark_script(tmp_path):
    r = run("bench", "timing", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    rows = json.loads((tmp_path / "timing.json").read_text())
    assert {r["case"] for r in rows} == {"point", "wam"}


def test_bench_progress_switch(tmp_path, monkeypatch):
    """--progress / --no-progress set the package-wide switch (legible.log) for the benchmark's run."""
    from legible import cli

    (tmp_path / "bench_probe.py").write_text(
        "import sys\nfrom legible import log\n"
        "def main(argv):\n    open(argv[0], 'a').write(str(log.progress_enabled()) + '\\n')\n")
    monkeypatch.setattr(cli, "_bench_dir", lambda: str(tmp_path))
    monkeypatch.setenv("LEGIBLE_PROGRESS", "0")
    out = tmp_path / "seen.txt"
    assert cli.main(["bench", "--progress", "probe", str(out)]) == 0
    assert cli.main(["bench", "probe", str(out)]) == 0
    monkeypatch.setenv("LEGIBLE_PROGRESS", "1")
    assert cli.main(["bench", "--no-progress", "probe", str(out)]) == 0
    assert out.read_text().split() == ["True", "False", "False"]
    assert os.environ["LEGIBLE_PROGRESS"] == "1"


def test_vv_logs_solver_iterations_live(tmp_path):
    r = run("-vv", "plan", "--robot", "point2", "--start", "0,0", "--goals", "0.4,1", "-0.4,1", "--mode",
            "legible", "--out", str(tmp_path / "p.json"))
    assert r.returncode == 0, r.stderr
    live = [ln for ln in r.stderr.splitlines() if "plan_legible iteration" in ln and "U=" in ln]
    summary = [ln for ln in r.stderr.splitlines() if ln.startswith("legible INFO: legible: ")]
    assert live and len(summary) == 1
    # One record per accepted iteration of the legibility solve, as the summary counts them.
    assert f", {len(live)} iterations," in summary[0]
