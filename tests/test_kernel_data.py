"""Named kernel data (walkctl.numerics.kernel_data) and the shared dense solve of the impact kernels."""

from __future__ import annotations

import numpy as np
import pytest

from walkctl.numerics.kernel_data import Argument, Layout, Slot, document, documented_arguments, signature_block
from walkctl.numerics.kernels import solve_dense

PD = Layout("K", (Slot("kp", 1, "N m/rad", "stiffness"), Slot("kd", 1, "N m s/rad", "damping"),
                  Slot("table", None, "-", "a spline table")))


def test_a_layout_names_offsets_and_packs_by_name():
    assert (PD.at.kp, PD.at.kd, PD.at.table) == (0, 1, 2) and PD.fixed_size == 2 and PD.variable
    data = PD.pack(kp=3.0, kd=4.0, table=[5.0, 6.0, 7.0])
    np.testing.assert_array_equal(data, [3, 4, 5, 6, 7])
    parts = PD.unpack(data)
    assert parts["kd"].tolist() == [4.0] and parts["table"].tolist() == [5.0, 6.0, 7.0]


@pytest.mark.parametrize("values,words", [({"kp": 1.0, "kd": [1.0, 2.0], "table": []}, "holds 1 floats, got 2"),
                                          ({"kp": 1.0, "table": []}, "missing slots ['kd']"),
                                          ({"kp": 1.0, "kd": 2.0, "table": [], "x": 1}, "unknown slots ['x']")])
def test_packing_refuses_a_wrong_size_or_name(values, words):
    with pytest.raises(ValueError, match=words.replace("[", r"\[").replace("]", r"\]")):
        PD.pack(**values)


def test_only_the_last_slot_may_vary_and_names_are_identifiers():
    with pytest.raises(ValueError, match="only the last slot"):
        Layout("K", (Slot("a", None, "-", ""), Slot("b", 1, "-", "")))
    with pytest.raises(ValueError, match="identifiers"):
        Layout("K", (Slot("a b", 1, "-", ""),))


def test_the_generated_docstring_lists_every_argument_and_slot():
    def kernel(t, K, out):
        """A law."""

    document(kernel, (Argument("t", "float", "s", "time"), Argument("K", "(K,)", "-", "data"),
                      Argument("out", "(1,)", "N m", "torque")), {"K": PD})
    assert documented_arguments(kernel.__doc__) == ["t", "K", "out"]
    assert "``K.kd`` at 1, (1,) [N m s/rad]: damping" in kernel.__doc__
    assert kernel.__doc__.startswith("A law.\n\nParameters\n----------\n")
    assert "``K.table`` at 2, (table,)" in signature_block([Argument("K", "(K,)", "-", "")], {"K": PD})


def test_solve_dense_matches_lapack_with_pivoting_and_flags_a_singular_matrix():
    rng = np.random.default_rng(3)
    for n, k in ((9, 1), (7, 2), (4, 1)):
        A = rng.normal(size=(n, n))
        A[0, 0] = 0.0  # needs a row exchange
        B = rng.normal(size=(n, k))
        X = B.copy()
        assert solve_dense(A.copy(), X)
        # the same elimination as LAPACK's dgesv, rounded in another order: 1e-14 measured on these matrices
        np.testing.assert_allclose(X, np.linalg.solve(A, B), rtol=1e-12, atol=1e-12)
    S = np.ones((3, 3))
    X = np.ones((3, 1))
    assert not solve_dense(S, X) and np.isnan(X).all()
