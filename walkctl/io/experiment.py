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
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import yaml
from pydantic import BaseModel, ValidationError

from .. import registry
from ..exceptions import ConfigError, PluginNotFoundError
from ..fields import MAX_MAGNITUDE
from .schema import SECTIONS, ExperimentConfig, experiment_model
from .yaml_input import YAMLRefused, clip, loads, quote, read_yaml

if TYPE_CHECKING:
    from pydantic_core import ErrorDetails

    from ..robots.base import Robot

BLOCK_DIRS = {"robot": "robots", "trajectory": "trajectories", "controller": "controllers",
              "observer": "observers", "saturation": "saturation"}
#: fields of a section that name a block of their own folder: (section, field) -> folder (a gait of ``kind: hzd``)
NESTED_BLOCKS = {("trajectory", "gait"): "gaits"}
CONFIG_PATH_ENV = "WALKCTL_CONFIG_PATH"
#: a block is named, not given as a path: ``robot: ../../x`` must not read files from anywhere
BLOCK_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,99}")
#: the characters the validation errors of one message may take (a huge input can have thousands of errors)
ERRORS_BUDGET = 1200


@dataclass(frozen=True)
class LoadedExperiment:
    """A validated experiment and where it came from."""

    config: ExperimentConfig
    source: Path
    overrides: tuple[str, ...] = ()
    blocks: dict[str, str] = field(default_factory=dict)
    #: ``simulation.steps`` as the file (or mapping) gives it, before ``overrides``: the steps its ``expect:`` is
    #: for (None: as the resolved config's)
    file_steps: int | None = None

    def resolved_yaml(self) -> str:
        return yaml.safe_dump(self.config.model_dump(mode="json"), sort_keys=False)

    def expect_steps(self) -> int:
        """The steps the experiment's ``expect:`` describes: the file's ``simulation.steps``, not a ``--set``'s."""
        return self.file_steps if self.file_steps is not None else self.config.simulation.steps


#: the fields a ``--set`` may change with ``expect:`` still judged (on the expectation's own steps): the output
#: options, and ``simulation.steps`` (a shorter walk is judged as the first steps of the expected one)
EXPECT_KEEPS = (("output",), ("simulation", "steps"))


def expect_not_judged(overrides: Sequence[str]) -> str | None:
    """The first field a ``--set`` in ``overrides`` changed that ``expect:`` does not allow for (anything but the
    output options and ``simulation.steps``: the run is then not the experiment the file describes), or None.

    >>> expect_not_judged(["simulation.steps=5", "output.figures=false"]) is None
    True
    >>> expect_not_judged(["controller.theta=15"])
    'controller.theta'
    """
    for text in overrides:
        keys = [k for k in str(text).partition("=")[0].strip().split(".") if k]
        if not any(tuple(keys[:len(keep)]) == keep for keep in EXPECT_KEEPS):
            return ".".join(keys) or str(text)
    return None


def expectation_line(loaded: LoadedExperiment, status: str, steps_completed: int, steps_run: int,
                     feasibility: Any = None) -> str | None:
    """What ``walkctl simulate`` says of the experiment's ``expect:`` (None without one): its verdict on a walk of
    ``steps_run`` steps, judged on the expectation's steps (:meth:`LoadedExperiment.expect_steps`), or
    ``"expect: not judged: --set changed FIELD"`` when a ``--set`` changed the experiment itself
    (:func:`expect_not_judged`)."""
    expect = loaded.config.expect
    if expect is None:
        return None
    changed = expect_not_judged(loaded.overrides)
    if changed is not None:
        return f"expect: not judged: --set changed {changed} (the expectation is for the file's experiment)"
    return expect.verdict(status, steps_completed, steps_run, loaded.expect_steps(), feasibility)[1]


