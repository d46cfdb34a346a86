"""Synthetic meshes whose symmetry group is known exactly, with every element's vertex map.

Each shape is a base surface (a latitude-longitude sphere, a torus or a cube's sphere, every quad
split into four triangles about its centre) whose vertices and triangles a finite group G of
orthogonal matrices maps onto themselves, deformed by a function that commutes with G only. Each
element g of G then maps vertex i to the vertex j with g U[i] = U[j] on the base surface, which is
its exact ground truth; an element's type (orientation-reversing or not, its order) is that of g.

group_shape(name) returns a shapes.Shape whose `symmetries` hold every element but the identity,
named '<kind><order>_<k>' (kind: 'rotation' preserves orientation, 'reflection' is an
orientation-reversing involution, 'rotoreflection' any other orientation-reversing element), and
whose `group` is the group's Schoenflies name and order.
"""

from __future__ import annotations

import numpy as np

from shapes import Shape, match_map


# ---------------------------------------------------------------------------
# groups of 3x3 orthogonal matrices


def rotation_z(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def mirror(axis):
    """The reflection that negates coordinate `axis`."""
    M = np.eye(3)
    M[axis, axis] = -1.0
    return M


def closure(generators):
    """Every product of the generators (the group they generate), the identity first."""
    elements = [np.eye(3)]
    frontier = [np.eye(3)]
    key = lambda M: tuple(np.round(M, 8).ravel())  # noqa: E731
    seen = {key(elements[0])}
    while frontier:
        new = []
        for M in frontier:
            for g in generators:
                P = g @ M
                if key(P) not in seen:
                    seen.add(key(P))
                    elements.append(P)
                    new.append(P)
        frontier = new
        if len(elements) > 200:
            raise AssertionError("the generators do not generate a finite group of this size")
    return elements


def element_kind(g):
    """('identity' | 'rotation' | 'reflection' | 'rotoreflection', order) of an orthogonal g."""
    order, P = 1, g.copy()
    while not np.allclose(P, np.eye(3), atol=1e-8):
        P = P @ g
        order += 1
    if order == 1:
        return "identity", 1
    if np.linalg.det(g) > 0:
        return "rotation", order
    return ("reflection" if order == 2 else "rotoreflection"), order


def group_maps(U, elements):
    """{name: vertex map} for every element but the identity (U: the base surface's vertices)."""
    maps, counts = {}, {}
    for g in elements[1:]:
        kind, order = element_kind(g)
        stem = "%s%d" % (kind, order)
        counts[stem] = counts.get(stem, 0) + 1
        maps["%s_%d" % (stem, counts[stem])] = match_map(U, U @ g.T)
    return maps


# ---------------------------------------------------------------------------
# base surfaces: every quad split into four triangles about its centre, so that the triangles
# are as symmetric as the vertices (a quad's diagonal is not mirror-symmetric)


def _split_quads(corner_index, centre_index):
    """Triangles (counter-clockwise as the quads are) of quads a-b-c-d with centre e."""
    a, b, c, d = corner_index
    e = centre_index
    return np.concatenate([np.stack(t, axis=1) for t in ((a, b, e), (b, c, e), (c, d, e), (d, a, e))])


def latitude_longitude_sphere(n_lat, n_lon):
    """Unit sphere: poles, n_lat - 1 rings of n_lon vertices (longitude 2 pi j / n_lon), and a
    vertex at the centre of every quad between rings. Its symmetries: rotations about z by
    multiples of 2 pi / n_lon, the mirrors through z, and z -> -z."""
    theta = np.pi * np.arange(1, n_lat) / n_lat
    phi = 2 * np.pi * np.arange(n_lon) / n_lon
    T, P = np.meshgrid(theta, phi, indexing="ij")
    rings = np.stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)], axis=-1).reshape(-1, 3)
    tc = np.pi * (np.arange(1, n_lat - 1) + 0.5) / n_lat
    pc = 2 * np.pi * (np.arange(n_lon) + 0.5) / n_lon
    TC, PC = np.meshgrid(tc, pc, indexing="ij")
    centres = np.stack([np.sin(TC) * np.cos(PC), np.sin(TC) * np.sin(PC), np.cos(TC)], axis=-1).reshape(-1, 3)
    north, south = 0, 1
    ring = lambda i, j: 2 + i * n_lon + (j % n_lon)  # noqa: E731  (ring i = 0 .. n_lat - 2)
    centre0 = 2 + (n_lat - 1) * n_lon
    U = np.concatenate([[[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]], rings, centres])
    j = np.arange(n_lon)
    faces = [np.stack([np.full(n_lon, north), ring(0, j), ring(0, j + 1)], axis=1),
             np.stack([np.full(n_lon, south), ring(n_lat - 2, j + 1), ring(n_lat - 2, j)], axis=1)]
    for i in range(n_lat - 2):
        faces.append(_split_quads((ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1)),
                                  centre0 + i * n_lon + j))
    return U, np.concatenate(faces)


