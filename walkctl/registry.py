"""Plugin registry in the style of Gymnasium.

A :class:`PluginSpec` holds a ``kind`` (``robot``, ``trajectory``,
``controller``, ``observer``, ``saturation``), a ``name``, an entry point given
as ``"module:attr"`` or as a callable, default keyword arguments and,
optionally, the pydantic model that validates the plugin's config section.
Entry points are imported lazily, on the first :func:`make`.

Third-party packages add plugins through the entry-point group
``walkctl.plugins``: each entry point names a callable that takes no argument
and calls :func:`register`.

The whole interface is :func:`register`, :func:`make` and :func:`list`.
"""

from __future__ import annotations

import builtins
import difflib
import importlib
import threading
from dataclasses import dataclass, field
from importlib import metadata
from typing import Any, Callable

from .exceptions import ConfigError, PluginNotFoundError

KINDS: tuple[str, ...] = ("robot", "trajectory", "controller", "observer", "saturation", "sensor")
ENTRY_POINT_GROUP = "walkctl.plugins"


@dataclass(frozen=True)
class PluginSpec:
    """What :func:`make` needs to build one plugin.

    Attributes
    ----------
    kind, name : str
        Registry key, e.g. ``("controller", "analytical")``.
    entry_point : str or callable
        ``"package.module:Factory"`` (imported lazily) or the factory itself.
    defaults : dict
        Keyword arguments merged under the caller's.
    config : str or type or None
        ``"module:Model"`` or the pydantic model of the plugin's config section.
    """

    kind: str
    name: str
    entry_point: str | Callable[..., Any]
    defaults: dict[str, Any] = field(default_factory=dict)
    config: str | type | None = None

    @property
    def id(self) -> str:
        return f"{self.kind}/{self.name}"

    def load(self) -> Callable[..., Any]:
        return _resolve(self.entry_point)

    def config_model(self) -> type | None:
        return None if self.config is None else _resolve(self.config)

    def describe(self) -> dict[str, Any]:
        """JSON-able description, stored in every result file."""
        ep = self.entry_point
        if not isinstance(ep, str):
            ep = f"{getattr(ep, '__module__', '?')}:{getattr(ep, '__qualname__', repr(ep))}"
        return {"id": self.id, "entry_point": ep, "defaults": dict(self.defaults)}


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


def register(
    kind: str,
    name: str,
    entry_point: str | Callable[..., Any],
    *,
    config: str | type | None = None,
    override: bool = False,
    **defaults: Any,
) -> PluginSpec:
    """Register a plugin factory under ``(kind, name)``.

    Raises
    ------
    ValueError
        If ``kind`` is unknown, or the name is taken and ``override`` is false.
    """
    if kind not in KINDS:
        raise ValueError(f"unknown plugin kind {kind!r}; expected one of {', '.join(KINDS)}")
    spec = PluginSpec(kind, name, entry_point, dict(defaults), config)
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
        ep.load()()


def spec(kind: str, name: str) -> PluginSpec:
    """The spec of ``(kind, name)``, with a "did you mean" on a miss."""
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


def make(kind: str, name: str, **params: Any) -> Any:
    """Build the plugin ``(kind, name)``.

    Keyword arguments are the spec's defaults updated by ``params``.  Those that
    are fields of the plugin's config model are validated by it, and its
    defaults fill the ones not given; the others (``robot=``, ``reference=``, ...)
    pass through unchanged.

    Raises
    ------
    PluginNotFoundError
        For an unknown name, with a "did you mean" suggestion.
    ConfigError
        If a parameter fails the config model's validation.
    """
    s = spec(kind, name)
    merged = {**s.defaults, **params}
    model = s.config_model()
    if model is not None:
        from pydantic import ValidationError

        fields = {k: v for k, v in merged.items() if k in model.model_fields and k != "kind"}
        try:
            validated = model(**fields).model_dump(exclude={"kind"})
        except ValidationError as exc:
            details = "; ".join(f"{'.'.join(map(str, e['loc']))}: {e['msg']}" for e in exc.errors())
            raise ConfigError(f"{kind} plugin {name!r}: invalid parameters: {details}") from None
        merged = {**{k: v for k, v in merged.items() if k not in fields}, **validated}
    return s.load()(**merged)


def list(kind: str | None = None) -> builtins.list[PluginSpec]:  # noqa: A001 - the registry's public name
    """Registered specs, sorted by kind then name (optionally of one kind)."""
    _load_external_plugins()
    return sorted((s for s in _specs.values() if kind is None or s.kind == kind), key=lambda s: (KINDS.index(s.kind), s.name))


def _register_builtins() -> None:
    r = register
    r("robot", "acrobot", "walkctl.robots.acrobot:Acrobot.create", config="walkctl.config:AcrobotConfig")
    r("robot", "four_link", "walkctl.robots.four_link:FourLink.create", config="walkctl.config:FourLinkConfig")
    r("trajectory", "four_link_pseudo_passive", "walkctl.trajectories.four_link_gaits:FourLinkPseudoPassive.tune",
      config="walkctl.config:FourLinkPseudoPassiveConfig")
    r("trajectory", "pseudo_passive", "walkctl.trajectories.pseudo_passive:PseudoPassiveReference.tune",
      config="walkctl.config:PseudoPassiveConfig")
    r("trajectory", "multi_step", "walkctl.trajectories.multi_step:MultiStepReference.tune",
      config="walkctl.config:MultiStepConfig")
    r("controller", "analytical", "walkctl.controllers.analytical:AnalyticalController",
      config="walkctl.config:AnalyticalConfig")
    r("controller", "lmi", "walkctl.controllers.lmi:LMIController", config="walkctl.config:LMIConfig")
    r("controller", "tilde_analytical", "walkctl.controllers.tilde_analytical:TildeAnalyticalController",
      config="walkctl.config:TildeAnalyticalConfig")
    r("controller", "extended_analytical", "walkctl.controllers.extended_analytical:ExtendedAnalyticalController",
      config="walkctl.config:ExtendedAnalyticalConfig")
    r("controller", "approximate_analytical",
      "walkctl.controllers.approximate_analytical:ApproximateAnalyticalController",
      config="walkctl.config:ApproximateAnalyticalConfig")
    r("controller", "passive", "walkctl.controllers.passive:PassiveController", config="walkctl.config:PassiveConfig")
    r("observer", "none", "walkctl.observers.none:NoObserver", config="walkctl.config:NoObserverConfig")
    r("observer", "reduced", "walkctl.observers.factory:reduced", config="walkctl.config:ReducedObserverConfig")
    r("observer", "high_gain", "walkctl.observers.factory:high_gain", config="walkctl.config:HighGainObserverConfig")
    r("sensor", "encoder", "walkctl.observers.sensors:Encoder", config="walkctl.config:EncoderConfig")
    r("sensor", "gyroscope", "walkctl.observers.sensors:RateSensor", config="walkctl.config:GyroscopeConfig")
    r("sensor", "laser_triangulation", "walkctl.observers.sensors:LaserTriangulation",
      config="walkctl.config:LaserTriangulationConfig")
    r("saturation", "none", "walkctl.controllers.saturation:NoSaturation", config="walkctl.config:NoSaturationConfig")
    r("saturation", "clip", "walkctl.controllers.saturation:ClipSaturation", config="walkctl.config:ClipSaturationConfig")


_register_builtins()