def shipped_dir(name: str) -> Path | None:
    """The ``configs`` or ``experiments`` directory shipped with walkctl, or None.

    An installed wheel carries them as package data (``walkctl/_data/<name>``, mapped from the repository's
    top-level directories by ``pyproject.toml``); a source checkout (an editable install) has them beside the
    package.
    """
    package = Path(__file__).resolve().parents[1]
    installed = package / "_data" / name
    if installed.is_dir():
        return installed
    checkout = package.parent / name
    if checkout.is_dir() and (package.parent / "pyproject.toml").is_file():
        return checkout
    return None


def config_dirs(source: Path) -> list[Path]:
    """Where config blocks are looked up: $WALKCTL_CONFIG_PATH, then ``configs/``
    beside the experiment file or in any parent, then in the working directory, and last the
    blocks shipped with walkctl (:func:`shipped_dir`), so an experiment copied anywhere still finds them."""
    dirs = [Path(p) for p in os.environ.get(CONFIG_PATH_ENV, "").split(os.pathsep) if p]
    for parent in [source.resolve().parent, *source.resolve().parents]:
        if (parent / "configs").is_dir():
            dirs.append(parent / "configs")
            break
    if (Path.cwd() / "configs").is_dir():
        dirs.append(Path.cwd() / "configs")
    shipped = shipped_dir("configs")
    if shipped is not None:
        dirs.append(shipped)
    return list(dict.fromkeys(dirs))


def _block(section: str, name: str, source: Path, folder: str | None = None) -> tuple[dict[str, Any], Path] | None:
    """The block ``name`` of the section's folder (or ``folder``) in the first configs directory that has it, and
    its file; None when none has it."""
    for d in config_dirs(source):
        path = d / (folder or BLOCK_DIRS[section]) / f"{name}.yaml"
        if path.is_file():
            data = read_yaml(path, f"the {section} block {name!r}")
            if not isinstance(data, dict):
                raise ConfigError(f"{path}: a config block must be a mapping of fields, got {type(data).__name__}.")
            _check_keys(section, data, str(path))
            return data, path
    return None


def _check_block_name(section: str, name: object, origin: str) -> None:
    """Refuse a block name that is a path (or no name at all), before any file is looked up."""
    if isinstance(name, str) and BLOCK_NAME.fullmatch(name):
        return
    raise ConfigError(
        f"{origin}: field '{section}': {quote(name)} is not a block name. Accepted: the name of a file in "
        f"{BLOCK_DIRS[section]}/ of a configs directory, without '.yaml' (letters, digits, '_', '-' and '.', not "
        f"starting with '.', no '/' or '\\', at most 100 characters), or a mapping with kind:. To use blocks of "
        f"another directory, add that configs directory to ${CONFIG_PATH_ENV}.")


def _known_blocks(section: str, source: Path, folder: str | None = None) -> list[str]:
    names: set[str] = set()
    for d in config_dirs(source):
        names.update(p.stem for p in (d / (folder or BLOCK_DIRS[section])).glob("*.yaml"))
    return sorted(names)


def _resolve_section(section: str, value: object, source: Path, origin: str) -> tuple[dict[str, Any], str]:
    """A section as a plain mapping with ``kind``, and the block it came from."""
    if value is None:  # an observer left out is none; a saturation, the robot's own limits
        value = "actuator" if section == "saturation" else "none"
    if isinstance(value, str):
        value = {"use": value}
    if not isinstance(value, dict):
        raise ConfigError(f"{origin}: field '{section}' must be a block name or a mapping with 'kind:', "
                          f"got {type(value).__name__} {quote(value)}.")
    _check_keys(section, value, origin)
    value = _nested_blocks(section, dict(value), source, origin)
    name = value.pop("use", None)
    if name is None:
        return value, ""
    _check_block_name(section, name, origin)
    found = _block(section, str(name), source)
    if found is None:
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
    return _nested_blocks(section, {**found[0], **value}, source, origin), str(name)


