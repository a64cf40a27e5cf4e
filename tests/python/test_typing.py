"""The typed API: mypy checks the README example and every script in examples/ against the
package's annotations and the stubs of legible._core (pybind11-stubgen, run by the CMake build;
`make stubs` copies them into the source tree), and the installed package carries the stubs."""

import os
import re
import shutil
import subprocess
import sys

import pytest

pytest.importorskip("mypy")
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
STUB = os.path.join(ROOT, "python", "legible", "_core.pyi")


def test_stubs_and_marker_are_shipped():
    assert os.path.isfile(os.path.join(ROOT, "python", "legible", "py.typed"))
    if not os.path.isfile(STUB):
        pytest.skip("no python/legible/_core.pyi: `make stubs` (pybind11-stubgen) generates it")
    text = open(STUB).read()
    for name in ("class Robot", "class Observer", "class Result", "def velocity_limits"):
        assert name in text


def _readme_example(tmp_path):
    readme = open(os.path.join(ROOT, "README.md")).read()
    block = re.search(r"## Python example\n\n```python\n(.*?)```", readme, re.S)
    assert block, "README.md has no Python example block"
    example = tmp_path / "readme_example.py"
    example.write_text(block.group(1))
    return example


def _mypy_errors(tmp_path, mypypath, files, cache_dir):
    """mypy's error lines for ``files`` plus a file that must fail (robot.dof is an int in the
    stubs, Any without them): the check is not vacuous. One run, mypy's start-up dominates."""
    bad = tmp_path / "bad.py"
    bad.write_text("import legible as lg\nrobot = lg.robots.wam7()\nn: str = robot.dof\n")
    env = dict(os.environ, MYPYPATH=mypypath)
    env.pop("PYTHONPATH", None)
    r = subprocess.run([sys.executable, "-m", "mypy", "--config-file", os.path.join(ROOT, "tests", "python", "mypy.ini"),
                        "--cache-dir", cache_dir, *map(str, files), str(bad)],
                       capture_output=True, text=True, timeout=300, env=env, cwd=str(tmp_path))
    errors = [line for line in r.stdout.splitlines() if ": error:" in line]
    assert len(errors) == 1 and "bad.py:3" in errors[0], r.stdout + r.stderr


def test_source_tree_stubs_are_the_builds():
    """`make stubs` copies the build's stubs next to py.typed, where mypy finds them in-tree."""
    built = os.path.join(os.environ.get("LEGIBLE_BUILD_DIR", os.path.join(ROOT, "build")), "stubs", "legible", "_core.pyi")
    if not (os.path.isfile(STUB) and os.path.isfile(built)):
        pytest.skip("no stubs: pybind11-stubgen was not importable when CMake configured")
    assert open(STUB).read() == open(built).read()


def test_cmake_install_ships_stubs_and_marker(tmp_path):
    """The build's install step (what scikit-build-core packs into the wheel) puts _core.pyi
    and py.typed next to the module; the package as a wheel lays it out (the sources of
    python/legible plus the installed files) passes mypy on the README example and examples/."""
    build = os.environ.get("LEGIBLE_BUILD_DIR", os.path.join(ROOT, "build"))
    cache = os.path.join(build, "CMakeCache.txt")
    if not os.path.isfile(cache):
        pytest.skip(f"no CMake build in {build}")
    if not os.path.isfile(os.path.join(build, "stubs", "legible", "_core.pyi")):
        pytest.skip("the build made no stubs: pybind11-stubgen was not importable when CMake configured")
    cmake = re.search(r"^CMAKE_COMMAND:INTERNAL=(.*)$", open(cache).read(), re.M).group(1)
    prefix = tmp_path / "prefix"
    r = subprocess.run([cmake, "--install", build, "--prefix", str(prefix)], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    installed = sorted(os.path.relpath(os.path.join(d, f), prefix) for d, _, fs in os.walk(prefix) for f in fs)
    assert "legible/_core.pyi" in installed and "legible/py.typed" in installed, installed
    assert any(re.fullmatch(r"legible/_core\..*\.so", f) for f in installed), installed
    stub = (prefix / "legible" / "_core.pyi").read_text()
    for name in ("class Robot", "class Observer", "class Result", "def velocity_limits"):
        assert name in stub
    site = tmp_path / "site"
    shutil.copytree(os.path.join(ROOT, "python", "legible"), site / "legible",
                    ignore=shutil.ignore_patterns("__pycache__", "_core.pyi", "*.so"))
    for f in installed:
        shutil.copyfile(prefix / f, site / f)
    examples = sorted(os.path.join(ROOT, "examples", f) for f in os.listdir(os.path.join(ROOT, "examples"))
                      if f.endswith(".py"))
    assert len(examples) >= 5
    _mypy_errors(tmp_path, str(site), [_readme_example(tmp_path), *examples], os.path.join(build, "mypy_cache"))
