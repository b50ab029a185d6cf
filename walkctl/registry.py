"""Plugin registry in the style of Gymnasium.

A :class:`PluginSpec` holds a ``kind`` (``robot``, ``trajectory``,
``controller``, ``observer``, ``saturation``, ``sensor``), a ``name``, an
entry point given as ``"module:attr"`` (imported lazily, on the first
:func:`make`) or as a callable, default field values, the pydantic model of
the plugin's config section, and what the plugin is compatible with:

* ``requires``: robot capabilities it needs (:data:`CAPABILITIES`);
* ``singular_guard``: a controller that needs the linearization, so the walk
  stops before the state reaches its singular set;
* ``wrapper``: for a robot with constrained joints (section 3.2), the
  controller of the whole robot built around the design of the generalized
  Acrobot (:class:`~walkctl.controllers.embedded.ConstrainedJointController`).

An entry point is called as ``factory(config, **context)``: ``config`` is the
validated config model (or, for a plugin without one, the keyword
arguments), ``context`` what the plugin is built on (``robot=``,
``reference=``, ...).  The defaults live once, in the config model.

Third-party packages add plugins through the entry-point group
``walkctl.plugins``: each entry point names a callable that takes no argument
and calls :func:`register`.  A plugin whose registration fails is skipped
with a warning that names it; the others still load.

The interface is :func:`register`, :func:`make`, :func:`make_from_config`, :func:`spec` and
:func:`list_plugins`; ``make("controller/analytical")`` takes a Gymnasium-style id.  A config section is
validated once: by :func:`make` from keyword arguments, or before :func:`make_from_config` (an experiment's
sections, validated as the experiment is loaded).
"""

from __future__ import annotations

import ast
import builtins
import difflib
import importlib
import importlib.util
import re
import threading
import warnings
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Literal, Protocol, overload

from .exceptions import ConfigError, PluginNotFoundError

if TYPE_CHECKING:
    from pydantic import BaseModel

    from .controllers.base import Controller, Saturation
    from .observers.base import Observer
    from .robots.base import Robot
    from .trajectories.hzd_gait import HZDGait
    from .trajectories.reference_step import ReferenceStep

KINDS: tuple[str, ...] = ("robot", "trajectory", "controller", "observer", "saturation", "sensor")
ENTRY_POINT_GROUP = "walkctl.plugins"

#: the kinds of gait (:attr:`PluginSpec.family`): a trajectory of one is tracked only by a controller of the same
FAMILIES: dict[str, str] = {
    "reference": "a reference step of the generalized Acrobot in time (chapters 4-5): the thesis's method",
    "hzd": "virtual constraints of a phase variable, impact invariant (hybrid zero dynamics)",
    "any": "works with every gait",
}

#: robot capabilities a plugin may require (see :func:`walkctl.robots.capabilities`)
CAPABILITIES: dict[str, str] = {
    "hip_actuated": "the hip q2 is driven by a motor (the input of the order-3 linearization)",
    "constraints_actuated": "every joint beyond the pivot and the hip is driven, so it can be held on its "
                            "constraint (section 3.2)",
    "two_joints": "a two-joint biped (the Acrobot, the compass gait) without constrained joints",
}


class ConfigSection(Protocol):
    """A validated config section (:func:`make_from_config`): an instance of a plugin's config model, whose
    ``kind`` names the plugin."""

    @property
    def kind(self) -> str: ...