def _nested_blocks(section: str, value: dict[str, Any], source: Path, origin: str) -> dict[str, Any]:
    """``value`` with each field of :data:`NESTED_BLOCKS` that names a block replaced by the block's mapping."""
    for (sec, key), folder in NESTED_BLOCKS.items():
        name = value.get(key)
        if sec != section or not isinstance(name, str):
            continue
        where = f"{section}.{key}"
        if not BLOCK_NAME.fullmatch(name):
            raise ConfigError(f"{origin}: field '{where}': {quote(name)} is not a block name. Accepted: the name of a "
                              f"file in {folder}/ of a configs directory, without '.yaml', or the mapping itself.")
        found = _block(section, name, source, folder)
        if found is None:
            known = _known_blocks(section, source, folder)
            close = difflib.get_close_matches(name, known, n=1)
            hint = f" Did you mean {close[0]!r}?" if close else ""
            raise ConfigError(f"{origin}: field '{where}': no block named {name!r} in {folder}/.{hint} Accepted: "
                              f"{', '.join(known) or '(none found)'} in {folder}/ of "
                              f"{', '.join(map(str, config_dirs(source))) or 'no configs directory'}.")
        block, path = found
        value = {**value, key: {"source": str(path), **block}}  # named by the block's own errors (a gait's)
    return value


def _check_keys(section: str, value: dict[Any, Any], origin: str) -> None:
    """Refuse a key that is no field name (``5: 1``): the section's fields are passed on as keywords."""
    bad = next((k for k in value if not isinstance(k, str)), None)
    if bad is not None:
        raise ConfigError(f"{origin}: field '{section}': the key {quote(bad)} is not a field name; accepted: field "
                          f"names (text), e.g. kind.")


def _parse_override(text: str) -> tuple[list[str], Any]:
    if "=" not in text:
        raise ConfigError(f"--set {quote(text)}: expected section.field=value, e.g. --set controller.theta=15.")
    path, _, raw = text.partition("=")
    keys = [k for k in path.strip().split(".") if k]
    if not keys:
        raise ConfigError(f"--set {quote(text)}: the field path before '=' is empty.")
    try:
        value = loads(raw) if raw.strip() else ""
    except YAMLRefused as exc:
        raise ConfigError(f"--set {quote(text)}: {exc}.") from None
    except yaml.YAMLError:  # not YAML: the text itself, e.g. a name with a colon
        value = raw
    return keys, value


def _set_path(data: dict[str, Any], keys: list[str], value: object, text: str) -> None:
    """Set ``data[k1][k2]... = value``; a list of named mappings (the segments of a robot table) is entered by name."""
    node: Any = data
    for k in keys[:-1]:
        if isinstance(node, list):
            named = [e for e in node if isinstance(e, dict) and e.get("name") == k]
            if not named:
                names = [str(e.get("name")) for e in node if isinstance(e, dict)]
                raise ConfigError(f"--set {clip(text)}: no entry named {quote(k)}; accepted: "
                                  f"{clip(', '.join(names) or 'none', 300)}.")
            node = named[0]
            continue
        nxt = node.get(k)
        if nxt is None:
            nxt = node[k] = {}
        if not isinstance(nxt, (dict, list)):
            raise ConfigError(f"--set {clip(text)}: {quote(k)} is not a section with fields (it is {quote(nxt)}).")
        node = nxt
    if isinstance(node, list):
        raise ConfigError(f"--set {clip(text)}: {quote(keys[-1])} must name a field of an entry, e.g. "
                          f"segments.<name>.mass.")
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
        raw = read_yaml(source, "the experiment file")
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
        config = cast(ExperimentConfig, experiment_model().model_validate(data))
    except ValidationError as exc:
        raise ConfigError(_format_validation(exc, source, overrides, data)) from None
    steps = (raw.get("simulation") or {}).get("steps") if isinstance(raw.get("simulation"), dict) else None
    file_steps = steps if isinstance(steps, int) and not isinstance(steps, bool) else None
    return LoadedExperiment(config, source, tuple(overrides), blocks, file_steps)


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
        origin = _origin(source, overrides, [section, "kind"])
        if not isinstance(kind, str) or len(kind) > 100:  # no plugin has such a name, and a huge one is slow to match
            kinds = ", ".join(s.name for s in registry.list(section))
            raise ConfigError(f"{origin}: field '{section}.kind' must be a plugin name, got {quote(kind)}; accepted: "
                              f"one of {kinds}.")
        try:
            registry.spec(section, kind)
        except PluginNotFoundError as exc:
            raise ConfigError(f"{origin}: field '{section}.kind': {exc}") from None


