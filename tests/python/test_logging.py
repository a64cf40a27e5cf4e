"""Logging and progress (legible.log) and urdfdom's messages captured into ModelError."""

import io
import logging

import numpy as np
import pytest

import legible as lg
from legible import log

BAD_URDF = ('<robot name="x"><link name="a"/><joint name="j" type="revolute"><parent link="a"/>'
            '<child link="b"/></joint></robot>')


def test_urdfdom_message_goes_into_the_error_not_onto_stderr(capfd):
    with pytest.raises(lg.ModelError, match="does not specify limits"):
        lg.Robot.from_urdf(BAD_URDF, base="a", tip="b")
    out, err = capfd.readouterr()
    assert "REVOLUTE" not in err and "REVOLUTE" not in out
    # A later good parse is unaffected (the handler is restored).
    assert lg.Robot.from_urdf(lg._core.planar_arm_urdf([0.5, 0.4]), base="base", tip="tip").dof == 2


_LINKS = "<link name='a'/><link name='b'/>"


@pytest.mark.parametrize("urdf, message", [
    ("<robot name='x'><link name='a'>", "Error reading Element value"),
    ("<foo/>", "Could not find the 'robot' element"),
    (f"<robot name='x'>{_LINKS}<joint name='j' type='spinny'><parent link='a'/><child link='b'/></joint></robot>",
     "Joint [j] has no known type [spinny]"),
    (f"<robot name='x'>{_LINKS}<joint name='j' type='fixed'><origin xyz='1 two 3'/><parent link='a'/>"
     "<child link='b'/></joint></robot>", "Malformed parent origin element for joint [j]"),
    (f"<robot name='x'>{_LINKS}<joint name='j' type='revolute'><axis xyz='0 0 1'/>"
     "<limit lower='x' upper='1' effort='1' velocity='1'/><parent link='a'/><child link='b'/></joint></robot>",
     "lower value (x) is not a valid float"),
    ("<robot name='x'><link name='a'/><joint name='j' type='fixed'><parent link='a'/><child link='zz'/></joint>"
     "</robot>", "child link [zz] of joint [j] not found"),
    (f"<robot name='x'>{_LINKS}</robot>", "Two root links found"),
])
def test_every_urdfdom_complaint_is_in_the_error_and_none_on_stderr(capfd, tmp_path, urdf, message):
    """urdfdom reports through console_bridge (stderr by default); each kind of broken URDF
    raises ModelError carrying urdfdom's own words, from a string and from a file alike."""
    path = tmp_path / "broken.urdf"
    path.write_text(urdf)
    for load in (lambda: lg.Robot.from_urdf(urdf, base="a", tip="b"),
                 lambda: lg.Robot.from_urdf(str(path), base="a", tip="b")):
        with pytest.raises(lg.ModelError) as info:
            load()
        assert message in str(info.value)
    assert str(path) in str(info.value)  # the file's error names the file
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_verbose_levels():
    try:
        log.set_verbose(0)
        assert log.logger.level == logging.WARNING
        log.set_verbose(True)
        assert log.logger.level == logging.INFO
        log.set_verbose(2)
        assert log.logger.level == logging.DEBUG
        log.set_verbose(2)
        assert sum(getattr(h, "_legible_verbose", False) for h in log.logger.handlers) == 1
    finally:
        log.set_verbose(0)


def test_log_history_writes_one_debug_record_per_iteration(caplog):
    goals = np.array([[0.4, 1.0], [-0.4, 1.0]])
    pred = lg.plan_predictable(lg.PointRobot(2), [0, 0], goals, 0)
    res = lg.plan_legible(lg.PointRobot(2), [0, 0], goals, 0, trust_region=1.3 * pred.scores["cost"])
    with caplog.at_level(logging.DEBUG, logger="legible"):
        log.log_history(res, "legible")
    iterations = [r for r in caplog.records if r.levelno == logging.DEBUG and "iteration" in r.getMessage()]
    n = max(len(v) for v in dict(res.cost_history).values())
    assert len(iterations) == n and n > 1
    assert any(r.levelno == logging.INFO and res.status in r.getMessage() for r in caplog.records)


def test_progress_switch(monkeypatch):
    """progress= decides; else LEGIBLE_PROGRESS; else a terminal without CI (pytest's captured
    stderr is no terminal)."""
    monkeypatch.delenv("LEGIBLE_PROGRESS", raising=False)
    monkeypatch.delenv("CI", raising=False)
    assert log.progress_enabled(True) and not log.progress_enabled(False)
    assert not log.progress_enabled()
    monkeypatch.setattr(log.sys, "stderr", type("Tty", (io.StringIO,), {"isatty": lambda self: True})())
    assert log.progress_enabled()
    monkeypatch.setenv("CI", "true")
    assert not log.progress_enabled() and log.progress_enabled(True)
    monkeypatch.setenv("LEGIBLE_PROGRESS", "1")
    assert log.progress_enabled()
    monkeypatch.setenv("LEGIBLE_PROGRESS", "0")
    assert not log.progress_enabled() and log.progress_enabled(True)


def test_progress_wraps_only_when_enabled(monkeypatch):
    monkeypatch.setenv("LEGIBLE_PROGRESS", "0")
    items = list(range(100))
    assert log.progress(items) is items
    assert log.progress(items, progress=True) is not items
    assert log.progress(items, disable=True) is items
    short = [1]
    assert log.progress(short, progress=True) is short
    stream = io.StringIO()
    monkeypatch.setattr(log.sys, "stderr", stream)
    bar = log.progress(items, desc="loop", progress=True, delay=0)
    assert list(bar) == items
    bar.close()
    assert "loop" in stream.getvalue() and "/100" in stream.getvalue()
    with log.progress_bar(total=5, desc="manual", delay=0) as quiet:
        quiet.update(5)
    assert "manual" not in stream.getvalue()
    with log.progress_bar(total=5, desc="manual", progress=True, delay=0) as shown:
        shown.update(5)
    assert "manual" in stream.getvalue()

