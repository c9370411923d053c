"""popup: plan and verify motions of robot arms with inflatable links.

The same library functions as the ``popup`` command line, from Python::

    import popup
    plan = popup.plan("scenes/debris_capture.toml")   # verified in the flexible model
    plan.duration, plan.t, plan.q, plan.moment_ratios
    report = popup.verify(plan)                        # popup verify's defaults
    summary = popup.campaign("scenes/debris_capture.toml", samples=8, seed=1)

Units are SI and angles radians. Errors are exceptions carrying popup's
message: :class:`InfeasibleError` (no trajectory satisfies the limits; the
message names the binding constraint, where, and what would make it
feasible), :class:`InputError` (a file, key or argument), both
:class:`PopupError`. Warnings of a call are issued with :func:`warnings.warn`
after it returns.
"""

from __future__ import annotations

import json
import os
import tempfile
import warnings
from pathlib import Path
from typing import Iterable, Optional, Sequence, Union

import numpy as np

from . import _popup
from ._popup import InfeasibleError, InputError, PopupError

__all__ = [
    "plan",
    "retime",
    "verify",
    "campaign",
    "size",
    "Plan",
    "Retimed",
    "Report",
    "Summary",
    "PopupError",
    "InfeasibleError",
    "InputError",
]

__version__ = _popup.version()

PathLike = Union[str, os.PathLike]


def _emit(messages: Iterable[Sequence[str]]) -> None:
    for kind, text in messages:
        if kind == "warning":
            warnings.warn(text, stacklevel=3)


