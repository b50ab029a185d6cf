"""Truncated Taylor series ("jets") for derivatives through the reference model.

A :class:`Jet` holds the Taylor coefficients ``c[k] = f^(k)(t0) / k!`` of a
scalar function of time up to a fixed order.  Arithmetic, ``sin`` and ``cos``
follow the standard recurrences of Taylor-mode automatic differentiation, so a
function evaluated on jets gives its exact time derivatives (to rounding).
:func:`ode_jet` grows the jet of an ODE solution order by order (the Taylor
method), which is how the reference step's derivatives are obtained without
any finite difference.
"""

from __future__ import annotations

import math
from typing import Any, Callable, Sequence, TypeVar, Union

import numpy as np


class Jet:
    """Taylor coefficients ``c`` (length ``order + 1``) of a scalar function at one time.

    ``c`` may also have trailing axes, ``(order + 1, N)``: N jets at once (N times), with the same
    arithmetic element by element, which is how a reference step's derivatives are taken on a whole
    time grid in one pass (:func:`walkctl.trajectories.derivatives.mu_derivatives`).
    """

    __slots__ = ("c",)
    #: numpy defers to the jet's operators (``array * jet`` is a jet, not an object array)
    __array_ufunc__ = None

    def __init__(self, coefficients: Sequence[float] | np.ndarray):
        self.c = np.asarray(coefficients, dtype=float)

    @classmethod
    def constant(cls, value: float | np.ndarray, order: int) -> "Jet":
        v = np.asarray(value, dtype=float)
        c = np.zeros((order + 1,) + v.shape)
        c[0] = v
        return cls(c)

    @classmethod
    def variable(cls, t0: float | np.ndarray, order: int) -> "Jet":
        """The jet of t itself at t0."""
        c = np.zeros((order + 1,) + np.shape(t0))
        c[0] = t0
        if order >= 1:
            c[1] = 1.0
        return cls(c)

    @property
    def order(self) -> int:
        return len(self.c) - 1

    def _per_order(self, v: np.ndarray) -> np.ndarray:
        """``v`` (one value per order) shaped to multiply ``c``."""
        return v.reshape((-1,) + (1,) * (self.c.ndim - 1))

    def derivatives(self) -> np.ndarray:
        """f(t0), f'(t0), ..., f^(order)(t0) (along the first axis)."""
        return self.c * self._per_order(np.array([float(math.factorial(k)) for k in range(len(self.c))]))

    def derivative(self) -> "Jet":
        """The jet of f', one order shorter."""
        return Jet(self.c[1:] * self._per_order(np.arange(1.0, len(self.c))))

    def integral(self, value: float | np.ndarray) -> "Jet":
        """The jet of the primitive with f(t0) = value, one order longer."""
        first = np.broadcast_to(np.asarray(value, dtype=float), (1,) + self.c.shape[1:])
        return Jet(np.concatenate((first, self.c / self._per_order(np.arange(1.0, len(self.c) + 1)))))

    def truncate(self, order: int) -> "Jet":
        return Jet(self.c[: order + 1])

    # ------------------------------------------------------------ arithmetic
    def _match(self, other: "Jet | float | np.ndarray") -> tuple[np.ndarray, np.ndarray]:
        """Both coefficient arrays, cut to the shorter order and with trailing axes that broadcast."""
        o = other if isinstance(other, Jet) else Jet.constant(other, self.order)
        n = min(len(self.c), len(o.c))
        a, b = self.c[:n], o.c[:n]
        if a.ndim < b.ndim:
            a = a.reshape(a.shape + (1,) * (b.ndim - a.ndim))
        elif b.ndim < a.ndim:
            b = b.reshape(b.shape + (1,) * (a.ndim - b.ndim))
        return a, b

    def __add__(self, other: "Jet | float | np.ndarray") -> "Jet":
        a, b = self._match(other)
        return Jet(a + b)

    __radd__ = __add__

    def __sub__(self, other: "Jet | float | np.ndarray") -> "Jet":
        a, b = self._match(other)
        return Jet(a - b)

    def __rsub__(self, other: "Jet | float | np.ndarray") -> "Jet":
        a, b = self._match(other)
        return Jet(b - a)

    def __neg__(self) -> "Jet":
        return Jet(-self.c)

    def __mul__(self, other: "Jet | float | np.ndarray") -> "Jet":
        if not isinstance(other, Jet) and np.ndim(other) == 0:
            return Jet(self.c * float(other))
        a, b = self._match(other)
        if a.ndim == 1:
            return Jet(np.convolve(a, b)[: len(a)])
        out = np.empty(np.broadcast_shapes(a.shape, b.shape))
        for k in range(len(a)):  # the Cauchy product, order by order (the convolution of every jet at once)
            acc = a[0] * b[k]
            for j in range(1, k + 1):
                acc = acc + a[j] * b[k - j]
            out[k] = acc
        return Jet(out)

    __rmul__ = __mul__

    def __truediv__(self, other: "Jet | float | np.ndarray") -> "Jet":
        if not isinstance(other, Jet) and np.ndim(other) == 0:
            return Jet(self.c / float(other))
        a, b = self._match(other)
        if a.ndim == 1:
            al, bl = a.tolist(), b.tolist()
            q: list[float] = []
            for k in range(len(al)):
                q.append((al[k] - sum(q[j] * bl[k - j] for j in range(k))) / bl[0])
            return Jet(np.array(q))
        out = np.empty(np.broadcast_shapes(a.shape, b.shape))
        for k in range(len(a)):
            acc = a[k]
            for j in range(k):
                acc = acc - out[j] * b[k - j]
            out[k] = acc / b[0]
        return Jet(out)

    def __rtruediv__(self, other: float | np.ndarray) -> "Jet":
        return Jet.constant(other, self.order) / self

    def __pow__(self, p: int) -> "Jet":
        if not isinstance(p, int) or p < 0:
            raise ValueError("Jet ** p needs a non-negative integer p")
        out = Jet.constant(1.0, self.order)
        for _ in range(p):
            out = out * self
        return out