def torus(n_u, n_v, R=2.0, r=0.6):
    """Torus about z (centre circle radius R, tube radius r): an n_u x n_v grid with quad centres.
    Its symmetries: rotations about z by multiples of 2 pi / n_u, the mirrors through z, z -> -z."""
    def points(u, v):
        U_, V_ = np.meshgrid(u, v, indexing="ij")
        rho = R + r * np.cos(V_)
        return np.stack([rho * np.cos(U_), rho * np.sin(U_), r * np.sin(V_)], axis=-1).reshape(-1, 3)
    u = 2 * np.pi * np.arange(n_u) / n_u
    v = 2 * np.pi * np.arange(n_v) / n_v
    grid = lambda i, j: (i % n_u) * n_v + (j % n_v)  # noqa: E731
    U = np.concatenate([points(u, v), points(u + np.pi / n_u, v + np.pi / n_v)])
    I, J = np.meshgrid(np.arange(n_u), np.arange(n_v), indexing="ij")
    I, J = I.ravel(), J.ravel()
    F = _split_quads((grid(I, J), grid(I + 1, J), grid(I + 1, J + 1), grid(I, J + 1)), n_u * n_v + I * n_v + J)
    return U, F


def cube_sphere(m):
    """Unit sphere from a cube's faces, each an m x m grid (equal angles) with quad centres,
    projected radially. Its symmetries: the cube's 48 (every signed permutation of x, y, z)."""
    s = np.tan(np.linspace(-np.pi / 4, np.pi / 4, m + 1))
    sc = np.tan(np.pi / 4 * (np.arange(m) + 0.5) * 2 / m - np.pi / 4)
    points, faces = {}, []
    key = lambda p: tuple(np.round(p, 9))  # noqa: E731

    def index(p):
        k = key(p)
        if k not in points:
            points[k] = (len(points), p)
        return points[k][0]
    for axis in range(3):
        for sign in (1.0, -1.0):
            a, b = (axis + 1) % 3, (axis + 2) % 3
            def at(x, y):
                p = np.zeros(3)
                p[axis], p[a], p[b] = sign, x, y
                return index(p)
            for i in range(m):
                for j in range(m):
                    quad = [at(s[i], s[j]), at(s[i + 1], s[j]), at(s[i + 1], s[j + 1]), at(s[i], s[j + 1])]
                    if sign < 0:
                        quad = quad[::-1]
                    e = at(sc[i], sc[j])
                    faces += [(quad[0], quad[1], e), (quad[1], quad[2], e), (quad[2], quad[3], e), (quad[3], quad[0], e)]
    U = np.zeros((len(points), 3))
    for i, p in points.values():
        U[i] = p
    return U / np.linalg.norm(U, axis=1, keepdims=True), np.asarray(faces, dtype=np.int64)


def signed_permutations():
    out = []
    for perm in ((0, 1, 2), (1, 2, 0), (2, 0, 1), (1, 0, 2), (0, 2, 1), (2, 1, 0)):
        for sx in (1, -1):
            for sy in (1, -1):
                for sz in (1, -1):
                    M = np.zeros((3, 3))
                    for row, (col, sgn) in enumerate(zip(perm, (sx, sy, sz))):
                        M[row, col] = sgn
                    out.append(M)
    return out


