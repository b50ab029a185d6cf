"""Reading walkctl's YAML input (experiments, config blocks, sweep files) safely.

A config file is small, printable UTF-8 text holding plain data: mappings,
lists, strings, numbers, booleans and null.  Anything else is refused before
it can cost time or memory, with a :class:`~walkctl.exceptions.ConfigError`
of one bounded paragraph naming the file:

* more than :data:`MAX_BYTES` (``/dev/zero``, a result file given by mistake);
* bytes that are not UTF-8 text, or control characters;
* collections nested deeper than :data:`MAX_DEPTH` (the composer recurses, so
  ``[[[[...]]]]`` would otherwise end in a ``RecursionError``);
* aliases that expand to more than :data:`MAX_ALIAS_NODES` nodes in total
  ("billion laughs": nine aliases of nine aliases ... is a few hundred bytes
  of text but ``9**n`` values to validate and to quote in an error message)
  and recursive aliases;
* tags other than YAML's standard ones (``!!python/object/apply:...``).

Numbers such as ``1e-8`` load as floats as in YAML 1.2 (YAML 1.1, which
PyYAML implements, wants a dot and a signed exponent and reads a string).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from ..exceptions import ConfigError

if TYPE_CHECKING:
    from yaml.error import Mark
    from yaml.events import Event
    from yaml.nodes import Node

#: the largest YAML file walkctl reads: the shipped ones are at most 3 kB, and a megabyte of dense YAML
#: takes PyYAML 2.5 s (8 s without libyaml)
MAX_BYTES = 1024 * 1024
#: the deepest nesting of mappings and lists: the shipped files nest 4 deep
MAX_DEPTH = 100
#: the most nodes all aliases of a document may stand for together
MAX_ALIAS_NODES = 10_000
#: the longest quotation of input in a message
MAX_QUOTE = 80

_STANDARD_TAG = "tag:yaml.org,2002:"


def clip(text: str, limit: int = MAX_QUOTE) -> str:
    """``text`` cut to ``limit`` characters, so that a message never echoes a huge input."""
    return text if len(text) <= limit else text[:limit - 3] + "..."


def quote(value: object, limit: int = MAX_QUOTE) -> str:
    """``repr(value)``, cut to ``limit`` characters."""
    return clip(repr(value), limit)


class YAMLRefused(yaml.YAMLError):
    """Well-formed YAML that walkctl does not read: a tag, an alias bomb, too deep a nesting.

    ``problem`` says what is refused, ``accepted`` what would be read instead.
    """

    def __init__(self, problem: str, accepted: str, mark: Mark) -> None:
        super().__init__(problem)
        self.problem = problem
        self.accepted = accepted
        self.problem_mark = mark

    def __str__(self) -> str:
        return f"{self.problem}{_where(self)}; accepted: {self.accepted}"


def _too_deep(mark: Mark) -> YAMLRefused:
    return YAMLRefused(f"mappings and lists nest deeper than {MAX_DEPTH} levels",
                       f"at most {MAX_DEPTH} levels (the shipped files nest 4)", mark)


def _short_tag(tag: str) -> str:
    return "!!" + tag[len(_STANDARD_TAG):] if tag.startswith(_STANDARD_TAG) else tag


class _PythonParser(yaml.reader.Reader, yaml.scanner.Scanner, yaml.parser.Parser):
    """PyYAML's pure-Python event parser, for a PyYAML built without libyaml."""

    def __init__(self, stream: str) -> None:
        yaml.reader.Reader.__init__(self, stream)
        yaml.scanner.Scanner.__init__(self)
        yaml.parser.Parser.__init__(self)


#: libyaml's event parser where PyYAML has it: 3-4 times faster than the pure-Python one on a large file (a
#: megabyte of "1," takes 2.5 s instead of 8 s); the composer stays PyYAML's Python one, which the checks hook
_Parser: Any = yaml.cyaml.CParser if getattr(yaml, "__with_libyaml__", False) else _PythonParser