def _write_atomic(path: Path, text: str) -> None:
    """Writes ``text`` to ``path`` through a temporary file and a rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def _samples_arrays(samples: list, key: str) -> np.ndarray:
    return np.array([s[key] for s in samples], dtype=float)


class Plan:
    """A plan (``plan.json``), with its samples as numpy arrays.

    Attributes: ``duration`` (s), ``status``, ``binding`` (binding
    constraints: name, grid points, s and t ranges), ``margins``,
    ``joint_names``, ``section_names``; arrays ``t`` (N,), ``q``, ``qd``,
    ``qdd``, ``tau`` (N, joints), ``moments`` and ``moment_ratios``
    (N, sections: bending moment / allowed moment), ``ee_position`` (N, 3).
    ``text`` is the exact ``plan.json`` the CLI writes; ``data`` its parse.
    """

    def __init__(self, text: str, dir: Optional[PathLike] = None, rounds: Sequence[str] = (),
                 path: Optional[PathLike] = None):
        self.text = text
        self.data = json.loads(text)
        self.dir = Path(dir) if dir is not None else None
        self.rounds = list(rounds)
        self.path = Path(path) if path is not None else None
        samples = self.data["samples"]
        self.t = _samples_arrays(samples, "t")
        self.q = _samples_arrays(samples, "q")
        self.qd = _samples_arrays(samples, "qd")
        self.qdd = _samples_arrays(samples, "qdd")
        self.tau = _samples_arrays(samples, "tau")
        self.moments = np.array([[c["moment"] for c in s["sections"]] for s in samples], dtype=float)
        self.moment_ratios = np.array([[c["ratio"] for c in s["sections"]] for s in samples],
                                      dtype=float)
        self.ee_position = np.array([s["ee"]["position"] for s in samples], dtype=float)

    @classmethod
    def load(cls, path: PathLike) -> "Plan":
        """Reads a ``plan.json`` (of ``popup plan``, ``popup retime -o`` or :meth:`save`)."""
        p = Path(path)
        return cls(p.read_text(encoding="utf-8"), dir=p.parent, path=p)

    name = property(lambda self: self.data["name"])
    duration = property(lambda self: self.data["duration"])
    status = property(lambda self: self.data["status"])
    binding = property(lambda self: self.data["binding"])
    margins = property(lambda self: self.data["margins"])
    joint_names = property(lambda self: self.data["joint_names"])
    section_names = property(lambda self: [s["name"] for s in self.data["sections"]])
    rate = property(lambda self: self.data["rate"])

    @property
    def max_moment_ratio(self) -> Optional[float]:
        m = self.data["margins"].get("max_moment_ratio")
        return None if m is None else m["value"]

    def save(self, path: Optional[PathLike] = None) -> Path:
        """Writes ``plan.json`` (atomically) into the folder the plan was made for, or to
        ``path`` there; its inputs are recorded relative to that folder, so it cannot
        move (plan again with ``output=`` for another folder)."""
        if self.dir is None:
            raise InputError("this plan has no folder: give popup.plan(..., output=DIR)")
        target = Path(path) if path is not None else self.dir / "plan.json"
        if target.is_dir() or target.suffix != ".json":
            target = target / "plan.json"
        if os.path.abspath(target.parent) != os.path.abspath(self.dir):
            raise InputError(
                f"{target}: the plan's inputs are recorded relative to {self.dir}; "
                f"save it there, or plan again with output={str(target.parent)!r}")
        _write_atomic(target, self.text)
        self.path = target
        return target

    def __repr__(self) -> str:
        return f"<popup.Plan {self.name!r}: {self.duration:.3f} s, {len(self.t)} samples, {self.status}>"


def plan(scene: PathLike, output: Optional[PathLike] = None, *, flex_check: bool = True,
         dynamic_scale: float = 1.0, package_paths: Sequence[PathLike] = ()) -> Plan:
    """Plans a scene as ``popup plan SCENE [-o output]`` does: collision-free, time-optimal,
    verified in the flexible model at ``popup verify``'s defaults (``flex_check=False``
    skips that). With ``output`` the plan's ``plan.json`` is written there; without, nothing
    is written and the plan is meant for ``outputs/<scene name>/`` (call :meth:`Plan.save`).
    Raises :class:`InfeasibleError` when no trajectory satisfies the limits."""
    text, dir, rounds, messages = _popup.plan(
        str(scene), None if output is None else str(output), flex_check, float(dynamic_scale),
        [str(p) for p in package_paths])
    _emit(messages)
    p = Plan(text, dir=dir, rounds=rounds)
    if output is not None:
        p.save()
    return p


class Retimed:
    """A retimed path: ``status``, ``duration`` (s), ``solve_time`` (s), ``joint_names``,
    arrays ``t``, ``q``, ``qd``, ``qdd`` (and ``tau`` with a robot), ``binding`` and
    ``max_moment_ratio`` (with a robot), and ``plan`` (a :class:`Plan`, with a robot and
    ``output``)."""

    def __init__(self, data: dict, plan_dir: Optional[Path]):
        self.data = data
        samples = data["samples"]
        self.t = _samples_arrays(samples, "t")
        self.q = _samples_arrays(samples, "q")
        self.qd = _samples_arrays(samples, "qd")
        self.qdd = _samples_arrays(samples, "qdd")
        self.tau = (_samples_arrays(samples, "tau")
                    if samples and samples[0].get("tau") is not None else None)
        self.plan = (Plan(data["plan"], dir=plan_dir)
                     if data.get("plan") is not None else None)

    status = property(lambda self: self.data["status"])
    duration = property(lambda self: self.data["duration"])
    solve_time = property(lambda self: self.data["solve_time"])
    joint_names = property(lambda self: self.data["joint_names"])
    binding = property(lambda self: self.data["binding"])

    @property
    def max_moment_ratio(self) -> Optional[float]:
        m = self.data.get("max_moment_ratio")
        return None if m is None else m["value"]

    def __repr__(self) -> str:
        return f"<popup.Retimed {self.status}: {self.duration:.6f} s, {len(self.t)} samples>"


def retime(waypoints: PathLike, *, robot: Optional[PathLike] = None,
           vmax: Union[float, Sequence[float], None] = None,
           amax: Union[float, Sequence[float], None] = None, payload: Optional[float] = None,
           solver: Optional[str] = None, ee_frame: Optional[str] = None,
           pressure: Optional[float] = None, formulation: str = "wielgosz",
           safety_factor: float = 1.0, gravity: Sequence[float] = (0.0, 0.0, 0.0),
           grid: int = 1000, rate: float = 1000.0, start_speed: float = 0.0,
           end_speed: float = 0.0, output: Optional[PathLike] = None,
           flex_check: bool = True) -> Retimed:
    """Time-optimal scaling of a waypoint CSV, as ``popup retime`` does. ``vmax``/``amax``:
    one value for all joints or one per joint (with a robot, its limits by default).
    With a robot and ``output`` (a ``.json`` path), a plan file for ``popup verify``,
    checked in the flexible model first; it is written there."""

    def limits(v):
        if v is None:
            return []
        return [float(x) for x in np.atleast_1d(np.asarray(v, dtype=float))]

    plan_path = None if output is None else str(output)
    text, messages = _popup.retime(
        str(waypoints), None if robot is None else str(robot), limits(vmax), limits(amax),
        payload, solver, ee_frame, pressure, formulation, float(safety_factor),
        [float(g) for g in gravity], int(grid), float(rate), float(start_speed),
        float(end_speed), plan_path, flex_check)
    _emit(messages)
    data = json.loads(text)
    if data["infeasible"] is not None:
        raise InfeasibleError(f"{waypoints}: {data['infeasible']}")
    out = Retimed(data, None if output is None else Path(output).parent)
    if out.plan is not None and output is not None:
        _write_atomic(Path(output), out.plan.text)
        out.plan.path = Path(output)
    return out


class Report:
    """A verification report (``report.json``): ``verdict`` ("pass"/"fail"), ``passed``,
    ``violations``, ``margins`` and ``max_moment_ratio`` (flexible model); ``data`` is
    the whole report."""

    def __init__(self, data: dict):
        self.data = data

    verdict = property(lambda self: self.data["verdict"])
    violations = property(lambda self: self.data["violations"])
    margins = property(lambda self: self.data["margins"])
    passed = property(lambda self: not self.data["violations"])

    @property
    def max_moment_ratio(self) -> Optional[float]:
        m = self.data["margins"].get("max_moment_ratio")
        return None if m is None else m["value"]

    def __repr__(self) -> str:
        r = self.max_moment_ratio
        ratio = "" if r is None else f", max M/M_w {r:.4f}"
        return f"<popup.Report {self.verdict.upper()}{ratio}, {len(self.violations)} violation(s)>"


def verify(plan: Union[Plan, PathLike], defects: Sequence[Union[PathLike, Sequence[PathLike]]] = (),
           *, settings: Optional[PathLike] = None, segments: Optional[int] = None,
           force: bool = False, capture: str = "visual_servo",
           start: str = "start") -> Union[Report, list]:
    """Replays a plan in the flexible model, as ``popup verify`` does (nothing is written).
    ``plan``: a :class:`Plan` (saved or not) or a ``plan.json`` path. ``defects``: defect
    files, each one set, or a list of files combined into one set. One :class:`Report`, or
    a list with one per defect set. ``capture``: "visual_servo", "open_loop" or "hold";
    ``start``: "start" or "handover"."""
    if isinstance(plan, Plan):
        if plan.dir is None:
            raise InputError("this plan has no folder its inputs resolve from")
        path, text = str(plan.dir / "plan.json"), plan.text
    else:
        path, text = str(plan), None
    sets = [[str(d)] if isinstance(d, (str, os.PathLike)) else [str(f) for f in d]
            for d in defects]
    reports, messages = _popup.verify(path, text, sets, None if settings is None else str(settings),
                                      segments, force, capture, start)
    _emit(messages)
    out = [Report(json.loads(r)) for r in reports]
    return out[0] if not sets else out


class Summary:
    """A campaign's summary (``campaign.json``): ``evaluated``, ``passed``, ``failed``,
    ``pass_rate`` with ``pass_rate_ci95``, ``failures_by_kind``, ``worst``, ``samples``
    (one record each) and ``plan`` (the scene's :class:`Plan`)."""

    def __init__(self, data: dict, plan: Plan):
        self.data = data
        self.plan = plan

    evaluated = property(lambda self: self.data["evaluated"])
    passed = property(lambda self: self.data["passed"])
    failed = property(lambda self: self.data["failed"])
    pass_rate = property(lambda self: self.data["pass_rate"])
    pass_rate_ci95 = property(lambda self: tuple(self.data["pass_rate_ci95"]))
    failures_by_kind = property(lambda self: self.data["failures_by_kind"])
    worst = property(lambda self: self.data["worst"])
    samples = property(lambda self: self.data["samples"])
    model = property(lambda self: self.data["campaign"]["model"])
    model_validation = property(lambda self: self.data.get("model_validation"))

    def __repr__(self) -> str:
        return (f"<popup.Summary {self.passed}/{self.evaluated} passed, 95 % interval "
                f"[{self.pass_rate_ci95[0]:.3f}, {self.pass_rate_ci95[1]:.3f}]>")


def campaign(scene: PathLike, samples: int, seed: int, *, spec: Optional[PathLike] = None,
             shard: Optional[str] = None, settings: Optional[PathLike] = None,
             segments: Optional[int] = None, start: str = "handover",
             capture: str = "visual_servo", output: Optional[PathLike] = None,
             fidelity: str = "reduced") -> Summary:
    """A Monte-Carlo campaign, as ``popup campaign SCENE --samples N --seed S`` does: plan
    the scene once, draw ``samples`` defect samples from ``spec`` (default
    ``campaigns/<scene name>.toml`` beside the scene), verify each in parallel. Nothing is
    written; ``shard`` is "i/n". ``fidelity``: "reduced" (3 cells per link, every 100th
    sample validated on the full model: ``Summary.model_validation``) or "full"."""
    text, plan_text, messages = _popup.campaign(
        str(scene), int(samples), int(seed), None if spec is None else str(spec), shard,
        None if settings is None else str(settings), segments, start, capture,
        None if output is None else str(output), fidelity)
    _emit(messages)
    dir = Path(output) if output is not None else Path("outputs") / f"campaign_{json.loads(plan_text)['name']}"
    return Summary(json.loads(text), Plan(plan_text, dir=dir / "plan"))


def size(radius: Optional[float] = None, thickness: Optional[float] = None,
         length: Optional[float] = None, pressure: Optional[float] = None, *,
         robot: Optional[PathLike] = None, link: Optional[str] = None,
         ee_frame: Optional[str] = None, e_x: Optional[float] = None,
         e_theta: Optional[float] = None, nu: Optional[float] = None,
         shear_modulus: Optional[float] = None, density: Optional[float] = None,
         formulation: str = "wielgosz", safety_factor: float = 1.0,
         tip_load: Optional[float] = None, accel: Optional[float] = None,
         tank_pressure: Optional[float] = None, tank_volume: float = 2e-3) -> dict:
    """Design helpers of ``popup size --json``: wrinkling and collapse moments under every
    formulation, allowed moment and tip force, stiffness, first bending frequency; with
    ``tip_load`` the pressure it needs, with ``accel`` the largest payload, with
    ``tank_pressure`` the gas budget. A tube (``radius``, ``thickness``, ``length``, m;
    ``pressure``, Pa) or a robot's inflatable ``link``."""
    return json.loads(_popup.size(
        radius, thickness, length, pressure, None if robot is None else str(robot), link,
        ee_frame, e_x, e_theta, nu, shear_modulus, density, formulation, float(safety_factor),
        tip_load, accel, tank_pressure, float(tank_volume)))
