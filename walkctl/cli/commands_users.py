"""Commands for a user's own folder: ``walkctl init``, ``walkctl config show``, ``walkctl schema``, ``--version``.

Registered by :func:`walkctl.cli.main._register_command_modules` through :func:`register`.
"""

from __future__ import annotations

import json
import os
import stat
import types
import typing
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any, Optional

import typer

if TYPE_CHECKING:
    from collections.abc import Iterable

    from pydantic import BaseModel
    from pydantic.fields import FieldInfo

#: the folders ``walkctl init`` copies, shipped with walkctl (:func:`walkctl.io.experiment.shipped_dir`)
INIT_FOLDERS = ("experiments", "configs")


# --------------------------------------------------------------------------- walkctl init
def init_files() -> list[tuple[Path, Path]]:
    """(shipped file, path relative to the target folder) of every file ``walkctl init`` copies.

    Raises
    ------
    ResultFileError
        If walkctl was installed without its experiments and configs.
    """
    from ..exceptions import ResultFileError
    from ..io.experiment import shipped_dir

    out: list[tuple[Path, Path]] = []
    for name in INIT_FOLDERS:
        root = shipped_dir(name)
        if root is None:
            raise ResultFileError(f"walkctl is installed without its {name}/ (expected walkctl/_data/{name} in the "
                                  f"package); reinstall it from a wheel or a source checkout.")
        out += [(p, Path(name) / p.relative_to(root)) for p in sorted(root.rglob("*.yaml"))
                if not any(part.startswith((".", "__")) for part in p.relative_to(root).parts)]
    return out


def copy_examples(directory: Path, force: bool = False) -> list[Path]:
    """Copy the shipped experiments and config blocks into ``directory`` (``experiments/``, ``configs/``), all
    or nothing.

    Every target is checked before the first file is written (a folder or a device in a file's way, an
    existing file without ``force``, a folder that cannot be written); the files are then written into a
    hidden temporary folder (beside ``directory`` if it is missing, inside it otherwise) and renamed into
    place, so a failure while copying (a full disk) leaves ``directory`` as it was.

    Returns
    -------
    list of Path
        The written files.

    Raises
    ------
    ConfigError
        ``directory`` is a file or cannot be written, or files exist there (without ``force``), or a folder or
        a special file is in a file's way, or a file cannot be written (nothing is copied then).
    """
    from ..exceptions import ConfigError
    from ..io.outputs import check_output_folder, special_kind

    if directory.exists() and not directory.is_dir():
        raise ConfigError(f"{directory}: not a directory; give a folder to copy the examples into (it is created if "
                          f"missing).")
    check_output_folder(directory, what="folder of walkctl init")
    files = init_files()
    for _, rel in files:  # a folder, a device or a file where a file or a folder of the copy must go
        target = directory / rel
        for place in (target, *[directory / p for p in rel.parents if str(p) != "."]):
            if not os.path.lexists(place):
                continue
            mode = os.lstat(place).st_mode
            wanted_dir = place != target
            kind = special_kind(mode) or ("a file" if wanted_dir and not stat.S_ISDIR(mode) else
                                          "a directory" if not wanted_dir and stat.S_ISDIR(mode) else None)
            if kind is not None:
                raise ConfigError(f"{directory}: {place} is {kind} where walkctl init would write "
                                  f"{'a folder' if wanted_dir else 'a file'}; nothing was copied. Choose another "
                                  f"folder, or move it away.")
    existing = [directory / rel for _, rel in files if (directory / rel).exists()]
    if existing and not force:
        shown = ", ".join(str(p) for p in existing[:4]) + (f" and {len(existing) - 4} more" if len(existing) > 4
                                                           else "")
        raise ConfigError(f"{directory}: {len(existing)} of the {len(files)} files to copy exist already ({shown}); "
                          f"nothing was copied. Pass --force to replace them with the shipped versions, or choose "
                          f"another folder.")
    return _copy_all_or_nothing(directory, files)