@dataclass(frozen=True)
class PluginSpec:
    """What :func:`make` needs to build one plugin, and what it is compatible with.

    Attributes
    ----------
    kind, name : str
        Registry key, e.g. ``("controller", "analytical")``; ``id`` is ``"controller/analytical"``.
    entry_point : str or callable
        ``"package.module:factory"`` (imported lazily) or the factory itself.
    defaults : dict
        Field values merged under the caller's.
    config : str or type or None
        ``"module:Model"`` or the pydantic model of the plugin's config section.
    requires : tuple of str
        Robot capabilities (:data:`CAPABILITIES`).
    singular_guard : bool
        Controllers: stop the walk near the singular set of the linearization.
    wrapper : str or callable or None
        Controllers: ``wrapper(robot, model, inner)`` for robots with constrained joints.
    deprecated : str or None
        Why and what to use instead; a :class:`DeprecationWarning` says it on :func:`make`.
    family : str
        The kind of gait: what a trajectory makes, what a controller tracks and an observer is designed on
        (:data:`FAMILIES`); ``"any"`` for a plugin that works with every gait (zero torque, no observer).
    """

    kind: str
    name: str
    entry_point: str | Callable[..., Any]
    defaults: dict[str, Any] = field(default_factory=dict)
    config: str | type[BaseModel] | None = None
    requires: tuple[str, ...] = ()
    singular_guard: bool = False
    wrapper: str | Callable[..., Any] | None = None
    deprecated: str | None = None
    family: str = "reference"

    @property
    def id(self) -> str:
        return f"{self.kind}/{self.name}"

    def load(self) -> Callable[..., Any]:
        return _resolve(self.entry_point)

    def config_model(self) -> type[BaseModel] | None:
        return None if self.config is None else _resolve(self.config)

    def load_wrapper(self) -> Callable[..., Any] | None:
        return None if self.wrapper is None else _resolve(self.wrapper)

    def summary(self) -> str:
        """One line on what the plugin is, without importing it (``walkctl list`` stays fast): the deprecation
        note of a deprecated plugin, else the first sentence of its entry point's docstring, read from the module's
        source (of the class, for ``Class.from_config``), or "" when there is none."""
        if self.deprecated:
            return f"deprecated: {self.deprecated}"
        doc = _docstring(self.entry_point)
        first = " ".join(doc.strip().split("\n\n")[0].split())
        return re.split(r"\.\s+(?=[A-Z(`])", first)[0].rstrip(".")

    def describe(self) -> dict[str, Any]:
        """JSON-able description, stored in every result file."""
        return {"id": self.id, "entry_point": _name(self.entry_point), "defaults": dict(self.defaults),
                "requires": builtins.list(self.requires), "singular_guard": self.singular_guard,
                "wrapper": None if self.wrapper is None else _name(self.wrapper), "deprecated": self.deprecated,
                "family": self.family}


def _docstring(target: str | Callable[..., Any]) -> str:
    """The docstring of an entry point: of a callable, or read with :mod:`ast` from the source of the module of a
    ``"module:Name.attr"`` string (its class's for ``Class.from_config``), without importing it."""
    if not isinstance(target, str):
        owner = getattr(target, "__self__", None)
        return (getattr(owner, "__doc__", None) if isinstance(owner, type) else None) or target.__doc__ or ""
    module, _, attr = target.partition(":")
    try:
        found = importlib.util.find_spec(module)
        source = Path(found.origin).read_text(encoding="utf-8") if found and found.origin else ""
        tree = ast.parse(source)
    except (ImportError, ValueError, OSError, SyntaxError):
        return ""
    node: Any = tree
    for part in attr.split("."):
        inner = next((n for n in getattr(node, "body", []) if isinstance(n, (ast.ClassDef, ast.FunctionDef))
                      and n.name == part), None)
        if inner is None:
            break
        node = inner
        if isinstance(node, ast.ClassDef) and ast.get_docstring(node):
            return ast.get_docstring(node) or ""  # Class.from_config: the class says what the plugin is
    return ast.get_docstring(node) or "" if node is not tree else ""


def _name(target: str | Callable[..., Any]) -> str:
    if isinstance(target, str):
        return target
    return f"{getattr(target, '__module__', '?')}:{getattr(target, '__qualname__', repr(target))}"


def _resolve(target: str | Any) -> Any:
    if not isinstance(target, str):
        return target
    module_name, _, attr = target.partition(":")
    obj: Any = importlib.import_module(module_name)
    for part in attr.split(".") if attr else []:
        obj = getattr(obj, part)
    return obj


