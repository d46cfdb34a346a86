"""Synthetic meshes with exact ground-truth symmetry maps.

Every generator returns a Shape: vertices V, faces F and a dict of named
symmetry maps (full vertex permutations: T[i] is the image of vertex i).

The icosphere-based shapes start from trimesh's icosphere, whose base
icosahedron has the vertices (0, +-1, +-phi) (and cyclic permutations); every
coordinate reflection maps it onto itself and midpoint subdivision followed
by projection onto the sphere commutes with them, so each sphere vertex has an
exact mirror vertex. We find the maps by matching coordinates on the sphere,
then deform the sphere with functions that commute with the wanted
reflections only. Near-isometric deformations (bend, articulation) are applied
afterwards: they keep the vertex permutation as the ground truth while the
symmetry stops being extrinsic.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import cKDTree


@dataclass
class Shape:
    name: str
    V: np.ndarray
    F: np.ndarray
    symmetries: dict = field(default_factory=dict)  # name -> vertex map (np.int64 array)
    description: str = ""

    @property
    def n_vertices(self):
        return len(self.V)


# ---------------------------------------------------------------------------
# helpers


def match_map(P, Q, tol=1e-9):
    """Index map i -> j with Q[i] == P[j] (P, Q: the same point set, permuted)."""
    d, j = cKDTree(P).query(Q)
    if d.max() > tol:
        raise AssertionError("points have no exact partner (max distance %g)" % d.max())
    j = np.asarray(j, dtype=np.int64)
    if len(np.unique(j)) != len(j):
        raise AssertionError("matching is not a permutation")
    return j


def reflection_map(P, axes, tol=1e-9):
    """Map of the reflection that negates the given coordinate axes (0=x, 1=y, 2=z)."""
    Q = np.array(P, dtype=float, copy=True)
    for a in axes:
        Q[:, a] = -Q[:, a]
    return match_map(P, Q, tol)


def compose(T1, T2):
    """(T1 o T2)[i] = T1[T2[i]]."""
    return np.asarray(T1)[np.asarray(T2)]


def map_to_pairs(T):
    T = np.asarray(T, dtype=np.int64)
    return np.stack([np.arange(len(T)), T], axis=1)


def icosphere(subdivisions=4):
    import trimesh

    m = trimesh.creation.icosphere(subdivisions=subdivisions)
    return np.asarray(m.vertices, dtype=float), np.asarray(m.faces, dtype=np.int64)


def gaussian_bumps(U, centers, amps, widths):
    """Sum of Gaussian bumps on the unit sphere: sum_k a_k exp(-|u - c_k|^2 / w_k^2)."""
    out = np.zeros(len(U))
    for c, a, w in zip(centers, amps, widths):
        c = np.asarray(c, dtype=float)
        c = c / np.linalg.norm(c)
        d2 = ((U - c) ** 2).sum(axis=1)
        out += a * np.exp(-d2 / (w * w))
    return out


def smoothstep(x):
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3 - 2 * x)


def _mirror_x(centers):
    out = []
    for c in centers:
        out.append(tuple(c))
        if abs(c[0]) > 0:
            out.append((-c[0], c[1], c[2]))
    return out


# ---------------------------------------------------------------------------
# one symmetry (x -> -x): an elongated body


# (center, amplitude, width). Centers with x != 0 get their mirror added.
# The pattern is invariant under x -> -x only: a "head" bump on top at +y,
# a pair of bumps low at -y, a ridge at the back: no y-, z- or other
# reflection or half-turn maps it onto itself.
BODY_AXES = (0.75, 1.8, 2.3)
BODY_BUMPS = [
    ((0.0, 0.45, 0.89), 0.30, 0.40),
    ((0.55, -0.75, -0.35), 0.22, 0.35),
    ((0.0, -0.95, 0.30), 0.15, 0.45),
]
BODY_EGG_Z = 0.35  # cross-section grows towards -z (pear-shaped along the long axis)
BODY_EGG_Y = 0.2  # the x and z extents grow towards +y (front/back asymmetry)
ARM_DIR = (1.0, 0.3, 0.0)
ARM_AMP = 0.7
ARM_WIDTH = 0.28


def _body(subdivisions=4, arms=False):
    U, F = icosphere(subdivisions)
    T = reflection_map(U, [0])
    centers, amps, widths = [], [], []
    for c, a, w in BODY_BUMPS:
        for cc in _mirror_x([c]):
            centers.append(cc)
            amps.append(a)
            widths.append(w)
    if arms:
        for cc in _mirror_x([ARM_DIR]):
            centers.append(cc)
            amps.append(ARM_AMP)
            widths.append(ARM_WIDTH)
    s = 1.0 + gaussian_bumps(U, centers, amps, widths)
    V = U * np.asarray(BODY_AXES)[None, :] * s[:, None]
    ez = 1.0 - BODY_EGG_Z * U[:, 2]
    ey = 1.0 + BODY_EGG_Y * U[:, 1]
    V[:, 0] *= ez * ey
    V[:, 1] *= ez
    V[:, 2] *= ey
    # sanity: exactly (to rounding) extrinsically symmetric before deformation
    Vm = V.copy()
    Vm[:, 0] *= -1
    assert np.abs(Vm - V[T]).max() < 1e-9
    return U, V, F, T


def plain_body(subdivisions=4):
    U, V, F, T = _body(subdivisions)
    return Shape("plain_body", V, F, {"x_mirror": T},
                 "elongated bumpy ellipsoid, extrinsic mirror x -> -x only")


def bend_xz(V, radius):
    """Bend the z axis into a circular arc of the given radius in the xz-plane.

    Arc length along the centre line x = 0 is kept; a point at offset x is
    moved to radius (radius - x) from the bend centre (radius, *, 0), so the
    map is an isometry to first order in x / radius.
    """
    x, y, z = V[:, 0], V[:, 1], V[:, 2]
    th = z / radius
    r = radius - x
    return np.stack([radius - r * np.cos(th), y, r * np.sin(th)], axis=1)


def bent_body(subdivisions=4, radius=18.0):
    U, V, F, T = _body(subdivisions)
    W = bend_xz(V, radius)
    return Shape("bent_body", W, F, {"x_mirror": T},
                 "bumpy ellipsoid bent in the plane of its mirror axis (bend radius %g): "
                 "intrinsic but not extrinsic mirror symmetry x -> -x" % radius)


def articulated_body(subdivisions=4, angle_deg=20.0):
    """The body with two arms along +-x; the +x arm is rotated about an elbow.

    The elbow is a band of the arm between 45% and 75% of the way from the body
    surface to the arm's tip: beyond it the arm turns rigidly by angle_deg about
    the y axis through the elbow's centre (towards +z), inside it the angle is
    blended smoothly, so only the elbow band is (mildly) stretched.
    """
    U, V, F, T = _body(subdivisions, arms=True)
    _, V0, _, _ = _body(subdivisions, arms=False)
    d = np.asarray(ARM_DIR, dtype=float)
    d /= np.linalg.norm(d)
    s = V @ d
    s_body = float((V0 @ d).max())  # the body's surface along the arm's axis
    s_tip = float(s.max())
    lo = s_body + 0.45 * (s_tip - s_body)
    hi = s_body + 0.75 * (s_tip - s_body)
    w = smoothstep((s - lo) / (hi - lo))
    cone = (U @ d) > np.cos(0.9)
    assert not np.any(w[~cone] > 0), "elbow weight leaks outside the +x arm"
    w = w * cone
    pivot = 0.5 * (lo + hi) * d
    th = np.radians(angle_deg) * w
    P = V - pivot
    c, sn = np.cos(th), np.sin(th)
    x = c * P[:, 0] - sn * P[:, 2]
    z = sn * P[:, 0] + c * P[:, 2]
    W = np.stack([x, P[:, 1], z], axis=1) + pivot
    return Shape("articulated_body", W, F, {"x_mirror": T},
                 "bumpy ellipsoid with two arms; the +x arm bent by %g degrees at its "
                 "elbow: intrinsic but not extrinsic mirror symmetry x -> -x" % angle_deg)


# ---------------------------------------------------------------------------
# two symmetries (x -> -x, y -> -y) and their composition (half-turn about z)

TWO_AXES = (1.0, 1.5, 2.5)
TWO_EGG = 0.35


def two_symmetries(subdivisions=4):
    U, F = icosphere(subdivisions)
    Tx = reflection_map(U, [0])
    Ty = reflection_map(U, [1])
    Txy = reflection_map(U, [0, 1])
    assert np.array_equal(compose(Tx, Ty), Txy)
    egg = 1.0 + TWO_EGG * U[:, 2]  # wider at the top: kills z -> -z
    V = U * np.asarray(TWO_AXES)[None, :]
    V[:, 0] *= egg
    V[:, 1] *= egg
    return Shape("two_symmetries", V, F,
                 {"x_mirror": Tx, "y_mirror": Ty, "xy_half_turn": Txy},
                 "egg-shaped ellipsoid: mirrors x -> -x and y -> -y and their composition")


# ---------------------------------------------------------------------------
# Moebius strip with its intrinsic symmetry T(x, y, z) = (x, -y, -z)


def mobius(n_u=120, n_v=23, half_width=0.8):
    """p(u, v) = ((1 + v cos(u/2)) cos u, (1 + v cos(u/2)) sin u, v sin(u/2)).

    u_k = 2 pi k / n_u, v_j symmetric in [-w, w]. Across the seam u = 2 pi the
    strip joins itself with v -> -v (p(u + 2 pi, v) = p(u, -v)), so the last
    column of quads connects column n_u - 1 with column 0 flipped.
    T(x, y, z) = (x, -y, -z) is u -> -u, v -> v: on the samples it maps vertex
    (k, j) to (0, j) for k = 0 and to (n_u - k, n_v - 1 - j) otherwise.
    """
    k = np.arange(n_u)
    j = np.arange(n_v)
    u = 2 * np.pi * k / n_u
    v = -half_width + 2 * half_width * j / (n_v - 1)
    v = 0.5 * (v - v[::-1])  # exactly antisymmetric samples
    uu, vv = np.meshgrid(u, v, indexing="ij")
    r = 1 + vv * np.cos(uu / 2)
    P = np.stack([r * np.cos(uu), r * np.sin(uu), vv * np.sin(uu / 2)], axis=-1).reshape(-1, 3)

    def vid(kk, jj):
        return kk * n_v + jj

    F = []
    for a in range(n_u):
        b = (a + 1) % n_u
        for c in range(n_v - 1):
            if b == 0:
                q = [vid(a, c), vid(0, n_v - 1 - c), vid(0, n_v - 2 - c), vid(a, c + 1)]
            else:
                q = [vid(a, c), vid(b, c), vid(b, c + 1), vid(a, c + 1)]
            # split along alternating diagonals for a less biased triangulation
            if (a + c) % 2 == 0:
                F += [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]
            else:
                F += [[q[0], q[1], q[3]], [q[1], q[2], q[3]]]
    F = np.asarray(F, dtype=np.int64)
    Q = P * np.array([1.0, -1.0, -1.0])
    T = match_map(P, Q, tol=1e-9)
    # cross-check against the analytic index formula from the docstring
    kk, jj = np.divmod(np.arange(len(P)), n_v)
    expect = np.where(kk == 0, vid(0, jj), vid((n_u - kk) % n_u, n_v - 1 - jj))
    assert np.array_equal(T, expect)
    return Shape("mobius", P, F, {"T": T},
                 "Moebius strip (paper's parametrisation), symmetry (x, y, z) -> (x, -y, -z)")


# ---------------------------------------------------------------------------
# a flat sheet: the in-plane mirror


def lattice_disk(h):
    """The triangles of the triangular lattice of spacing h (a vertex at the origin) inside the
    unit disk, in the plane. The lattice and its triangles are symmetric under x -> -x."""
    n = int(np.ceil(1.0 / h)) + 2
    a, b = np.meshgrid(np.arange(-2 * n, 2 * n + 1), np.arange(-n, n + 1), indexing="ij")
    P = np.stack([(a + b / 2.0) * h, b * np.sqrt(3.0) / 2.0 * h], axis=-1)
    inside = (P ** 2).sum(-1) <= 1.0 + 1e-12
    index = -np.ones(a.shape, dtype=np.int64)
    index[inside] = np.arange(inside.sum())
    corners = [(index[:-1, :-1], index[1:, :-1], index[:-1, 1:]), (index[1:, :-1], index[1:, 1:], index[:-1, 1:])]
    F = np.concatenate([np.stack([c.ravel() for c in t], axis=1) for t in corners])
    return P[inside], F[(F >= 0).all(axis=1)]


def flat_outline(h=0.04):
    """A flat sheet (z = 0, a boundary all round): the unit disk stretched radially by
    r(theta) = 1 + 0.3 cos 4theta + 0.25 sin theta, which keeps x -> -x only, as classic/woody, a
    flat figure whose data ground truth is the identity (its mirror was taken across z = 0)."""
    P, F = lattice_disk(h)
    theta = np.arctan2(P[:, 1], P[:, 0])
    P = P * (1.0 + 0.3 * np.cos(4 * theta) + 0.25 * np.sin(theta))[:, None]
    V = np.column_stack([P, np.zeros(len(P))])
    return Shape("flat_outline", V, F, {"x_mirror": reflection_map(V, [0])},
                 "flat sheet with a four-lobed outline: the in-plane mirror x -> -x")


# ---------------------------------------------------------------------------
# no symmetry


ASYM_LIMBS = (2.5, 2.0, 1.5, 1.0, 0.6)  # protrusion amplitudes: five limbs of different lengths


def asymmetric(subdivisions=4, seed=7, n_bumps=5):
    """An ellipsoid with five limbs of different lengths and a few bumps, all in random
    (seeded) directions: no symmetry, by a margin that has to be measured, not assumed.
    Intrinsically a bumpy sphere stays within a few percent of a sphere, which has every
    reflection, and a few small limbs do not change that: the earlier blob of this suite (three
    limbs of amplitude 1.0, 0.7, 0.45) has self-maps with a geodesic distortion of 0.023*sqrt(area)
    and a retention of 0.66-0.86, as isometric as the left-right maps of TOSCA's posed cats, and
    so do some seeds of this construction. With this seed every refined candidate map that
    fixes at most 15% of the vertices has a distortion of at least 0.063 (Belkin-Sun-Wang: 0.090),
    and those under the 0.07 gate a retention of at most 0.26 (the gate: 0.5)."""
    U, F = icosphere(subdivisions)
    rng = np.random.default_rng(seed)
    limb_dirs = rng.normal(size=(len(ASYM_LIMBS), 3))
    s = 1.0 + gaussian_bumps(U, limb_dirs, ASYM_LIMBS, [0.3] * len(ASYM_LIMBS))
    centers = rng.normal(size=(n_bumps, 3))
    amps = rng.uniform(0.15, 0.3, size=n_bumps)
    widths = rng.uniform(0.4, 0.7, size=n_bumps)
    s += gaussian_bumps(U, centers, amps, widths)
    V = U * np.array([1.0, 1.3, 1.7])[None, :] * s[:, None]
    return Shape("asymmetric", V, F, {},
                 "ellipsoid with five limbs of different lengths and %d bumps in random "
                 "(seed %d) directions: no symmetry" % (n_bumps, seed))


GENERATORS = {
    "plain_body": plain_body,
    "bent_body": bent_body,
    "articulated_body": articulated_body,
    "two_symmetries": two_symmetries,
    "mobius": mobius,
    "flat_outline": flat_outline,
    "asymmetric": asymmetric,
}


def make(name):
    return GENERATORS[name]()


# ---------------------------------------------------------------------------
# mesh sanity (used by the tests of the generators themselves)


def edge_manifold_info(F):
    """Return (n_boundary_edges, max faces per edge)."""
    F = np.asarray(F)
    e = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    _, counts = np.unique(e, axis=0, return_counts=True)
    return int((counts == 1).sum()), int(counts.max())


def n_components(n_vertices, F):
    import scipy.sparse as sp
    import scipy.sparse.csgraph as csgraph

    F = np.asarray(F)
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    A = sp.coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n_vertices, n_vertices))
    return csgraph.connected_components(A, directed=False)[0]
