"""Invariance: the symmetries and maps of `gisym detect` do not depend on the input's vertex
order, position, orientation in space or scale (issue 24).

For each mesh we run `gisym detect --threads 1` on the mesh as read and rewritten by
meshfiles.write_off (%.17g: every double kept), and on these changes of it, written by the same
writer:
  permute    a random permutation of the vertex order (faces renumbered, face order kept);
             the maps are read back through the permutation;
  translate  moved by about 20 bounding-box diagonals;
  rotate     a generic rotation (axis (1, 2, 3), 0.7 rad; not axis-aligned);
  scale37.5  and scale0.001: uniform scales;
  combined   all at once: permuted, rotated, scaled by 1/1000 and moved.
Compared with the original run, per symmetry k: the number of symmetries, sign sequence and
orientation, the share of vertices whose image differs, and, on the original mesh (heat-method
geodesics of geodesic.py), the distance / sqrt(area) between the two images of each differing
vertex: a vertex sent to a neighbour of its former image (about 0.01 sqrt(area) on these
meshes) is not a different map; a share of vertices sent more than FAR = 0.05 sqrt(area) away is.

Why the changes are not all bit-exact: gisym centres the mesh and scales it to unit area
first, so a translation, rotation or scale changes only the last bits of the coordinates it
works on, and a permutation the order of every sum (eigenvalues the same to about 1e-12). Every
subsample the detection and the final maps take (queries, distortion samples, refinement
samples) is a leading part of intrinsic_vertex_order (src/vertex_order.cpp), which moves with
the vertices; so the maps come out the same. Before that order, index-strided subsamples
changed with a permutation and moved up to 35% of the images to a neighbouring vertex (SCAPE
mesh000) and lost FAUST tr_reg_000's symmetry-1. The measured numbers are printed with -s.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from geodesic import HeatGeodesics, PairEvaluator, total_area
from gisym_io import REPO, run_gisym, validate_outputs
from meshfiles import read_mesh, read_sym, write_off

FAR = 0.05  # sqrt(area): images further apart than this are a different map, not a neighbour
TRANSFORMS = ("permute", "translate", "rotate", "scale37.5", "scale0.001", "combined")
MAX_GEODESIC_SAMPLES = 300  # differing vertices whose geodesic size is measured (evenly strided)


def rotation_matrix(axis=(1.0, 2.0, 3.0), angle=0.7):
    a = np.asarray(axis, dtype=float)
    a /= np.linalg.norm(a)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def transform(name, V, F, seed=24):
    """(V', F', q): the changed mesh and q[i] = the new index of input vertex i."""
    n = len(V)
    q = np.arange(n)
    diag = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
    shift = np.array([17.3, -11.9, 5.6]) * diag
    if name in ("permute", "combined"):
        q = np.random.default_rng(seed).permutation(n)
    W = V
    if name in ("rotate", "combined"):
        W = W @ rotation_matrix().T
    if name == "scale37.5":
        W = W * 37.5
    if name in ("scale0.001", "combined"):
        W = W * 0.001
        shift = shift * 0.001
    if name in ("translate", "combined"):
        W = W + shift
    V2 = np.empty_like(W)
    V2[q] = W
    return V2, q[F], q


class Run:
    """One detect run's maps, in the input's vertex order, and its report."""

    def __init__(self, outdir, n_vertices, q):
        out = validate_outputs(outdir, n_vertices)
        self.report = out.report
        inv = np.argsort(q)  # new index -> input index
        self.maps = [inv[m[q]] for m in out.maps]
        self.signs = [s["sign_sequence"] for s in out.symmetries]
        self.orientations = [s["orientation"] for s in out.symmetries]


def detect(mesh, outdir, n_vertices, q, extra=()):
    res = run_gisym(["detect", mesh, "-o", outdir, "--quiet", "--threads", "1"] + list(extra), timeout=600)
    assert res.returncode == 0, "%s: exit %d: %s" % (mesh, res.returncode, res.stderr[-500:])
    return Run(outdir, n_vertices, q)


class Case:
    """A mesh, its original run, and the comparison of each change's run with it."""

    def __init__(self, label, path, workdir, extra=(), truth=None):
        self.label = label
        self.truth = Path(truth) if truth and Path(truth).is_file() else None
        self._pairs = None
        self.V, self.F = read_mesh(path)
        self.workdir = Path(workdir)
        self.workdir.mkdir(parents=True, exist_ok=True)
        self.extra = tuple(extra)
        n = len(self.V)
        mesh = self.workdir / "original.off"
        write_off(str(mesh), self.V, self.F)
        self.original = detect(mesh, self.workdir / "original", n, np.arange(n), self.extra)
        self._geodesics = None
        self.results = {}
        E = np.concatenate([self.F[:, [0, 1]], self.F[:, [1, 2]], self.F[:, [2, 0]]])
        self.edge = float(np.linalg.norm(self.V[E[:, 0]] - self.V[E[:, 1]], axis=1).mean()
                          / math.sqrt(total_area(self.V, self.F)))  # mean edge / sqrt(area)

    def geodesics(self):
        if self._geodesics is None:
            self._geodesics = HeatGeodesics(self.V, self.F)
        return self._geodesics

    def within(self, m):
        """Share of the ground-truth pairs (at most 500) that map m puts within FAR of their image."""
        if self.truth is None:
            return float("nan")
        if self._pairs is None:
            self._pairs = PairEvaluator(self.V, self.F, read_sym(self.truth), solver=self.geodesics())
        return float(np.mean(self._pairs.errors(m) <= FAR))

    def compare(self, name):
        if name in self.results:
            return self.results[name]
        V2, F2, q = transform(name, self.V, self.F)
        mesh = self.workdir / ("%s.off" % name)
        write_off(str(mesh), V2, F2)
        run = detect(mesh, self.workdir / name, len(self.V), q, self.extra)
        a, b = self.original, run
        # Symmetry k of the original against the changed run's symmetry of the same sign sequence
        # and orientation (two of nearly the same rank may swap places).
        match = []
        for k, key in enumerate(zip(a.signs, a.orientations)):
            same = [j for j, other in enumerate(zip(b.signs, b.orientations)) if other == key]
            match.append(same[0] if same else (k if k < len(b.maps) else None))
        r = {"mesh": self.label, "transform": name, "n": (len(a.maps), len(b.maps)),
             "signs": (a.signs, b.signs), "orientations": (a.orientations, b.orientations),
             "same_symmetries": sorted(zip(a.signs, a.orientations)) == sorted(zip(b.signs, b.orientations)),
             "same_order": a.signs == b.signs and a.orientations == b.orientations, "match": match,
             "edge": self.edge, "differ": [], "far": [], "median_distance": [], "p90_distance": []}
        for ma, j in zip(a.maps, match):
            if j is None:
                for key in ("differ", "far", "median_distance", "p90_distance"):
                    r[key].append(float("nan"))
                continue
            mb = b.maps[j]
            diff = np.flatnonzero(ma != mb)
            r["differ"].append(len(diff) / len(ma))
            if len(diff) == 0:
                r["far"].append(0.0)
                r["median_distance"].append(0.0)
                r["p90_distance"].append(0.0)
                continue
            pick = diff[np.linspace(0, len(diff) - 1, min(len(diff), MAX_GEODESIC_SAMPLES)).round().astype(int)]
            pick = np.unique(pick)
            g = self.geodesics()
            rows = g.distances(ma[pick])
            d = rows[np.arange(len(pick)), mb[pick]].astype(float) / math.sqrt(g.area)
            r["far"].append(float(np.mean(d > FAR)) * len(diff) / len(ma))  # share of all vertices
            r["median_distance"].append(float(np.median(d)))
            r["p90_distance"].append(float(np.percentile(d, 90)))
        r["within"] = (self.within(a.maps[0]), self.within(b.maps[match[0]]) if match[0] is not None else float("nan"))
        r["report"] = report_differences(a.report, b.report)
        self.results[name] = r
        return r


