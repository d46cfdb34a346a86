"""Minimal, order-preserving mesh readers/writers used by the tests.

The readers keep the file's own vertex order (the symmetry maps written by
gisym and the ground-truth pair files refer to it), so we do not rely on a
general-purpose loader that may merge or reorder vertices.
"""

from __future__ import annotations

import os

import numpy as np


def write_off(path, V, F):
    V = np.asarray(V, dtype=float)
    F = np.asarray(F, dtype=np.int64)
    with open(path, "w") as fh:
        fh.write("OFF\n%d %d 0\n" % (len(V), len(F)))
        for p in V:
            fh.write("%.17g %.17g %.17g\n" % (p[0], p[1], p[2]))
        for f in F:
            fh.write("3 %d %d %d\n" % (f[0], f[1], f[2]))


def write_obj(path, V, F):
    V = np.asarray(V, dtype=float)
    F = np.asarray(F, dtype=np.int64)
    with open(path, "w") as fh:
        for p in V:
            fh.write("v %.17g %.17g %.17g\n" % (p[0], p[1], p[2]))
        for f in F:
            fh.write("f %d %d %d\n" % (f[0] + 1, f[1] + 1, f[2] + 1))


def write_ply_ascii(path, V, F):
    V = np.asarray(V, dtype=float)
    F = np.asarray(F, dtype=np.int64)
    with open(path, "w") as fh:
        fh.write("ply\nformat ascii 1.0\nelement vertex %d\nproperty double x\nproperty double y\n"
                 "property double z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n"
                 % (len(V), len(F)))
        for p in V:
            fh.write("%.17g %.17g %.17g\n" % (p[0], p[1], p[2]))
        for f in F:
            fh.write("3 %d %d %d\n" % (f[0], f[1], f[2]))


def write_ply_binary(path, V, F):
    V = np.asarray(V, dtype="<f8")
    F = np.asarray(F, dtype="<i4")
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        "element vertex %d\nproperty double x\nproperty double y\nproperty double z\n"
        "element face %d\nproperty list uchar int vertex_indices\nend_header\n"
        % (len(V), len(F))
    )
    face_dtype = np.dtype([("n", "u1"), ("idx", "<i4", (3,))])
    faces = np.empty(len(F), dtype=face_dtype)
    faces["n"] = 3
    faces["idx"] = F
    with open(path, "wb") as fh:
        fh.write(header.encode("ascii"))
        fh.write(V.tobytes())
        fh.write(faces.tobytes())


def write_sym(path, pairs, comment):
    with open(path, "w") as fh:
        for line in comment.splitlines():
            fh.write("# %s\n" % line)
        for i, j in pairs:
            fh.write("%d %d\n" % (i, j))


def _triangulate(polys):
    tris = []
    for poly in polys:
        for k in range(1, len(poly) - 1):
            tris.append((poly[0], poly[k], poly[k + 1]))
    return np.asarray(tris, dtype=np.int64).reshape(-1, 3)


def _tokens_off(text):
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            yield line


def read_off(path):
    with open(path, "r") as fh:
        lines = list(_tokens_off(fh.read()))
    head = lines[0]
    if not head.upper().endswith("OFF"):
        raise ValueError("%s: not an OFF file" % path)
    rest = head[head.upper().rfind("OFF") + 3:].split()
    li = 1
    if rest:
        counts = rest
    else:
        counts = lines[1].split()
        li = 2
    nv, nf = int(counts[0]), int(counts[1])
    V = np.array([[float(t) for t in lines[li + k].split()[:3]] for k in range(nv)])
    polys = []
    for k in range(nf):
        toks = lines[li + nv + k].split()
        n = int(toks[0])
        polys.append([int(t) for t in toks[1:1 + n]])
    return V, _triangulate(polys)


def read_obj(path):
    verts, polys = [], []
    with open(path, "r") as fh:
        for line in fh:
            if line.startswith("v "):
                verts.append([float(t) for t in line.split()[1:4]])
            elif line.startswith("f "):
                idx = []
                for tok in line.split()[1:]:
                    k = int(tok.split("/")[0])
                    idx.append(k - 1 if k > 0 else len(verts) + k)
                polys.append(idx)
    return np.asarray(verts, dtype=float), _triangulate(polys)


def read_ply(path):
    # trimesh keeps the vertex order of a PLY file when process=False.
    import trimesh

    m = trimesh.load(path, process=False, force="mesh")
    return np.asarray(m.vertices, dtype=float), np.asarray(m.faces, dtype=np.int64)


def read_mesh(path):
    ext = os.path.splitext(str(path))[1].lower()
    if ext == ".off":
        return read_off(path)
    if ext == ".obj":
        return read_obj(path)
    if ext == ".ply":
        return read_ply(path)
    if ext == ".stl":
        import trimesh

        m = trimesh.load(path, process=False, force="mesh")
        return np.asarray(m.vertices, dtype=float), np.asarray(m.faces, dtype=np.int64)
    raise ValueError("unsupported mesh extension: %s" % path)


def read_sym(path):
    """Ground-truth pairs: '# comment' lines, then 'i j' lines. Returns (n, 2) int array."""
    rows = []
    with open(path) as fh:
        for line in fh:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            a, b = line.split()[:2]
            rows.append((int(a), int(b)))
    return np.asarray(rows, dtype=np.int64).reshape(-1, 2)


def read_symmetry_file(path):
    """Parse a gisym symmetry-<k>.txt file: returns (header dict, map array).

    Header lines are '# key: value'; every other non-empty line must be one integer.
    """
    header = {}
    values = []
    with open(path) as fh:
        for lineno, line in enumerate(fh, 1):
            s = line.strip()
            if s.startswith("#"):
                body = s[1:].strip()
                if ":" in body:
                    k, v = body.split(":", 1)
                    header[k.strip()] = v.strip()
                continue
            if not s:
                continue
            try:
                values.append(int(s))
            except ValueError:
                raise ValueError("%s:%d: not an integer: %r" % (path, lineno, s))
    return header, np.asarray(values, dtype=np.int64)

