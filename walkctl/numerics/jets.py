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
from typing import Callable, Sequence

import numpy as np


class Jet:
    """Taylor coefficients ``c`` (length ``order + 1``) of a scalar function at one time."""

    __slots__ = ("c",)

    def __init__(self, coefficients: Sequence[float] | np.ndarray):
        self.c = np.asarray(coefficients, dtype=float)

    @classmethod
    def constant(cls, value: float, order: int) -> "Jet":
        c = np.zeros(order + 1)
        c[0] = value
        return cls(c)

    @classmethod
    def variable(cls, t0: float, order: int) -> "Jet":
        """The jet of t itself at t0."""
        c = np.zeros(order + 1)
        c[0] = t0
        if order >= 1:
            c[1] = 1.0
        return cls(c)

    @property
    def order(self) -> int:
        return len(self.c) - 1

    def derivatives(self) -> np.ndarray:
        """f(t0), f'(t0), ..., f^(order)(t0)."""
        return self.c * np.array([math.factorial(k) for k in range(len(self.c))])

    def derivative(self) -> "Jet":
        """The jet of f', one order shorter."""
        k = np.arange(1, len(self.c))
        return Jet(self.c[1:] * k)

    def integral(self, value: float) -> "Jet":
        """The jet of the primitive with f(t0) = value, one order longer."""
        k = np.arange(1, len(self.c) + 1)
        return Jet(np.concatenate(([value], self.c / k)))

    def truncate(self, order: int) -> "Jet":
        return Jet(self.c[: order + 1])

    # ------------------------------------------------------------ arithmetic
    def _coerce(self, other: "Jet | float") -> "Jet":
        if isinstance(other, Jet):
            n = min(len(self.c), len(other.c))
            return other if len(other.c) == n else Jet(other.c[:n])
        return Jet.constant(float(other), self.order)

    def _match(self, other: "Jet | float") -> tuple[np.ndarray, np.ndarray]:
        o = self._coerce(other)
        n = min(len(self.c), len(o.c))
        return self.c[:n], o.c[:n]

    def __add__(self, other: "Jet | float") -> "Jet":
        a, b = self._match(other)
        return Jet(a + b)

    __radd__ = __add__

    def __sub__(self, other: "Jet | float") -> "Jet":
        a, b = self._match(other)
        return Jet(a - b)

    def __rsub__(self, other: "Jet | float") -> "Jet":
        a, b = self._match(other)
        return Jet(b - a)

    def __neg__(self) -> "Jet":
        return Jet(-self.c)

    def __mul__(self, other: "Jet | float") -> "Jet":
        if not isinstance(other, Jet):
            return Jet(self.c * float(other))
        a, b = self._match(other)
        return Jet(np.convolve(a, b)[: len(a)])

    __rmul__ = __mul__

    def __truediv__(self, other: "Jet | float") -> "Jet":
        if not isinstance(other, Jet):
            return Jet(self.c / float(other))
        a, b = self._match(other)
        al, bl = a.tolist(), b.tolist()
        q: list[float] = []
        for k in range(len(al)):
            q.append((al[k] - sum(q[j] * bl[k - j] for j in range(k))) / bl[0])
        return Jet(np.array(q))

    def __rtruediv__(self, other: float) -> "Jet":
        return Jet.constant(float(other), self.order) / self

    def __pow__(self, p: int) -> "Jet":
        if not isinstance(p, int) or p < 0:
            raise ValueError("Jet ** p needs a non-negative integer p")
        out = Jet.constant(1.0, self.order)
        for _ in range(p):
            out = out * self
        return out


def sincos(x: Jet | float) -> tuple[Jet | float, Jet | float]:
    """sin and cos of a jet by the coupled recurrences s' = c x', c' = -s x'."""
    if not isinstance(x, Jet):
        return math.sin(x), math.cos(x)
    xc = x.c.tolist()
    n = len(xc)
    s, c = [math.sin(xc[0])], [math.cos(xc[0])]
    for m in range(1, n):
        s.append(sum(j * xc[j] * c[m - j] for j in range(1, m + 1)) / m)
        c.append(-sum(j * xc[j] * s[m - j] for j in range(1, m + 1)) / m)
    return Jet(np.array(s)), Jet(np.array(c))


def sin(x: Jet | float) -> Jet | float:
    return sincos(x)[0]


def cos(x: Jet | float) -> Jet | float:
    return sincos(x)[1]


def ode_jet(rhs: Callable[[Jet, list[Jet]], list[Jet]], t0: float, x0: Sequence[float], order: int) -> list[Jet]:
    """Taylor coefficients of the solution of x' = rhs(t, x) through x(t0) = x0, up to ``order``.

    ``rhs`` must be written with jet arithmetic (``+ - * /``, :func:`sin`, :func:`cos`).
    Each pass evaluates rhs on the jets known so far and gains one order.
    """
    xs = [Jet([v]) for v in x0]
    for k in range(order):
        t = Jet.variable(t0, k)
        f = rhs(t, [x.truncate(k) if x.order > k else x for x in xs])
        xs = [Jet(np.concatenate((x.c[: k + 1], [fi.c[k] / (k + 1)]))) for x, fi in zip(xs, f)]
    return xs