def ranking(rep):
    """Each reported symmetry's ranking key: retention - penalty * fixed region (or share)."""
    penalty = rep["options"]["fixed-share-penalty"]
    out = []
    for s in rep["symmetries"]:
        c = rep["candidates"][s["candidate"]]
        out.append(round(c["retention"] - penalty * (c["fixed_region"] if c["fixed_region"] >= 0 else c["fixed_share"]), 5))
    return out


def report_differences(ra, rb):
    """The report.json fields that tell which stage made two runs differ."""
    ev_a, ev_b = np.asarray(ra["eigenvalues"]), np.asarray(rb["eigenvalues"])
    m = min(len(ev_a), len(ev_b), 31)
    rel = np.abs(ev_a[1:m] - ev_b[1:m]) / np.maximum(np.abs(ev_a[1:m]), 1e-300)
    cand = lambda r: [(c["sign_sequence"], c["source"]) for c in r["candidates"]]  # noqa: E731
    out = {
        "eigenvalue_rel": float(rel.max()) if len(rel) else 0.0,
        "same_signature": ra["signature"] == rb["signature"] and ra["repeated"] == rb["repeated"],
        "pair_rotations": ([(p["coordinates"], round(p["angle_degrees"], 2)) for p in ra["pair_rotations"]],
                           [(p["coordinates"], round(p["angle_degrees"], 2)) for p in rb["pair_rotations"]]),
        "negative": ([e["negative"] for e in ra["eigenfunctions"]] == [e["negative"] for e in rb["eigenfunctions"]]),
        "same_candidates": cand(ra) == cand(rb),
        "solved_vertices": (ra["mesh"].get("solved_vertices"), rb["mesh"].get("solved_vertices")),
        "symmetries": [],
        "ranking": (ranking(ra), ranking(rb)),
    }
    for sa, sb in zip(ra["symmetries"], rb["symmetries"]):
        out["symmetries"].append({k: (sa.get(k), sb.get(k)) for k in
                                  ("score", "retention", "distortion", "fixed_share", "involution_share")})
    return out


