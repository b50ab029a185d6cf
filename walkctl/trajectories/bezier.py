"""Bézier polynomials of degree M in s in [0, 1], the virtual constraints of hybrid zero dynamics.

.. math::
    h(s) = \\sum_{k=0}^{M}\\alpha_k\\binom{M}{k}s^k(1-s)^{M-k},\\qquad
    h'(s) = M\\sum_{k=0}^{M-1}(\\alpha_{k+1}-\\alpha_k)\\binom{M-1}{k}s^k(1-s)^{M-1-k},

and likewise for h'' with the second differences (Westervelt et al., 2007, chapter 6).
So :math:`h(0) = \\alpha_0`, :math:`h(1) = \\alpha_M`, :math:`h'(0) = M(\\alpha_1-\\alpha_0)`,
:math:`h'(1) = M(\\alpha_M - \\alpha_{M-1})`: the end values and slopes are set by two coefficients each,
which the impact-invariance construction uses (:mod:`.virtual_constraints`).
"""

from __future__ import annotations

from math import comb

import numpy as np

from ..numerics import Array


def bernstein(degree: int, s: float | Array) -> Array:
    """The Bernstein basis b_{k,degree}(s), k = 0..degree: shape (degree + 1,) for a scalar s, (degree + 1, N) for
    N phases."""
    k = np.arange(degree + 1).reshape((-1,) + (1,) * np.ndim(s))
    binom = np.array([comb(degree, int(i)) for i in k.ravel()], dtype=float).reshape(k.shape)
    return np.asarray(binom * np.power(s, k) * np.power(1.0 - np.asarray(s, dtype=float), degree - k), dtype=float)


def bezier(alpha: Array, s: float | Array, order: int = 2) -> tuple[Array, ...]:
    """(h, h', ..., h^(order)) at s for coefficients ``alpha`` of shape (p, M + 1); each of shape (p,), or (p, N)
    for N phases.

    Derivatives are with respect to s.  Degree M >= order is required.
    """
    a = np.asarray(alpha, dtype=float)
    M = a.shape[-1] - 1
    if M < order:
        raise ValueError(f"a Bézier polynomial of degree {M} has no derivative of order {order}")
    out = []
    diff, scale = a, 1.0
    for j in range(order + 1):
        out.append(scale * diff @ bernstein(M - j, s))
        scale *= M - j
        diff = np.diff(diff, axis=-1)
    return tuple(out)
