"""The symbolic derivation and the printing of :mod:`.biped_codegen`: the part that needs sympy.

Imported only when a structure's generated modules are not in the cache yet (sympy's import alone takes
about half a second; a model found in the cache runs without it).  See :mod:`.biped_codegen` for what is
derived and how it is printed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import sympy as sp
from sympy.printing.precedence import PRECEDENCE
from sympy.printing.str import StrPrinter
from sympy.simplify.fu import TR8

from ..numerics.cache import fingerprint
from ..numerics.kernel_data import Argument, signature_block
from .biped_format import GENERATOR_VERSION
from .biped_table import BipedTopology


@dataclass(frozen=True)
class BipedSymbolic:
    """The sympy model of one topology (see the module docstring)."""

    params: tuple[sp.Symbol, ...]
    q: tuple[sp.Symbol, ...]
    qd: tuple[sp.Symbol, ...]
    D: sp.Matrix
    C: sp.Matrix
    G: sp.Matrix
    h: sp.Matrix
    points: tuple[sp.Matrix, ...]
    com_coupling: sp.Matrix  # (n, 2): sum of m dr/dq over all masses
    swing_foot_jacobian: sp.Matrix  # (2, n)
    hip_jacobian: sp.Matrix  # (2, n)
    embedded_args: tuple[sp.Symbol, ...]
    embedded: tuple[sp.Expr, ...]
    d11_curvature: sp.Expr


def parameter_names(topo: BipedTopology) -> tuple[str, ...]:
    """Order of the flat parameter tuple: (m, l, c, I) per segment, the point masses, g."""
    names = [f"{p}{k}" for k in range(topo.n) for p in ("m", "l", "c", "I")]
    names += [f"mp{j}" for j in range(len(topo.point_masses))]
    return tuple(names) + ("g",)


def _simplify_trig(expr: sp.Expr) -> sp.Expr:
    # products sin(a) sin(b), cos(a) cos(b) -> cos(a - b) etc.; the cos(a + b) parts cancel, leaving D
    # in the relative angles only
    return sp.expand(TR8(sp.expand(expr)))


def derive(topo: BipedTopology) -> BipedSymbolic:
    """Derive the symbolic model of ``topo``'s structure."""
    n = topo.n
    params = sp.symbols(" ".join(parameter_names(topo)), real=True)
    seg = [params[4 * k: 4 * k + 4] for k in range(n)]
    pm = params[4 * n: 4 * n + len(topo.point_masses)]
    g = params[-1]
    q = sp.symbols(f"q1:{n + 1}", real=True)
    qd = sp.symbols(f"qd1:{n + 1}", real=True)
    Q = sp.Matrix(q)
    angles = [sum(int(a) * x for a, x in zip(row, q)) for row in topo.angle_map]
    prox: list[sp.Matrix] = []
    tip: list[sp.Matrix] = []
    coms: list[sp.Matrix] = []
    for k, s in enumerate(topo.segments):
        base = sp.zeros(2, 1) if s.parent < 0 else tip[s.parent]
        e = sp.Matrix([sp.sin(angles[k]), sp.cos(angles[k])])
        prox.append(base)
        tip.append(base + seg[k][1] * e)
        coms.append(base + seg[k][2] * e)
    points = tuple(tip[k] if at_tip else prox[k] for _, k, at_tip in topo.points)
    masses = [(seg[k][0], coms[k]) for k in range(n)] + [(pm[j], points[pt]) for j, (pt, _) in
                                                         enumerate(topo.point_masses)]
    D = sp.zeros(n, n)
    coupling = sp.zeros(n, 2)
    for m, r in masses:
        J = r.jacobian(Q)
        D += m * J.T * J
        coupling += m * J.T
    for k in range(n):
        A = sp.Matrix([[sp.diff(angles[k], x) for x in q]])
        D += seg[k][3] * A.T * A
    D = D.applyfunc(_simplify_trig)
    V = g * sum(m * r[1] for m, r in masses)
    G = sp.Matrix([sp.expand(sp.diff(V, x)) for x in q])
    dD = [D.diff(x) for x in q]
    C = sp.zeros(n, n)
    for k in range(n):
        for j in range(n):
            C[k, j] = sp.expand(sum((dD[i][k, j] + dD[j][k, i] - dD[k][i, j]) * qd[i] for i in range(n)) / 2)
    h = (C * sp.Matrix(qd)).applyfunc(sp.expand) + G
    swing = points[[p[0] for p in topo.points].index("swing_foot")]
    hip_point = tip[topo.stance_path[-1]]
    args, embedded = _derive_embedded(q, qd, D, h, G)
    return BipedSymbolic(params=params, q=q, qd=qd, D=D, C=C, G=G, h=h, points=points,
                         com_coupling=coupling.applyfunc(sp.expand), swing_foot_jacobian=swing.jacobian(Q),
                         hip_jacobian=hip_point.jacobian(Q), embedded_args=args, embedded=embedded[:10],
                         d11_curvature=embedded[10])


