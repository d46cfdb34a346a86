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
works on (a translation by 20 diagonals the most: eigenvalues up to 3e-5 apart on cat0, 1e-6 on
the others, against 1e-7 for a rotation or scale; the coordinates are probably read in single
precision, issue 24 part 2). A permutation changes the order of every sum and which vertices
the evenly strided subsamples pick: the 2000 detection queries its sums (energies, couplings,
scores, retentions) run over, the distortion's 12 sources and 500 targets, the 3000 vertices of
the final refinement's rounds, the 10,000 search points of a larger mesh (SCAPE's 12,500). The
eigenvalues stay the same to 1e-12, but scores and ranking keys move by up to 0.03 (cow's
score 0.0040 -> 0.0113 with the same map), and maps computed from a slightly different
functional map send many vertices to a neighbour of their former image. On bent_body,
--samples 100000 --final-samples 100000 --refine-epsilon 0 (every vertex a query, exact
kd-tree starts) still leaves 21% of symmetry-0's images differing: the rest comes from a stage
not measured here (the distortion's samples or the refinement's own subsample). The measured
numbers are printed with -s; the limits in each test's docstring leave room for another CPU's
rounding.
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
# The limits. Measured on this machine (AMD EPYC, -march=native, at the commit of this file);
# the tables are in the docstrings of the tests.

GEOMETRIC = ("translate", "rotate", "scale37.5", "scale0.001")


def check_geometric(r):
    """A translation, rotation or scale: every symmetry the same, in the same order; images
    differing on at most 2% of the vertices for symmetry-0 and 15% for the others (measured at
    most 0.22% and 4.1%), at most 0.5% sent further than FAR (measured at most 0.01%)."""
    check(r, max_differ=0.15, max_far=0.005)
    assert r["differ"][0] <= 0.02, "%s %s symmetry-0: %.2f%% of the images differ (at most 2%%)" % (
        r["mesh"], r["transform"], 100 * r["differ"][0])


def check_permuted(r, max_differ0, same_order=True, all_symmetries=True):
    """A vertex permutation (alone or with the rest): symmetry-0 the same sign sequence and
    orientation; its images differing on at most max_differ0 of the vertices (the measured share
    plus a margin: the subsamples change, see the module's docstring), at most 3% of every
    compared symmetry's vertices sent further than FAR (measured at most 1.52%, SCAPE's
    symmetry-1 combined; symmetry-0 at most 0.82%), and symmetry-0 at most 3 points worse on the
    ground-truth pairs within FAR (measured at most 0.4 points: FAUST, 95.2 -> 94.8%)."""
    check(r, max_differ=1.0, max_far=0.03, all_symmetries=all_symmetries, same_order=same_order)
    assert r["differ"][0] <= max_differ0, "%s %s symmetry-0: %.2f%% of the images differ (at most %.0f%%)" % (
        r["mesh"], r["transform"], 100 * r["differ"][0], 100 * max_differ0)
    if not math.isnan(r["within"][0]):
        assert r["within"][1] >= r["within"][0] - 0.03, "%s %s: ground-truth pairs within %.2f: %.1f%% -> %.1f%%" % (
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
# Symmetry-0's measured share of differing images under a permutation, and the limit.
EXAMPLE_PERMUTED = {"bent_body": (0.198, 0.40), "articulated_body": (0.0, 0.10), "two_symmetries": (0.0, 0.10),
                    "mobius": (0.991, 1.0)}


@pytest.mark.parametrize("name, transform_name", EXAMPLE_RUNS)
def test_examples_invariant(example_case, name, transform_name):
    """The shipped examples, against their runs as written (measured with --threads 1).
    Translated, rotated, scaled (check_geometric): symmetry-0's images differ on 0% of the
    vertices but for mobius rotated (0.22%), the other symmetries' on at most 4.1%
    (two_symmetries' second mirror, rotated; bent_body's symmetry-1 translated: 0.55%), none
    sent further than 0.05 sqrt(area).
    Permuted (check_permuted; "combined" gives the same numbers): bent_body's three symmetries
    the same, their images differing on 19.8 / 10.2 / 9.8% of the vertices, none further than
    0.05 sqrt(area) (median 0.017, under the mean edge of 0.023: neighbours); limit 40% for
    symmetry-0. articulated_body: 0% differ. two_symmetries: the same three symmetries, but its
    two mirrors swap ranks (ranking keys, retention less the fixed-region penalty, 0.9962 and
    0.9907 as read, 0.9879 and 0.9937 permuted, the half-turn between them both times), so the
    order is not required; the first mirror and the half-turn 0% differ, the second mirror 95.2%
    (median 0.026, about one edge; none further than 0.05: as read its distortion is 0.008,
    permuted 0). mobius: the same half-turn, 99.1% of the images differ but none by more than
    0.05 sqrt(area) (median 0.014, under one edge): the exact image of most vertices lies
    between vertices, and the map's pick depends on the samples; both maps put 100% of the
    ground-truth pairs within 0.05."""
    r = example_case(name).compare(transform_name)
    print_result(r)
    if transform_name in GEOMETRIC:
        check_geometric(r)
    else:
        check_permuted(r, EXAMPLE_PERMUTED[name][1], same_order=name != "two_symmetries")


# ---------------------------------------------------------------------------------------------
# Real meshes (../shared/data), symmetry-0 right on each (ground truth within 0.05 for most pairs).

# Two of the four meshes measured (the test suite's time): the other two's numbers stay in the docstring.
REAL = ("tosca_bcicp_5k_iso/cat0.off", "classic/cow.off")
REAL_TRANSFORMS = ("permute", "rotate", "combined")
# Symmetry-0's measured share of differing images under a permutation, and the limit.
REAL_PERMUTED = {"tosca_bcicp_5k_iso/cat0.off": (0.043, 0.20), "classic/cow.off": (0.0, 0.10)}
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
    """FAUST-5k tr_reg_000, TOSCA-5k cat0, SCAPE mesh000 (12,500 vertices) and classic/cow.
    Translated, rotated, scaled by 1/1000 (check_geometric): every symmetry the same; measured at
    most 0.14% differing images (FAUST, translated; SCAPE 0.07%, cat0 and cow 0%), at most 0.01%
    further than 0.05 sqrt(area) (SCAPE, translated).
    Permuted (check_permuted; on FAUST symmetry-0 only: its symmetry-1 is lost, the coupling E_ji
    of signature coordinates 10 and 12 being 0.246 as read and 0.271 permuted, either side of
    --coupling-threshold 0.25, as its sums run over other strided queries): symmetry-0's images differ on 20.7% (FAUST),
    4.3% (cat0), 35.0% (SCAPE) and 0% (cow) of the vertices, with 0.21 / 0.08 / 0.47 / 0% sent
    further than 0.05 sqrt(area) (combined: 0.28 / 0.08 / 0.82 / 0%; median distance 0.008-0.012
    sqrt(area), under one mean edge: neighbours); SCAPE's symmetry-1 41.6%, 1.25% further (1.52%
    combined). Ground-truth pairs within 0.05 for symmetry-0, as read -> permuted: 95.2 -> 94.8%
    (FAUST), 99.4 -> 99.6% (cat0), 100 -> 100% (SCAPE), 99.4 -> 99.4% (cow). Limits: 40 / 20 /
    55 / 10% differing for symmetry-0, 3% further than 0.05 for every symmetry compared."""
    r = real_case(mesh_id).compare(transform_name)
    print_result(r)
    if transform_name in GEOMETRIC:
        check_geometric(r)
    else:
        check_permuted(r, REAL_PERMUTED[mesh_id][1])