def _origin(source: Path, overrides: tuple[str, ...] | list[str], loc: list[str]) -> str:
    """The file, and the ``--set`` that set the field at ``loc``: of the overrides covering it, the most specific
    (``controller.theta=5`` rather than ``controller=lmi_box`` for an error at ``controller.theta``), the
    last of equals (it wins); else one that set a field below ``loc`` (``--set foo.bar=1`` made ``foo``)."""
    dotted = ".".join(loc)
    best: tuple[int, int, str] | None = None
    for i, o in enumerate(overrides):
        key = o.partition("=")[0].strip()
        if dotted == key or dotted.startswith(key + "."):
            rank = (key.count(".") + 1, i, o)
            best = rank if best is None or rank > best else best
        elif key.startswith(dotted + "."):  # the --set made the field: --set foo.bar=1 is an unknown 'foo'
            rank = (0, i, o)
            best = rank if best is None or rank > best else best
    return f"{source} (--set {clip(best[2])})" if best is not None else str(source)


def _model_at(loc: list[Any]) -> type[BaseModel] | None:
    """The pydantic model that owns the last element of ``loc``."""
    model: type[BaseModel] | None = experiment_model()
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
            close = difflib.get_close_matches(str(loc[-1])[:100], names, n=1)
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
    if typ in ("finite_number", "finite_magnitude"):
        return f"a finite number of magnitude below {MAX_MAGNITUDE:g}"
    if typ == "literal_error":
        return f"one of {ctx.get('expected')}"
    if typ == "missing":
        return "add this field"
    return err["msg"].lower()


def _named(data: object, loc: list[Any]) -> list[Any]:
    """``loc`` with the index of a named entry (a segment of a robot table) replaced by its name, as ``--set``
    spells it (``robot.segments.stance_leg.mass``, not ``robot.segments.0.mass``)."""
    out: list[Any] = []
    node = data
    for key in loc:
        if isinstance(node, list) and isinstance(key, int) and 0 <= key < len(node):
            node = node[key]
            name = node.get("name") if isinstance(node, dict) else None
            out.append(name if isinstance(name, str) and name else key)
        else:
            out.append(key)
            node = node.get(key) if isinstance(node, dict) else None
    return out


def _format_validation(exc: ValidationError, source: Path, overrides: tuple[str, ...] | list[str],
                       data: object | None = None) -> str:
    errors = exc.errors()
    # a tuple whose item failed is also "too short" after validation (pydantic drops the failed item): the
    # item's error says it all, a second paragraph about the count would be false
    failed = [tuple(e["loc"]) for e in errors]
    errors = [e for e in errors if not (e["type"] == "too_short" and any(
        len(other) > len(e["loc"]) and other[:len(e["loc"])] == tuple(e["loc"]) for other in failed))]
    parts: list[str] = []
    for err in errors:
        loc = list(err["loc"])
        # drop the discriminator tag that pydantic puts after a plugin section
        shown = _named(data, [x for i, x in enumerate(loc) if not (i == 1 and loc[0] in SECTIONS)])
        dotted = clip(".".join(str(x) for x in shown))
        got = "" if err["type"] == "missing" else f" (got {quote(err.get('input'))})"
        origin = _origin(source, overrides, [str(x) for x in shown])
        part = f"{origin}: field '{dotted}': {clip(err['msg'], 300)}{got}; accepted: {clip(_accepted(err, loc), 600)}."
        if parts and sum(map(len, parts)) + len(part) > ERRORS_BUDGET:
            parts.append(f"({len(errors) - len(parts)} more errors.)")
            break
        parts.append(part)
    return " ".join(parts)


