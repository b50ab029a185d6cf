"""``walkctl check-plugin``: a registered plugin against its contracts, as Gymnasium's environment checker.

For a controller :func:`check_plugin` checks

* its config model: the defaults validate, and dump to YAML and back unchanged;
* on every shipped robot and gait it is compatible with (the blocks of ``configs/``), that the registry builds
  it and that it has the members of :class:`~walkctl.controllers.base.Controller`, with a JSON-able
  ``describe()``;
* where it has a compiled kernel (``kernel()``): that the kernel declares its data layout, that its packed
  data fit it, that its docstring lists the kernel's arguments (:mod:`walkctl.numerics.kernel_data`), and that
  it agrees with the plugin's Python oracle (``oracle_torque``) at ``states`` seeded random states: joint angles
  uniform within the robot table's joint ranges (the reference's span widened by
  :data:`ANGLE_MARGIN` where a joint has none), rates uniform within 3x the reference's largest rate of each
  joint, times uniform on the step.  Agreement: ``|kernel - oracle| <= tol max(|oracle|, 1 N m)``, with the
  plugin's ``oracle_tolerance`` or :data:`RELATIVE_TOLERANCE`; both undefined (the singular set) agrees.

An observer: on every shipped robot and gait (with the default analytical controller), its protocol members
and its kernels against its Python oracles (:func:`check_observer_kernel`).  A saturation: its ``apply``
(the law both engines run, :func:`walkctl.controllers.saturation.motor_clip`) against its ``oracle_apply``
at ``states`` random requests within 3x its limits, on every shipped robot.  A trajectory or sensor gets the
config round trip.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np
import yaml

from .. import registry
from ..exceptions import ConfigError, DesignError, SingularityError, WalkctlError

if TYPE_CHECKING:
    from ..controllers.base import KernelController
    from ..observers.base import OracleObserver
    from .build import BuildCache, Built

#: the kernel against its oracle, relative to max(|oracle|, 1 N m), unless the plugin declares its own
RELATIVE_TOLERANCE = 1e-10
#: rad added on both sides of the reference's span of a joint without a range in its table
ANGLE_MARGIN = 0.3
#: the shipped robot tables with the gaits shipped for them (``configs/``): trajectory blocks, and HZD gaits of
#: ``configs/gaits/`` as ``hzd:<name>`` (:func:`trajectory_section`)
SHIPPED_GAITS = {"acrobot": ("pseudo_passive", "multi_step"), "compass_gait": ("pseudo_passive", "multi_step"),
                 "four_link": ("four_link_pseudo_passive", "hzd:four_link_05"),
                 "five_link": ("five_link_pseudo_passive", "hzd:rabbit_075"),
                 "three_link_torso": ("hzd:three_link_torso_05",)}


def trajectory_section(gait: str) -> str | dict[str, str]:
    """The experiment's trajectory section of a :data:`SHIPPED_GAITS` entry: a block name, or for ``hzd:<name>``
    the HZD gait ``{kind: hzd, gait: <name>}``."""
    return {"kind": "hzd", "gait": gait[4:]} if gait.startswith("hzd:") else gait


@dataclass(frozen=True)
class Check:
    """One check: what, whether it passed, and the numbers."""

    name: str
    passed: bool
    detail: str


@dataclass
class PluginCheck:
    """What :func:`check_plugin` found for one plugin."""

    plugin: str
    checks: list[Check] = field(default_factory=list)

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    def add(self, name: str, passed: bool, detail: str) -> None:
        self.checks.append(Check(name, bool(passed), detail))

    def summary(self) -> str:
        lines = [f"{self.plugin}: {'passes' if self.passed else 'FAILS'} {len(self.checks)} checks"]
        lines += [f"  {'ok  ' if c.passed else 'FAIL'} {c.name}: {c.detail}" for c in self.checks]
        return "\n".join(lines)


def check_plugin(name: str, *, states: int = 1000, seed: int = 0, gaits: Mapping[str, Sequence[str]] | None = None,
                 cache: BuildCache | None = None) -> PluginCheck:
    """Check the plugin ``name`` (``"controller/analytical"``, or a bare controller name) against its contracts.

    Parameters
    ----------
    name : str
        A plugin id, or the name of a controller.
    states : int
        Random states at which a kernel is compared with its oracle, per robot and gait.
    seed : int
        Seed of those states.
    gaits : mapping, optional
        Robot table -> gaits to check on (default :data:`SHIPPED_GAITS`).
    cache : BuildCache, optional
        Reuse the references and designs built before (the test suite checks every plugin with one).

    Raises
    ------
    PluginNotFoundError
        For an unknown plugin, with a "did you mean".
    """
    kind, sep, short = name.partition("/")
    if not sep:
        kind, short = "controller", name
    spec = registry.spec(kind, short)
    report = PluginCheck(spec.id)
    _config_round_trip(spec, report)
    on_gait = {"controller": _check_controller_on, "observer": _check_observer_on}.get(kind)
    if on_gait is not None:
        from ..io.experiment import shipped_dir
        from .build import BuildCache

        folder = shipped_dir("experiments")
        if folder is None:
            raise ConfigError("walkctl is installed without its experiments/ and configs/ (the robots and gaits "
                              "a plugin is checked on); reinstall it from a wheel or a source checkout.")
        cache = cache if cache is not None else BuildCache()
        for robot, names in (gaits or SHIPPED_GAITS).items():
            for gait in names:
                on_gait(spec.name, robot, gait, report, states, seed, folder, cache)
    if kind == "saturation":
        for robot in (gaits or SHIPPED_GAITS):
            _check_saturation_on(spec, robot, report, states, seed)
    return report


def _check_observer_on(name: str, robot: str, gait: str, report: PluginCheck, states: int, seed: int,
                       folder: Path, cache: BuildCache) -> None:
    """The observer ``name`` built on the robot and gait (with the default analytical controller): its protocol
    and, with a kernel, :func:`check_observer_kernel`."""
    where = f"{robot}/{gait}"
    data = {"name": f"check-{name}-{robot}-{gait}", "robot": robot, "trajectory": trajectory_section(gait),
            "controller": "analytical" if not gait.startswith("hzd:") else "hzd",
            "observer": {"kind": name}, "saturation": "none", "simulation": {"steps": 1}}
    built = _build_on(data, where, ("field 'observer", "field 'controller.kind'"), report, folder, cache)
    if built is None:
        return
    observer = built.observer
    members = ("initial_state", "exact_state", "derivative", "estimate", "impact", "latch", "describe")
    missing = [m for m in members if not callable(getattr(observer, m, None))]
    report.add(f"{where} protocol", not missing, f"missing {missing}" if missing else ", ".join(members))
    if callable(getattr(observer, "kernel", None)) and not missing:
        check_observer_kernel(cast("OracleObserver", observer), built, where, report, states, seed)


def _check_saturation_on(spec: registry.PluginSpec, robot_name: str, report: PluginCheck, states: int,
                         seed: int) -> None:
    """``apply`` (the law both engines run) against ``oracle_apply`` at random requests within 3x the limits."""
    from ..io.experiment import load_robot_section

    robot = load_robot_section(robot_name)
    try:
        saturation = registry.make(spec.kind, spec.name, biped=robot)
    except WalkctlError as exc:
        report.add(f"{robot_name} build", False, f"{type(exc).__name__}: {str(exc)[:300]}")
        return
    oracle = getattr(saturation, "oracle_apply", None)
    if not callable(oracle):
        report.add(f"{robot_name} law vs oracle", True, "no oracle_apply: the saturation's apply is its only law")
        return
    m = int(robot.n_inputs)
    limits = np.asarray(getattr(saturation, "tau_max", np.full(m, 100.0)), dtype=float) * np.ones(m)
    scale = 3.0 * np.where(np.isfinite(limits), limits, 100.0)
    rng = np.random.default_rng(seed)
    worst = 0.0
    agree = 0
    for _ in range(states):
        tau = rng.uniform(-scale, scale)
        a, b = np.asarray(saturation.apply(tau), dtype=float), np.asarray(oracle(tau), dtype=float)
        err = float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1.0)))
        worst = max(worst, err)
        agree += err <= RELATIVE_TOLERANCE
    report.add(f"{robot_name} law vs oracle", agree == states,
               f"{agree}/{states} requests within {RELATIVE_TOLERANCE:.0e} (largest relative difference {worst:.2e})")


def _config_round_trip(spec: registry.PluginSpec, report: PluginCheck) -> None:
    model = spec.config_model()
    if model is None:
        report.add("config", True, "no config model (keyword arguments)")
        return
    try:
        config = model(**{k: v for k, v in spec.defaults.items() if k in model.model_fields})
        text = yaml.safe_dump(config.model_dump(mode="json"), sort_keys=False)
        back = model(**yaml.safe_load(text))
    except Exception as exc:  # a config model that cannot validate its own defaults
        report.add("config round trip", False, f"{type(exc).__name__}: {str(exc)[:300]}")
        return
    report.add("config round trip", back == config, "defaults -> YAML -> model " +
               ("unchanged" if back == config else f"changed: {config!r} -> {back!r}"))


def _build_on(data: dict[str, Any], where: str, refusals: tuple[str, ...], report: PluginCheck, folder: Path,
              cache: BuildCache) -> Built | None:
    """The experiment ``data`` built, or None with the reason in ``report``: a ConfigError naming one of
    ``refusals`` is the plugin refused on this robot (as it must be), a DesignError a design the theory does not
    give on this gait; any other error fails the check."""
    from ..io.experiment import load_experiment
    from .build import build

    try:
        return build(load_experiment(data, source=folder / "check.yaml"), cache=cache)
    except ConfigError as exc:
        if any(r in str(exc) for r in refusals):
            report.add(f"{where} refused", True, str(exc).split(". ")[0][:160])
        else:
            report.add(f"{where} build", False, str(exc)[:300])
    except DesignError as exc:
        report.add(f"{where} design", True, f"no design on this gait: {str(exc)[:160]}")
    except WalkctlError as exc:
        report.add(f"{where} build", False, f"{type(exc).__name__}: {str(exc)[:300]}")
    return None


def _check_controller_on(name: str, robot: str, gait: str, report: PluginCheck, states: int, seed: int,
                         folder: Path, cache: BuildCache) -> None:
    where = f"{robot}/{gait}"
    data = {"name": f"check-{name}-{robot}-{gait}", "robot": robot, "trajectory": trajectory_section(gait),
            "controller": {"kind": name}, "observer": "none", "saturation": "none", "simulation": {"steps": 1}}
    built = _build_on(data, where, ("field 'controller.kind'",), report, folder, cache)
    if built is None:
        return
    controller = built.controller
    missing = [m for m in ("torque", "describe") if not callable(getattr(controller, m, None))]
    try:
        json.dumps(controller.describe())
        described = ""
    except (TypeError, ValueError) as exc:
        described = f"; describe() is not JSON-able: {exc}"
    report.add(f"{where} protocol", not missing and not described,
               f"missing {missing}{described}" if missing or described else "torque, describe")
    if callable(getattr(controller, "kernel", None)):
        _check_kernel(cast("KernelController", controller), built, where, report, states, seed)


def _check_kernel(controller: KernelController, built: Built, where: str, report: PluginCheck, states: int,
                  seed: int) -> None:
    from ..numerics.kernel_data import documented_arguments, kernel_doc

    kernel = controller.kernel()
    if kernel is None:
        report.add(f"{where} kernel", True, "none (the scipy engine runs the law)")
        return
    layout = kernel.layout
    if layout is None:
        report.add(f"{where} kernel data", False, "the kernel declares no layout of its data (ControllerKernel.layout)")
    else:
        fits = kernel.data.size >= layout.fixed_size and (layout.variable or kernel.data.size == max(layout.fixed_size, 1))
        report.add(f"{where} kernel data", fits, f"{kernel.data.size} floats in the layout "
                   f"{', '.join(s.name for s in layout.slots)} (fixed part {layout.fixed_size})")
    import inspect

    fn = getattr(kernel.function, "_pyfunc", kernel.function)
    params = list(inspect.signature(fn).parameters)
    documented = documented_arguments(kernel_doc(kernel.function))
    report.add(f"{where} kernel docstring", documented == params,
               f"documents {documented}" if documented == params else
               f"documents {documented or 'nothing'}, the kernel takes {params}")
    oracle = getattr(controller, "oracle_torque", None)
    if not callable(oracle):
        report.add(f"{where} kernel vs oracle", False, "a kernel without a Python oracle (oracle_torque)")
        return
    # a number, or a function of the state for a law whose rounding grows with a condition number it can state
    declared = getattr(controller, "oracle_tolerance", RELATIVE_TOLERANCE)
    tol = RELATIVE_TOLERANCE if callable(declared) else float(declared)
    worst, agree, undefined, where_worst = 0.0, 0, 0, ""
    for t, q, qd in random_states(built, states, seed):
        if callable(declared):
            tol = max(RELATIVE_TOLERANCE, float(declared(t, q, qd)))
        a, b = _torque_or_none(controller.torque, t, q, qd), _torque_or_none(oracle, t, q, qd)
        if a is None or b is None:
            if a is None and b is None:
                undefined += 1
                agree += 1
            else:
                worst, where_worst = math.inf, f"t = {t:.4g}, q = {np.round(q, 4).tolist()}: only one is undefined"
            continue
        err = float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1.0)))
        if err > worst:
            worst, where_worst = err, f"t = {t:.4g}, q = {np.round(q, 4).tolist()}"
        agree += err <= tol
    within = "the law's stated tolerance (at least 1e-10)" if callable(declared) else f"{tol:.0e}"
    report.add(f"{where} kernel vs oracle", agree == states,
               f"{agree}/{states} states within {within} (largest relative difference {worst:.2e}"
               f"{' at ' + where_worst if worst > tol else ''}; {undefined} undefined in both)")


def _torque_or_none(law: Callable[[float, np.ndarray, np.ndarray], np.ndarray], t: float, q: np.ndarray,
                    qd: np.ndarray) -> np.ndarray | None:
    try:
        with np.errstate(all="ignore"):
            u = np.asarray(cast("Callable[..., Any]", law)(t, q, qd), dtype=float)
    except (SingularityError, ZeroDivisionError, FloatingPointError):
        return None
    return u if np.all(np.isfinite(u)) else None


def random_states(built: Built, states: int, seed: int) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """``states`` seeded random (t, q, qd) of the built experiment's robot (see the module docstring)."""
    robot, reference = built.robot, built.reference
    period = float(reference.period)
    grid = np.linspace(0.0, period, 201)
    xs = np.asarray(reference.full_state(grid), dtype=float)  # the whole robot's state on the gait
    n = robot.n_dof
    ranges = list(getattr(getattr(robot, "topology", None), "ranges", [None] * n))
    lo, hi = xs[:, :n].min(0) - ANGLE_MARGIN, xs[:, :n].max(0) + ANGLE_MARGIN
    for j, r in enumerate(ranges):
        if r is not None:
            lo[j], hi[j] = r
    rate = 3.0 * np.maximum(np.abs(xs[:, n:]).max(0), 1e-3)
    rng = np.random.default_rng(seed)
    return [(float(rng.uniform(0.0, period)), rng.uniform(lo, hi), rng.uniform(-rate, rate)) for _ in range(states)]


