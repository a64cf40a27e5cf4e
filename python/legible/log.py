"""Logging and progress: the ``legible`` logger, a ``verbose`` shortcut, progress bars.

The package logs under ``logging.getLogger("legible")`` (children such as ``legible.viz``) and
is silent by default (a ``NullHandler``; OMPL's own output is off in the core). Turn it on with
the standard library (``logging.basicConfig(level=logging.INFO)``) or with
:func:`set_verbose` (``legible -v`` / ``-vv`` on the command line): 1 = INFO (what is planned,
files written, the viewer's address), 2 = DEBUG (per-iteration records where a loop reports
them: CHOMP's live iterations through :func:`iteration_callback`).

``verbose=True`` on :func:`legible.chomp` and the observer planners logs each solver iteration
at DEBUG and makes the records visible for that call (:func:`verbose_scope`).

:func:`progress` wraps an iterable in a tqdm bar on stderr (:func:`progress_bar` for a bar that is
advanced by hand). One switch decides whether bars show (:func:`progress_enabled`): an explicit
``progress=True/False`` of the caller, else the environment variable ``LEGIBLE_PROGRESS``
(``0``/``1``), else on only when stderr is a terminal and ``CI`` is not set. A bar appears only
once its loop has run for ``delay`` seconds (2 s), so short loops print nothing.
"""

from __future__ import annotations

import contextlib
import logging
import os
import sys
from typing import Callable, Iterable, Iterator, Optional, TypeVar

__all__ = ["logger", "set_verbose", "progress", "progress_bar", "progress_enabled", "log_history", "iteration_callback", "verbose_scope",
           "attach_callback", "log_summary"]

logger = logging.getLogger("legible")
logger.addHandler(logging.NullHandler())

T = TypeVar("T")


def set_verbose(level=1) -> None:
    """Sends the ``legible`` logger to stderr: ``level`` 0 (or False) = WARNING, 1 (or True) =
    INFO, 2 or more = DEBUG."""
    level = int(level)
    logger.setLevel(logging.WARNING if level <= 0 else logging.INFO if level == 1 else logging.DEBUG)
    if not any(getattr(h, "_legible_verbose", False) for h in logger.handlers):
        handler = logging.StreamHandler()
        handler.setFormatter(logging.Formatter("%(name)s %(levelname)s: %(message)s"))
        handler._legible_verbose = True  # type: ignore[attr-defined]
        logger.addHandler(handler)


_OFF = ("0", "false", "no", "off")


def progress_enabled(progress: Optional[bool] = None) -> bool:
    """Whether progress bars show: ``progress`` when it is True or False; else
    ``LEGIBLE_PROGRESS`` (``0``/``false``/``no``/``off`` = never, any other value = always);
    else only when stderr is a terminal and the ``CI`` variable is unset (or ``0``/``false``)."""
    if progress is not None:
        return bool(progress)
    env = os.environ.get("LEGIBLE_PROGRESS", "").strip().lower()
    if env:
        return env not in _OFF
    if os.environ.get("CI", "").strip().lower() not in ("",) + _OFF:
        return False
    stream = sys.stderr
    return stream is not None and hasattr(stream, "isatty") and stream.isatty()


def _tqdm_options(desc, unit, delay, leave, options):
    return dict(dict(desc=desc or None, unit=unit, file=sys.stderr, delay=delay, leave=leave, dynamic_ncols=True),
                **options)


def progress_bar(total: Optional[int] = None, desc: str = "", unit: str = "it", progress: Optional[bool] = None,
                 delay: float = 2.0, leave: bool = False, **tqdm_options):
    """A tqdm bar on stderr advanced by hand (``bar.update(n)``, ``bar.close()`` or ``with``);
    a disabled tqdm (same methods, prints nothing) when :func:`progress_enabled` says no.
    ``tqdm_options`` go to tqdm as they are."""
    from tqdm import tqdm
    return tqdm(total=total, disable=not progress_enabled(progress),
                **_tqdm_options(desc, unit, delay, leave, tqdm_options))