def load_robot_section(name_or_path: str) -> Robot:
    """A robot built from a block name (``configs/robots/<name>.yaml``), a robot YAML file, or an experiment file.

    Raises
    ------
    ConfigError
        For an unknown block or an invalid table.
    """
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") and path.is_file():
        data = read_yaml(path, "the robot or experiment file")
        if isinstance(data, dict) and "robot" in data:
            loaded = load_experiment(path)
            return registry.make_from_config("robot", loaded.config.robot)
        if not isinstance(data, dict):
            raise ConfigError(f"{path}: a robot file must be a mapping with kind: and its fields.")
        value, _ = _resolve_section("robot", data, path, str(path))
    else:
        value, _ = _resolve_section("robot", str(name_or_path), Path.cwd() / "robot.yaml", f"robot {name_or_path!r}")
    kind = value.pop("kind", None)
    if kind is None:
        raise ConfigError(f"robot {name_or_path!r}: the robot section has no kind:.")
    return registry.make("robot", str(kind), **value)


def load_gait(source: str, robot: str | None = None) -> LoadedExperiment:
    """An HZD gait on its model robot, as an experiment of ``trajectory: {kind: hzd}`` and ``controller: hzd``.

    Parameters
    ----------
    source : str
        A gait block name (``configs/gaits/<name>.yaml`` of a configs directory: :func:`config_dirs`), a gait
        file, or an experiment file whose trajectory is an HZD gait.
    robot : str, optional
        The model robot (a block name, a robot file or an experiment file); default: the experiment's robot, or the
        robot block the gait names (its ``robot:`` field).

    Raises
    ------
    ConfigError
        For an unknown gait (with a "did you mean"), a malformed gait file, an experiment without an HZD gait, or
        a gait whose robot is no robot block and no ``robot`` is given.
    """
    path = Path(source)
    here = Path.cwd() / "gait.yaml"
    data = read_yaml(path, "the gait or experiment file") if path.suffix in (".yaml", ".yml") and path.is_file() \
        else None
    if isinstance(data, dict) and "trajectory" in data:  # an experiment: its gait and (unless given) its robot
        loaded = load_experiment(path)
        trajectory = loaded.config.trajectory.model_dump(mode="json")
        if trajectory.get("kind") != "hzd":  # the section's own tag: which plugin, not a branch on behaviour
            raise ConfigError(f"{path}: field 'trajectory': the experiment's trajectory is {trajectory.get('kind')!r}, "
                              f"not an HZD gait (trajectory: {{kind: hzd, gait: NAME}}).")
        if robot is None:
            return loaded
        block: dict[str, Any] = trajectory["gait"]
    elif data is not None:
        if not isinstance(data, dict):
            raise ConfigError(f"{path}: a gait file is a mapping of fields (robot, fingerprint, phase, outputs, "
                              f"alpha, theta_plus, theta_minus); got {type(data).__name__}.")
        block = {"source": str(path), **data}
    else:
        block = _nested_blocks("trajectory", {"gait": source}, here, f"gait {source!r}")["gait"]
    model = robot if robot is not None else block.get("robot")
    if not isinstance(model, str) or not model:
        raise ConfigError(f"{block.get('source') or source}: field 'robot': the gait names no robot block; give the "
                          f"model robot (--robot NAME or a robot file).")
    robot_section: Any = model
    model_path = Path(model)
    if model_path.suffix in (".yaml", ".yml") and model_path.is_file():
        table = read_yaml(model_path, "the robot or experiment file")
        robot_section = load_experiment(model_path).config.robot.model_dump(mode="json") \
            if isinstance(table, dict) and "robot" in table else table
    # blocks are looked up beside the file that names them: the robot file given, else the gait's own file (its
    # configs directory: configs/gaits/<name>.yaml), else the working directory
    gait_file = Path(str(block["source"])) if block.get("source") else None
    origin = model_path if robot_section is not model else gait_file if gait_file is not None else here
    return load_experiment({"name": Path(str(block.get("source") or source)).stem, "robot": robot_section,
                            "trajectory": {"kind": "hzd", "gait": block}, "controller": {"kind": "hzd"}},
                           source=origin)