_specs: dict[tuple[str, str], PluginSpec] = {}
_lock = threading.Lock()
_plugins_loaded = False
#: external plugins that failed to register: entry-point name -> message
plugin_errors: dict[str, str] = {}


def register(kind: str, name: str, entry_point: str | Callable[..., Any], *, config: str | type[BaseModel] | None = None,
             requires: tuple[str, ...] = (), singular_guard: bool = False,
             wrapper: str | Callable[..., Any] | None = None, deprecated: str | None = None,
             family: str = "reference", override: bool = False, **defaults: object) -> PluginSpec:
    """Register a plugin factory under ``(kind, name)``.

    Raises
    ------
    ValueError
        If ``kind`` or a capability is unknown, or the name is taken and ``override`` is false.
    """
    if kind not in KINDS:
        raise ValueError(f"unknown plugin kind {kind!r}; expected one of {', '.join(KINDS)}")
    unknown = [c for c in requires if c not in CAPABILITIES]
    if unknown:
        raise ValueError(f"unknown capabilities {unknown}; known: {', '.join(CAPABILITIES)}")
    if family not in FAMILIES:
        raise ValueError(f"unknown gait family {family!r}; known: {', '.join(FAMILIES)}")
    spec = PluginSpec(kind, name, entry_point, dict(defaults), config, tuple(requires), singular_guard, wrapper,
                      deprecated, family)
    with _lock:
        if (kind, name) in _specs and not override and _specs[(kind, name)] != spec:
            raise ValueError(f"{kind} plugin {name!r} is already registered")
        _specs[(kind, name)] = spec
    return spec


def _load_external_plugins() -> None:
    global _plugins_loaded
    if _plugins_loaded:
        return
    _plugins_loaded = True
    for ep in metadata.entry_points(group=ENTRY_POINT_GROUP):
        try:
            ep.load()()
        except Exception as exc:  # one broken plugin must not break every command
            message = f"{type(exc).__name__}: {exc}"[:300]
            plugin_errors[ep.name] = message
            warnings.warn(f"walkctl plugin {ep.name!r} ({ep.value}) failed to register and is skipped: {message}",
                          RuntimeWarning, stacklevel=2)


def _split(kind: str, name: str | None) -> tuple[str, str]:
    if name is None:
        kind, sep, name = kind.partition("/")
        if not sep or not name:
            raise PluginNotFoundError(f"plugin id {kind!r}: expected 'kind/name', e.g. 'robot/planar_biped'")
    return kind, name


def spec(kind: str, name: str | None = None) -> PluginSpec:
    """The spec of ``(kind, name)`` (or of the id ``"kind/name"``), with a "did you mean" on a miss."""
    kind, name = _split(kind, name)
    _load_external_plugins()
    try:
        return _specs[(kind, name)]
    except KeyError:
        known = sorted(n for k, n in _specs if k == kind)
        close = difflib.get_close_matches(str(name), known, n=1)
        hint = f" Did you mean {close[0]!r}?" if close else ""
        raise PluginNotFoundError(
            f"unknown {kind} plugin {name!r}.{hint} Registered {kind} plugins: {', '.join(known) or 'none'}."
        ) from None


def validate(kind: str, name: str | None = None, **params: object) -> tuple[PluginSpec, Any, dict[str, Any]]:
    """(spec, validated config, pass-through context) for :func:`make`; ConfigError on a bad field."""
    s = spec(kind, name)
    merged = {**s.defaults, **params}
    model = s.config_model()
    if model is None:
        return s, merged, {}
    from pydantic import ValidationError

    fields = {k: v for k, v in merged.items() if k in model.model_fields}
    try:
        config = model(**fields)
    except ValidationError as exc:
        details = "; ".join(f"{'.'.join(map(str, e['loc']))}: {e['msg']}" for e in exc.errors())
        raise ConfigError(f"{s.kind} plugin {s.name!r}: invalid parameters: {details}"[:2000]) from None
    return s, config, {k: v for k, v in merged.items() if k not in fields}


