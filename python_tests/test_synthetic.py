"""gisym detect on synthetic meshes with exact ground truth (python_tests/shapes.py).

For every shape and both Laplacians (belkin, cotan):
  * the outputs parse as documented (gisym_io.validate_outputs);
  * shapes with a symmetry: symmetry-0 is the true one -- at least 90% of the
    (sampled) vertices land within 0.05 * sqrt(area) (geodesic, heat method) of
    their true image -- and symmetry-0 composed with itself returns at least 90%
    of the vertices within 0.05 * sqrt(area) of where they started;
  * the two-symmetry egg: both mirrors AND their composition are among the outputs;
  * the asymmetric blob: no symmetry is reported as good.
"""

import numpy as np
import pytest

import shapes
from geodesic import HeatGeodesics, PairEvaluator
from gisym_io import run_gisym, validate_outputs
from meshfiles import write_off, write_ply_binary

LAPLACIANS = ["belkin", "cotan"]
TOL = 0.05          # geodesic tolerance, in units of sqrt(total area)
MIN_SHARE = 0.90    # share of sampled vertices that must be within TOL
ONE_SYMMETRY = ["plain_body", "bent_body", "articulated_body", "mobius", "flat_outline"]
ALL_SHAPES = ONE_SYMMETRY + ["two_symmetries", "asymmetric"]

# The Moebius strip's spectrum is almost entirely made of (near-)repeated pairs: with
# the default 2% repeat tolerance only eigenfunctions 5 and 6 of the first 80 are
# simple (see test_shapes.py), so the restricted signature has d = 2.
EXTRA_ARGS = {}  # every shape runs with the default options


class Case:
    def __init__(self, shape, path):
        self.shape = shape
        self.path = path
        self._geo = None
        self._eval = {}

    @property
    def geo(self):
        if self._geo is None:
            self._geo = HeatGeodesics(self.shape.V, self.shape.F)
        return self._geo

    def evaluator(self, key, pairs):
        if key not in self._eval:
            self._eval[key] = PairEvaluator(self.shape.V, self.shape.F, pairs, solver=self.geo)
        return self._eval[key]

    def share_within(self, T, gt_name):
        gt = self.shape.symmetries[gt_name]
        ev = self.evaluator(gt_name, shapes.map_to_pairs(gt))
        return float(np.mean(ev.errors(T) <= TOL))

    def involution_share(self, T):
        n = len(self.shape.V)
        ev = self.evaluator("identity", shapes.map_to_pairs(np.arange(n)))
        return float(np.mean(ev.errors(T[T]) <= TOL))


@pytest.fixture(scope="session")
def cases(tmp_path_factory):
    d = tmp_path_factory.mktemp("shapes")
    out = {}
    for name in ALL_SHAPES:
        sh = shapes.make(name)
        p = d / (name + ".off")
        write_off(p, sh.V, sh.F)
        out[name] = Case(sh, p)
    return out


_RUNS = {}


@pytest.fixture
def detect(gisym_bin, cases, tmp_path_factory):
    """detect(name, laplacian) -> validated Outputs (one gisym run per pair, cached)."""

    def _detect(name, lap):
        key = (name, lap)
        if key not in _RUNS:
            case = cases[name]
            work = tmp_path_factory.mktemp("run_%s_%s" % (name, lap))
            out = work / "out"
            res = run_gisym(["detect", case.path, "-o", out, "--laplacian", lap, "--quiet"]
                            + EXTRA_ARGS.get(name, []), cwd=work, timeout=300)
            _RUNS[key] = (res, out)
        res, out = _RUNS[key]
        assert res.returncode == 0, "gisym failed (%d): %s" % (res.returncode, res.stderr)
        sh = cases[name].shape
        return validate_outputs(out, len(sh.V), len(sh.F))

    return _detect


# --------------------------------------------------------------------------- outputs


@pytest.mark.parametrize("lap", LAPLACIANS)
@pytest.mark.parametrize("name", ALL_SHAPES)
def test_outputs_well_formed(detect, cases, name, lap):
    out = detect(name, lap)
    rep = out.report
    assert out.option("laplacian") == lap
    assert rep["mesh"]["components"] == 1
    area = sum(shapes_area(cases[name].shape))
    assert rep["mesh"]["area"] == pytest.approx(area, rel=1e-6)
    for h in out.headers:
        assert h["mesh"].endswith(name + ".off")
    if "--dims" in EXTRA_ARGS.get(name, []):
        d = int(EXTRA_ARGS[name][EXTRA_ARGS[name].index("--dims") + 1])
        assert out.option("dims") == d
        assert len(rep["eigenfunctions"]) == d


