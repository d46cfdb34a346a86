"""The independent geodesic code used to judge gisym's maps is itself checked here."""

import numpy as np

import shapes
from geodesic import HeatGeodesics, pair_errors, sample_pairs, total_area


def _sphere(sub=4, radius=1.0):
    V, F = shapes.icosphere(sub)
    return V * radius, F


def test_heat_method_on_sphere_matches_great_circles():
    r = 1.7
    V, F = _sphere(4, r)
    H = HeatGeodesics(V, F)
    src = np.arange(0, len(V), 37)
    D = H.distances(src)
    U = V / r
    exact = r * np.arccos(np.clip(U[src] @ U.T, -1, 1))
    mask = exact > 0.1 * r
    rel = np.abs(D[mask] - exact[mask]) / exact[mask]
    assert rel.mean() < 0.05, rel.mean()
    assert np.percentile(rel, 95) < 0.10
    assert np.all(D[np.arange(len(src)), src] == 0)


def test_pair_errors_identity_and_antipodal():
    V, F = _sphere(3)
    n = len(V)
    area = total_area(V, F)
    ident = np.arange(n)
    pairs = np.stack([ident, ident], axis=1)
    assert np.all(pair_errors(V, F, ident, pairs) == 0)
    anti = shapes.reflection_map(V, [0, 1, 2])
    e = pair_errors(V, F, anti, pairs)
    # antipode is pi away on the unit sphere
    assert np.allclose(e * np.sqrt(area), np.pi, rtol=0.05)


def test_pair_sampling_is_deterministic_and_bounded():
    pairs = np.stack([np.arange(3000), np.arange(3000)[::-1]], axis=1)
    a = sample_pairs(pairs, 500)
    b = sample_pairs(pairs, 500)
    assert len(a) == 500 and np.array_equal(a, b)
    assert len(np.unique(a[:, 0])) == 500
    assert np.array_equal(sample_pairs(pairs[:40], 500), pairs[:40])


def test_boundary_mesh_distances_are_sane():
    sh = shapes.mobius()
    H = HeatGeodesics(sh.V, sh.F)
    src = [0, 7, 100, 1500]  # boundary and interior vertices
    D = H.distances(src)
    assert np.isfinite(D).all()
    # geodesic distance >= straight-line distance, up to the discretisation error of the
    # heat method on this strip's thin triangles (aspect ratio ~7 where 1 + v cos(u/2) = 0.2)
    eu = np.linalg.norm(sh.V[src][:, None, :] - sh.V[None, :, :], axis=2)
    far = eu > 0.3
    assert np.all(D[far] >= 0.90 * eu[far]), (D[far] / eu[far]).min()
    # along the straight boundary-to-boundary segment at u = 0 (the x axis, v in [-w, w])
    # the geodesic is that segment
    col = np.arange(sh.V.shape[0])[:23]
    d0 = H.distances([col[0]])[0, col]
    exact = np.linalg.norm(sh.V[col] - sh.V[col[0]], axis=1)
    assert np.abs(d0 - exact)[1:].max() < 0.10 * exact.max()