def _derive_embedded(q: Sequence[sp.Symbol], qd: Sequence[sp.Symbol], D: sp.Matrix, h: sp.Matrix,
                     G: sp.Matrix) -> tuple[tuple[sp.Symbol, ...], tuple[sp.Expr, ...]]:
    """Terms of the generalized Acrobot with q_k = phi_k(q2) for every k >= 3, section 3.2."""
    n = len(q)
    q1, q2 = q[0], q[1]
    qd1, qd2 = qd[0], qd[1]
    ks = range(2, n)
    phis = [sp.Function(f"phi{k + 1}")(q2) for k in ks]
    f = sp.symbols(" ".join(f"f{k + 1}" for k in ks), real=True) if n > 2 else ()
    df = sp.symbols(" ".join(f"df{k + 1}" for k in ks), real=True) if n > 2 else ()
    ddf = sp.symbols(" ".join(f"ddf{k + 1}" for k in ks), real=True) if n > 2 else ()
    f, df, ddf = (tuple(x) if isinstance(x, (tuple, list)) else (x,) for x in (f, df, ddf))
    on_constraint = {q[k]: phi for k, phi in zip(ks, phis)}
    J = sp.zeros(n, 2)
    J[0, 0] = J[1, 1] = 1
    for k, phi in zip(ks, phis):
        J[k, 1] = phi.diff(q2)
    psidot = J * sp.Matrix([qd1, qd2])
    D_psi = D.subs(on_constraint)
    Dbar = J.T * D_psi * J
    dd11 = sp.diff(Dbar[0, 0], q2)
    curvature = sp.zeros(n, 1)
    for k, phi in zip(ks, phis):
        curvature[k] = phi.diff(q2, 2) * qd2 ** 2
    h_psi = h.subs(on_constraint).subs({qd[k]: psidot[k] for k in ks}, simultaneous=True)
    hbar = J.T * (h_psi + D_psi * curvature)
    s = -G[0].subs(on_constraint)
    ds1, ds2 = sp.diff(s, q1), sp.diff(s, q2)
    hess = sp.diff(ds1, q1) * qd1 ** 2 + 2 * sp.diff(ds1, q2) * qd1 * qd2 + sp.diff(ds2, q2) * qd2 ** 2
    to_symbols: dict[sp.Expr, sp.Expr] = {}
    for phi, second in zip(phis, ddf):  # phi'' first: the derivative objects contain phi itself
        to_symbols[phi.diff(q2, 2)] = second
    for phi, first in zip(phis, df):
        to_symbols[phi.diff(q2)] = first
    for phi, value in zip(phis, f):
        to_symbols[phi] = value
    out = []
    # the last one, d^2 dbar11 / dq2^2 along the constraint, is the approximate design's (5.5.1) curvature
    for e in (Dbar[0, 0], Dbar[0, 1], Dbar[1, 1], dd11, hbar[0], hbar[1], s, ds1, ds2, hess, sp.diff(dd11, q2)):
        e = e.xreplace(to_symbols)
        if e.has(sp.Derivative) or any(e.has(type(phi)) for phi in phis):
            raise RuntimeError(f"unreplaced constraint function in {e}")  # pragma: no cover
        out.append(e)
    args = (q1, q2, qd1, qd2) + tuple(x for triple in zip(f, df, ddf) for x in triple)
    return args, tuple(out)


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
    """Polynomial in ``outer`` (the velocities, constraint slopes) with coefficients grouped by trig products.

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
    """Python source with integer powers written out as products (jets have no ``**``; ``x*x`` is faster)."""

    def _print_Pow(self, expr: sp.Pow, rational: bool = False) -> str:
        base, exponent = expr.as_base_exp()
        if not exponent.is_Integer:
            raise ValueError(f"non-integer power in generated code: {expr}")  # pragma: no cover
        n = int(exponent)
        if n < 0:
            return "1/" + self._print(sp.Pow(base, -n, evaluate=False))
        factor = self.parenthesize(base, PRECEDENCE["Mul"], strict=True)
        return factor if n == 1 else "(" + "*".join([factor] * n) + ")"

    def _print_Rational(self, expr: sp.Rational) -> str:
        return f"({expr.p}.0/{expr.q}.0)"

    def _print_Integer(self, expr: sp.Integer) -> str:
        return f"{int(expr)}.0"  # floats only: numba types a tuple with an int in it heterogeneously

    def _print_Function(self, expr: sp.Function) -> str:
        name = expr.func.__name__
        if name not in ("sin", "cos"):
            raise ValueError(f"unexpected function in generated code: {expr}")  # pragma: no cover
        return f"{name}({self._print(expr.args[0])})"


@dataclass(frozen=True)
class _Body:
    """One generated function body: the CSE temporaries and the returned expressions, printed."""

    used_params: tuple[str, ...]
    lines: tuple[str, ...]
    results: tuple[str, ...]


def _body(exprs: Sequence[sp.Expr], params: Sequence[sp.Symbol], prefix: str = "x") -> _Body:
    printer = _ProductPrinter()
    temps, reduced = sp.cse(list(exprs), symbols=sp.numbered_symbols(prefix), order="canonical")
    used = set().union(*(e.free_symbols for e in exprs)) if exprs else set()
    lines = tuple(f"{sym} = {printer.doprint(value)}" for sym, value in temps)
    return _Body(tuple(str(s) for s in params if s in used), lines, tuple(printer.doprint(e) for e in reduced))


def _emit(name: str, args: Sequence[str], doc: str, body: _Body, params: Sequence[sp.Symbol], kernel: bool,
          extra: Sequence[str] = (), returns: Sequence[str] | None = None) -> str:
    """The text of one function in the Python module (``kernel=False``) or the numba module."""
    names = [str(s) for s in params]
    if kernel:
        lines = ["@njit(cache=True)", f"def {name}({', '.join(['p', *args])}):", f'    """{doc}"""']
        lines += [f"    {nm} = p[{i}]" for i, nm in enumerate(names) if nm in body.used_params]
    else:
        lines = [f"def {name}({', '.join(['p', *args, 'sin=math.sin', 'cos=math.cos'])}):", f'    """{doc}"""']
        unpack = [nm if nm in body.used_params else "_" for nm in names]
        lines.append(f"    {', '.join(unpack)} = p")
    lines += [f"    {ln}" for ln in body.lines]
    lines += [f"    {ln}" for ln in extra]
    out = returns if returns is not None else body.results
    lines.append("    return (" + ", ".join(out) + ("," if len(out) == 1 else "") + ")")
    return "\n".join(lines)


def _cholesky_solve(n: int, d: Sequence[str], b: Sequence[str]) -> tuple[list[str], list[str]]:
    """Unrolled Cholesky solve of D x = b for symmetric positive definite D (upper triangle ``d``)."""
    idx = {}
    k = 0
    for i in range(n):
        for j in range(i, n):
            idx[(i, j)] = idx[(j, i)] = d[k]
            k += 1
    lines = []
    for j in range(n):
        s = " - ".join([idx[(j, j)]] + [f"L{j}_{m}*L{j}_{m}" for m in range(j)])
        lines.append(f"L{j}_{j} = sqrt({s})")
        for i in range(j + 1, n):
            s = " - ".join([idx[(i, j)]] + [f"L{i}_{m}*L{j}_{m}" for m in range(j)])
            lines.append(f"L{i}_{j} = ({s})/L{j}_{j}")
    for i in range(n):
        s = " - ".join([f"({b[i]})"] + [f"L{i}_{m}*y{m}" for m in range(i)])
        lines.append(f"y{i} = ({s})/L{i}_{i}")
    for i in reversed(range(n)):
        s = " - ".join([f"y{i}"] + [f"L{m}_{i}*a{m}" for m in range(i + 1, n)])
        lines.append(f"a{i} = ({s})/L{i}_{i}")
    return lines, [f"a{i}" for i in range(n)]


_HEADER = '''"""Planar biped model: GENERATED CODE, DO NOT EDIT.

