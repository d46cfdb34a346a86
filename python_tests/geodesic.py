"""Independent geodesic distances (heat method) and symmetry-map errors.

Heat method of Crane, Weischedel & Wardetzky (2013), written with scipy.sparse
only (nothing shared with gisym's C++ code):

1. integrate the heat flow  (M + t L) u = delta_s   with t = mean_edge^2,
2. X = -grad u / |grad u|   per face,
3. solve the Poisson equation  L phi = G^T A X   (the weak form of
   Delta phi = div X), fix the constant so phi(source) = 0.

L is the (positive semi-definite) cotan stiffness matrix, M the lumped
(barycentric) mass matrix, G the per-face gradient operator and A the face
areas.  Both systems are factored once; many sources are solved in batches.
On a mesh with boundary the heat step averages the Neumann and Dirichlet
solutions, as the paper recommends.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.csgraph as csgraph
import scipy.sparse.linalg as spla


def face_areas(V, F):
    V = np.asarray(V, dtype=float)
    F = np.asarray(F, dtype=np.int64)
    c = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    return 0.5 * np.linalg.norm(c, axis=1)


def total_area(V, F):
    return float(face_areas(V, F).sum())


def cotan_laplacian(V, F):
    """Cotan stiffness matrix L (PSD, rows sum to 0) and lumped mass vector."""
    V = np.asarray(V, dtype=float)
    F = np.asarray(F, dtype=np.int64)
    n = len(V)
    I, J, W = [], [], []
    for a in range(3):
        i = F[:, a]
        j = F[:, (a + 1) % 3]
        k = F[:, (a + 2) % 3]
        u = V[i] - V[k]
        v = V[j] - V[k]
        cr = np.linalg.norm(np.cross(u, v), axis=1)
        cot = np.einsum("ij,ij->i", u, v) / np.maximum(cr, 1e-300)
        cot[cr <= 0] = 0.0
        I.append(i)
        J.append(j)
        W.append(0.5 * cot)
    I = np.concatenate(I)
    J = np.concatenate(J)
    W = np.concatenate(W)
    off = sp.coo_matrix((-W, (I, J)), shape=(n, n))
    off = off + off.T
    diag = -np.asarray(off.sum(axis=1)).ravel()
    L = (off + sp.diags(diag)).tocsc()
    A = face_areas(V, F)
    mass = np.zeros(n)
    for a in range(3):
        np.add.at(mass, F[:, a], A / 3.0)
    return L, mass


def gradient_operator(V, F):
    """Sparse (3F x V) operator: rows 3f..3f+2 give grad of a P1 function on face f."""
    V = np.asarray(V, dtype=float)
    F = np.asarray(F, dtype=np.int64)
    nf = len(F)
    x0, x1, x2 = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    nrm = np.cross(x1 - x0, x2 - x0)
    dbl = np.linalg.norm(nrm, axis=1)
    ok = dbl > 0
    nhat = np.zeros_like(nrm)
    nhat[ok] = nrm[ok] / dbl[ok, None]
    inv = np.zeros(nf)
    inv[ok] = 1.0 / dbl[ok]
    rows, cols, vals = [], [], []
    # grad phi_i = (n x e_i) / (2A), e_i the edge opposite i, counter-clockwise.
    opp = [(2, 1), (0, 2), (1, 0)]  # e_0 = x2 - x1, e_1 = x0 - x2, e_2 = x1 - x0
    for a, (p, q) in enumerate(opp):
        e = V[F[:, p]] - V[F[:, q]]
        g = np.cross(nhat, e) * inv[:, None]
        for d in range(3):
            rows.append(3 * np.arange(nf) + d)
            cols.append(F[:, a])
            vals.append(g[:, d])
    G = sp.coo_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
        shape=(3 * nf, len(V)),
    ).tocsr()
    return G, 0.5 * dbl


class HeatGeodesics:
    """Prefactored heat-method solver for one mesh."""

    def __init__(self, V, F, t_factor=1.0):
        V = np.asarray(V, dtype=float)
        F = np.asarray(F, dtype=np.int64)
        self.V, self.F = V, F
        self.n = len(V)
        L, mass = cotan_laplacian(V, F)
        self.L = L
        self.mass = mass
        self.area = float(mass.sum())
        edges = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
        h = np.linalg.norm(V[edges[:, 0]] - V[edges[:, 1]], axis=1).mean()
        self.t = t_factor * h * h
        self.G, self.face_area = gradient_operator(V, F)
        A = (sp.diags(mass) + self.t * L).tocsc()
        self._heat = spla.splu(A)
        # With a boundary, average the Neumann and Dirichlet heat solutions (Crane et al.,
        # section 3.2.2): the Neumann solution alone bends distances near the boundary.
        e = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
        ue, cnt = np.unique(e, axis=0, return_counts=True)
        bnd = np.zeros(self.n, dtype=bool)
        bnd[ue[cnt == 1].ravel()] = True
        self.boundary = bnd
        self._interior = np.flatnonzero(~bnd)
        self._heat_d = None
        if bnd.any() and len(self._interior):
            self._heat_d = spla.splu(A[self._interior][:, self._interior].tocsc())
        # Poisson: pin one vertex per connected component (L is singular).
        ncomp, labels = csgraph.connected_components(L, directed=False)
        self.labels = labels
        pins = np.array([np.flatnonzero(labels == c)[0] for c in range(ncomp)])
        keep = np.ones(self.n, dtype=bool)
        keep[pins] = False
        self._keep = np.flatnonzero(keep)
        self._poisson = spla.splu(L[self._keep][:, self._keep].tocsc())

    def distances(self, sources, batch=96, dtype=np.float32):
        """Rows: geodesic distance from each source to every vertex (inf across components)."""
        sources = np.asarray(sources, dtype=np.int64).ravel()
        out = np.empty((len(sources), self.n), dtype=dtype)
        wA = np.repeat(self.face_area, 3)
        for s0 in range(0, len(sources), batch):
            src = sources[s0:s0 + batch]
            rhs = np.zeros((self.n, len(src)))
            rhs[src, np.arange(len(src))] = 1.0
            u = self._heat.solve(rhs)
            if self._heat_d is not None:
                ud = np.zeros_like(u)
                ud[self._interior] = self._heat_d.solve(np.ascontiguousarray(rhs[self._interior]))
                u = 0.5 * (u + ud)
            g = (self.G @ u).reshape(-1, 3, len(src))
            norm = np.linalg.norm(g, axis=1, keepdims=True)
            X = np.where(norm > 0, -g / np.where(norm > 0, norm, 1.0), 0.0)
            X = X.reshape(-1, len(src)) * wA[:, None]
            b = self.G.T @ X
            phi = np.zeros((self.n, len(src)))
            phi[self._keep] = self._poisson.solve(np.ascontiguousarray(b[self._keep]))
            phi = phi - phi[src, np.arange(len(src))][None, :]
            phi = np.maximum(phi, 0.0)
            other = self.labels[:, None] != self.labels[src][None, :]
            phi[other] = np.inf
            out[s0:s0 + len(src)] = phi.T.astype(dtype)
        return out


def sample_pairs(pairs, max_pairs=500):
    """Deterministic subsample (fixed seed) of at most max_pairs ground-truth pairs."""
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    if len(pairs) <= max_pairs:
        return pairs
    rng = np.random.default_rng(12345)
    idx = np.sort(rng.choice(len(pairs), size=max_pairs, replace=False))
    return pairs[idx]


class PairEvaluator:
    """Distance fields from the (sampled) ground-truth targets j, reusable for many maps."""

    def __init__(self, V, F, pairs, max_pairs=500, solver=None):
        self.solver = solver if solver is not None else HeatGeodesics(V, F)
        self.pairs = sample_pairs(pairs, max_pairs)
        self.targets, inv = np.unique(self.pairs[:, 1], return_inverse=True)
        self._row = inv.ravel()
        self.fields = self.solver.distances(self.targets)
        self.scale = np.sqrt(self.solver.area)

    def errors(self, T):
        """Per sampled pair (i, j): geodesic distance d(T[i], j) / sqrt(area)."""
        T = np.asarray(T, dtype=np.int64)
        img = T[self.pairs[:, 0]]
        return self.fields[self._row, img].astype(float) / self.scale


def pair_errors(V, F, T, pairs, max_pairs=500, solver=None):
    """Geodesic error of map T on ground-truth pairs (i, j): d(T[i], j) / sqrt(total area).

    At most max_pairs pairs are used (a deterministic sample) when the ground truth is larger;
    the sources of the heat method are the distinct j of the sample.
    """
    return PairEvaluator(V, F, pairs, max_pairs=max_pairs, solver=solver).errors(T)
