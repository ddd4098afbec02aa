"""The permutation parity behind the determinant sign of the Newton matrix (issue 22)."""

from __future__ import annotations

import numpy as np
import pytest

from tenseg.statics.nonlinear_model import _parity


@pytest.mark.parametrize("n", [0, 1, 2, 3, 7, 40])
def test_parity_is_the_sign_of_the_permutation_matrix(n):
    rng = np.random.default_rng(n)
    for _ in range(10):
        perm = rng.permutation(n)
        det = np.linalg.det(np.eye(n)[perm]) if n else 1.0
        assert _parity(perm) == (0 if det > 0 else 1)


def test_parity_of_transpositions():
    assert _parity(np.arange(5)) == 0
    assert _parity(np.array([1, 0, 2, 3])) == 1
    assert _parity(np.array([1, 2, 0])) == 0  # a 3-cycle is two transpositions
