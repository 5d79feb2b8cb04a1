"""pushgrasp: push-grasp quality under pose uncertainty, from Python (docs/python.md).

The same library calls as the `pushgrasp` command line, with the same results: every result has the
keys of the command's JSON output as attributes and as ``to_dict()``.

    import pushgrasp
    scenario = pushgrasp.load_scenario("configs/default.yaml", overrides={"gripper.friction": 0.3})
    result = pushgrasp.evaluate(scenario, samples=1000, seed=1)
    print(result.quality, result.ci_low, result.ci_high, result.outcomes)
    result.pose_errors      # (n, 3) NumPy array: dx, dy, dtheta_deg per sample
    result.sample_outcomes  # (n,) outcome names

Long calls release the GIL, can be cancelled with Ctrl-C (KeyboardInterrupt within a second), and take
an optional ``progress(stage, done, total)`` callback, called from the calling thread. Bad input raises
ValueError naming the field.
"""

from __future__ import annotations

import copy
import functools
import inspect
import numbers
import os
import tempfile
import types
import typing
from collections import abc as collections_abc
from typing import Any, Callable, Optional, Sequence

import numpy  # noqa: F401  (imported here, once, rather than by the first evaluate)

from . import _pushgrasp
from ._pushgrasp import Grasp, Gripper, Part, Scenario, Uncertainty

__version__ = _pushgrasp.__version__
__all__ = [
    "Grasp", "Gripper", "Part", "Scenario", "Uncertainty", "Result", "EvaluateResult", "ArgumentTypeError",
    "load_scenario", "simulate", "evaluate", "candidates", "rank", "plan", "sweep", "tradeoff", "render",
]

Progress = Optional[Callable[[str, int, int], None]]


class Result:
    """A command's JSON output: its keys as attributes (nested objects too) and ``to_dict()``."""

    def __init__(self, data: dict):
        self._data = data

    def __getattr__(self, name: str) -> Any:
        try:
            return _wrap(self.__dict__["_data"][name])
        except KeyError:
            raise AttributeError(f"{type(self).__name__} has no field {name!r}; fields: {', '.join(self._data)}") from None

    def __getitem__(self, key: str) -> Any:
        return _wrap(self._data[key])

    def __contains__(self, key: str) -> bool:
        return key in self._data

    def __dir__(self):
        return list(self._data) + ["to_dict"]

    def keys(self):
        return self._data.keys()

    def to_dict(self) -> dict:
        """The command's JSON as plain dicts and lists (a copy)."""
        return copy.deepcopy(self._data)

    def __repr__(self) -> str:
        shown = ", ".join(f"{k}={self._data[k]!r}" for k in list(self._data)[:4] if not isinstance(self._data[k], (dict, list)))
        return f"{type(self).__name__}({shown}, ...)"


def _wrap(value: Any) -> Any:
    if isinstance(value, dict):
        return Result(value)
    if isinstance(value, list):
        return [_wrap(v) for v in value]
    return value


class EvaluateResult(Result):
    """`evaluate --json`'s fields, plus every sample as NumPy arrays (``keep_samples=True``):

    - ``pose_errors``: (n, 3) float, dx, dy (the scenario's unit) and dtheta_deg, sample i at row i;
    - ``sample_outcomes``: (n,) str, the outcome of each sample;
    - ``success``: (n,) bool, the sample ended in force closure;
    - ``weights``: (n,) float, p(δ)/p(0) as in `evaluate --samples-out`;
    - ``sample_measures``: dict of (n,) float per graded measure, NaN for a failed sample.
    """

    def __init__(self, data: dict, arrays: dict):
        super().__init__(data)
        self.pose_errors = arrays.get("pose_errors")
        self.sample_outcomes = arrays.get("sample_outcomes")
        self.weights = arrays.get("weights")
        self.sample_measures = arrays.get("sample_measures")
        self.success = None if self.sample_outcomes is None else self.sample_outcomes == "force_closure"


# ---- Argument types: named in the error, not pybind11's list of overloads ----

_TYPE_NAMES = {int: "an int", float: "a number", str: "a str", bool: "a bool", dict: "a dict", os.PathLike: "a path",
               Scenario: "a pushgrasp.Scenario"}