def progress(iterable: Iterable[T], total: Optional[int] = None, desc: str = "", min_items: int = 1,
             disable: Optional[bool] = None, progress: Optional[bool] = None, unit: str = "it",
             delay: float = 2.0, leave: bool = False, **tqdm_options) -> Iterable[T]:
    """``iterable`` under a tqdm bar on stderr when :func:`progress_enabled` (``progress``, or
    ``disable`` inverted) says so and the loop has more than ``min_items`` items; else the
    iterable itself, untouched. The bar shows once the loop has run ``delay`` seconds;
    ``tqdm_options`` go to tqdm as they are."""
    if disable is not None and progress is None:
        progress = not disable
    if not progress_enabled(progress):
        return iterable
    if total is None:
        try:
            total = len(iterable)  # type: ignore[arg-type]
        except TypeError:
            total = None
    if total is not None and total <= min_items:
        return iterable
    from tqdm import tqdm
    return tqdm(iterable, total=total, **_tqdm_options(desc, unit, delay, leave, tqdm_options))


def log_history(result, name: str = "solve") -> None:
    """DEBUG records of a planner ``Result``'s per-iteration cost history after the solve, then
    :func:`log_summary` (for results from elsewhere; the planners log live with ``verbose``)."""
    if logger.isEnabledFor(logging.DEBUG):
        history = {k: list(v) for k, v in dict(result.cost_history).items()}
        n = max((len(v) for v in history.values()), default=0)
        for i in range(n):
            terms = " ".join(f"{k}={v[i]:.6g}" for k, v in history.items() if i < len(v))
            logger.debug("%s iteration %d: %s", name, i, terms)
    log_summary(result, name)


def log_summary(result, name: str = "solve") -> None:
    """One INFO line for a planner ``Result`` (status, success, iterations, time); the iterations
    themselves are logged live at DEBUG by the solvers' callback (:func:`iteration_callback`)."""
    logger.info("%s: %s, success=%s, %d iterations, %.3f s", name, result.status, result.success,
                result.iterations, result.time_s)


def iteration_callback(name: str = "chomp", callback: Optional[Callable] = None) -> Callable:
    """A CHOMP per-iteration callback that logs each accepted iteration (a
    ``legible.IterationInfo``) at DEBUG on the ``legible`` logger, then returns what
    ``callback(info)`` returns (None without one: never stops the solve)."""
    def hook(info):
        if logger.isEnabledFor(logging.DEBUG):
            terms = " ".join(f"{k}={v:.6g}" for k, v in sorted(info.terms.items()))
            logger.debug("%s iteration %d: U=%.6g %s stationarity=%.3g eta=%.3g rejected=%d", name,
                         info.iteration, info.cost, terms, info.stationarity, info.eta, info.rejected_trials)
        return None if callback is None else callback(info)
    return hook


def attach_callback(options, callback: Optional[Callable], name: str) -> None:
    """Sets the per-iteration observer of ``options`` (a ChompOptions): the user's ``callback``
    (TypeError unless None or callable) wrapped by :func:`iteration_callback`; none at all when
    there is no callback and DEBUG is off (the solve then never takes the GIL)."""
    if callback is not None and not callable(callback):
        raise TypeError(f"callback must be callable or None, got {type(callback).__name__}")
    if callback is None and not logger.isEnabledFor(logging.DEBUG):
        options._set_on_iteration(None)
    else:
        options._set_on_iteration(iteration_callback(name, callback))


@contextlib.contextmanager
def verbose_scope(verbose: bool) -> Iterator[None]:
    """With ``verbose``: the ``legible`` logger at DEBUG for the block, plus a stderr handler at
    DEBUG unless :func:`set_verbose` already installed one; both restored afterwards."""
    if not verbose:
        yield
        return
    old_level = logger.level
    handler = None
    if not any(getattr(h, "_legible_verbose", False) for h in logger.handlers):
        handler = logging.StreamHandler()
        handler.setLevel(logging.DEBUG)
        handler.setFormatter(logging.Formatter("%(name)s %(levelname)s: %(message)s"))
        logger.addHandler(handler)
    logger.setLevel(logging.DEBUG)
    try:
        yield
    finally:
        logger.setLevel(old_level)
        if handler is not None:
            logger.removeHandler(handler)
