"""Point clouds made from a mesh's vertices, clean or degraded, with the link back to the mesh so
that a cloud's map is scored on the mesh's ground truth and geodesics (tests and scripts/points).

Every kind is deterministic for a given seed. Lengths are in units of sqrt(area) of the mesh."""

from __future__ import annotations

import numpy as np

KINDS = ("clean", "noise0.5", "noise1", "uneven", "holes", "outliers")
HOLES = 3               # patches removed ...
HOLE_SHARE = 0.02       # ... each about this share of the area
OUTLIER_SHARE = 0.01    # points added off the surface ...
OUTLIER_OFFSET = (0.05, 0.15)  # ... at these distances from it
DENSITY_RATIO = 4.0     # uneven: densest / sparsest sampling


def mesh_area(V, F):
    return float(0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1).sum())


def make_cloud(V, F, kind, seed=0):
    """(P, origin, real): the cloud's points P (m, 3); origin[i] the mesh vertex point i stands for
    (an outlier: the vertex it was pushed off from); real[i] False for outliers."""
    V = np.asarray(V, dtype=np.float64)
    n = len(V)
    rng = np.random.default_rng(seed)
    scale = np.sqrt(mesh_area(V, F))
    keep = np.arange(n)
    P = V.copy()
    if kind.startswith("noise"):
        sigma = float(kind[len("noise"):]) / 100 * scale
        P = V + rng.normal(0.0, sigma, V.shape)
    elif kind == "uneven":
        axis = np.linalg.svd(V - V.mean(0), full_matrices=False)[2][0]
        t = (V - V.mean(0)) @ axis
        t = (t - t.min()) / max(t.max() - t.min(), 1e-300)
        keep = np.flatnonzero(rng.random(n) < (1 + (DENSITY_RATIO - 1) * t) / DENSITY_RATIO)
    elif kind == "holes":
        radius = np.sqrt(HOLE_SHARE / np.pi) * scale
        gone = np.zeros(n, bool)
        for c in rng.choice(n, HOLES, replace=False):
            gone |= np.linalg.norm(V - V[c], axis=1) < radius
        keep = np.flatnonzero(~gone)
    elif kind == "outliers":
        m = max(1, int(round(OUTLIER_SHARE * n)))
        base = rng.choice(n, m, replace=False)
        direction = rng.normal(size=(m, 3))
        direction /= np.linalg.norm(direction, axis=1, keepdims=True)
        offset = rng.uniform(*OUTLIER_OFFSET, size=(m, 1)) * scale
        # Spread through the cloud, not appended: a reader must not rely on their position.
        P = np.vstack([V, V[base] + direction * offset])
        origin = np.concatenate([np.arange(n), base])
        real = np.concatenate([np.ones(n, bool), np.zeros(m, bool)])
        order = rng.permutation(len(P))
        return P[order], origin[order], real[order]
    elif kind != "clean":
        raise ValueError("unknown cloud kind %r (one of %s)" % (kind, ", ".join(KINDS)))
    return P[keep], keep, np.ones(len(keep), bool)


def cloud_map_on_mesh(cloud_map, origin, real, n):
    """The cloud's map as a map of the mesh's n vertices: vertex origin[i] of a real point i goes
    to origin[cloud_map[i]] (an outlier image: the vertex it was pushed off from); vertices with
    no point map to themselves (score them only through pairs whose source has a point)."""
    mesh_map = np.arange(n)
    src = np.flatnonzero(real)
    mesh_map[origin[src]] = origin[np.asarray(cloud_map)[src]]
    return mesh_map


def pairs_in_cloud(pairs, origin, real, n):
    """The ground-truth pairs (i, j) of the mesh whose source i and target j both have a point."""
    present = np.zeros(n, bool)
    present[origin[real]] = True
    pairs = np.asarray(pairs)
    return pairs[present[pairs[:, 0]] & present[pairs[:, 1]]]