def _matches(value: Any, hint: Any) -> bool:
    """Whether ``value`` can be passed as ``hint`` (the annotations of the calls below)."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if hint is Any:
        return True
    if origin in (typing.Union, types.UnionType):
        return any(_matches(value, a) for a in args)
    if hint is type(None):
        return value is None
    if hint is bool:
        return isinstance(value, (bool, numpy.bool_))
    if hint is int:  # numpy integers too, but not bool (samples=True is a mistake)
        return isinstance(value, numbers.Integral) and not isinstance(value, (bool, numpy.bool_))
    if hint is float:
        return isinstance(value, numbers.Real) and not isinstance(value, (bool, numpy.bool_))
    if origin is collections_abc.Callable:
        return callable(value)
    if origin is collections_abc.Sequence:
        return (not isinstance(value, (str, bytes)) and isinstance(value, (collections_abc.Sequence, numpy.ndarray))
                and all(_matches(v, args[0]) for v in value))
    return isinstance(value, hint)


def _describe(hint: Any) -> str:
    """"an int", "a number or None", "a sequence of numbers", ..."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin in (typing.Union, types.UnionType):
        return " or ".join(_describe(a) for a in args)
    if hint is type(None):
        return "None"
    if origin is collections_abc.Callable:
        return "a callable"
    if origin is collections_abc.Sequence:
        return "a sequence of " + _describe(args[0]).split(" ", 1)[1] + "s"
    return _TYPE_NAMES.get(hint, getattr(hint, "__name__", str(hint)))


class ArgumentTypeError(TypeError, ValueError):
    """An argument of the wrong type. A TypeError, and a ValueError as all bad input is."""


def _checked(function):
    """Raises ArgumentTypeError naming the argument, e.g. ``samples: expected an int or None, got str``,
    for an argument of the wrong type or an int out of 64 bits (the compiled module would list its
    overloads instead)."""
    signature = inspect.signature(function)
    hints = typing.get_type_hints(function)

    @functools.wraps(function)
    def call(*args, **kwargs):
        bound = signature.bind(*args, **kwargs)  # a missing or unknown argument: Python's own TypeError
        for name, value in bound.arguments.items():
            hint = hints.get(name, Any)
            if not _matches(value, hint):
                raise ArgumentTypeError(f"{name}: expected {_describe(hint)}, got {type(value).__name__}")
            if isinstance(value, numbers.Integral) and not isinstance(value, (bool, numpy.bool_)):
                low, high = (0, 2**64 - 1) if name == "seed" else (-2**63, 2**63 - 1)
                if not low <= int(value) <= high:
                    raise ArgumentTypeError(f"{name}: expected an int from {low} to {high}, got {int(value)}")
        return function(*args, **kwargs)

    return call


@_checked
def load_scenario(path: str | os.PathLike, overrides: Optional[dict] = None) -> Scenario:
    """Loads a scenario file (configs/README.md); ``overrides`` are `--set` keys, e.g.
    ``{"gripper.friction": 0.3, "grasp.angle_deg": 30}``, validated exactly like the file."""
    return _pushgrasp.load_scenario(os.fspath(path), overrides)


@_checked
def simulate(scenario: Scenario, pose_error: Sequence[float] = (0.0, 0.0, 0.0)) -> Result:
    """One push-grasp at the nominal pose plus ``pose_error`` = (dx, dy, dtheta_deg): `simulate --json`."""
    return Result(_pushgrasp.simulate(scenario, list(pose_error)))


@_checked
def evaluate(scenario: Scenario, samples: Optional[int] = None, seed: Optional[int] = None, threads: int = 0,
             estimator: str = "mean", sampler: str = "random", accuracy: Optional[str] = None,
             engine: Optional[str] = None, robustness_factor: Optional[float] = None, keep_samples: bool = True,
             progress: Progress = None) -> EvaluateResult:
    """The grasp's Monte Carlo quality: `evaluate --json` (samples and seed default to the scenario's;
    threads 0 = every core). Same seed, same result at any thread count."""
    out = _pushgrasp.evaluate(scenario, samples, seed, threads, estimator, sampler, accuracy, engine, robustness_factor,
                              keep_samples, progress)
    return EvaluateResult(out.pop("json"), out)


@_checked
def candidates(scenario: Scenario, angle_step_deg: Optional[float] = None, offsets: Optional[int] = None,
               clearance: Optional[float] = None) -> Result:
    """The candidate pre-grasp poses: `candidates --json`; ``.candidates`` can be passed to rank and plan."""
    return Result(_pushgrasp.candidates(scenario, angle_step_deg, offsets, clearance))