def make(kind: str, name: str | None = None, **params: object) -> Any:
    """Build the plugin ``(kind, name)`` or ``"kind/name"``.

    Keyword arguments are the spec's defaults updated by ``params``; those that
    are fields of the plugin's config model are validated by it into the
    ``config`` the entry point receives, the others (``robot=``,
    ``reference=``, ...) pass through as context.  A config section validated
    already (an experiment's) goes to :func:`make_from_config` instead.

    Raises
    ------
    PluginNotFoundError
        For an unknown name, with a "did you mean" suggestion.
    ConfigError
        If a parameter fails the config model's validation.
    """
    s, config, context = validate(kind, name, **params)
    if s.config_model() is None:
        _warn_deprecated(s, stacklevel=3)
        return s.load()(**config)
    return _call(s, config, context)


@overload
def make_from_config(kind: Literal["robot"], config: ConfigSection, **context: object) -> Robot: ...
@overload
def make_from_config(kind: Literal["trajectory"], config: ConfigSection, **context: object
                     ) -> ReferenceStep | HZDGait: ...
@overload
def make_from_config(kind: Literal["controller"], config: ConfigSection, **context: object) -> Controller: ...
@overload
def make_from_config(kind: Literal["observer"], config: ConfigSection, **context: object) -> Observer: ...
@overload
def make_from_config(kind: Literal["saturation"], config: ConfigSection, **context: object) -> Saturation: ...
@overload
def make_from_config(kind: str, config: ConfigSection, **context: object) -> object: ...
def make_from_config(kind: str, config: ConfigSection, **context: object) -> object:
    """Build the plugin of a validated config section: ``config`` is the plugin's config model (its ``kind``
    field names the plugin), as :func:`walkctl.io.experiment.load_experiment` validated it, so it is not
    validated again; ``context`` (``robot=``, ``reference=``, ...) passes through, over the spec's defaults that
    are not config fields (as :func:`make` passes them).

    Raises
    ------
    PluginNotFoundError
        For an unknown plugin.
    TypeError
        If ``config`` is not an instance of the plugin's config model (plain values go to :func:`make`).
    """
    name = getattr(config, "kind", None)
    if not isinstance(name, str):
        raise TypeError(f"make_from_config takes a validated config model, not {type(config).__name__}; "
                        f"registry.make validates plain keyword arguments")
    s = spec(kind, name)
    model = s.config_model()
    if model is None or not isinstance(config, model):
        raise TypeError(f"{s.id} takes a config of {'no model' if model is None else model.__name__}, not "
                        f"{type(config).__name__}; registry.make validates plain keyword arguments")
    defaults = {k: v for k, v in s.defaults.items() if k not in model.model_fields}
    return _call(s, config, {**defaults, **context})


def _call(s: PluginSpec, config: BaseModel | ConfigSection, context: dict[str, Any]) -> Any:
    """The plugin ``s`` built on its validated ``config`` and ``context``."""
    _warn_deprecated(s)
    return s.load()(config, **context)


def _warn_deprecated(s: PluginSpec, stacklevel: int = 4) -> None:
    """Say that ``s`` is deprecated, at the line that called :func:`make` or :func:`make_from_config`."""
    if s.deprecated:
        warnings.warn(f"{s.id} is deprecated: {s.deprecated}", DeprecationWarning, stacklevel=stacklevel)


def list_plugins(kind: str | None = None) -> builtins.list[PluginSpec]:
    """Registered specs, sorted by kind then name (optionally of one kind)."""
    _load_external_plugins()
    return sorted((s for s in _specs.values() if kind is None or s.kind == kind),
                  key=lambda s: (KINDS.index(s.kind), s.name))


#: the 0.1.0 name; not exported by ``from walkctl import *`` because it shadows the builtin
list = list_plugins  # noqa: A001