def shapes_area(sh):
    c = np.cross(sh.V[sh.F[:, 1]] - sh.V[sh.F[:, 0]], sh.V[sh.F[:, 2]] - sh.V[sh.F[:, 0]])
    return 0.5 * np.linalg.norm(c, axis=1)


# --------------------------------------------------------------------------- accuracy


@pytest.mark.parametrize("lap", LAPLACIANS)
@pytest.mark.parametrize("name", ONE_SYMMETRY)
def test_best_symmetry_is_the_true_one(detect, cases, name, lap):
    out = detect(name, lap)
    case = cases[name]
    (gt_name,) = case.shape.symmetries
    assert out.maps, "no symmetry reported for %s (it has one: %s)" % (name, gt_name)
    shares = [case.share_within(m, gt_name) for m in out.maps]
    print("%s/%s: share within %.2f sqrt(area) per output: %s"
          % (name, lap, TOL, ", ".join("%.3f" % s for s in shares)))
    assert shares[0] >= MIN_SHARE, (
        "symmetry-0 (%s) puts only %.1f%% of vertices within %.2f*sqrt(area) of the true "
        "image; per output: %s" % (out.symmetries[0]["sign_sequence"], 100 * shares[0], TOL,
                                   ["%.3f" % s for s in shares]))
    inv = case.involution_share(out.maps[0])
    assert inv >= MIN_SHARE, "T(T(v)) within tolerance of v for only %.1f%%" % (100 * inv)


@pytest.mark.parametrize("lap", LAPLACIANS)
def test_two_symmetries_and_composition(detect, cases, lap):
    out = detect("two_symmetries", lap)
    case = cases["two_symmetries"]
    assert out.maps, "no symmetry found"
    table = {g: [case.share_within(m, g) for m in out.maps] for g in case.shape.symmetries}
    print("two_symmetries/%s: %s" % (lap, {g: ["%.3f" % s for s in v] for g, v in table.items()}))
    for g, v in table.items():
        assert max(v) >= MIN_SHARE, "%s not among the outputs (best share %.3f)" % (g, max(v))
    assert max(v[0] for v in table.values()) >= MIN_SHARE, "symmetry-0 is none of the three"
    best = {g: int(np.argmax(v)) for g, v in table.items()}
    for g, k in best.items():
        inv = case.involution_share(out.maps[k])
        assert inv >= MIN_SHARE, "%s (symmetry-%d) is not an involution: %.3f" % (g, k, inv)
    # The mirrors reverse orientation and the half-turn keeps it: the report says which.
    kinds = {g: out.symmetries[k]["orientation"] for g, k in best.items()}
    assert kinds == {"x_mirror": "reflection", "y_mirror": "reflection", "xy_half_turn": "rotation"}, kinds


@pytest.mark.parametrize("lap", LAPLACIANS)
def test_asymmetric_has_no_good_symmetry(detect, lap):
    out = detect("asymmetric", lap)
    max_score = out.option("max-score")
    bad = [(s["sign_sequence"], s["score"]) for s in out.symmetries if s["score"] <= max_score]
    assert not bad, ("an asymmetric blob got %d symmetries with score <= max-score %.3g: %s"
                     % (len(bad), max_score, bad))
    assert not out.files


# --------------------------------------------------------------------------- formats


def _write_ascii_ply(path, V, F):
    with open(path, "w") as fh:
        fh.write("ply\nformat ascii 1.0\nelement vertex %d\nproperty double x\n"
                 "property double y\nproperty double z\nelement face %d\n"
                 "property list uchar int vertex_indices\nend_header\n" % (len(V), len(F)))
        for p in V:
            fh.write("%.17g %.17g %.17g\n" % tuple(p))
        for f in F:
            fh.write("3 %d %d %d\n" % tuple(f))


