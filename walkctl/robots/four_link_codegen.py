"""Symbolic derivation of the 4-link model (section 2.1.2) and its code generator.

The thesis prints only the energies (2.25)-(2.26) of the 4-link, not D, C or G
(`NOTES.md` item 8).  This module derives them with sympy from the positions of
the link centres of mass and of the hip point mass:

* :math:`D(q)` is the Hessian of the kinetic energy (2.25) in :math:`\\dot q`;
* :math:`C(q, \\dot q)` is built from the Christoffel symbols of D, so that
  :math:`\\dot D - 2C` is skew-symmetric;
* :math:`G(q) = \\partial\\mathcal V/\\partial q` with the potential (2.26).

It also derives the terms of the embedded generalized Acrobot of section 3.2,
(3.36)-(3.47): with the knees constrained to :math:`q_3 = \\phi_3(q_2)`,
:math:`q_4 = \\phi_4(q_2)` and :math:`\\Psi(\\bar q) = (q_1, q_2, \\phi_3(q_2), \\phi_4(q_2))`,
:math:`J = \\partial\\Psi/\\partial\\bar q`,

.. math::
    \\bar D = J^\\top D(\\Psi) J,\\qquad
    \\bar h = J^\\top\\big(C(\\Psi, J\\dot{\\bar q})J\\dot{\\bar q} + G(\\Psi)
              + D(\\Psi)(0, 0, \\phi_3''\\dot q_2^2, \\phi_4''\\dot q_2^2)\\big),

so the constrained motion obeys :math:`\\bar D\\ddot{\\bar q} + \\bar h = (0, u)`,
:math:`u = \\tau_2 + \\phi_3'\\tau_3 + \\phi_4'\\tau_4`.  This is the corrected
reading of (3.41)-(3.46): there :math:`\\bar\\phi` carries a spurious factor
:math:`\\dot q_2` and (3.43) writes :math:`\\bar\\phi^\\top G\\bar\\phi` for a vector.
The linearizing output is :math:`s = \\xi_3 = -G_1(\\Psi)` (sign of `NOTES.md`
item 3) with its total derivatives along the constraint.

All expressions go through :func:`sympy.cse` and are printed as plain Python
with ``+ - * /`` only (powers expanded into products) and ``sin``/``cos`` taken
as function arguments, so the generated module
:mod:`walkctl.robots._four_link_generated` runs on floats and on
:class:`~walkctl.trajectories.jets.Jet` alike.

Regenerate it with ``python -m walkctl.robots.four_link_codegen``.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import sympy as sp
from sympy.printing.precedence import PRECEDENCE
from sympy.printing.str import StrPrinter
from sympy.simplify.fu import TR8

#: Order of the flat parameter tuple ``p``: per chain link (stance shank,
#: stance thigh, swing thigh, swing shank) mass, length, distance of the centre
#: of mass from the link's proximal joint along the chain, inertia about the
#: centre of mass; then the hip point mass and gravity.
PARAMETER_NAMES: tuple[str, ...] = tuple(
    f"{name}{k}" for k in range(4) for name in ("m", "l", "c", "I")
) + ("m_hip", "g")

#: Rows map q = (q1, q2, q3, q4) to the absolute link angles, joint order of (2.26).
ANGLE_MAP = ((1, 0, 0, 0), (1, 0, 1, 0), (1, 1, 1, 0), (1, 1, 1, 1))

GENERATED_PATH = Path(__file__).with_name("_four_link_generated.py")


@dataclass(frozen=True)
class FourLinkSymbolic:
    """The sympy model: matrices in q, qd and the embedded-Acrobot terms.

    Attributes
    ----------
    params : tuple of Symbol, length 18
        In the order of :data:`PARAMETER_NAMES`.
    q, qd : tuple of Symbol, length 4
    D : Matrix, shape (4, 4)
    C : Matrix, shape (4, 4)
    G : Matrix, shape (4, 1)
    h : Matrix, shape (4, 1)
        ``C qd + G``.
    embedded_args : tuple of Symbol
        ``(q1, q2, qd1, qd2, f3, df3, ddf3, f4, df4, ddf4)``.
    embedded : tuple of Expr, length 10
        ``(d11, d12, d22, dd11, h1, h2, s, ds1, ds2, hess)``.
    """

    params: tuple[sp.Symbol, ...]
    q: tuple[sp.Symbol, ...]
    qd: tuple[sp.Symbol, ...]
    D: sp.Matrix
    C: sp.Matrix
    G: sp.Matrix
    h: sp.Matrix
    embedded_args: tuple[sp.Symbol, ...]
    embedded: tuple[sp.Expr, ...]


def _simplify_trig(expr: sp.Expr) -> sp.Expr:
    # products sin(a) sin(b), cos(a) cos(b) -> cos(a - b) etc.; the cos(a + b)
    # parts cancel, leaving D in the relative angles only
    return sp.expand(TR8(sp.expand(expr)))


def derive() -> FourLinkSymbolic:
    """Derive D, C, G and the embedded-Acrobot terms symbolically."""
    params = sp.symbols(" ".join(PARAMETER_NAMES), real=True)
    links = [params[4 * k: 4 * k + 4] for k in range(4)]
    m_hip, g = params[16], params[17]
    q = sp.symbols("q1:5", real=True)
    qd = sp.symbols("qd1:5", real=True)
    Q = sp.Matrix(q)
    angles = [sum(a * x for a, x in zip(row, q)) for row in ANGLE_MAP]

    # positions of the centres of mass and of the hip, stance foot at the origin (2.8)
    joint = sp.zeros(2, 1)
    points = []  # (mass, position)
    for k, (angle, (m, length, c, _)) in enumerate(zip(angles, links)):
        e = sp.Matrix([sp.sin(angle), sp.cos(angle)])
        points.append((m, joint + c * e))
        joint = joint + length * e
        if k == 1:
            points.append((m_hip, joint))

    # kinetic energy (2.25): translation of the points plus rotation of the links
    D = sp.zeros(4, 4)
    for m, r in points:
        J = r.jacobian(Q)
        D += m * J.T * J
    for angle, (_, _, _, inertia) in zip(angles, links):
        A = sp.Matrix([[sp.diff(angle, x) for x in q]])
        D += inertia * A.T * A
    D = D.applyfunc(_simplify_trig)

    # potential energy (2.26) and G = dV/dq
    V = g * sum(m * r[1] for m, r in points)
    G = sp.Matrix([sp.expand(sp.diff(V, x)) for x in q])

    # Christoffel symbols: C_kj = sum_i (d_i D_kj + d_j D_ki - d_k D_ij) qd_i / 2
    dD = [D.diff(x) for x in q]
    C = sp.zeros(4, 4)
    for k in range(4):
        for j in range(4):
            C[k, j] = sp.expand(sum((dD[i][k, j] + dD[j][k, i] - dD[k][i, j]) * qd[i] for i in range(4)) / 2)
    h = (C * sp.Matrix(qd)).applyfunc(sp.expand) + G

    embedded_args, embedded = _derive_embedded(q, qd, D, h, G)
    return FourLinkSymbolic(params=params, q=q, qd=qd, D=D, C=C, G=G, h=h,
                            embedded_args=embedded_args, embedded=embedded)


def _derive_embedded(q: Sequence[sp.Symbol], qd: Sequence[sp.Symbol], D: sp.Matrix, h: sp.Matrix,
                     G: sp.Matrix) -> tuple[tuple[sp.Symbol, ...], tuple[sp.Expr, ...]]:
    """Terms of the embedded generalized Acrobot, section 3.2."""
    q1, q2, q3, q4 = q
    qd1, qd2, qd3, qd4 = qd
    phi3 = sp.Function("phi3")(q2)
    phi4 = sp.Function("phi4")(q2)
    f3, df3, ddf3, f4, df4, ddf4 = sp.symbols("f3 df3 ddf3 f4 df4 ddf4", real=True)

    on_constraint = {q3: phi3, q4: phi4}
    J = sp.Matrix([[1, 0], [0, 1], [0, phi3.diff(q2)], [0, phi4.diff(q2)]])
    psidot = J * sp.Matrix([qd1, qd2])
    D_psi = D.subs(on_constraint)
    Dbar = J.T * D_psi * J
    dd11 = sp.diff(Dbar[0, 0], q2)
    # qdd = J qbar'' + (0, 0, phi3'' qd2^2, phi4'' qd2^2) along the constraint
    curvature = sp.Matrix([0, 0, phi3.diff(q2, 2) * qd2 ** 2, phi4.diff(q2, 2) * qd2 ** 2])
    h_psi = h.subs(on_constraint).subs({qd3: psidot[2], qd4: psidot[3]}, simultaneous=True)
    hbar = J.T * (h_psi + D_psi * curvature)
    # s = xi3 = -G1 (NOTES item 3), as a function of (q1, q2) through Psi
    s = -G[0].subs(on_constraint)
    ds1, ds2 = sp.diff(s, q1), sp.diff(s, q2)
    hess = (sp.diff(ds1, q1) * qd1 ** 2 + 2 * sp.diff(ds1, q2) * qd1 * qd2 + sp.diff(ds2, q2) * qd2 ** 2)

    # phi'' first: the derivative objects contain phi itself
    to_symbols = {phi3.diff(q2, 2): ddf3, phi4.diff(q2, 2): ddf4, phi3.diff(q2): df3, phi4.diff(q2): df4,
                  phi3: f3, phi4: f4}
    exprs = (Dbar[0, 0], Dbar[0, 1], Dbar[1, 1], dd11, hbar[0], hbar[1], s, ds1, ds2, hess)
    out = []
    for e in exprs:
        e = e.xreplace(to_symbols)
        if e.has(sp.Derivative) or e.has(sp.Function("phi3")) or e.has(sp.Function("phi4")):
            raise RuntimeError(f"unreplaced constraint function in {e}")
        out.append(e)
    return (q1, q2, qd1, qd2, f3, df3, ddf3, f4, df4, ddf4), tuple(out)


# ---------------------------------------------------------------- arrangement
def _by_trig(expr: sp.Expr, params: set[sp.Symbol]) -> sp.Expr:
    """Sum over products of sines and cosines, each with a factored parameter coefficient."""
    expr = sp.expand(expr)
    gens = sorted(expr.atoms(sp.sin, sp.cos) | (expr.free_symbols - params), key=sp.default_sort_key)
    if not gens:
        return sp.factor(expr)
    poly = sp.Poly(expr, *gens)
    return sp.Add(*[sp.factor(c) * sp.Mul(*[g ** k for g, k in zip(gens, mono)]) for mono, c in poly.terms()])


def _arrange(expr: sp.Expr, outer: Sequence[sp.Symbol], params: set[sp.Symbol]) -> sp.Expr:
    """Polynomial in the velocities (``outer``) with coefficients grouped by :func:`_by_trig`.

    Grouping before :func:`sympy.cse` lets it share the parameter products and
    roughly halves the operation count of h and of the embedded terms, which
    matters most when the code runs on jets.
    """
    expr = sp.expand(expr)
    gens = [g for g in outer if expr.has(g)]
    if not gens:
        return _by_trig(expr, params)
    poly = sp.Poly(expr, *gens)
    return sp.Add(*[_by_trig(c, params) * sp.Mul(*[g ** k for g, k in zip(gens, mono)])
                    for mono, c in poly.terms()])


# ------------------------------------------------------------------------ printing
class _ProductPrinter(StrPrinter):
    """Python source with integer powers written out as products.

    Jets support ``*`` and ``/`` but should not rely on ``**``, and ``x*x`` is
    also faster than ``x**2`` on floats.  A power is always parenthesized so
    that it stays one factor inside a quotient (``a/(x*x)``, not ``a/x*x``).
    """

    def _print_Pow(self, expr: sp.Pow, rational: bool = False) -> str:
        base, exponent = expr.as_base_exp()
        if not exponent.is_Integer:
            raise ValueError(f"non-integer power in generated code: {expr}")
        n = int(exponent)
        if n < 0:
            return "1/" + self._print(sp.Pow(base, -n, evaluate=False))
        factor = self.parenthesize(base, PRECEDENCE["Mul"], strict=True)
        return factor if n == 1 else "(" + "*".join([factor] * n) + ")"

    def _print_Rational(self, expr: sp.Rational) -> str:
        return f"({expr.p}/{expr.q})"

    def _print_Function(self, expr: sp.Function) -> str:
        name = expr.func.__name__
        if name not in ("sin", "cos"):
            raise ValueError(f"unexpected function in generated code: {expr}")
        return f"{name}({self._print(expr.args[0])})"


def _function_source(name: str, args: Sequence[str], doc: str, exprs: Sequence[sp.Expr],
                     params: Sequence[sp.Symbol]) -> str:
    """One generated function: unpack ``p``, the CSE temporaries, the returned tuple."""
    printer = _ProductPrinter()
    temps, reduced = sp.cse(list(exprs), symbols=sp.numbered_symbols("x"), order="canonical")
    signature = ", ".join(["p", *args, "sin=math.sin", "cos=math.cos"])
    lines = [f"def {name}({signature}):", f'    """{doc}"""']
    used = set().union(*(e.free_symbols for e in exprs))
    names = [str(s) if s in used else "_" for s in params]
    lines.append(f"    {', '.join(names)} = p")
    for sym, value in temps:
        lines.append(f"    {sym} = {printer.doprint(value)}")
    lines.append("    return (")
    lines.extend(f"        {printer.doprint(e)}," for e in reduced)
    lines.append("    )")
    return "\n".join(lines)


_HEADER = '''"""4-link biped model, section 2.1.2: GENERATED CODE, DO NOT EDIT.

