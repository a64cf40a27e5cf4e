"""Every script in examples/ runs as a newcomer would run it, and says what it should."""

import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(name, *args):
    r = subprocess.run([sys.executable, os.path.join(ROOT, "examples", name), *args], capture_output=True,
                       text=True, timeout=180, env=dict(os.environ, MPLBACKEND="Agg"))
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


def test_legible_reach_wam(tmp_path):
    out = run("legible_reach_wam.py", "--out", str(tmp_path))
    lines = {line.split()[0]: line for line in out.splitlines() if line.strip()}
    leg = float(lines["legible"].split("LEGIBILITY=")[1].split()[0])
    pred = float(lines["predictable"].split("LEGIBILITY=")[1].split()[0])
    assert leg > pred
    assert (tmp_path / "legible_wam.yaml").stat().st_size > 1000


def test_panda_mbm_scene_runs_or_skips_cleanly():
    out = run("panda_mbm_scene.py")
    assert "executable in" in out or "make bench-data" in out


def test_constrained_carrying_keeps_the_cup_upright():
    out = run("constrained_carrying.py")
    upright = [line for line in out.splitlines() if line.startswith("upright:")][0]
    assert float(upright.split("largest tilt")[1].split()[0]) < 0.01


def test_adapt_demonstration_hits_the_new_endpoints():
    out = run("adapt_demonstration.py")
    assert out.count("-> [1.4, 0.4]") == 2


def test_deception_keeps_the_actual_goal_unlikely():
    out = run("deception.py")
    mean = {line.split()[0]: float(line.split("mean P(actual goal)")[1].split(",")[0]) for line in out.splitlines()}
    assert mean["deceptive"] < mean["predictable"] < mean["legible"]


def test_quickstart_page_runs(tmp_path):
    """The Python block of docs/quickstart.md runs as printed (the viewer is closed instead of
    waited on) and its legible motion is more legible than the predictable one."""
    import re

    page = open(os.path.join(ROOT, "docs", "quickstart.md")).read()
    code = re.search(r"```python\n(.*?)```", page, re.S).group(1)
    assert code.count(".wait()") == 1
    script = tmp_path / "quickstart.py"
    script.write_text(code.replace(".wait()", ".close()"))
    path = os.pathsep.join(os.path.abspath(p) for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p)
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300, cwd=str(tmp_path),
                       env=dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=path))
    assert r.returncode == 0, r.stdout + r.stderr
    numbers = [line.split() for line in r.stdout.splitlines() if re.fullmatch(r"[-+.\de]+ [-+.\de]+", line.strip())]
    assert len(numbers) == 1, r.stdout
    pred, leg = map(float, numbers[0])
    assert leg > pred
    assert (tmp_path / "legible.yaml").stat().st_size > 1000
