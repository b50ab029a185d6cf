"""Loading an experiment: YAML, reusable config blocks and ``--set`` overrides.

A plugin section is either a mapping with ``kind:`` and the plugin's
parameters, a block name such as ``robot: acrobot`` (which loads
``configs/robots/acrobot.yaml``), or a mapping ``{use: acrobot, leg_mass: 6}``
that loads a block and overrides single fields.  A bare name that is no block
but a registered plugin means ``{kind: name}``.

Every failure raises :class:`~walkctl.exceptions.ConfigError` with one
paragraph naming the file, the field path and what would be accepted.
"""

from __future__ import annotations

import copy
import difflib
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import yaml
from pydantic import BaseModel, ValidationError

from .. import registry
from ..exceptions import ConfigError, PluginNotFoundError
from .schema import SECTIONS, ExperimentConfig, experiment_model

if TYPE_CHECKING:
    from pydantic_core import ErrorDetails

BLOCK_DIRS = {"robot": "robots", "trajectory": "trajectories", "controller": "controllers",
              "observer": "observers", "saturation": "saturation"}
CONFIG_PATH_ENV = "WALKCTL_CONFIG_PATH"


@dataclass(frozen=True)
class LoadedExperiment:
    """A validated experiment and where it came from."""

    config: ExperimentConfig
    source: Path
    overrides: tuple[str, ...] = ()
    blocks: dict[str, str] = field(default_factory=dict)

    def resolved_yaml(self) -> str:
        return yaml.safe_dump(self.config.model_dump(mode="json"), sort_keys=False)


def config_dirs(source: Path) -> list[Path]:
    """Where config blocks are looked up: $WALKCTL_CONFIG_PATH, then ``configs/``
    beside the experiment file or in any parent, then in the working directory."""
    dirs = [Path(p) for p in os.environ.get(CONFIG_PATH_ENV, "").split(os.pathsep) if p]
    for parent in [source.resolve().parent, *source.resolve().parents]:
        if (parent / "configs").is_dir():
            dirs.append(parent / "configs")
            break
    if (Path.cwd() / "configs").is_dir():
        dirs.append(Path.cwd() / "configs")
    return list(dict.fromkeys(dirs))


def _read_yaml(path: Path, what: str) -> Any:
    try:
        text = path.read_text()
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read {what}: {exc.strerror}. Check the path.") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ConfigError(f"{path}: YAML syntax error{where}: {problem}. Fix the YAML syntax there "
                          f"(indentation, a missing ':' or an unclosed bracket are the usual causes).") from None


def _block(section: str, name: str, source: Path) -> dict[str, Any] | None:
    for d in config_dirs(source):
        path = d / BLOCK_DIRS[section] / f"{name}.yaml"
        if path.is_file():
            data = _read_yaml(path, f"the {section} block {name!r}")
            if not isinstance(data, dict):
                raise ConfigError(f"{path}: a config block must be a mapping of fields, got {type(data).__name__}.")
            return data
    return None


def _known_blocks(section: str, source: Path) -> list[str]:
    names: set[str] = set()
    for d in config_dirs(source):
        names.update(p.stem for p in (d / BLOCK_DIRS[section]).glob("*.yaml"))
    return sorted(names)


def _resolve_section(section: str, value: Any, source: Path, origin: str) -> tuple[dict[str, Any], str]:
    """A section as a plain mapping with ``kind``, and the block it came from."""
    if value is None:
        value = "none"
    if isinstance(value, str):
        value = {"use": value}
    if not isinstance(value, dict):
        raise ConfigError(f"{origin}: field '{section}' must be a block name or a mapping with 'kind:', "
                          f"got {type(value).__name__} {value!r}.")
    value = dict(value)
    name = value.pop("use", None)
    if name is None:
        return value, ""
    block = _block(section, str(name), source)
    if block is None:
        kinds = [s.name for s in registry.list(section)]
        if name in kinds:
            return {"kind": name, **value}, ""
        options = _known_blocks(section, source) + kinds
        close = difflib.get_close_matches(str(name), options, n=1)
        hint = f" Did you mean {close[0]!r}?" if close else ""
        raise ConfigError(
            f"{origin}: field '{section}': no config block or plugin named {name!r}.{hint} Accepted: the blocks "
            f"{', '.join(_known_blocks(section, source)) or '(none found)'} in {BLOCK_DIRS[section]}/ of "
            f"{', '.join(map(str, config_dirs(source))) or 'no configs directory'}, or a mapping with kind: "
            f"one of {', '.join(kinds)}.")
    return {**block, **value}, str(name)