Generated by :mod:`walkctl.robots.four_link_codegen` (sympy, CSE) from the
energies (2.25)-(2.26).  Regenerate with::

    python -m walkctl.robots.four_link_codegen

Every function takes the flat parameter tuple ``p`` (order :data:`PARAMETER_NAMES`,
see :attr:`walkctl.robots.four_link.FourLinkParameters.p`), the joint angles in
the order of (2.26) -- q1 pivot, q2 hip, q3 stance knee, q4 swing knee -- and
``sin``/``cos`` as arguments, and returns a tuple of scalars.  Only ``+ - * /``
and those two functions are used, so the same code runs on floats and on
:class:`walkctl.trajectories.jets.Jet` (pass ``jets.sin``, ``jets.cos``).
"""

import math

'''


def generate_source() -> str:
    """The full text of :mod:`walkctl.robots._four_link_generated`."""
    model = derive()
    q = [str(x) for x in model.q]
    qd = [str(x) for x in model.qd]
    params = set(model.params)
    _, _, qd1, qd2, _, df3, ddf3, _, df4, ddf4 = model.embedded_args

    def arrange(exprs: Sequence[sp.Expr], outer: Sequence[sp.Symbol] = ()) -> list[sp.Expr]:
        return [_arrange(e, outer, params) for e in exprs]

    upper = arrange([model.D[i, j] for i in range(4) for j in range(i, 4)])
    h = arrange(model.h, model.qd)
    embedded = arrange(model.embedded, (qd1, qd2, df3, df4, ddf3, ddf4))
    blocks = [
        _function_source(
            "mass_matrix_terms", q,
            "Upper triangle of D(q), row-major: (d00, d01, d02, d03, d11, d12, d13, d22, d23, d33).",
            upper, model.params),
        _function_source(
            "bias_terms", q + qd,
            "h = C(q, qd) qd + G(q), 4 entries.",
            h, model.params),
        _function_source(
            "dynamics_terms", q + qd,
            "mass_matrix_terms followed by bias_terms (14 entries), sharing subexpressions.",
            upper + h, model.params),
        _function_source(
            "coriolis_terms", q + qd,
            "C(q, qd) from the Christoffel symbols of D, row-major, 16 entries.",
            arrange(model.C, model.qd), model.params),
        _function_source(
            "gravity_terms", q,
            "G(q) = dV/dq of the potential (2.26), 4 entries.",
            arrange(model.G), model.params),
        _function_source(
            "embedded_terms", [str(x) for x in model.embedded_args],
            "Embedded generalized Acrobot, section 3.2: (d11, d12, d22, dd11, h1, h2, s, ds1, ds2, hess).\n\n"
            "    f3, df3, ddf3 (f4, df4, ddf4) are phi3 (phi4) and its first two derivatives at q2.\n"
            "    Dbar = J^T D J, dd11 = d(dbar11)/dq2 along the constraint, hbar = J^T (C qd + G + D qdd_curv),\n"
            "    s = -G1, ds = ds/dqbar and hess = qbar_dot^T d2s/dqbar2 qbar_dot, all total in q2.\n    ",
            embedded, model.params),
    ]
    names = ", ".join(f'"{n}"' for n in PARAMETER_NAMES)
    return _HEADER + f"PARAMETER_NAMES = ({names})\n\n\n" + "\n\n\n".join(blocks) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    """Write the generated module next to this file (or to ``argv[0]``)."""
    args = list(sys.argv[1:] if argv is None else argv)
    path = Path(args[0]) if args else GENERATED_PATH
    start = time.perf_counter()
    source = generate_source()
    path.write_text(source)
    print(f"wrote {path} ({len(source.splitlines())} lines) in {time.perf_counter() - start:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