Generated by walkctl.robots.biped_codegen (sympy, CSE), generator version {version},
for the structure {key}.  {what}
"""

'''


def generate_sources(topo: BipedTopology) -> tuple[str, str]:
    """The text of the Python module and of the numba kernel module for ``topo``'s structure."""
    model = derive(topo)
    n = topo.n
    q = [str(x) for x in model.q]
    qd = [str(x) for x in model.qd]
    params = set(model.params)
    emb = model.embedded_args
    outer_emb = [x for x in emb[2:] if not str(x).startswith("f")]  # velocities and constraint slopes

    def arrange(exprs: Sequence[sp.Expr], outer: Sequence[sp.Symbol] = ()) -> list[sp.Expr]:
        return [_arrange(e, outer, params) for e in exprs]

    upper = arrange([model.D[i, j] for i in range(n) for j in range(i, n)])
    h = arrange(model.h, model.qd)
    G = arrange(model.G)
    C = arrange(model.C, model.qd)
    pts = [sp.expand(c) for p in model.points for c in p]
    coupling = [model.com_coupling[i, a] for i in range(n) for a in range(2)]
    jac = [sp.expand(model.swing_foot_jacobian[a, i]) for a in range(2) for i in range(n)]
    hipj = [sp.expand(model.hip_jacobian[a, i]) for a in range(2) for i in range(n)]
    swing_idx = [p[0] for p in topo.points].index("swing_foot")
    hip_point = _hip_point(topo, model)
    guard = [sp.expand(model.points[swing_idx][0]), sp.expand(model.points[swing_idx][1]),
             sp.expand(hip_point[0]), sp.expand(hip_point[1])]
    embedded = arrange(model.embedded, outer_emb)
    dyn = _body(upper + h, model.params)
    forces = [f"f{i}" for i in range(n)]
    chol, acc = _cholesky_solve(n, dyn.results[: len(upper)], [f"f{i} - ({e})" for i, e in
                                                                enumerate(dyn.results[len(upper):])])
    funcs = [
        ("dynamics_terms", q + qd, f"Upper triangle of D(q), row-major ({len(upper)}), then h = C qd + G ({n}).",
         dyn, (), None),
        ("mass_matrix_terms", q, "Upper triangle of D(q), row-major.", _body(upper, model.params), (), None),
        ("bias_terms", q + qd, "h = C(q, qd) qd + G(q).", _body(h, model.params), (), None),
        ("gravity_terms", q, "G(q) = dV/dq.", _body(G, model.params), (), None),
        ("coriolis_terms", q + qd, "C(q, qd) from the Christoffel symbols of D, row-major.",
         _body(C, model.params), (), None),
        ("acceleration", q + qd + forces, "qdd solving D qdd = f - h (f: generalized forces B tau), by Cholesky.",
         dyn, chol, acc),
        ("point_terms", q, f"(x, y) of the named points {[p[0] for p in topo.points]}, flattened.",
         _body(pts, model.params), (), None),
        ("guard_terms", q, "Swing foot (x, y) and hip (x, y), stance foot at the origin.",
         _body(guard, model.params), (), None),
        ("impact_terms", q, f"Upper triangle of D, the centre-of-mass coupling sum(m dr/dq) ({n} x 2, row-major) "
         f"and the swing-foot Jacobian E2 (2 x {n}, row-major).",
         _body(upper + coupling + jac, model.params), (), None),
        ("hip_jacobian_terms", q, f"d(hip position)/dq, 2 x {n}, row-major.", _body(hipj, model.params), (), None),
        ("embedded_terms", [str(x) for x in emb], "Embedded generalized Acrobot, section 3.2: (d11, d12, d22, "
         "dd11, h1, h2, s, ds1, ds2, hess); f_k, df_k, ddf_k are phi_k and its first two derivatives at q2.",
         _body(embedded, model.params), (), None),
        ("d11_curvature", [str(x) for x in emb], "d^2 dbar11 / dq2^2 along the constraints.",
         _body([_arrange(model.d11_curvature, outer_emb, params)], model.params), (), None),
    ]
    key = fingerprint(topo.structure())
    names = ", ".join(f'"{x}"' for x in parameter_names(topo))
    py = [_HEADER.format(version=GENERATOR_VERSION, key=key, what="Functions take sin and cos as arguments, so "
                         "they run on floats and on walkctl.numerics.jets.Jet alike."),
          "import math\nfrom math import sqrt\n\n", f"PARAMETER_NAMES = ({names})\n"]
    nb = [_HEADER.format(version=GENERATOR_VERSION, key=key, what="numba kernels of the compiled engine; "
                         "p is a float64 array."),
          "from math import cos, sin, sqrt\n\nfrom numba import njit\n"]
    for name, args, doc, body, extra, returns in funcs:
        py.append("\n\n\n" + _emit(name, args, doc, body, model.params, False, extra, returns))
        nb.append("\n\n\n" + _emit(name, args, doc, body, model.params, True, extra, returns))
    nb.append("\n\n\n" + _engine_entry_points(topo))
    return "".join(py) + "\n", "".join(nb) + "\n"