def _outward(V, F):
    """F with every triangle turned outward when the (closed) surface's volume is negative."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    volume = np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0
    return F if volume > 0 else F[:, ::-1].copy()


# ---------------------------------------------------------------------------
# the shapes


def star(n, n_lat=28, n_lon=None):
    """A domed star: a sphere with n arms round its equator, tilted upwards (so that z -> -z is
    not a symmetry), flattened. Group C_nv (dihedral, order 2n): n rotations, n reflections."""
    n_lon = n_lon or (8 * n if n >= 6 else 10 * n)
    U, F = latitude_longitude_sphere(n_lat, n_lon)
    theta = np.arccos(np.clip(U[:, 2], -1, 1))
    phi = np.arctan2(U[:, 1], U[:, 0])
    arm = ((1 + np.cos(n * phi)) / 2) ** 6 * np.exp(-((theta - 0.42 * np.pi) / 0.3) ** 2)
    V = U * (1.0 + 1.2 * arm)[:, None]
    V[:, 2] *= 0.7
    elements = closure([rotation_z(2 * np.pi / n), mirror(1)])
    return Shape("star%d" % n, V, _outward(V, F), group_maps(U, elements),
                 "domed star with %d arms: group C%dv (order %d)" % (n, n, 2 * n)), "C%dv" % n, len(elements)


def pinwheel(n, n_lat=28, n_lon=None):
    """The domed star with a smaller spur beside each arm, on the same side of each (0.3 of the
    way to the next arm): rotations only, no mirror. Group C_n (order n)."""
    n_lon = n_lon or 10 * n
    U, F = latitude_longitude_sphere(n_lat, n_lon)
    theta = np.arccos(np.clip(U[:, 2], -1, 1))
    phi = np.arctan2(U[:, 1], U[:, 0])
    spur = phi - 0.3 * 2 * np.pi / n
    profile = ((1 + np.cos(n * phi)) / 2) ** 6 + 0.6 * ((1 + np.cos(n * spur)) / 2) ** 16
    arm = profile * np.exp(-((theta - 0.42 * np.pi) / 0.3) ** 2)
    V = U * (1.0 + 1.2 * arm)[:, None]
    V[:, 2] *= 0.7
    elements = closure([rotation_z(2 * np.pi / n)])
    return Shape("pinwheel%d" % n, V, _outward(V, F), group_maps(U, elements),
                 "domed pinwheel with %d arms, a spur beside each on one side: group C%d (order %d)" % (n, n, n)), \
        "C%d" % n, len(elements)


def ring(n, n_u=None, n_v=24):
    """A torus with n bumps round its outer equator. Group D_nh (order 4n)."""
    n_u = n_u or 12 * n
    U, F = torus(n_u, n_v)
    u = np.arctan2(U[:, 1], U[:, 0])
    rho = np.hypot(U[:, 0], U[:, 1])
    v = np.arctan2(U[:, 2], rho - 2.0)
    bump = ((1 + np.cos(n * u)) / 2) ** 4 * np.exp(-(v / 0.8) ** 2)
    tube = 0.6 * (1.0 + 0.7 * bump)
    centre = np.stack([2.0 * np.cos(u), 2.0 * np.sin(u), np.zeros_like(u)], axis=1)
    out = np.stack([np.cos(v) * np.cos(u), np.cos(v) * np.sin(u), np.sin(v)], axis=1)
    V = centre + tube[:, None] * out
    elements = closure([rotation_z(2 * np.pi / n), mirror(1), mirror(2)])
    return Shape("ring%d" % n, V, _outward(V, F), group_maps(U, elements),
                 "torus with %d bumps: group D%dh (order %d)" % (n, n, 4 * n)), "D%dh" % n, len(elements)


def rounded_cube(m=20, p=8.0):
    """A cube with rounded edges and corners (|x|^p + |y|^p + |z|^p = 1). Group O_h (48)."""
    U, F = cube_sphere(m)
    V = U / (np.abs(U) ** p).sum(axis=1, keepdims=True) ** (1.0 / p)
    elements = closure(signed_permutations())
    return Shape("rounded_cube", V, _outward(V, F), group_maps(U, elements),
                 "rounded cube: group Oh (order 48)"), "Oh", len(elements)


def bumpy_sphere(m=20):
    """A sphere with a bump at each of its 6 axis points and 8 cube corners, of two sizes, as
    classic/bumpy's octahedral bumps. Group O_h (48)."""
    U, F = cube_sphere(m)
    axes = np.concatenate([np.eye(3), -np.eye(3)])
    corners = np.array([[x, y, z] for x in (1, -1) for y in (1, -1) for z in (1, -1)]) / np.sqrt(3)
    bumps = (0.35 * np.exp(-((U[:, None, :] - axes[None]) ** 2).sum(-1) / 0.35 ** 2).sum(1)
             + 0.2 * np.exp(-((U[:, None, :] - corners[None]) ** 2).sum(-1) / 0.3 ** 2).sum(1))
    V = U * (1.0 + bumps)[:, None]
    elements = closure(signed_permutations())
    return Shape("bumpy_sphere", V, _outward(V, F), group_maps(U, elements),
                 "sphere with 14 bumps: group Oh (order 48)"), "Oh", len(elements)


# name -> (generator returning (Shape, group name, group order))
GROUP_SHAPES = {
    "star3": lambda: star(3),
    "star5": lambda: star(5),
    "star8": lambda: star(8),
    "pinwheel5": lambda: pinwheel(5),
    "ring6": lambda: ring(6),
    "rounded_cube": rounded_cube,
    "bumpy_sphere": bumpy_sphere,
}


def group_shape(name):
    """(Shape with every non-identity element's map, group name, group order)."""
    return GROUP_SHAPES[name]()