def _copy_all_or_nothing(directory: Path, files: list[tuple[Path, Path]]) -> list[Path]:
    """Write ``files`` into a temporary folder, then rename them into ``directory`` (see :func:`copy_examples`)."""
    import shutil
    import tempfile

    from ..exceptions import ConfigError
    from ..numerics.atomic import write_text_atomic

    missing = not directory.exists()
    beside = directory.parent if str(directory.parent) else Path(".")
    if missing:
        beside.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f".{directory.name or 'walkctl'}.init-", dir=beside if missing
                                  else directory))
    try:
        try:
            for source, rel in files:
                write_text_atomic(stage / rel, source.read_text(encoding="utf-8"))
        except OSError as exc:
            raise ConfigError(f"{directory}: cannot write the copy ({exc.strerror or exc}); nothing was copied "
                              f"and {directory} is as it was. Free space, or choose a folder you can write "
                              f"to.") from None
        mask = os.umask(0)
        os.umask(mask)
        if missing:  # one rename: the whole folder appears at once
            os.chmod(stage, 0o777 & ~mask)  # mkdtemp makes it 0700
            os.replace(stage, directory)
        else:  # renames within one file system: each file is whole, and they cannot fail for lack of space
            for top in INIT_FOLDERS:
                if not (directory / top).exists():
                    os.replace(stage / top, directory / top)
                    continue
                for _, rel in files:
                    if rel.parts[0] == top and (stage / rel).exists():
                        (directory / rel).parent.mkdir(parents=True, exist_ok=True)
                        os.replace(stage / rel, directory / rel)
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    return [directory / rel for _, rel in files]


# --------------------------------------------------------------------------- walkctl schema
class FieldDoc(typing.NamedTuple):
    """One config field as ``walkctl schema`` prints it."""

    path: str
    type: str
    default: str
    units: str
    bounds: str
    source: str
    description: str

    def lines(self) -> list[str]:
        """The field as printed: its path and type, then its facts, then its description."""
        head = f"{self.path}: {self.type}"
        facts = [f"default {self.default}"]
        facts += [f"units {self.units}"] if self.units else []
        facts += [f"bounds {self.bounds}"] if self.bounds else []
        facts += [f"source: {self.source}"] if self.source else []
        out = [head, "    " + "; ".join(facts)]
        return out + (["    " + self.description] if self.description else [])


def _type_name(annotation: object) -> str:
    """A type as a user writes it in YAML terms: ``float``, ``tuple[float, ...] | None``, ``"hold" | "continue"``."""
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is typing.Annotated:
        return _type_name(args[0])
    if origin is typing.Literal:
        return " | ".join(json.dumps(a) for a in args)
    if origin is typing.Union or isinstance(annotation, types.UnionType):
        return " | ".join(_type_name(a) for a in args)
    if annotation is type(None):
        return "None"
    if annotation is Ellipsis:
        return "..."
    if origin is not None:
        return f"{getattr(origin, '__name__', str(origin))}[{', '.join(_type_name(a) for a in args)}]"
    if isinstance(annotation, type):
        return annotation.__name__
    return str(annotation).replace("typing.", "")


def _limits(metadata: Iterable[object]) -> list[str]:
    parts = []
    for m in metadata:
        for attr, sign in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<="), ("min_length", "length >="),
                           ("max_length", "length <=")):
            value = getattr(m, attr, None)
            if value is not None:
                parts.append(f"{sign} {value:g}" if isinstance(value, float) else f"{sign} {value}")
    return parts


def _element_limits(annotation: object) -> list[str]:
    """The bounds of the elements of a tuple, list or mapping field (``Annotated`` items)."""
    for a in typing.get_args(annotation):
        if typing.get_origin(a) is typing.Annotated:
            inner = [m for x in typing.get_args(a)[1:] for m in (getattr(x, "metadata", None) or [x])]
            found = _limits(inner)
            if found:
                return found
        found = _element_limits(a)
        if found:
            return found
    return []


def _bounds(info: FieldInfo) -> str:
    own = _limits(info.metadata)
    items = _element_limits(info.annotation)
    return ", ".join(own + ([f"each element {', '.join(items)}"] if items else []))


def _default(info: FieldInfo) -> str:
    from pydantic import BaseModel

    if info.is_required():
        return "required"
    try:
        value = info.get_default(call_default_factory=True)
    except TypeError:  # a factory that wants the validated data
        return "computed"
    if isinstance(value, BaseModel):
        return "(its fields' defaults)"
    try:
        return json.dumps(value, default=str)
    except (TypeError, ValueError):
        return repr(value)