def table_line(r):
    share = lambda xs: "/".join("%.2f%%" % (100 * x) for x in xs) or "-"  # noqa: E731
    dist = lambda xs: "/".join("%.4f" % x for x in xs) or "-"  # noqa: E731
    rep = r["report"]
    same = "same" if r["same_order"] else ("reordered" if r["same_symmetries"] else "DIFFER")
    return "%-32s %-10s %5s %9s %-22s %-22s %-20s edge %.4f gt0 %.3f->%.3f ev %.1e%s" % (
        r["mesh"], r["transform"], "%d/%d" % r["n"], same, share(r["differ"]), share(r["far"]),
        dist(r["median_distance"]), r["edge"], r["within"][0], r["within"][1], rep["eigenvalue_rel"], "" if rep["same_candidates"] else " cand.differ")


TABLE_HEAD = "%-32s %-10s %5s %9s %-22s %-22s %-20s" % (
    "mesh", "transform", "syms", "signs", "differing per sym", "> 0.05 sqrt(A) per sym", "median dist/sqrt(A)")


def print_result(r):
    print("\n" + TABLE_HEAD + "\n" + table_line(r))
    rep = r["report"]
    if not r["same_order"] or not rep["same_candidates"]:
        print("  signs %s -> %s; orientations %s -> %s; ranking %s -> %s" % (
            r["signs"][0], r["signs"][1], *r["orientations"], *rep["ranking"]))
    if rep["pair_rotations"][0] != rep["pair_rotations"][1]:
        print("  pair rotations %s -> %s" % rep["pair_rotations"])
    for k, s in enumerate(rep["symmetries"]):
        print("  symmetry-%d: %s" % (k, json.dumps(s)))


def check(r, max_differ, max_far, all_symmetries=True, same_order=True):
    """Symmetry-0 (all symmetries, unless all_symmetries is False) the same sign sequence and
    orientation, in the same order (unless same_order is False); per symmetry compared, at most
    `max_differ` of the vertices with another image, at most `max_far` sent further than FAR."""
    assert r["n"][0] >= 1, "%s: no symmetry on the original" % r["mesh"]
    what = "%s %s" % (r["mesh"], r["transform"])
    first = lambda i: (r["signs"][i][:1], r["orientations"][i][:1])  # noqa: E731
    assert first(0) == first(1) or not same_order, "%s: symmetry-0 %s -> %s" % (what, first(0), first(1))
    if all_symmetries:
        assert r["n"][0] == r["n"][1], "%s: %d symmetries, %d after" % (what, *r["n"])
        assert r["same_symmetries"], "%s: %s" % (what, (r["signs"], r["orientations"]))
        if same_order:
            assert r["same_order"], "%s: %s" % (what, r["signs"])
    for k in range(len(r["differ"]) if all_symmetries else 1):
        assert r["differ"][k] <= max_differ, "%s symmetry-%d: %.2f%% of the images differ (at most %.2f%%)" % (
            what, k, 100 * r["differ"][k], 100 * max_differ)
        assert r["far"][k] <= max_far, "%s symmetry-%d: %.2f%% sent further than %.2f sqrt(area) (at most %.2f%%)" \
            % (what, k, 100 * r["far"][k], FAR, 100 * max_far)


# ---------------------------------------------------------------------------------------------
# The limit, for every change. Measured with --threads 1 on this machine (AMD EPYC, x86-64-v3
# build): every image the same (0.00%) on every mesh and change of this file.

MAX_DIFFER = 0.01  # share of the vertices with another image, per symmetry
MAX_FAR = 0.002  # share sent further than FAR from their image as read
MAX_WITHIN_LOSS = 0.01  # symmetry-0's ground-truth pairs within FAR, as read -> changed


def check_invariant(r):
    """Every symmetry the same sign sequence and orientation, in the same order; per symmetry at
    most MAX_DIFFER of the images differ (measured 0), at most MAX_FAR are sent further than
    FAR; symmetry-0 at most MAX_WITHIN_LOSS worse on the ground-truth pairs. The margins leave
    room for a rounding flip of a near-tie (a subsample's hash, a nearest neighbour)."""
    check(r, max_differ=MAX_DIFFER, max_far=MAX_FAR)
    if not math.isnan(r["within"][0]):
        assert r["within"][1] >= r["within"][0] - MAX_WITHIN_LOSS, \
            "%s %s: ground-truth pairs within %.2f: %.1f%% -> %.1f%%" % (
                r["mesh"], r["transform"], FAR, 100 * r["within"][0], 100 * r["within"][1])