def _arg(name: str, shape: str, units: str, doc: str) -> Argument:
    return Argument(name, shape, units, doc)


#: the arguments of the generated entry points (:mod:`walkctl.numerics.kernel_types`), for their docstrings
_P = _arg("p", "(4 segments + point masses + 1,)", "SI", "the parameters: (m, l, c, I) per segment, the point "
          "masses, g (walkctl.robots.biped_codegen.parameter_names)")
ENTRY_ARGUMENTS = {
    "ACCEL": (_P, _arg("x", "(2 n + nz,)", "rad, rad/s", "the state (q, qd, then any observer state)"),
              _arg("f", "(n,)", "N m", "the generalized forces of the joints"),
              _arg("out", "(n,)", "rad/s^2", "qdd")),
    "GUARD": (_P, _arg("q", "(n,)", "rad", "the joint angles"),
              _arg("out", "(4,)", "m", "the swing foot's (x, y), then the hip's")),
    "DYN": (_P, _arg("q", "(n,)", "rad", "the joint angles"), _arg("qd", "(n,)", "rad/s", "the joint rates"),
            _arg("out", "(n (n + 1)/2 + n,)", "kg m^2, N m", "D's upper triangle row-major, then h = C qd + G")),
    "IMPACT": (_P, _arg("q", "(n,)", "rad", "the joint angles at the impact"),
               _arg("qd", "(n,)", "rad/s", "the joint rates just before it"),
               _arg("out", "(n + 4,)", "rad/s, m/s, N s", "qd_e+ (the joint rates and the stance foot's velocity "
                    "just after, before relabeling), then the impulse F_2 on the swing foot")),
    "PUSH": (_P, _arg("q", "(n,)", "rad", "the joint angles"),
             _arg("out", "(2 n,)", "rad/s per N s", "D^-1 J_hip^T row-major: the rate jump per unit hip "
                  "impulse (x, y)")),
    "GA": (_P, _arg("c", "(C,)", "-", "the model's constraints (walkctl.linearization.kernels.constraint_data)"),
           _arg("q1", "float", "rad", "the pivot angle"), _arg("q2", "float", "rad", "the hip angle"),
           _arg("qd1", "float", "rad/s", "the pivot rate"), _arg("qd2", "float", "rad/s", "the hip rate"),
           _arg("out", "(10 + 3 m_c + 1,)", "SI", "the 10 embedded terms, then phi, phi', phi'' of each of the m_c "
                "constrained joints, then d^2 d11/dq2^2")),
}