#: a value the laws are written once for: a float, or a Taylor jet of it (the Jet-based oracles and the
#: references' derivatives run the very same formula on jets; pass the jet ``sin``/``cos``)
Real = Union[float, Jet]
#: one :data:`Real` kind through a law: floats in, floats out; jets in, jets out
RealT = TypeVar("RealT", float, Jet)
#: ``sin`` or ``cos`` for a :data:`Real` (``math.sin`` for floats, :func:`sin` for jets): loose on purpose,
#: ``math.sin`` takes any ``SupportsFloat`` and a jet is not one, so no one callable type covers both
Trig = Callable[[Any], Any]


def select(mask: np.ndarray, a: Any, b: Any) -> Any:
    """``a`` where ``mask``, else ``b``, element by element: floats, arrays or jets of many times."""
    if not isinstance(a, Jet) and not isinstance(b, Jet):
        return np.where(mask, a, b)
    order = (a if isinstance(a, Jet) else b).order
    ja = a if isinstance(a, Jet) else Jet.constant(a, order)
    jb = b if isinstance(b, Jet) else Jet.constant(b, order)
    ca, cb = ja._match(jb)
    return Jet(np.where(np.asarray(mask)[None], ca, cb))


def sincos(x: Jet | float) -> tuple[Jet | float, Jet | float]:
    """sin and cos of a jet by the coupled recurrences s' = c x', c' = -s x'."""
    if not isinstance(x, Jet):
        if np.ndim(x) == 0:
            return math.sin(x), math.cos(x)
        return np.sin(x), np.cos(x)
    if x.c.ndim == 1:
        xc = x.c.tolist()
        n = len(xc)
        s, c = [math.sin(xc[0])], [math.cos(xc[0])]
        for m in range(1, n):
            s.append(sum(j * xc[j] * c[m - j] for j in range(1, m + 1)) / m)
            c.append(-sum(j * xc[j] * s[m - j] for j in range(1, m + 1)) / m)
        return Jet(np.array(s)), Jet(np.array(c))
    xa = x.c
    sa, ca = np.empty_like(xa), np.empty_like(xa)
    sa[0], ca[0] = np.sin(xa[0]), np.cos(xa[0])
    for m in range(1, len(xa)):
        ss = 1.0 * xa[1] * ca[m - 1]
        cc = 1.0 * xa[1] * sa[m - 1]
        for j in range(2, m + 1):
            ss = ss + j * xa[j] * ca[m - j]
            cc = cc + j * xa[j] * sa[m - j]
        sa[m], ca[m] = ss / m, -cc / m
    return Jet(sa), Jet(ca)


def sin(x: Jet | float) -> Jet | float:
    return sincos(x)[0]


def cos(x: Jet | float) -> Jet | float:
    return sincos(x)[1]


def ode_jet(
    rhs: Callable[[Jet, list[Jet]], list[Jet]], t0: float | np.ndarray, x0: Sequence[float | np.ndarray], order: int
) -> list[Jet]:
    """Taylor coefficients of the solution of x' = rhs(t, x) through x(t0) = x0, up to ``order``.

    ``t0`` and the entries of ``x0`` may be arrays: the jets of many initial points at once.

    ``rhs`` must be written with jet arithmetic (``+ - * /``, :func:`sin`, :func:`cos`).
    Each pass evaluates rhs on the jets known so far and gains one order.
    """
    xs = [Jet(np.asarray(v, dtype=float)[None]) for v in x0]
    for k in range(order):
        t = Jet.variable(t0, k)
        f = rhs(t, [x.truncate(k) if x.order > k else x for x in xs])
        xs = [Jet(np.concatenate((x.c[: k + 1], np.broadcast_to(fi.c[k:k + 1] / (k + 1), (1,) + x.c.shape[1:]))))
              for x, fi in zip(xs, f)]
    return xs
