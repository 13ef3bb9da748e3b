"""Many symmetric 3x3 eigen-decompositions at once (core/symmetric3.py), judged by the definition
(H v = w v, V orthonormal) and by LAPACK's eigenvalues (numpy.linalg.eigh)."""

import numpy as np
import pytest

from addon.core import symmetric3

COUNT = 3000  # above symmetric3.FEW: the rotations run, not LAPACK


def _rotated(eigenvalues, rng):
    q, _ = np.linalg.qr(rng.normal(size=(COUNT, 3, 3)))
    return q @ (np.asarray(eigenvalues, float)[None, :, None] * q.transpose(0, 2, 1))


def _matrices(kind, rng):
    if kind == "random":
        a = rng.normal(size=(COUNT, 3, 3))
        return a + a.transpose(0, 2, 1)
    if kind == "diagonal":
        return np.broadcast_to(np.diag([3.0, -1.0, 2.0]), (COUNT, 3, 3)).copy()
    eigenvalues = {
        "repeated": [1.0, 1.0, 2.0],
        "rank_one": [0.0, 0.0, 5.0],
        "rank_two": [0.0, 3.0, -4.0],  # a line of singular points: the Hessian's null direction
        "flat_cone": [-8686.0, -511.0, 248.0],  # an Endrass node's Hessian
        "spread": [1e-12, 1.0, 1e12],
        "tiny": [1e-300, 2e-300, -1e-300],
        "huge": [1e300, -2e300, 1e299],
    }[kind]
    return _rotated(eigenvalues, rng)


KINDS = ["random", "diagonal", "repeated", "rank_one", "rank_two", "flat_cone", "spread", "tiny", "huge"]


@pytest.mark.parametrize("kind", KINDS)
def test_eigenpairs_reconstruct_the_matrix_with_orthonormal_vectors_and_lapacks_values(kind):
    h = _matrices(kind, np.random.default_rng(7))
    w, v = symmetric3.eigh(h)
    scale = np.max(np.abs(h), axis=(1, 2))
    residual = np.abs(h @ v - v * w[:, None, :]).max(axis=(1, 2)) / scale  # H v_k = w_k v_k
    assert residual.max() < 1e-13
    assert np.abs(v.transpose(0, 2, 1) @ v - np.eye(3)).max() < 1e-13
    expected = np.linalg.eigh(h)[0]
    assert (np.abs(np.sort(w, axis=1) - expected).max(axis=1) / scale).max() < 1e-13


def test_a_matrix_that_is_not_finite_gives_values_that_are_not_finite_and_spares_the_others():
    h = _matrices("random", np.random.default_rng(3))
    h[5, 0, 0], h[9, 1, 2], h[9, 2, 1] = np.nan, np.inf, np.inf
    w, v = symmetric3.eigh(h)
    assert not np.isfinite(w[5]).all() and not np.isfinite(w[9]).all()
    ok = np.ones(len(h), bool)
    ok[[5, 9]] = False
    assert np.allclose(np.sort(w[ok], axis=1), np.linalg.eigh(h[ok])[0], rtol=0, atol=1e-12)


@pytest.mark.parametrize("kind", [k for k in KINDS if k != "spread"])
def test_the_pseudo_inverse_solve_is_numpys_pinv_for_well_and_ill_conditioned_matrices(kind):
    """singular.pseudo_solve (Cramer's rule where the matrix is well conditioned, the
    eigen-decomposition elsewhere) against numpy.linalg.pinv with the same cut-off, matrix by
    matrix: the same step to rounding (a rank-deficient matrix steps within its range). Not
    "spread": its middle eigenvalue, 1, is the cut-off itself (1e-12 of 1e12), where either
    answer is right."""
    from addon.core.singular import pseudo_solve

    rng = np.random.default_rng(12)
    h = _matrices(kind, rng)
    g = rng.normal(size=(len(h), 3)) * np.abs(h).max(axis=(1, 2))[:, None]
    got = pseudo_solve(h, g)
    truth = np.einsum("nij,nj->ni", np.linalg.pinv(h, rcond=1e-12, hermitian=True), g)
    size = np.linalg.norm(truth, axis=1)
    assert np.all(np.linalg.norm(got - truth, axis=1) <= 1e-8 * size + 1e-300), kind