def _candidate_list(given: Any) -> Any:
    if isinstance(given, Result):
        given = given.to_dict()["candidates"]
    if isinstance(given, os.PathLike):
        return os.fspath(given)
    if isinstance(given, list):
        return [c.to_dict() if isinstance(c, Result) else c for c in given]
    return given


@_checked
def rank(scenario: Scenario, candidates: Any = None, policy: Optional[str] = None, budget: Optional[int] = None,
         seed: Optional[int] = None, threads: int = 0, progress: Progress = None) -> Result:
    """Ranks the candidates by the bandit: `rank --json`. ``candidates``: None (generated from the
    scenario), a CSV path, a `candidates()` result or a list of its rows."""
    return Result(_pushgrasp.rank(scenario, _candidate_list(candidates), policy, budget, seed, threads, progress))


@_checked
def plan(scenario: Scenario, candidates: Any = None, budget: Optional[int] = None, time_limit: Optional[float] = None,
         seed: Optional[int] = None, threads: int = 0, progress: Progress = None) -> Result:
    """The best grasp with an honest quality: plan.json (`plan --json`). ``candidates`` as for rank."""
    return Result(_pushgrasp.plan(scenario, _candidate_list(candidates), budget, time_limit, seed, threads, progress))


@_checked
def sweep(scenario: Scenario, positions: Any = None, orientations_deg: Any = None, along_axis: Any = None,
          targets: Sequence[float] = (), samples: Optional[int] = None, seed: Optional[int] = None, threads: int = 0,
          estimator: str = "mean", sampler: str = "random", accuracy: Optional[str] = None,
          engine: Optional[str] = None, progress: Progress = None) -> Result:
    """Quality over a grid of position x orientation stds: sweep.json. Axes: a list of numbers or
    "a:b:n" (default the paper's 10 x 10); ``samples`` per cell (default 100); ``cells`` position-major,
    along-axis fastest."""
    return Result(_pushgrasp.sweep(scenario, positions, orientations_deg, along_axis, list(targets), samples, seed,
                                   threads, estimator, sampler, accuracy, engine, progress))


@_checked
def tradeoff(scenario: Scenario, positions: Any = None, orientations_deg: Any = None,
             sensors: str | os.PathLike | None = None, targets: Sequence[float] = (), target_axis: str = "ray",
             grasp: Optional[str] = None, candidates: Any = None, refine: bool = False, budget: Optional[int] = None,
             validation_samples: Optional[int] = None, seed: Optional[int] = None, threads: int = 0,
             progress: Progress = None) -> Result:
    """How accurate must sensing be: tradeoff.json (`pushgrasp tradeoff`). The best grasp re-planned at
    every level of a grid of position x orientation stds (axes as for sweep; default the paper's
    10 x 10) or of a ``sensors`` file, the fixed grasp (``grasp``: a candidate id or "config"; default
    the most accurate level's best) beside it, and per ``targets`` entry the largest scale of the
    scenario's uncertainty along ``target_axis`` (ray, position or orientation) at which the best
    grasp's validated lower bound reaches it. ``budget``: ranking pulls per level (default 1000);
    ``candidates`` as for rank."""
    return Result(_pushgrasp.tradeoff(scenario, positions, orientations_deg,
                                      None if sensors is None else os.fspath(sensors), list(targets), target_axis,
                                      grasp, _candidate_list(candidates), refine, budget, validation_samples, seed,
                                      threads, progress))


@_checked
def render(scenario: Scenario, path: str | os.PathLike | None = None, pose_error: Optional[Sequence[float]] = None,
           samples: int = 0, animate: bool = False) -> bytes | list[str]:
    """Draws the push-grasp as `pushgrasp render` does: pre-grasp, after the push, after the close.

    With ``path`` (.png, .svg or .pdf) writes it and returns the files written (``animate``: the
    frames); without, returns the PNG as bytes (for a notebook: ``IPython.display.Image(data)``).
    ``samples=K`` draws samples 0..K-1 of the scenario's seed instead of one ``pose_error``."""
    if path is not None:
        return _pushgrasp.render(scenario, os.fspath(path), None if pose_error is None else list(pose_error),
                                 samples, animate)
    if animate:
        raise ValueError("animate: give a path (.svg, .png frames or .pdf); bytes are one PNG")
    with tempfile.TemporaryDirectory(prefix="pushgrasp-") as directory:
        file = os.path.join(directory, "render.png")
        _pushgrasp.render(scenario, file, None if pose_error is None else list(pose_error), samples, False)
        with open(file, "rb") as f:
            return f.read()