class _Loader(yaml.composer.Composer, _Parser, yaml.constructor.SafeConstructor, yaml.resolver.Resolver):
    """PyYAML's safe loader with bounds on nesting and alias expansion, and standard tags only.

    The checks run while the document is composed into nodes, before any
    value is constructed: an alias node is shared, not copied, so the cost
    of an alias bomb appears only later, when the values are walked.
    """

    #: the tags of PyYAML's safe constructors (None is its fallback, not a tag)
    ALLOWED_TAGS = frozenset(t for t in yaml.SafeLoader.yaml_constructors if t is not None) | {"!"}

    def __init__(self, stream: str) -> None:
        _Parser.__init__(self, stream)
        yaml.composer.Composer.__init__(self)
        yaml.constructor.SafeConstructor.__init__(self)
        yaml.resolver.Resolver.__init__(self)
        self._depth = 0
        self._open_anchors: list[str] = []
        self._alias_nodes = 0
        self._sizes: dict[int, int] = {}

    def compose_node(self, parent: Node | None, index: object) -> Node | None:
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent):
            self._count_alias(event)
            return super().compose_node(parent, index)
        self._check_tag(event)
        nested = not isinstance(event, yaml.ScalarEvent)
        if nested:
            self._depth += 1
            if self._depth > MAX_DEPTH:
                raise _too_deep(event.start_mark)
        if event.anchor is not None:
            self._open_anchors.append(event.anchor)
        try:
            return super().compose_node(parent, index)
        finally:
            if event.anchor is not None:
                self._open_anchors.pop()
            if nested:
                self._depth -= 1

    def _check_tag(self, event: Event) -> None:
        tag = getattr(event, "tag", None)
        if tag is not None and tag not in self.ALLOWED_TAGS:
            raise YAMLRefused(f"the tag {quote(_short_tag(tag))} is not allowed",
                              "plain data (mappings, lists, strings, numbers, booleans, null) with YAML's standard "
                              "tags only (!!str, !!int, !!float, ...); remove the tag", event.start_mark)

    def _count_alias(self, event: Event) -> None:
        anchor = event.anchor
        if anchor in self._open_anchors:  # PyYAML forbids a second anchor of the same name, so this is an ancestor
            raise YAMLRefused(f"the alias *{clip(anchor)} refers to a node that contains it",
                              "aliases of complete nodes only (no recursive structures)", event.start_mark)
        node = self.anchors.get(anchor)
        if node is None:  # the composer reports the undefined alias
            return
        self._alias_nodes += self._size(node)
        if self._alias_nodes > MAX_ALIAS_NODES:
            raise YAMLRefused(f"the aliases (*name) expand to more than {MAX_ALIAS_NODES} values",
                              f"anchors and aliases standing for at most {MAX_ALIAS_NODES} values in all; write the "
                              f"values out", event.start_mark)

    def _size(self, node: Node) -> int:
        """The number of nodes ``node`` stands for, aliases expanded; memoised, since aliases share nodes."""
        key = id(node)
        if key not in self._sizes:
            if isinstance(node, yaml.SequenceNode):
                children = node.value
            elif isinstance(node, yaml.MappingNode):
                children = [n for pair in node.value for n in pair]
            else:
                children = []
            # nesting is bounded by MAX_DEPTH, and the nodes an alias refers to are complete, so no cycles
            self._sizes[key] = 1 + sum(self._size(c) for c in children)
        return self._sizes[key]


# YAML 1.2's floats with an exponent: 1e-8, 2E5, 1.5e3, .5e-3 (the other forms YAML 1.1 reads already)
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9][0-9_]*)[eE][-+]?[0-9]+$"),
    list("-+.0123456789"))


def loads(text: str) -> Any:
    """The data of one YAML document, read with the bounds of this module.

    Raises
    ------
    yaml.YAMLError
        On a syntax error; :class:`YAMLRefused` on input walkctl does not read.
    """
    loader = _Loader(text)
    try:
        return loader.get_single_data()
    except RecursionError:  # MAX_DEPTH keeps the composer well inside the stack; a last resort
        raise _too_deep(None) from None
    except yaml.scanner.ScannerError as exc:
        if "maximum nesting depth" in str(exc.problem):  # libyaml's own bound (1000), met while it looks ahead
            raise _too_deep(exc.problem_mark) from None
        raise
    except (ValueError, OverflowError) as exc:  # a constructor's own: 2020-02-30, an integer of 5000 digits
        raise YAMLRefused(f"a value cannot be read ({clip(str(exc), 200)})", "dates that exist, integers of at most "
                          "4300 digits; quote a value meant as text", None) from None
    finally:
        loader.dispose()


def read_text(path: Path, what: str) -> str:
    """The text of a YAML file: at most :data:`MAX_BYTES` of UTF-8, whatever the locale.

    Raises
    ------
    ConfigError
        If the file cannot be read, is larger than the limit, or is not UTF-8 text.
    """
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_BYTES + 1)  # a device such as /dev/zero never ends
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read {what}: {exc.strerror}. Check the path.") from None
    if len(data) > MAX_BYTES:
        raise ConfigError(f"{path}: {what} is larger than {MAX_BYTES // 2**20} MiB, the limit of a walkctl YAML "
                          f"file; give a YAML config file (the shipped ones are a few kB).")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: {what} is not UTF-8 text (byte {quote(data[exc.start:exc.start + 1])} at offset "
                          f"{exc.start}); give a YAML text file saved as UTF-8.") from None
    # universal newlines, as Path.read_text: the text of a sweep file is part of its fingerprint
    return text.replace("\r\n", "\n").replace("\r", "\n")


def parse(text: str, path: Path | str) -> Any:
    """The data of the YAML ``text`` read from ``path``.

    Raises
    ------
    ConfigError
        On a syntax error or input walkctl does not read, naming ``path``, the line and the column.
    """
    try:
        return loads(text)
    except YAMLRefused as exc:
        raise ConfigError(f"{path}: {exc}.") from None
    except yaml.reader.ReaderError as exc:
        char = chr(exc.character) if isinstance(exc.character, int) else exc.character
        raise ConfigError(f"{path}: the control character {quote(char)} at offset {exc.position} is not allowed "
                          f"in YAML ({exc.reason}): this is not a text file; give a YAML text file.") from None
    except yaml.YAMLError as exc:
        problem = clip(getattr(exc, "problem", None) or str(exc), 300)
        raise ConfigError(f"{path}: YAML syntax error{_where(exc)}: {problem}. Fix the YAML syntax there "
                          f"(indentation, a missing ':' or an unclosed bracket are the usual causes).") from None


def _where(exc: yaml.YAMLError) -> str:
    mark = getattr(exc, "problem_mark", None)
    return f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""


def read_yaml(path: Path, what: str) -> Any:
    """The data of the YAML file ``path`` (``what`` it is, for messages: "the experiment file")."""
    return parse(read_text(path, what), path)