def _write_obj(path, V, F):
    with open(path, "w") as fh:
        fh.write("# gisym test\n")
        for p in V:
            fh.write("v %.17g %.17g %.17g\n" % tuple(p))
        for f in F:
            fh.write("f %d %d %d\n" % tuple(f + 1))


def _write_stl(path, V, F):
    import trimesh

    trimesh.Trimesh(V, F, process=False).export(path)


@pytest.fixture(scope="module")
def format_runs(gisym_bin, tmp_path_factory):
    sh = shapes.two_symmetries(subdivisions=3)
    d = tmp_path_factory.mktemp("formats")
    writers = {"off": write_off, "ply": write_ply_binary, "ascii.ply": _write_ascii_ply,
               "obj": _write_obj, "stl": _write_stl}
    runs = {}
    for ext, w in writers.items():
        p = d / ("egg." + ext)
        w(p, sh.V, sh.F)
        out = d / ("out_" + ext)
        res = run_gisym(["detect", p, "-o", out, "--laplacian", "cotan", "--quiet"], cwd=d,
                        timeout=300)
        runs[ext] = (res, out)
    return sh, runs


@pytest.mark.parametrize("ext", ["ply", "ascii.ply", "obj"])
def test_formats_agree_with_off(format_runs, ext):
    sh, runs = format_runs
    res0, out0 = runs["off"]
    assert res0.returncode == 0, res0.stderr
    ref = validate_outputs(out0, len(sh.V), len(sh.F))
    res, outp = runs[ext]
    assert res.returncode == 0, res.stderr
    got = validate_outputs(outp, len(sh.V), len(sh.F))
    assert got.maps, "no symmetry found reading ." + ext
    assert [s["sign_sequence"] for s in got.symmetries] == \
        [s["sign_sequence"] for s in ref.symmetries]
    for a, b in zip(ref.maps, got.maps):
        assert np.mean(a == b) >= 0.99


def test_stl_is_read(format_runs):
    sh, runs = format_runs
    res, outp = runs["stl"]
    assert res.returncode == 0, res.stderr
    import json

    rep = json.load(open(outp / "report.json"))
    nv = rep["mesh"]["vertices"]
    out = validate_outputs(outp, nv)
    assert rep["mesh"]["faces"] == len(sh.F)
    assert rep["mesh"]["components"] == 1, "STL facets were not welded into one surface"
    assert out.maps, "no symmetry found on the STL egg"


# --------------------------------------------------------------------------- limits


@pytest.mark.slow
def test_mobius_default_options_terminate(gisym_bin, cases, tmp_path):
    """With default options gisym looks for d = 15 simple eigenvalues; the Moebius strip
    hardly has any. It must still finish (exit 0 or 4) in reasonable time."""
    import subprocess

    try:
        res = run_gisym(["detect", cases["mobius"].path, "-o", tmp_path / "out", "--quiet"],
                        cwd=tmp_path, timeout=120)
    except subprocess.TimeoutExpired:
        pytest.fail("gisym detect on the Moebius strip (default options) ran over 120 s")
    assert res.returncode in (0, 4), res.stderr