def _parse_override(text: str) -> tuple[list[str], Any]:
    if "=" not in text:
        raise ConfigError(f"--set {text!r}: expected section.field=value, e.g. --set controller.theta=15.")
    path, _, raw = text.partition("=")
    keys = [k for k in path.strip().split(".") if k]
    if not keys:
        raise ConfigError(f"--set {text!r}: the field path before '=' is empty.")
    try:
        value = yaml.safe_load(raw) if raw.strip() else ""
    except yaml.YAMLError:
        value = raw
    return keys, value


def _set_path(data: dict[str, Any], keys: list[str], value: Any, text: str) -> None:
    """Set ``data[k1][k2]... = value``; a list of named mappings (the segments of a robot table) is entered by name."""
    node: Any = data
    for k in keys[:-1]:
        if isinstance(node, list):
            named = [e for e in node if isinstance(e, dict) and e.get("name") == k]
            if not named:
                names = [str(e.get("name")) for e in node if isinstance(e, dict)]
                raise ConfigError(f"--set {text}: no entry named {k!r}; accepted: {', '.join(names) or 'none'}."[:600])
            node = named[0]
            continue
        nxt = node.get(k)
        if nxt is None:
            nxt = node[k] = {}
        if not isinstance(nxt, (dict, list)):
            raise ConfigError(f"--set {text}: '{k}' is not a section with fields (it is {nxt!r})."[:600])
        node = nxt
    if isinstance(node, list):
        raise ConfigError(f"--set {text}: '{keys[-1]}' must name a field of an entry, e.g. segments.<name>.mass.")
    node[keys[-1]] = value


def load_experiment(path: str | os.PathLike[str] | dict[str, Any], overrides: list[str] | tuple[str, ...] = (),
                    *, source: str | os.PathLike[str] | None = None) -> LoadedExperiment:
    """Read, resolve and validate an experiment file, or an experiment given as a mapping.

    A mapping may use block names (``robot: acrobot``) like a file; they are
    looked up from ``source`` (default: the working directory).

    Raises
    ------
    ConfigError
        On a YAML error, an unknown block or plugin, an unknown or missing
        field, or a value out of bounds, from the file or from ``overrides``.
    """
    if isinstance(path, dict):
        raw: Any = path
        source = Path(source) if source is not None else Path.cwd() / "<experiment>"
    else:
        source = Path(path)
        raw = _read_yaml(source, "the experiment file")
    if not isinstance(raw, dict):
        raise ConfigError(f"{source}: an experiment must be a mapping with the sections "
                          f"{', '.join(SECTIONS)}, simulation and output; got {type(raw).__name__}.")
    data = copy.deepcopy(raw)
    data.setdefault("name", "experiment" if isinstance(path, dict) else source.stem)
    parsed = [(_parse_override(o), o) for o in overrides]
    for (keys, value), _ in parsed:
        if len(keys) == 1 and keys[0] in SECTIONS:
            data[keys[0]] = value
    blocks: dict[str, str] = {}
    for section in SECTIONS:
        if section in data or section == "observer" or section == "saturation":
            origin = _origin(source, overrides, [section])
            data[section], blocks[section] = _resolve_section(section, data.get(section), source, origin)
    for (keys, value), text in parsed:
        if not (len(keys) == 1 and keys[0] in SECTIONS):
            _set_path(data, keys, value, text)
    _check_kinds(data, source, overrides)
    try:
        # the model experiment_model() makes has the fields ExperimentConfig describes
        config = cast(ExperimentConfig, experiment_model()(**data))
    except ValidationError as exc:
        raise ConfigError(_format_validation(exc, source, overrides)) from None
    return LoadedExperiment(config, source, tuple(overrides), blocks)


