"""Types that check the contracts (issue 22): the annotations in ``walkctl/`` that say nothing.

:func:`loose_annotations` counts, with :mod:`ast` (no import, no mypy: about a second), every
annotation in ``walkctl/`` that is

- exactly ``Any`` (``Any``, ``typing.Any`` or the string ``"Any"``), or a name a module binds to it
  (``Thing = Any``, ``Thing: TypeAlias = Any``), or
- ``object`` on a parameter or attribute whose name is that of a contract (:data:`PROTOCOL_NAMES`: a
  ``robot: object`` stands for a :class:`~walkctl.robots.base.Robot` and hides it as much as ``Any``),

on a function's parameters (``*args`` and ``**kwargs`` included: they are parameters; ``**_: object`` for
context a plugin ignores is precise and not counted), on its return, and on annotated attributes and
variables (``name: Any = ...``, at any depth).  An ``Any`` inside another type (``dict[str, Any]``,
``Callable[..., Any]``) is not counted here: mypy's ``disallow_any_explicit`` forbids those in the layers
``pyproject.toml`` names.  Unannotated parameters (the numba kernels', ``# noqa: ANN``) are not annotations
and are not counted.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "walkctl"
#: the most loose annotations walkctl may have (the issue's bound); lower it when you type more
LIMIT = 40
#: parameter and attribute names that carry one of walkctl's contracts (protocols or classes)
PROTOCOL_NAMES = frozenset({
    "robot", "biped", "acrobot", "model", "reference", "trajectory", "controller", "observer", "saturation",
    "sensor", "linearization", "loaded", "built", "experiment", "result", "walk", "law",
})


def _is_any(node: ast.expr | None, aliases: set[str]) -> bool:
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        try:
            node = ast.parse(node.value, mode="eval").body
        except SyntaxError:
            return False
    if isinstance(node, ast.Name):
        return node.id == "Any" or node.id in aliases
    if isinstance(node, ast.Attribute):
        return node.attr == "Any" and isinstance(node.value, ast.Name) and node.value.id == "typing"
    return False


def _is_object(node: ast.expr | None) -> bool:
    if isinstance(node, ast.Constant):
        return node.value == "object"
    return isinstance(node, ast.Name) and node.id == "object"


def _any_aliases(tree: ast.Module) -> set[str]:
    """The module-level names bound to ``Any``."""
    aliases: set[str] = set()
    for node in tree.body:
        if isinstance(node, ast.Assign) and _is_any(node.value, set()):
            aliases |= {t.id for t in node.targets if isinstance(t, ast.Name)}
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name) and _is_any(node.value, set()):
            aliases.add(node.target.id)
    return aliases


def loose_in(source: str, where: str = "<string>") -> list[str]:
    """``file:line kind name`` of every loose annotation in one module's source."""
    tree = ast.parse(source)
    aliases = _any_aliases(tree)
    found = []

    def check(node: ast.expr | None, name: str, line: int, kind: str) -> None:
        if _is_any(node, aliases) or (_is_object(node) and name.lstrip("_") in PROTOCOL_NAMES):
            found.append(f"{where}:{line} {kind} {name}")

    for node in _statements(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            a = node.args
            for arg in [*a.posonlyargs, *a.args, *a.kwonlyargs, *filter(None, (a.vararg, a.kwarg))]:
                check(arg.annotation, arg.arg, arg.lineno, "parameter")
            check(node.returns, node.name, node.lineno, "return")
        elif isinstance(node, ast.AnnAssign):
            target = node.target
            check(node.annotation, target.attr if isinstance(target, ast.Attribute) else ast.unparse(target),
                  node.lineno, "attribute")
    return found


def _statements(tree: ast.Module) -> list[ast.stmt]:
    """Every statement at any depth (functions and annotations are statements: the expressions, most of the
    tree, are not walked)."""
    out: list[ast.stmt] = []
    todo: list[ast.stmt] = list(tree.body)
    while todo:
        node = todo.pop()
        out.append(node)
        for name in ("body", "orelse", "finalbody", "handlers", "cases"):
            for child in getattr(node, name, ()):
                todo.extend(child.body if isinstance(child, (ast.ExceptHandler, ast.match_case)) else [child])
    return sorted(out, key=lambda n: (n.lineno, n.col_offset))


#: a file without these can have no loose annotation (it is not parsed)
_CANDIDATE = re.compile(r"\bAny\b|[:>]\s*[\"']?object\b")


def loose_annotations(root: Path = ROOT) -> list[str]:
    hits = []
    for path in sorted(root.rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        if _CANDIDATE.search(text):
            hits += loose_in(text, str(path.relative_to(root.parent)))
    return hits


def test_the_count_sees_any_aliases_protocol_objects_and_star_parameters():
    source = '''
import typing
from typing import Any
Loose = Any
def f(robot: object, x: Any, *args: Any, y: "Any" = 1, **kw: Loose) -> typing.Any: ...
def g(value: object, z: dict[str, Any], **_: object) -> object: ...
class C:
    built: Any
    n: int
    if True:
        def m(self, reference: "object") -> None:
            try:
                pass
            except ValueError:
                def h(**kwargs: Any) -> int: ...
'''
    hits = loose_in(source)
    assert [h.split(" ", 1)[1] for h in hits] == [
        "parameter robot", "parameter x", "parameter y", "parameter args", "parameter kw", "return f",
        "attribute built", "parameter reference", "parameter kwargs"]


def test_at_most_forty_loose_annotations():
    hits = loose_annotations()
    assert len(hits) <= LIMIT, (f"{len(hits)} annotations are Any (or object for a contract), at most {LIMIT}; "
                                "type them by their protocol or class:\n" + "\n".join(hits))