def _register_builtins() -> None:
    r = register
    ga = ("hip_actuated", "constraints_actuated")
    r("robot", "planar_biped", "walkctl.robots.planar_biped:PlanarBiped.from_config",
      config="walkctl.robots.biped_table:PlanarBipedConfig")
    r("robot", "acrobot", "walkctl.robots.legacy:acrobot", config="walkctl.robots.legacy:AcrobotConfig",
      deprecated="use the table configs/robots/acrobot.yaml (kind: planar_biped)")
    r("robot", "four_link", "walkctl.robots.legacy:four_link", config="walkctl.robots.legacy:FourLinkConfig",
      deprecated="use the table configs/robots/four_link.yaml (kind: planar_biped)")
    r("trajectory", "pseudo_passive", "walkctl.trajectories.pseudo_passive:tune", requires=ga,
      config="walkctl.trajectories.pseudo_passive:PseudoPassiveConfig")
    r("trajectory", "multi_step", "walkctl.trajectories.multi_step:tune", requires=ga,
      config="walkctl.trajectories.multi_step:MultiStepConfig")
    r("trajectory", "four_link_pseudo_passive", "walkctl.trajectories.legacy:four_link_pseudo_passive",
      requires=ga, config="walkctl.trajectories.legacy:FourLinkPseudoPassiveConfig",
      deprecated="use pseudo_passive with constraints (configs/trajectories/four_link_pseudo_passive.yaml)")
    wrap = "walkctl.controllers.embedded:ConstrainedJointController"
    for name, entry in (("analytical", "analytical:AnalyticalController"), ("lmi", "lmi:LMIController"),
                        ("tilde_analytical", "tilde_analytical:TildeAnalyticalController"),
                        ("extended_analytical", "extended_analytical:ExtendedAnalyticalController"),
                        ("approximate_analytical", "approximate_analytical:ApproximateAnalyticalController")):
        module, cls = entry.split(":")
        r("controller", name, f"walkctl.controllers.{module}:{cls}.from_config", requires=ga, singular_guard=True,
          wrapper=wrap, config=f"walkctl.controllers.{module}:{cls.replace('Controller', 'Config')}")
    r("trajectory", "hzd", "walkctl.trajectories.hzd_gait:tune", config="walkctl.trajectories.hzd_gait:HZDGaitConfig",
      requires=ga, family="hzd")
    r("controller", "hzd", "walkctl.controllers.hzd:HZDController.from_config", config="walkctl.controllers.hzd:HZDConfig",
      requires=ga, family="hzd")
    r("controller", "passive", "walkctl.controllers.passive:PassiveController.from_config",
      config="walkctl.controllers.passive:PassiveConfig", family="any")
    r("observer", "none", "walkctl.observers.none:NoObserver.from_config", config="walkctl.observers.none:NoObserverConfig",
      family="any")
    r("observer", "reduced", "walkctl.observers.reduced:ReducedObserver.from_config", requires=("two_joints",),
      config="walkctl.observers.reduced:ReducedObserverConfig")
    r("observer", "high_gain", "walkctl.observers.high_gain:HighGainObserver.from_config", requires=ga,
      config="walkctl.observers.high_gain:HighGainObserverConfig")
    r("sensor", "encoder", "walkctl.observers.sensors:Encoder.from_config", config="walkctl.observers.sensors:EncoderConfig")
    r("sensor", "gyroscope", "walkctl.observers.sensors:RateSensor.from_config",
      config="walkctl.observers.sensors:GyroscopeConfig")
    r("sensor", "laser_triangulation", "walkctl.observers.sensors:LaserTriangulation.from_config",
      config="walkctl.observers.sensors:LaserTriangulationConfig")
    r("saturation", "none", "walkctl.controllers.saturation:NoSaturation.from_config",
      config="walkctl.controllers.saturation:NoSaturationConfig")
    r("saturation", "clip", "walkctl.controllers.saturation:ClipSaturation.from_config",
      config="walkctl.controllers.saturation:ClipSaturationConfig")
    r("saturation", "actuator", "walkctl.controllers.saturation:ActuatorSaturation.from_config",
      config="walkctl.controllers.saturation:ActuatorSaturationConfig")


_register_builtins()