def _check_kinds(data: dict[str, Any], source: Path, overrides: tuple[str, ...] | list[str]) -> None:
    for section in SECTIONS:
        value = data.get(section)
        if not isinstance(value, dict):
            continue
        kind = value.get("kind")
        if kind is None:
            kinds = ", ".join(s.name for s in registry.list(section))
            raise ConfigError(f"{source}: field '{section}.kind' is missing. Name the plugin with kind: one of "
                              f"{kinds}, or use a config block such as {section}: <name>.")
        try:
            registry.spec(section, str(kind))
        except PluginNotFoundError as exc:
            origin = _origin(source, overrides, [section, "kind"])
            raise ConfigError(f"{origin}: field '{section}.kind': {exc}") from None


def _origin(source: Path, overrides: tuple[str, ...] | list[str], loc: list[str]) -> str:
    dotted = ".".join(loc)
    for o in overrides:
        key = o.partition("=")[0].strip()
        if dotted == key or dotted.startswith(key + "."):
            return f"{source} (--set {o})"
    return str(source)


def _model_at(loc: list[Any]) -> type[BaseModel] | None:
    """The pydantic model that owns the last element of ``loc``."""
    model: Any = experiment_model()
    for i, key in enumerate(loc[:-1]):
        if i == 0 and key in SECTIONS:
            continue
        if i == 1 and loc[0] in SECTIONS:
            spec = next((s for s in registry.list(loc[0]) if s.name == key), None)
            model = spec.config_model() if spec else None
            continue
        info = model.model_fields.get(key) if model is not None else None
        ann = getattr(info, "annotation", None)
        model = ann if isinstance(ann, type) and issubclass(ann, BaseModel) else None
    return model


def _accepted(err: ErrorDetails, loc: list[Any]) -> str:
    ctx = err.get("ctx") or {}
    typ = err["type"]
    if typ == "extra_forbidden":
        model = _model_at(loc)
        if model is not None:
            names = list(model.model_fields)
            close = difflib.get_close_matches(str(loc[-1]), names, n=1)
            hint = f"did you mean {close[0]!r}? " if close else ""
            return f"{hint}accepted fields: {', '.join(names)}"
        return "remove the field"
    bounds = {"greater_than": "> {gt}", "greater_than_equal": ">= {ge}", "less_than": "< {lt}",
              "less_than_equal": "<= {le}"}
    if typ in bounds:
        model = _model_at(loc)
        info = model.model_fields.get(loc[-1]) if model is not None else None
        desc = f" ({info.description})" if info is not None and info.description else ""
        return f"a value {bounds[typ].format(**ctx)}{desc}"
    if typ == "literal_error":
        return f"one of {ctx.get('expected')}"
    if typ == "missing":
        return "add this field"
    return err["msg"].lower()


def _format_validation(exc: ValidationError, source: Path, overrides: tuple[str, ...] | list[str]) -> str:
    parts = []
    for err in exc.errors():
        loc = list(err["loc"])
        # drop the discriminator tag that pydantic puts after a plugin section
        shown = [x for i, x in enumerate(loc) if not (i == 1 and loc[0] in SECTIONS)]
        dotted = ".".join(str(x) for x in shown)
        got = "" if err["type"] == "missing" else f" (got {err.get('input')!r})"
        origin = _origin(source, overrides, [str(x) for x in shown])
        parts.append(f"{origin}: field '{dotted}': {err['msg']}{got}; accepted: {_accepted(err, loc)}.")
    return " ".join(parts)


def load_robot_section(name_or_path: str) -> Any:
    """A robot built from a block name (``configs/robots/<name>.yaml``), a robot YAML file, or an experiment file.

    Raises
    ------
    ConfigError
        For an unknown block or an invalid table.
    """
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") and path.is_file():
        data = _read_yaml(path, "the robot or experiment file")
        if isinstance(data, dict) and "robot" in data:
            loaded = load_experiment(path)
            section = loaded.config.robot
            return registry.make("robot", section.kind, **section.model_dump(exclude={"kind"}))
        if not isinstance(data, dict):
            raise ConfigError(f"{path}: a robot file must be a mapping with kind: and its fields.")
        value, _ = _resolve_section("robot", data, path, str(path))
    else:
        value, _ = _resolve_section("robot", str(name_or_path), Path.cwd() / "robot.yaml", f"robot {name_or_path!r}")
    kind = value.pop("kind", None)
    if kind is None:
        raise ConfigError(f"robot {name_or_path!r}: the robot section has no kind:.")
    return registry.make("robot", str(kind), **value)
