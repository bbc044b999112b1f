"""The Rust extension: the dense generalized eigen-solve against SciPy, and its error mapping."""

import numpy as np
import pytest
import scipy.linalg

import tirefe
from tirefe import _core


def spd(n, rng):
    a = rng.standard_normal((n, n))
    return a @ a.T + n * np.eye(n)


@pytest.mark.parametrize("n", [1, 2, 3, 12, 60])
def test_generalized_eigh_matches_scipy(n):
    rng = np.random.default_rng(n)
    k, m = spd(n, rng), spd(n, rng)
    lam, x = tirefe.generalized_eigh(k, m)
    ref = scipy.linalg.eigh(k, m, eigvals_only=True)
    assert np.allclose(lam, ref, rtol=1e-12, atol=0)
    assert np.allclose(x.T @ m @ x, np.eye(n), atol=1e-11)
    assert np.allclose(k @ x, m @ x * lam, atol=1e-10 * lam.max())


def test_non_contiguous_and_integer_free_input():
    rng = np.random.default_rng(0)
    k, m = spd(6, rng), spd(6, rng)
    lam, _ = tirefe.generalized_eigh(np.asfortranarray(k), m[:, :].copy())
    assert np.allclose(lam, scipy.linalg.eigh(k, m, eigvals_only=True), rtol=1e-12)


@pytest.mark.parametrize(
    ("k", "m", "words"),
    [
        (np.eye(2), -np.eye(2), "mass matrix M is not positive definite"),
        (np.ones((2, 3)), np.eye(2), r"stiffness matrix K: expected shape \(n, n\)"),
        (np.eye(3), np.eye(2), "mass matrix M: expected shape"),
        (np.array([[1.0, 2.0], [0.0, 1.0]]), np.eye(2), "stiffness matrix K is not symmetric"),
        (np.array([[1.0, np.nan], [np.nan, 1.0]]), np.eye(2), "entry 2 is NaN or infinite"),
    ],
)
def test_errors_are_value_errors_not_panics(k, m, words):
    with pytest.raises(ValueError, match=words):
        tirefe.generalized_eigh(k, m)


def test_exception_types_exported():
    assert issubclass(_core.ConvergenceError, RuntimeError)
    assert tirefe.__version__ == _core.__version__