def _nested(annotation: object) -> tuple[Any, str] | None:
    """(model, path suffix) of a field whose values are config models: a model, an optional one, a list or tuple
    of them (``[]``, or ``.<name>`` for named entries), a mapping of them (``.<key>``)."""
    from pydantic import BaseModel

    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation, ""
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is None:
        return None
    if origin in (list, tuple, set, frozenset):
        for a in args:
            found = _nested(a)
            if found is not None:
                model = found[0]
                return model, ".<name>" if "name" in model.model_fields else "[]"
        return None
    if origin is dict and len(args) == 2:
        found = _nested(args[1])
        return (found[0], ".<key>") if found is not None else None
    for a in args:  # Union, Optional, Annotated
        found = _nested(a)
        if found is not None:
            return found
    return None


def model_fields(model: type[BaseModel], prefix: str, seen: frozenset[Any] = frozenset()) -> Iterator[FieldDoc]:
    """Every field of a pydantic model, nested models included, as :class:`FieldDoc` (paths from ``prefix``)."""
    for name, info in model.model_fields.items():
        path = f"{prefix}.{name}" if prefix else name
        extra = info.json_schema_extra if isinstance(info.json_schema_extra, dict) else {}
        units, source = str(extra.get("units", "")), str(extra.get("source", ""))
        description = info.description or ""
        suffix = f" [{units}]. Source: {source}."
        if units and description.endswith(suffix):
            description = description[:-len(suffix)]
        yield FieldDoc(path, _type_name(info.annotation), _default(info), units, _bounds(info), source, description)
        nested = _nested(info.annotation)
        if nested is not None and nested[0] not in seen:
            yield from model_fields(nested[0], path + nested[1], seen | {nested[0]})


def schema_groups() -> dict[str, list[FieldDoc]]:
    """The config schema by group: ``<section>/<plugin>`` for every registered plugin (sensors as
    ``sensor/<name>``, inside ``observer.sensors``), ``experiment`` (name, description), ``simulation``,
    ``poincare``, ``feasibility``, ``output`` and ``expect``."""
    from .. import registry
    from ..io.schema import SECTIONS, Expect, FeasibilityConfig, OutputConfig, PoincareConfig, SimulationConfig

    groups: dict[str, list[FieldDoc]] = {}
    for kind in (*SECTIONS, "sensor"):
        for spec in registry.list_plugins(kind):
            model = spec.config_model()
            if model is None:
                continue
            prefix = kind if kind in SECTIONS else "observer.sensors.<signal>"
            groups[spec.id] = list(model_fields(model, prefix))
    groups["experiment"] = [
        FieldDoc("name", "str", '"<the file name>"', "", "", "", "experiment name, used in output paths"),
        FieldDoc("description", "str", '""', "", "", "", "free text"),
        FieldDoc("plant", "dict", "{}", "", "", "", "model mismatch: robot fields whose values differ in the simulated "
                 "plant, overlaid on the robot section (e.g. plant.segments.stance_leg.mass)")]
    for name, model in (("simulation", SimulationConfig), ("poincare", PoincareConfig),
                        ("feasibility", FeasibilityConfig), ("output", OutputConfig), ("expect", Expect)):
        groups[name] = list(model_fields(model, name))
    return groups


def select_schema(groups: dict[str, list[FieldDoc]], section: str | None) -> dict[str, list[FieldDoc]]:
    """The groups (or fields) ``section`` names: a group (``simulation``, ``controller/analytical``), a kind
    (``controller``: every controller), or a field path (``simulation.initial_error``).

    Raises
    ------
    ConfigError
        If nothing matches, with the accepted names.
    """
    from ..exceptions import ConfigError

    if section is None:
        return groups
    key = section.strip().replace("/", ".")
    chosen = {g: f for g, f in groups.items() if g.replace("/", ".") == key or g.split("/")[0] == key}
    if chosen:
        return chosen
    fields = {g: [f for f in fs if f.path == key or f.path.startswith(key + ".") or f.path.startswith(key + "[")]
              for g, fs in groups.items()}
    fields = {g: fs for g, fs in fields.items() if fs}
    if fields:
        return fields
    kinds = sorted({g.split("/")[0] for g in groups})
    raise ConfigError(f"walkctl schema {section!r}: no such section, plugin or field. Accepted: a section "
                      f"({', '.join(kinds)}), a plugin such as {next(g for g in groups if '/' in g)}, or a field "
                      f"path such as simulation.initial_error.")