def check_observer_kernel(observer: OracleObserver, built: Built, where: str, report: PluginCheck, states: int,
                          seed: int) -> None:
    """An observer's kernels against its Python oracles at ``states`` seeded random states.

    At each (t, q, qd) of :func:`random_states` (t also the sensors' global time) the sensors are latched by
    both (``latch`` and ``oracle_latch``: the held samples S against the Python sensors'), z is the observer's
    ``exact_state`` perturbed by a seeded 10 % relative and 0.01 absolute normal error, and tau is uniform in
    +-20 N m; ``estimate``, ``derivative`` and ``impact`` are compared with ``oracle_estimate``,
    ``oracle_derivative`` and ``oracle_impact``: ``|kernel - oracle| <= tol max(|oracle|, 1)`` with the
    observer's ``oracle_tolerance`` or :data:`RELATIVE_TOLERANCE`; both undefined agrees.
    """
    names = ("estimate", "derivative", "impact", "latch")
    missing = [f"oracle_{m}" for m in names if not callable(getattr(observer, f"oracle_{m}", None))]
    if missing:
        report.add(f"{where} observer kernel vs oracle", False, f"a kernel without Python oracles ({', '.join(missing)})")
        return
    tol = float(getattr(observer, "oracle_tolerance", RELATIVE_TOLERANCE))
    m = built.robot.n_inputs
    rng = np.random.default_rng([seed, 1])
    worst = dict.fromkeys(names, 0.0)
    agree = dict.fromkeys(names, 0)
    undefined = dict.fromkeys(names, 0)
    sensors = list(getattr(observer, "kernel_sensors", []))
    for t, q, qd in random_states(built, states, seed):
        observer.latch(t, q, qd)
        observer.oracle_latch(t, q, qd)
        z0 = np.asarray(observer.exact_state(q, qd), dtype=float)
        z = z0 * (1.0 + 0.1 * rng.standard_normal(z0.size)) + 0.01 * rng.standard_normal(z0.size)
        tau = rng.uniform(-20.0, 20.0, m)
        held = [s._held for s in sensors if s.sample_rate]
        S = np.asarray(observer.__dict__.get("sensor_state", np.zeros(0)))
        pairs = {
            "latch": (np.array([S[i] for i, s in enumerate(sensors) if s.sample_rate]), np.array(held, dtype=float)),
            "estimate": (_observer_call(observer.estimate, t, q, qd, z),
                         _observer_call(observer.oracle_estimate, t, q, qd, z)),
            "derivative": (_observer_call(observer.derivative, t, q, qd, z, tau),
                           _observer_call(observer.oracle_derivative, t, q, qd, z, tau)),
            "impact": (_observer_call(observer.impact, q, qd, z), _observer_call(observer.oracle_impact, q, qd, z)),
        }
        for name, (a, b) in pairs.items():
            if a is None or b is None:
                if a is None and b is None:
                    undefined[name] += 1
                    agree[name] += 1
                else:
                    worst[name] = math.inf
                continue
            err = float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1.0), initial=0.0))
            worst[name] = max(worst[name], err)
            agree[name] += err <= tol
    for name in names:
        report.add(f"{where} observer {name} vs oracle", agree[name] == states,
                   f"{agree[name]}/{states} states within {tol:.0e} (largest relative difference {worst[name]:.2e}; "
                   f"{undefined[name]} undefined in both)")


def _observer_call(method: Callable[..., Any], *args: object) -> np.ndarray | None:
    """An observer's method at ``args`` as floats (an estimate's pair concatenated), or None where it is undefined
    (raises, or is not finite)."""
    try:
        with np.errstate(all="ignore"):
            out = method(*args)
            v = np.asarray(np.concatenate(out) if isinstance(out, tuple) else out, dtype=float)
    except (SingularityError, ZeroDivisionError, FloatingPointError, ValueError, np.linalg.LinAlgError):
        return None
    return v if np.all(np.isfinite(v)) else None
