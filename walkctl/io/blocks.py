"""The config blocks an experiment can name (``robot: compass_gait``, ``controller: lmi_box``): what ``walkctl list``
prints first, before the plugin kinds.

A block is a YAML file ``configs/<robots|trajectories|controllers|observers|saturation>/<name>.yaml`` in one of the
directories of :func:`walkctl.io.experiment.config_dirs` (``$WALKCTL_CONFIG_PATH``, ``configs/`` beside the
experiment or in the working directory, and last the blocks shipped with walkctl). Its one-line description is
its ``description:`` field, else the first sentence of the comment at its top, else its plugin's summary
(:meth:`walkctl.registry.PluginSpec.summary`). A block
whose description or header comment says "deprecated" is marked so and listed after the others of its section.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import yaml

from .. import registry
from ..exceptions import ConfigError
from .experiment import BLOCK_DIRS, NESTED_BLOCKS, config_dirs, shipped_dir
from .yaml_input import YAMLRefused, loads

#: at most this many characters of a description
DESCRIPTION_WIDTH = 110


@dataclass(frozen=True)
class BlockInfo:
    """One config block: its ``section`` (robot, trajectory, ...), ``name``, ``kind`` (its plugin), one-line
    ``description``, ``path``, whether it is ``shipped`` with walkctl, and whether it is ``deprecated``."""

    section: str
    name: str
    kind: str
    description: str
    path: Path
    shipped: bool
    deprecated: bool


def _header(text: str) -> str:
    """The comment lines at the top of a YAML file, joined."""
    lines = []
    for line in text.splitlines():
        if not line.startswith("#"):
            break
        lines.append(line.lstrip("#").strip())
    return " ".join(x for x in lines if x)


def _first_sentence(text: str) -> str:
    first = re.split(r"[.;]\s+(?=[A-Z(`])", text)[0].rstrip(".;")  # "et al. (2007)", "Fig. 5" stay whole
    return first if len(first) <= DESCRIPTION_WIDTH else first[:DESCRIPTION_WIDTH - 1] + "…"


def describe_block(path: Path) -> tuple[str, str, bool]:
    """(kind, one-line description, deprecated) of the block file ``path``; an unreadable file says so."""
    try:
        text = path.read_text(encoding="utf-8")
        data = loads(text)
    except (OSError, UnicodeDecodeError, YAMLRefused, ValueError) as exc:
        return "?", f"unreadable: {type(exc).__name__}", False
    except yaml.YAMLError as exc:  # listed, not fatal to the listing
        return "?", f"unreadable YAML: {str(exc).splitlines()[0][:80]}", False
    if not isinstance(data, dict):
        return "?", "not a mapping (a block is a mapping with kind:)", False
    kind = str(data.get("kind", data.get("use", "?")))
    header = _header(text)
    description = str(data.get("description") or "") or _first_sentence(header) or f"kind: {kind}"
    deprecated = "deprecated" in f"{description} {header}".lower()
    return kind, _first_sentence(description), deprecated


def _plugin_summary(section: str, kind: str) -> str:
    try:
        return registry.spec(section, kind).summary()
    except ConfigError:  # a block of a plugin not installed here
        return "(its plugin is not installed)"


def list_blocks(source: Path | None = None, section: str | None = None) -> list[BlockInfo]:
    """Every block an experiment at ``source`` (default: the working directory) can name, by section in the
    order of :data:`walkctl.io.experiment.BLOCK_DIRS`, then not deprecated before deprecated, then by name; a
    name found in several directories is listed where it is found first (the one an experiment gets).

    Parameters
    ----------
    source : Path, optional
        An experiment file (its ``configs/`` and those of its parents count).
    section : str, optional
        Only this section (robot, trajectory, controller, observer, saturation).
    """
    shipped = shipped_dir("configs")
    seen: set[tuple[str, str]] = set()
    out: list[BlockInfo] = []
    # then the blocks a section's field names (an HZD gait: trajectory: {kind: hzd, gait: NAME})
    nested = [(f"{sec}.{key}", folder) for (sec, key), folder in NESTED_BLOCKS.items()]
    for sec, folder in [*BLOCK_DIRS.items(), *nested]:
        if section is not None and sec.partition(".")[0] != section:
            continue
        found: list[BlockInfo] = []
        for d in config_dirs(source or Path.cwd() / "experiment.yaml"):
            for path in sorted((d / folder).glob("*.yaml")) if (d / folder).is_dir() else ():
                if (sec, path.stem) in seen:
                    continue
                seen.add((sec, path.stem))
                kind, description, deprecated = describe_block(path)
                if "." in sec and kind == "?" and not description.startswith("unreadable"):
                    kind = sec.rpartition(".")[2]  # a gait block has no kind: of its own
                if description == f"kind: {kind}":  # no words of its own: its plugin's
                    description = f"{kind}: {_plugin_summary(sec, kind)}".rstrip(": ")
                is_shipped = shipped is not None and path.resolve().is_relative_to(shipped.resolve())
                found.append(BlockInfo(sec, path.stem, kind, description, path, is_shipped, deprecated))
        out.extend(sorted(found, key=lambda b: (b.deprecated, b.name)))
    return out
