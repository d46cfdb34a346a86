"""The synthetic meshes and their ground truth (no gisym binary needed)."""

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import shapes
from geodesic import cotan_laplacian

NAMES = list(shapes.GENERATORS)


@pytest.fixture(scope="module", params=NAMES)
def shape(request):
    return shapes.make(request.param)


def mean_edge(V, F):
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    return np.linalg.norm(V[e[:, 0]] - V[e[:, 1]], axis=1).mean()


def test_mesh_is_a_single_manifold_surface(shape):
    V, F = shape.V, shape.F
    assert 2000 <= len(V) <= 4000
    assert shapes.n_components(len(V), F) == 1
    n_boundary, max_faces = shapes.edge_manifold_info(F)
    assert max_faces == 2, "non-manifold edge"
    if shape.name in ("mobius", "flat_outline"):
        assert n_boundary > 0
    else:
        assert n_boundary == 0, "closed surface expected"
    assert np.isfinite(V).all()
    assert len(np.unique(np.sort(F, axis=1), axis=0)) == len(F)


def test_ground_truth_maps_are_symmetric_involutions(shape):
    n = len(shape.V)
    for name, T in shape.symmetries.items():
        assert sorted(T.tolist()) == list(range(n)), "%s is not a permutation" % name
        assert np.array_equal(T[T], np.arange(n)), "%s is not an involution" % name
        # maps faces onto faces
        Fs = {tuple(sorted(f)) for f in shape.F.tolist()}
        assert all(tuple(sorted(T[f])) in Fs for f in shape.F.tolist()), name
        assert np.mean(T != np.arange(n)) > 0.9


def test_symmetry_counts():
    assert shapes.make("asymmetric").symmetries == {}
    two = shapes.make("two_symmetries").symmetries
    assert set(two) == {"x_mirror", "y_mirror", "xy_half_turn"}
    assert np.array_equal(two["x_mirror"][two["y_mirror"]], two["xy_half_turn"])


def _procrustes_residual(V, T):
    """RMS residual of the best orthogonal map + translation taking V to V[T]."""
    A = V - V.mean(0)
    B = V[T] - V[T].mean(0)
    U, _, Wt = np.linalg.svd(A.T @ B)
    R = U @ Wt
    return np.sqrt(((A @ R - B) ** 2).sum(1).mean())


def _procrustes_max_residual(V, T):
    A = V - V.mean(0)
    B = V[T] - V[T].mean(0)
    U, _, Wt = np.linalg.svd(A.T @ B)
    return np.linalg.norm(A @ (U @ Wt) - B, axis=1).max()


def test_extrinsic_or_not():
    """plain/two_symmetries/mobius: exact extrinsic symmetries; bent/articulated: not extrinsic
    (no rigid motion or reflection realises the ground truth), yet nearly isometric."""
    for name in ["plain_body", "two_symmetries", "mobius"]:
        sh = shapes.make(name)
        for T in sh.symmetries.values():
            assert _procrustes_residual(sh.V, T) < 1e-9
    plain = shapes.make("plain_body")
    for name in ["bent_body", "articulated_body"]:
        sh = shapes.make(name)
        (T,) = sh.symmetries.values()
        h = mean_edge(sh.V, sh.F)
        assert _procrustes_max_residual(sh.V, T) > h, name
        # near-isometric: edge lengths change little under the ground-truth map
        e = np.concatenate([sh.F[:, [0, 1]], sh.F[:, [1, 2]], sh.F[:, [2, 0]]])
        l = np.linalg.norm(sh.V[e[:, 0]] - sh.V[e[:, 1]], axis=1)
        lT = np.linalg.norm(sh.V[T[e[:, 0]]] - sh.V[T[e[:, 1]]], axis=1)
        rel = np.abs(lT / l - 1)
        assert rel.mean() < 0.03 and np.percentile(rel, 99) < 0.10, (name, rel.mean())
    assert len(plain.V) == len(shapes.make("bent_body").V)


def _eigs(sh, k):
    L, m = cotan_laplacian(sh.V, sh.F)
    w, U = spla.eigsh(L, k=k + 1, M=sp.diags(m), sigma=-1e-8, which="LM")
    o = np.argsort(w)
    return w[o][1:], U[:, o][:, 1:], m


@pytest.mark.parametrize("name", ["plain_body", "bent_body", "articulated_body",
                                  "two_symmetries", "asymmetric"])
def test_low_spectrum_is_simple(name):
    """No repeated eigenvalue among the first 15 (relative gap >= 2%, gisym's default
    repeat tolerance), so the paper's method applies to every shape but the Moebius strip."""
    w, _, _ = _eigs(shapes.make(name), 16)
    gaps = np.diff(w) / w[:-1]
    assert gaps[:15].min() >= 0.02, np.round(gaps, 4)


@pytest.mark.parametrize("name", ["bent_body", "articulated_body"])
def test_deformed_eigenfunctions_keep_their_parity(name):
    """After the bend / articulation each of the first 15 (cotan) eigenfunctions is still
    almost even or odd under the ground-truth map (|<phi o T, phi>_M| >= 0.85): the
    deformation is mild enough for a sign-sequence method to recover the symmetry."""
    sh = shapes.make(name)
    (T,) = sh.symmetries.values()
    w, U, m = _eigs(sh, 15)
    c = np.array([(U[T, i] * U[:, i] * m).sum() for i in range(15)])
    assert np.abs(c).min() >= 0.85, np.round(c, 2)


def test_mobius_spectrum_is_mostly_repeated():
    """The strip is intrinsically almost rotation-invariant: its eigenvalues come in close
    pairs; only eigenvalues 5 and 6 of the first 30 are simple at a 2% tolerance."""
    w, _, _ = _eigs(shapes.make("mobius"), 30)
    rel = np.diff(w) / w[:-1]
    rep = np.zeros(len(w), bool)
    rep[1:] |= rel < 0.02
    rep[:-1] |= rel < 0.02
    simple = np.flatnonzero(~rep) + 1  # 1-based, the constant eigenfunction is 0
    assert list(simple[simple < 30]) == [5, 6], simple


def _fibonacci_sphere(n):
    k = np.arange(n) + 0.5
    phi = np.arccos(1 - 2 * k / n)
    th = np.pi * (1 + 5 ** 0.5) * k
    return np.stack([np.cos(th) * np.sin(phi), np.sin(th) * np.sin(phi), np.cos(phi)], axis=1)


def test_asymmetric_shape_has_no_mirror_plane():
    """No plane through the centroid mirrors the asymmetric shape onto itself: for every
    plane, 5% of the mirrored vertices land more than 2 mean edge lengths from any vertex
    and some land more than 4 away (the limbs do not match)."""
    from scipy.spatial import cKDTree

    sh = shapes.make("asymmetric")
    h = mean_edge(sh.V, sh.F)
    P = sh.V - sh.V.mean(0)
    tree = cKDTree(P)
    p95, dmax = np.inf, np.inf
    for nrm in _fibonacci_sphere(400):
        d = tree.query(P - 2 * np.outer(P @ nrm, nrm))[0]
        p95 = min(p95, np.percentile(d, 95))
        dmax = min(dmax, d.max())
    assert p95 > 2 * h and dmax > 4 * h, (p95, dmax, h)
    # while the plain body's mirror plane x = 0 is exact
    pb = shapes.make("plain_body")
    P = pb.V - pb.V.mean(0)
    Q = P * np.array([-1.0, 1.0, 1.0])
    assert cKDTree(P).query(Q)[0].max() < 1e-9