# ---------------------------------------------------------------------------------------------
# The shipped examples (no data needed).

_EXAMPLE_CASES = {}


@pytest.fixture(scope="module")
def example_case(gisym_bin, tmp_path_factory):
    def get(name):
        if name not in _EXAMPLE_CASES:
            _EXAMPLE_CASES[name] = Case("examples/%s.off" % name, REPO / "examples" / ("%s.off" % name),
                                        tmp_path_factory.mktemp(name),
                                        # two_symmetries.sym.txt is the x mirror, not necessarily symmetry-0
                                        truth=None if name == "two_symmetries" else REPO / "examples" / ("%s.sym.txt" % name))
        return _EXAMPLE_CASES[name]
    return get


# (example, transform): bent_body with every change (about 40 s), the others (slow) with
# everything combined (permuted, rotated, scaled and moved at once).
EXAMPLE_RUNS = [("bent_body", t) for t in TRANSFORMS] + [
    pytest.param(name, "combined", marks=pytest.mark.slow) for name in ("articulated_body", "two_symmetries", "mobius")]


@pytest.mark.parametrize("name, transform_name", EXAMPLE_RUNS)
def test_examples_invariant(example_case, name, transform_name):
    """The shipped examples, against their runs as written (check_invariant). Measured: every
    image of every symmetry the same under every change, on all four (bent_body's three
    symmetries, two_symmetries' two mirrors and half-turn in the same order). These meshes are
    exactly symmetric, so many vertices have a twin with the same hash, whose order among
    themselves follows the input's; a subsample's end splits at most one such group."""
    r = example_case(name).compare(transform_name)
    print_result(r)
    check_invariant(r)


# ---------------------------------------------------------------------------------------------
# Real meshes (../shared/data), symmetry-0 right on each (ground truth within 0.05 for most pairs).

REAL = ("faust_bcicp_5k/tr_reg_000.off", "tosca_bcicp_5k_iso/cat0.off", "scape_bim/mesh000.off", "classic/cow.off")
REAL_TRANSFORMS = ("permute", "rotate", "combined")
_REAL_CASES = {}


@pytest.fixture(scope="module")
def real_case(gisym_bin, data_dir, tmp_path_factory):
    def get(mesh_id):
        if mesh_id not in _REAL_CASES:
            path = data_dir / mesh_id
            if not path.is_file():
                pytest.skip("%s not found in the shared data" % path)
            _REAL_CASES[mesh_id] = Case(mesh_id, path, tmp_path_factory.mktemp(Path(mesh_id).stem),
                                        truth=path.with_suffix(".sym.txt"))
        return _REAL_CASES[mesh_id]
    return get


@pytest.mark.data
@pytest.mark.slow
@pytest.mark.parametrize("transform_name", REAL_TRANSFORMS)
@pytest.mark.parametrize("mesh_id", REAL)
def test_real_meshes_invariant(real_case, mesh_id, transform_name):
    """FAUST-5k tr_reg_000, TOSCA-5k cat0, SCAPE mesh000 (12,500 vertices: its 10,000 search
    points a leading part of the order too) and classic/cow, permuted, rotated, and all changes
    at once (check_invariant). Measured: every image of every symmetry the same."""
    r = real_case(mesh_id).compare(transform_name)
    print_result(r)
    check_invariant(r)


@pytest.mark.data
@pytest.mark.slow
@pytest.mark.parametrize("transform_name", ("permute", "combined"))
def test_simplified_mesh_invariant(real_case, transform_name):
    """TOSCA full-resolution cat0 (27,894 vertices), solved on its simplification to about
    10,000: the one place the maps still move. The edge collapse orders edges of nearly equal
    length by their last bits, which the change moves, so the simplified mesh differs
    (eigenvalues 2e-4 apart; docs/development.md, "Vertex order"). Measured: the same symmetry;
    7.4% of the images differ (combined 9.7%), median 0.0011 sqrt(area) (a fifth of the mean edge),
    0.29% further than 0.05 sqrt(area) (combined 0.23%); ground-truth pairs within 0.05 99.8 ->
    99.8% (99.6%). Limits: 25% differing, 1% further than 0.05 sqrt(area), 1 point of the
    ground-truth pairs."""
    r = real_case("tosca_hires_bim/cat0.off").compare(transform_name)
    print_result(r)
    check(r, max_differ=0.25, max_far=0.01)
    assert r["within"][1] >= r["within"][0] - MAX_WITHIN_LOSS