def test_unorientable_mesh_is_solved_unsimplified(gisym_bin, cases, tmp_path):
    """CGAL's simplification needs an oriented halfedge mesh, which the Moebius strip cannot be
    without a cut: with --solve-vertices below its vertex count it is solved at full size, and
    the report must say so rather than leave the user to wonder why it was not simplified."""
    import json

    case = cases["mobius"]
    n = len(case.shape.V)
    out = tmp_path / "out"
    res = run_gisym(["detect", case.path, "-o", out, "--quiet", "--laplacian", "cotan", "--dims", "4",
                     "--solve-vertices", str(n // 2)], timeout=120)
    assert res.returncode == 0, res.stderr
    rep = json.load(open(out / "report.json"))
    assert rep["mesh"]["solved_vertices"] == n
    assert any(note.startswith("solved at full size, not simplified") for note in rep["notes"]), rep["notes"]


def test_vertex_order_rigid_motion_and_scale(gisym_bin, cases, tmp_path):
    """The bent body with its vertices shuffled, rotated, moved and scaled by 1e-6, 1 and 1e6:
    the maps must name vertices in the file's own (shuffled) order and be right there, and, the
    mesh being scaled to area 1 first, be the same at every scale (the detection's samples are
    strided in vertex order, so the shuffled mesh's maps may differ from the original's)."""
    case = cases["bent_body"]
    V0, F0, T0 = case.shape.V, case.shape.F, case.shape.symmetries["x_mirror"]
    n = len(V0)
    rng = np.random.default_rng(5)
    order = rng.permutation(n)  # file vertex k is the shape's vertex order[k]
    position = np.empty(n, dtype=int)
    position[order] = np.arange(n)
    rotation, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    F = position[F0]
    T = position[T0[order]]  # the true image of file vertex k, in file order
    maps = {}
    for scale in (1e-6, 1.0, 1e6):
        V = (V0[order] @ rotation.T + [3.0, -2.0, 7.0]) * scale
        mesh = tmp_path / ("scaled_%g.off" % scale)
        write_off(mesh, V, F)
        res = run_gisym(["detect", mesh, "-o", tmp_path / str(scale), "--quiet"], timeout=300)
        assert res.returncode == 0, res.stderr
        outputs = validate_outputs(tmp_path / str(scale), n, len(F))
        assert outputs.maps, "no symmetry found at scale %g" % scale
        maps[scale] = outputs.maps[0]
    assert np.array_equal(maps[1e-6], maps[1.0]) and np.array_equal(maps[1e6], maps[1.0])
    # The shape's own evaluator, with the map carried back to the shape's vertex order.
    share = case.share_within(order[maps[1.0][position]], "x_mirror")
    assert share >= MIN_SHARE, "shuffled, moved and scaled: %.3f of vertices within %.2f" % (share, TOL)
    assert np.mean(maps[1.0] == T) > 0.3  # and the images are named in the file's order


@pytest.mark.parametrize("lap", LAPLACIANS)
def test_detection_on_a_vertex_subsample(gisym_bin, cases, tmp_path, lap):
    """--search-points below the vertex count: detection searches and refines among an evenly
    strided subsample (as on every mesh above 10,000 vertices), and what it finds must still map
    every vertex right (a mix-up of subsample positions and vertex indices would not)."""
    case = cases["bent_body"]
    n = len(case.shape.V)
    out = tmp_path / "out"
    res = run_gisym(["detect", case.path, "-o", out, "--laplacian", lap, "--quiet",
                     "--search-points", str(n // 3)], timeout=300)
    assert res.returncode == 0, res.stderr
    outputs = validate_outputs(out, n, len(case.shape.F))
    assert outputs.report["options"]["search-points"] == n // 3
    assert outputs.maps, "no symmetry found on a subsample of %d of %d vertices" % (n // 3, n)
    share = case.share_within(outputs.maps[0], "x_mirror")
    assert share >= MIN_SHARE, "symmetry-0 on a subsample: %.3f of vertices within %.2f" % (share, TOL)


@pytest.mark.parametrize("refine", ["cotan", "signature"])
def test_belkin_refined_in_either_basis(detect, gisym_bin, cases, tmp_path, refine):
    """Under Belkin-Sun-Wang the maps are refined in the cotangent eigenbasis by default
    (--refine-laplacian cotan), and then the Belkin-Sun-Wang solve computes only the signature's
    --eigenpairs; with `signature` it computes the refinement's --refine-basis eigenpairs (or
    the final maps' --final-basis, if more) as well. Either way the bent body's symmetry must
    come out right."""
    case = cases["bent_body"]
    n = len(case.shape.V)
    out = tmp_path / "out"
    res = run_gisym(["detect", case.path, "-o", out, "--quiet", "--refine-laplacian", refine], timeout=300)
    assert res.returncode == 0, res.stderr
    outputs = validate_outputs(out, n, len(case.shape.F))
    rep = outputs.report
    assert rep["options"]["laplacian"] == "belkin" and rep["options"]["refine-laplacian"] == refine
    opts = rep["options"]
    wanted = opts["eigenpairs"] if refine == "cotan" else max(opts["refine-basis"], opts["final-basis"])
    assert len(rep["eigenvalues"]) == wanted, (len(rep["eigenvalues"]), wanted)
    assert outputs.maps and outputs.report["symmetries"][0]["refined"]
    share = case.share_within(outputs.maps[0], "x_mirror")
    assert share >= MIN_SHARE, "refined in the %s basis: %.3f of vertices within %.2f" % (refine, share, TOL)