def _docstring(doc: str, arguments: tuple[Argument, ...]) -> list[str]:
    """The docstring lines of a generated entry point: its summary and its :func:`signature_block`."""
    body = [doc, "", *signature_block(arguments).splitlines()]
    return ['    """' + body[0], *[("    " + line).rstrip() for line in body[1:]], '    """']


def _engine_entry_points(topo: BipedTopology) -> str:
    """cfuncs of fixed signature for the compiled engine (:mod:`walkctl.numerics.kernel_types`)."""
    n = topo.n
    m = n - 2
    q = ", ".join(f"q[{i}]" for i in range(n))
    qd = ", ".join(f"qd[{i}]" for i in range(n))
    xq = ", ".join(f"x[{i}]" for i in range(n))
    xqd = ", ".join(f"x[{n + i}]" for i in range(n))
    fs = ", ".join(f"f[{i}]" for i in range(n))
    up = n * (n + 1) // 2
    cons = "".join(f", cv[{3 * k}], cv[{3 * k + 1}], cv[{3 * k + 2}]" for k in range(m))
    lines = [
        "# ---------------------------------------------------------------- engine entry points",
        "import numpy as np",
        "from numba import cfunc",
        "",
        "from walkctl.linearization.kernels import constraint_values",
        "from walkctl.numerics.kernels import solve_dense",
        "from walkctl.numerics.kernel_types import ACCEL, DYN, GA, GUARD, IMPACT, PUSH",
        "",
        "",
        "@cfunc(ACCEL, cache=True, _nrt=False)",
        "def k_accel(p, x, f, out):",
        *_docstring("qdd of the plant at x (q, qd, ...) under the generalized forces f (n,).", ENTRY_ARGUMENTS["ACCEL"]),
        f"    a = acceleration(p, {xq}, {xqd}, {fs})",
        f"    for i in range({n}):",
        "        out[i] = a[i]",
        "",
        "",
        "@cfunc(GUARD, cache=True, _nrt=False)",
        "def k_guard(p, q, out):",
        *_docstring("Swing foot (x, y) and hip (x, y).", ENTRY_ARGUMENTS["GUARD"]),
        f"    g = guard_terms(p, {q})",
        "    for i in range(4):",
        "        out[i] = g[i]",
        "",
        "",
        "@cfunc(DYN, cache=True, _nrt=False)",
        "def k_dyn(p, q, qd, out):",
        *_docstring("Upper triangle of D, then h.", ENTRY_ARGUMENTS["DYN"]),
        f"    d = dynamics_terms(p, {q}, {qd})",
        f"    for i in range({up + n}):",
        "        out[i] = d[i]",
        "",
        "",
        "@cfunc(IMPACT, cache=True)",
        "def k_impact(p, q, qd, out):",
        *_docstring("(2.36): qd_e+ (n + 2) then the impulse (2), with the extended model from impact_terms.", ENTRY_ARGUMENTS["IMPACT"]),
        f"    t = impact_terms(p, {q})",
        f"    n = {n}",
        "    mt = 0.0",
        f"    for j in range({len(topo.segments)}):",
        "        mt += p[4 * j]",
        f"    for j in range({len(topo.point_masses)}):",
        f"        mt += p[{4 * n} + j]",
        "    lhs = np.zeros((n + 4, n + 4))",
        "    k = 0",
        "    for i in range(n):",
        "        for j in range(i, n):",
        "            lhs[i, j] = t[k]",
        "            lhs[j, i] = t[k]",
        "            k += 1",
        "    for i in range(n):",
        f"        lhs[i, n] = t[{up} + 2 * i]",
        f"        lhs[i, n + 1] = t[{up} + 2 * i + 1]",
        f"        lhs[n, i] = t[{up} + 2 * i]",
        f"        lhs[n + 1, i] = t[{up} + 2 * i + 1]",
        "    lhs[n, n] = mt",
        "    lhs[n + 1, n + 1] = mt",
        "    for i in range(n):",
        f"        lhs[i, n + 2] = -t[{up + 2 * n} + i]",
        f"        lhs[i, n + 3] = -t[{up + 3 * n} + i]",
        f"        lhs[n + 2, i] = t[{up + 2 * n} + i]",
        f"        lhs[n + 3, i] = t[{up + 3 * n} + i]",
        "    lhs[n, n + 2] = -1.0",
        "    lhs[n + 1, n + 3] = -1.0",
        "    lhs[n + 2, n] = 1.0",
        "    lhs[n + 3, n + 1] = 1.0",
        "    rhs = np.zeros((n + 4, 1))",
        "    for i in range(n + 2):",
        "        acc = 0.0",
        "        for j in range(n):",
        "            acc += lhs[i, j] * qd[j]",
        "        rhs[i, 0] = acc",
        "    solve_dense(lhs, rhs)",
        "    for i in range(n + 4):",
        "        out[i] = rhs[i, 0]",
        "",
        "",
        "@cfunc(PUSH, cache=True)",
        "def k_push(p, q, out):",
        *_docstring("D^-1 J_hip^T, n x 2 row-major: the joint-rate jump per unit hip impulse.", ENTRY_ARGUMENTS["PUSH"]),
        f"    d = mass_matrix_terms(p, {q})",
        f"    jh = hip_jacobian_terms(p, {q})",
        f"    n = {n}",
        "    D = np.empty((n, n))",
        "    k = 0",
        "    for i in range(n):",
        "        for j in range(i, n):",
        "            D[i, j] = d[k]",
        "            D[j, i] = d[k]",
        "            k += 1",
        "    J = np.empty((n, 2))",
        "    for i in range(n):",
        "        J[i, 0] = jh[i]",
        "        J[i, 1] = jh[n + i]",
        "    solve_dense(D, J)",
        "    for i in range(n):",
        "        out[2 * i] = J[i, 0]",
        "        out[2 * i + 1] = J[i, 1]",
        "",
        "",
        "@cfunc(GA, cache=True, _nrt=False)",
        "def k_ga(p, c, q1, q2, qd1, qd2, out):",
        *_docstring("The generalized Acrobot at (q1, q2, qd1, qd2): embedded terms, constraint values, d11 curvature.", ENTRY_ARGUMENTS["GA"]),
        f"    cv = out[10:10 + {3 * m}]",
        "    constraint_values(c, q2, cv)",
        f"    e = embedded_terms(p, q1, q2, qd1, qd2{cons})",
        "    for i in range(10):",
        "        out[i] = e[i]",
        f"    out[{10 + 3 * m}] = d11_curvature(p, q1, q2, qd1, qd2{cons})[0]",
    ]
    return "\n".join(lines)


def _hip_point(topo: BipedTopology, model: BipedSymbolic) -> sp.Matrix:
    """The hip: the distal end of the last stance-leg segment, which is the proximal point of the hip segment."""
    hip_seg = next(i for i, s in enumerate(topo.segments) if s.coordinate == 1)
    j = next(j for j, p in enumerate(topo.points) if p[1] == hip_seg and not p[2])
    return model.points[j]
