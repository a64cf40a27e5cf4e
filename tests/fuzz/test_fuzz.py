"""Short, fixed-seed fuzzing profile of the public entry points (part of `make test`).

Every example runs in a worker process (fuzzlib.Worker): a crash, a hang, an untyped exception
or a broken invariant fails the test, and hypothesis shrinks the input to a minimal reproducer
(printed in the failure). `make fuzz` runs the long profile (tests/fuzz/run_long.py). The
CHOMP and observer entry points belong to the planning-core rooms and run in the long profile
only, where their findings are listed rather than failing this suite.
"""

import pytest
from hypothesis import HealthCheck, given, seed, settings

import fuzzlib

SHORT = {name: 100 for name in fuzzlib.ENTRY_POINTS if name not in fuzzlib.CORE_ROOMS}
SHORT["plan_functional"] = 40
SHORT["robot.from_urdf"] = 200
SHORT["scene.add"] = 150
SHORT.update({"cli": 20, "io.load_moveit_scene": 30, "io.load_request": 30, "trajectory_io.load": 30,
              "robot.from_urdf_meshes": 30})


@pytest.fixture(scope="module")
def worker():
    w = fuzzlib.Worker(timeout=20.0)
    yield w
    w.close()


@pytest.mark.parametrize("entry", sorted(SHORT))
def test_entry_point_survives_fuzzing(worker, entry):
    @seed(20261215)
    @settings(max_examples=SHORT[entry], deadline=None, database=None, derandomize=True,
              suppress_health_check=list(HealthCheck))
    @given(fuzzlib.ENTRY_POINTS[entry])
    def run(args):
        kind, detail, _ = worker.call(entry, args)
        assert kind not in fuzzlib.FAILURES, f"{kind} in {entry}: {detail}\nreproducer args: {args!r}"

    run()
