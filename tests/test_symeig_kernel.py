"""The compiled eigenvalue kernel (rotorsim.kernels.symeig) against LAPACK's dsyevd (numpy.linalg.eigvalsh).

The kernel's values are those of a backward-stable reduction and of Sturm-count brackets, so each may be
off by a small multiple of n eps ||A - r B|| (docs/campbell-kernel.md); LAPACK's are too, and the tests
allow 8 n eps ||A - r B|| between the two.
"""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rotorsim.kernels.symeig import Pencil

EPS = np.finfo(float).eps


def symmetric(rng: np.random.Generator, n: int) -> np.ndarray:
    a = rng.standard_normal((n, n))
    return a + a.T


def lapack(a: np.ndarray, b: np.ndarray, ratios: np.ndarray, k: int) -> np.ndarray:
    return np.linalg.eigvalsh(a[None] - ratios[:, None, None] * b[None])[:, ::-1][:, :k]


def assert_agree(a: np.ndarray, b: np.ndarray, ratios: np.ndarray, k: int) -> None:
    got, ref = Pencil(a, b).largest(ratios, k), lapack(a, b, ratios, k)
    size = np.linalg.norm(a[None] - ratios[:, None, None] * b[None], ord=2, axis=(1, 2))
    bound = 8 * len(a) * EPS * np.maximum(size, np.finfo(float).tiny)
    assert np.all(np.abs(got - ref) <= bound[:, None]), np.max(np.abs(got - ref) / bound[:, None])


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5, 8, 13, 24, 31, 48, 96, 128])
def test_random_pencils_agree_with_lapack(n):
    rng = np.random.default_rng(n)
    ratios = np.concatenate([np.linspace(-4.0, 4.0, 37), [0.0, 1e-9, -1e6]])
    assert_agree(symmetric(rng, n), symmetric(rng, n), ratios, min(n, 6))


def test_every_eigenvalue_when_k_is_n():
    rng = np.random.default_rng(1)
    assert_agree(symmetric(rng, 12), symmetric(rng, 12), np.linspace(-1.0, 1.0, 11), 12)


def test_graded_spectrum_keeps_the_small_top_eigenvalues():
    """Eigenvalues 1, 1e-2, ..., 1e-22 (a ratio pencil's lambda = 1/omega^2 spans such ranges): the top ones to
    a few eps relative, the rest to eps of the largest."""
    rng = np.random.default_rng(2)
    q, _ = np.linalg.qr(rng.standard_normal((12, 12)))
    lam = 10.0 ** -np.arange(0, 24, 2.0)
    a = q @ np.diag(lam) @ q.T
    got = Pencil(a, np.zeros((12, 12))).largest(np.zeros(1), 12)[0]
    assert np.all(np.abs(got - lam) <= 16 * 12 * EPS)
    assert np.all(np.abs(got[:3] / lam[:3] - 1) < 1e-11)


def test_multiple_and_clustered_eigenvalues():
    """Exact multiples (a bracket that never holds one eigenvalue alone: bisection all the way) and a cluster."""
    eye, zero = np.eye(6), np.zeros((6, 6))
    assert np.all(np.abs(Pencil(eye, zero).largest(np.zeros(1), 6) - 1) <= 8 * 6 * EPS)
    d = np.diag([3.0, 3.0, 3.0, 1.0, 1.0, -2.0])
    rng = np.random.default_rng(3)
    q, _ = np.linalg.qr(rng.standard_normal((6, 6)))
    assert_agree(q @ d @ q.T, zero, np.zeros(1), 6)
    cluster = q @ np.diag([1.0, 1.0 + 1e-13, 1.0 + 2e-13, 0.5, 0.2, 0.1]) @ q.T
    assert_agree(cluster, zero, np.zeros(1), 4)


def test_a_lane_gives_the_same_bits_alone_and_in_any_batch():
    """Lanes are independent: ratio i's values do not depend on the others in the call, or on their number
    (8 matrices interleave, so 1, 7, 9 and 17 ratios exercise partly filled blocks)."""
    rng = np.random.default_rng(4)
    pencil = Pencil(symmetric(rng, 10), symmetric(rng, 10))
    ratios = np.linspace(-2.0, 2.0, 17)
    whole = pencil.largest(ratios, 3)
    for count in (1, 7, 9, 17):
        assert np.array_equal(pencil.largest(ratios[:count], 3), whole[:count])
    assert np.array_equal(pencil.largest(ratios[5:6], 3), whole[5:6])


def test_scaling_zero_and_non_finite_matrices():
    rng = np.random.default_rng(5)
    a, zero = symmetric(rng, 5), np.zeros((5, 5))
    for scale in (1e-300, 1e300):
        got = Pencil(scale * a, zero).largest(np.zeros(1), 5)
        ref = scale * np.linalg.eigvalsh(a)[::-1]
        assert np.all(np.abs(got - ref) <= 40 * EPS * np.abs(ref).max())
    assert np.array_equal(Pencil(zero, zero).largest(np.zeros(2), 2), np.zeros((2, 2)))
    huge = np.zeros((5, 5))
    huge[3, 1] = huge[1, 3] = 1e300   # r B overflows to inf at r = 1e10: that ratio's matrix is not finite
    got = Pencil(a, huge).largest(np.array([0.0, 1e10]), 2)
    assert np.all(np.isfinite(got[0])) and np.all(np.isnan(got[1]))
    with_nan = a.copy()
    with_nan[2, 0] = np.nan
    assert np.all(np.isnan(Pencil(with_nan, zero).largest(np.zeros(3), 1)))


def test_sizes_are_checked():
    a = np.eye(3)
    assert Pencil(a, a).largest(np.zeros(0), 2).shape == (0, 2)
    with pytest.raises(ValueError, match="1 <= k <= n"):
        Pencil(a, a).largest(np.zeros(1), 4)
    with pytest.raises(ValueError, match="square"):
        Pencil(a, np.eye(2))


@settings(max_examples=60, deadline=None)
@given(n=st.integers(1, 20), seed=st.integers(0, 2**32 - 1), spread=st.floats(-12, 12))
def test_any_pencil_agrees_with_lapack(n, seed, spread):
    rng = np.random.default_rng(seed)
    a = symmetric(rng, n) * 10.0**spread
    b = symmetric(rng, n) * 10.0 ** rng.uniform(-12, 12)
    assert_agree(a, b, rng.uniform(-3, 3, 9) * 10.0 ** rng.uniform(-6, 6, 9), rng.integers(1, n + 1))


def test_a_missing_kernel_is_a_clear_error(monkeypatch):
    """A source checkout without the install-time build: one line saying how to build it, not a ctypes trace."""
    from rotorsim.errors import SimulationError
    from rotorsim.kernels import symeig

    monkeypatch.setattr(symeig, "_LIBRARY", OSError("symeig.so: cannot open shared object file"))
    with pytest.raises(SimulationError, match=r"symeig\.so is not built .*pip install -e \."):
        Pencil(np.eye(2), np.eye(2))