# --------------------------------------------------------------------------- registration
def register(app: typer.Typer) -> None:
    """Add ``init``, ``config show``, ``schema`` and, if ``app`` has no callback yet, ``--version`` to ``app``."""
    from . import exit_codes
    from .common import SetOption, handled

    @app.command("init")
    @handled
    def init(
        directory: Path = typer.Argument(..., help="Folder to create (or an existing one) for the copies."),
        force: bool = typer.Option(False, "--force", help="Replace files that exist there with the shipped ones."),
    ) -> None:
        """Copy the example experiments and config blocks into a folder to edit (DIRECTORY/experiments/,
        DIRECTORY/configs/); existing files are kept unless --force (exit 2)."""
        written = copy_examples(directory, force)
        n_exp = sum(1 for p in written if p.relative_to(directory).parts[0] == "experiments")
        typer.echo(f"copied {len(written)} files into {directory}: {n_exp} experiments and sweeps in "
                   f"{directory / 'experiments'}, {len(written) - n_exp} config blocks in {directory / 'configs'}")
        example = directory / "experiments" / "acrobot_pseudo_passive.yaml"
        if example.is_file():
            typer.echo(f"try: walkctl simulate {example}")

    config_app = typer.Typer(no_args_is_help=True, help="Inspect experiment configurations.")

    @config_app.command("show")
    @handled
    def show(
        experiment: Path = typer.Argument(..., help="Experiment YAML file."),
        overrides: Optional[list[str]] = SetOption,
    ) -> None:
        """Print the fully resolved experiment as YAML: blocks expanded, overrides applied, defaults filled (what
        every result file stores as its config)."""
        from ..io.experiment import load_experiment

        loaded = load_experiment(experiment, overrides or [])
        blocks = ", ".join(f"{s}: {b}" for s, b in loaded.blocks.items() if b)
        typer.echo(f"# {experiment}" + (f" (blocks {blocks})" if blocks else "")
                   + (f", --set {' --set '.join(loaded.overrides)}" if loaded.overrides else ""))
        typer.echo(loaded.resolved_yaml(), nl=False)

    app.add_typer(config_app, name="config")

    @app.command("schema")
    @handled
    def schema(
        section: Optional[str] = typer.Argument(None, help="A section (simulation, controller, ...), a plugin "
                                                "(controller/analytical) or a field path (simulation.initial_error); "
                                                "default: everything."),
        as_json: bool = typer.Option(False, "--json", help="Print JSON (one object per group)."),
    ) -> None:
        """Print every config field with its type, default, units, bounds and source."""
        chosen = select_schema(schema_groups(), section)
        if as_json:
            typer.echo(json.dumps({g: [f._asdict() for f in fs] for g, fs in chosen.items()}, indent=1))
            return
        for group, fields in chosen.items():
            typer.echo(f"== {group}")
            for f in fields:
                for line in f.lines():
                    typer.echo(line)
            typer.echo("")

    if app.registered_callback is None:  # main.py defines none; a later one of its own takes precedence
        def show_version(value: bool) -> None:
            if value:
                from .. import __version__

                typer.echo(f"walkctl {__version__}")
                raise typer.Exit(exit_codes.OK)

        @app.callback()
        def root(
            version: bool = typer.Option(False, "--version", callback=show_version, is_eager=True,
                                         help="Print walkctl's version and exit."),
            strict_cache: bool = typer.Option(False, "--strict-cache", help="Exit 2 when the cache of compiled "
                                              "code is not trusted (not yours, or writable by others), instead of "
                                              "compiling in memory (also WALKCTL_STRICT_CACHE=1)."),
        ) -> None:
            from ..numerics import cache

            if strict_cache:
                os.environ[cache.STRICT_ENV] = "1"  # the library's switch; inherited by worker processes
            if cache.strict():  # check now, before any command computes, rather than at the first kernel
                try:
                    cache.state()
                except cache.CacheError as exc:
                    typer.echo(f"error: {exc}", err=True)
                    raise typer.Exit(exit_codes.CONFIG_ERROR) from None
