"""gisym detect on a small deterministic sample of real meshes with left-right ground truth.

Sample (from ../shared/data/INDEX.tsv, rows with ground truth, sorted by path):
  faust_bcicp_5k, tosca_bcicp_5k_iso, scape_bim: rows 0 and n//2 of each;
  classic: the first two rows (INDEX.tsv order) with at most 5,000 vertices.
Per mesh: gisym exits 0 and its outputs are well formed; we measure the ground-truth
pairs' geodesic error d(T(i), j) / sqrt(area) of symmetry-0 (at most 500 pairs).
A mesh passes when that median error is <= 0.10 (no symmetry reported = fail).
Criterion: at least 2/3 of the sampled meshes pass (a faithful implementation of the
paper is not perfect on near-isometric poses). The per-mesh numbers are printed.
"""

import json
import math

import pytest

from evaluate import RANKED_FIRST_MEDIAN, evaluate_mesh
from gisym_io import data_dir, read_index, run_gisym

pytestmark = pytest.mark.data

PASS_SHARE = 2.0 / 3.0
# An ablation (a step turned off) must leave symmetry-0 missing or clearly worse: at least this
# share of the pairs fewer within 0.05 * sqrt(area). Not "nothing reported": what the ablated run
# reports sits near its gates, and its answer is a knife's edge, not the property tested.
CLEARLY_WORSE = 0.15


def clearly_worse(ablated, full):
    """The ablated run reported nothing, or a symmetry-0 at least CLEARLY_WORSE below the full run's."""
    return ablated["n_symmetries"] == 0 or ablated["within05"] <= full["within05"] - CLEARLY_WORSE


def sample_rows(data):
    rows = [r for r in read_index(data) if r.get("symmetry_pairs")]
    pick = []
    for ds in ("faust_bcicp_5k", "tosca_bcicp_5k_iso", "scape_bim"):
        sub = sorted((r for r in rows if r["dataset"] == ds), key=lambda r: r["mesh"])
        if sub:
            idx = sorted({0, len(sub) // 2})
            pick += [sub[i] for i in idx]
    classic = [r for r in rows if r["dataset"] == "classic" and int(r["n_vertices"]) <= 5000]
    pick += classic[:2]  # INDEX.tsv order: the organic bilateral models come first
    return pick


def _sample_ids():
    d = data_dir()
    if not (d / "INDEX.tsv").is_file():
        return ["no-data"]
    return [r["mesh"] for r in sample_rows(d)]


SAMPLE = _sample_ids()
_RESULTS = {}


@pytest.fixture(scope="module")
def results(gisym_bin, data_dir, tmp_path_factory):
    rows = {r["mesh"]: r for r in sample_rows(data_dir)}
    base = tmp_path_factory.mktemp("real")

    def get(mesh_id):
        if mesh_id not in _RESULTS:
            r = rows[mesh_id]
            out = base / mesh_id.replace("/", "__")
            _RESULTS[mesh_id] = evaluate_mesh(data_dir / r["mesh"], data_dir / r["symmetry_pairs"],
                                              out, timeout=300)
        return _RESULTS[mesh_id]

    get.rows = rows
    return get


@pytest.mark.parametrize("mesh_id", SAMPLE)
def test_real_mesh_runs(results, mesh_id):
    r = results(mesh_id)
    assert r["ok"], "%s: %s" % (mesh_id, r["error"])


def test_left_right_ranked_first_on_most(results, capsys):
    rows = results.rows
    res = [results(m) for m in rows]
    lines = ["", "%-40s %6s %6s %5s %8s %8s %8s %8s" % (
        "mesh", "V", "sec", "syms", "median0", "<=0.05", "<=0.10", "best_med")]
    for m, r in zip(rows, res):
        if not r["ok"]:
            lines.append("%-40s %6d %6.1f  FAILED: %s" % (m, r["vertices"], r["seconds"] or 0,
                                                        r["error"][:80]))
            continue
        lines.append("%-40s %6d %6.1f %5d %8.3f %8.3f %8.3f %8.3f" % (
            m, r["vertices"], r["seconds"], r["n_symmetries"], r["median0"], r["within05"],
            r["within10"], r["best_median"]))
    passed = [m for m, r in zip(rows, res) if r["ok"] and r["ranked_first"]]
    need = math.ceil(PASS_SHARE * len(rows))
    lines.append("symmetry-0 median error <= %.2f sqrt(area): %d of %d (need %d)"
                 % (RANKED_FIRST_MEDIAN, len(passed), len(rows), need))
    with capsys.disabled():
        print("\n".join(lines))
    assert len(passed) >= need, "\n".join(lines)


@pytest.mark.parametrize("lap", ["belkin", "cotan"])
def test_bunny_has_no_symmetry(gisym_bin, data_dir, tmp_path, lap):
    """The Stanford bunny (classic/bunny.off, listed in the data's README as having no symmetry)
    is the real-world false positive to avoid: its best refined self-maps measured a geodesic
    distortion of 0.043-0.07 * sqrt(area), under the 0.07 gate, but a retention of only
    0.41-0.47, under the 0.5 gate. Nothing may be reported."""
    mesh = data_dir / "classic" / "bunny.off"
    if not mesh.is_file():
        pytest.skip("%s not found" % mesh)
    out = tmp_path / "bunny"
    p = run_gisym(["detect", mesh, "-o", out, "--quiet", "--laplacian", lap], binary=gisym_bin, timeout=300)
    assert p.returncode == 0, p.stderr
    rep = json.loads((out / "report.json").read_text())
    assert rep["symmetries"] == [], "the bunny got %d symmetries: %s" % (
        len(rep["symmetries"]), [(s["sign_sequence"], s["distortion"], s["retention"]) for s in rep["symmetries"]])


def test_orientation_separates_mirror_from_half_turn(gisym_bin, data_dir, tmp_path):
    """FAUST's pose 8 (faust_6890/tr_reg_028: one arm reaching forward): the left-right mirror
    and a half-turn of the torso negate the same leading eigenfunctions, and without the
    orientation term (--orientation-functions 0) the refined symmetry-0 mixed the two: 44% of
    the ground-truth pairs within 0.05 * sqrt(area), median error 0.064. With it, symmetry-0
    must be the mirror: a reflection, at least 85% of the pairs within 0.05 (measured: 89%)."""
    mesh = data_dir / "faust_6890" / "tr_reg_028.ply"
    sym = data_dir / "faust_6890" / "tr_reg_028.sym.txt"
    if not mesh.is_file() or not sym.is_file():
        pytest.skip("%s or its ground truth not found" % mesh)
    r = evaluate_mesh(mesh, sym, tmp_path / "pose8", timeout=300, binary=gisym_bin)
    assert r["ok"], r["error"]
    assert r["n_symmetries"] >= 1, "no symmetry reported"
    rep = json.loads((tmp_path / "pose8" / "report.json").read_text())
    print("tr_reg_028: symmetry-0 %s, median %.3f, within 0.05: %.1f%%"
          % (rep["symmetries"][0]["orientation"], r["median0"], 100 * r["within05"]))
    assert rep["symmetries"][0]["orientation"] == "reflection"
    assert r["within05"] >= 0.85, "symmetry-0: %.1f%% of pairs within 0.05" % (100 * r["within05"])


@pytest.mark.parametrize("mesh_id, min_within", [
    ("tosca_bcicp_5k_iso/cat4.off", 0.35),
    ("faust_6890/tr_reg_048.ply", 0.50),
])
def test_mixtures_become_the_mirror(gisym_bin, data_dir, tmp_path, mesh_id, min_within):
    """Refined maps that mix the mirror with the identity on a region, or with a half-turn of the
    torso, commute with the Laplacian nearly as well as the mirror does.
    - TOSCA cat4 (5k, Belkin-Sun-Wang): before the orientation pull started from every map that
      passes the score and retention gates, no refined map passed the fixed-share and distortion
      gates and nothing was reported; now symmetry-0 has 44% of the pairs within 0.05 * sqrt(area),
      median 0.054 (a cat whose eigenfunctions mix: cotan maps it better, 0.021);
    - FAUST-6890 tr_reg_048 (pose 8): ranked by retention alone, symmetry-0 was a mixture that
      fixes 8% of the queries (median error 0.178, 19% of pairs within 0.05); the fixed-share
      penalty puts the mirror first: median 0.042, 60% within 0.05.
    symmetry-0 must be a reflection with its median error within 0.10 * sqrt(area) and at least
    `min_within` of the pairs within 0.05."""
    mesh = data_dir / mesh_id
    sym = data_dir / mesh_id.replace(".off", ".sym.txt").replace(".ply", ".sym.txt")
    if not mesh.is_file() or not sym.is_file():
        pytest.skip("%s or its ground truth not found" % mesh)
    out = tmp_path / "out"
    r = evaluate_mesh(mesh, sym, out, timeout=300, binary=gisym_bin)
    assert r["ok"], r["error"]
    assert r["n_symmetries"] >= 1, "no symmetry reported"
    rep = json.loads((out / "report.json").read_text())
    print("%s: symmetry-0 %s, median %.3f, within 0.05: %.1f%%"
          % (mesh_id, rep["symmetries"][0]["orientation"], r["median0"], 100 * r["within05"]))
    assert rep["symmetries"][0]["orientation"] == "reflection"
    assert r["median0"] <= RANKED_FIRST_MEDIAN, "symmetry-0 median error %.3f" % r["median0"]
    assert r["within05"] >= min_within, "symmetry-0: %.1f%% of pairs within 0.05" % (100 * r["within05"])


@pytest.mark.parametrize("mesh_id", ["shrec07_bim/89.off", "shrec07_bim/93.off"])
def test_feature_seeds_find_the_ants_mirror(gisym_bin, data_dir, tmp_path, mesh_id):
    """SHREC'07 ants: no sign sequence gives their left-right map (89: no symmetry reported
    without the group search; 93: a wrong map, 43% of the pairs within 0.05 * sqrt(area)). The
    group search's feature seeds do, from every feature as an anchor (93: one of the strongest
    feature's two nearest has no counterpart among the maxima) with the tolerances that cover a scanned shape's asymmetry (89:
    its mirror leg tips differ by 12% in signature). Measured: median error 0.012 and 0.010, 81%
    and 100% of the pairs within 0.05; required: a reflection, median within 0.05 (4x margin),
    at least 60% of the pairs (4 of 21 pairs of margin), and without the group search
    (--max-group-order 0) nothing or a symmetry-0 at least 15 points worse (CLEARLY_WORSE)."""
    mesh = data_dir / mesh_id
    sym = data_dir / mesh_id.replace(".off", ".sym.txt")
    if not mesh.is_file() or not sym.is_file():
        pytest.skip("%s or its ground truth not found" % mesh)
    seeded = evaluate_mesh(mesh, sym, tmp_path / "seeded", timeout=300, binary=gisym_bin)
    plain = evaluate_mesh(mesh, sym, tmp_path / "plain", extra=("--max-group-order", "0"), timeout=300, binary=gisym_bin)
    assert seeded["ok"] and plain["ok"], (seeded["error"], plain["error"])
    assert clearly_worse(plain, seeded), "as good without the group search: %.1f%%" % (100 * plain["within05"])
    rep = json.loads((tmp_path / "seeded" / "report.json").read_text())
    print("%s: symmetry-0 %s, median %.3f, within 0.05: %.1f%%"
          % (mesh_id, rep["symmetries"][0]["orientation"], seeded["median0"], 100 * seeded["within05"]))
    assert rep["symmetries"][0]["orientation"] == "reflection"
    assert seeded["median0"] <= 0.05, "symmetry-0 median error %.3f" % seeded["median0"]
    assert seeded["within05"] >= 0.60, "symmetry-0: %.1f%% of pairs within 0.05" % (100 * seeded["within05"])


@pytest.mark.parametrize("mesh_id", ["tosca_bcicp_5k_iso/cat5.off", "tosca_bcicp_5k_iso/michael18.off"])
def test_pair_rotation_unmixes_eigenfunctions(gisym_bin, data_dir, tmp_path, mesh_id):
    """TOSCA-5k cat5 and michael18 under Belkin-Sun-Wang: two eigenfunctions of close eigenvalues
    mix (cat5: coordinates 4 and 5, 7% apart; michael18: 0 and 1, 25% apart), neither passes the
    E_i test, and without pair rotations (--pair-gap 0; and without the collapse-stop rescue,
    which then reports partial or wrong maps: 45.7% and 26.5% of the pairs, and without the group
    search, whose feature seeds find michael18's mirror on their own: 72.2%) no symmetry was
    reported. With them the pair is rotated and the left-right symmetry comes first: measured
    93.7% and 77.3% of the pairs within 0.05 * sqrt(area); required: median error within 0.10
    and at least 70%, and without them nothing or a symmetry-0 at least 15 points worse
    (CLEARLY_WORSE; margin: 24 points or more)."""
    mesh = data_dir / mesh_id
    sym = data_dir / mesh_id.replace(".off", ".sym.txt")
    if not mesh.is_file() or not sym.is_file():
        pytest.skip("%s or its ground truth not found" % mesh)
    rotated = evaluate_mesh(mesh, sym, tmp_path / "rotated", timeout=300, binary=gisym_bin)
    plain = evaluate_mesh(mesh, sym, tmp_path / "plain",
                          extra=("--pair-gap", "0", "--rescue-collapse-stop", "0", "--max-group-order", "0"),
                          timeout=300, binary=gisym_bin)
    assert rotated["ok"] and plain["ok"], (rotated["error"], plain["error"])
    reports = [json.loads((tmp_path / d / "report.json").read_text()) for d in ("rotated", "plain")]
    assert reports[1]["pair_rotations"] == []
    assert clearly_worse(plain, rotated), "as good without pair rotations: %.1f%%" % (100 * plain["within05"])
    assert len(reports[0]["pair_rotations"]) >= 1
    print("%s: rotations %s; symmetry-0 median %.3f, within 0.05: %.1f%%"
          % (mesh_id, reports[0]["pair_rotations"], rotated["median0"], 100 * rotated["within05"]))
    assert rotated["median0"] <= RANKED_FIRST_MEDIAN, "symmetry-0 median error %.3f" % rotated["median0"]
    assert rotated["within05"] >= 0.70, "symmetry-0: %.1f%% of pairs within 0.05" % (100 * rotated["within05"])


@pytest.mark.parametrize("lap", ["belkin", "cotan"])
def test_collapse_stop_rescues_dino(gisym_bin, data_dir, tmp_path, lap):
    """classic/dino: the paper's map is right (median 0.022), but refined in the full basis the
    candidates slide towards the identity. At the default --max-fixed-share 0.15 one of them, a
    partial mirror that fixes 14.9% of the queries (margin 0.006; 46.8% of the pairs within 0.05
    * sqrt(area)), passes, and the rescue does not run: a knife's edge (float input put it just
    above the gate). At 0.13 it fails by 15%, nothing passes without the rescue (--rescue-collapse-
    stop 0), and the rescue refines the candidates again, the basis growing only until a map
    starts to fix more than 15% of its samples: it finds the mirror, fixing 4.3% of the vertices,
    every margin at least 0.29. Required: median within 0.10, at least 70% of the 500 pairs
    within 0.05 (measured 92.2% Belkin-Sun-Wang, 81.0% cotan), a reflection marked
    collapse_stopped, and without the rescue nothing or a symmetry-0 at least 15 points worse
    (CLEARLY_WORSE)."""
    mesh = data_dir / "classic" / "dino.off"
    sym = data_dir / "classic" / "dino.sym.txt"
    if not mesh.is_file() or not sym.is_file():
        pytest.skip("%s or its ground truth not found" % mesh)
    options = ("--laplacian", lap, "--max-fixed-share", "0.13")
    rescued = evaluate_mesh(mesh, sym, tmp_path / "rescued", extra=options, timeout=300, binary=gisym_bin)
    plain = evaluate_mesh(mesh, sym, tmp_path / "plain", extra=options + ("--rescue-collapse-stop", "0"),
                          timeout=300, binary=gisym_bin)
    assert rescued["ok"] and plain["ok"], (rescued["error"], plain["error"])
    rep = json.loads((tmp_path / "rescued" / "report.json").read_text())
    assert rescued["n_symmetries"] >= 1, "no symmetry reported"
    assert clearly_worse(plain, rescued), "as good without the rescue: %.1f%%" % (100 * plain["within05"])
    first = rep["candidates"][rep["symmetries"][0]["candidate"]]
    print("dino (%s): symmetry-0 %s, median %.3f, within 0.05: %.1f%%"
          % (lap, rep["symmetries"][0]["orientation"], rescued["median0"], 100 * rescued["within05"]))
    assert first["collapse_stopped"] and rep["symmetries"][0]["orientation"] == "reflection"
    assert rescued["median0"] <= RANKED_FIRST_MEDIAN, "symmetry-0 median error %.3f" % rescued["median0"]
    assert rescued["within05"] >= 0.70, "symmetry-0: %.1f%% of pairs within 0.05" % (100 * rescued["within05"])


@pytest.mark.parametrize("mesh_id", ["faust_bcicp_5k/tr_reg_000.off", "faust_6890/tr_reg_010.ply"])
def test_final_basis_sharpens_the_map(gisym_bin, data_dir, tmp_path, mesh_id):
    """The final refinement (--final-basis 100: the reported maps refined from the 60
    eigenfunctions of the detection up to 100) changes neither the symmetries nor their order,
    and puts more of the ground-truth pairs within 0.05 * sqrt(area) than the maps of the 60
    (--final-basis 60: not refined further). Measured: FAUST-5k tr_reg_000 96.0% against 91.8%,
    FAUST-6890 tr_reg_010 99.8% against 97.6%; required: at least 1 point more."""
    mesh = data_dir / mesh_id
    sym = data_dir / mesh_id.replace(".off", ".sym.txt").replace(".ply", ".sym.txt")
    if not mesh.is_file() or not sym.is_file():
        pytest.skip("%s or its ground truth not found" % mesh)
    fine = evaluate_mesh(mesh, sym, tmp_path / "fine", timeout=300, binary=gisym_bin)
    coarse = evaluate_mesh(mesh, sym, tmp_path / "coarse", extra=("--final-basis", "60"), timeout=300,
                           binary=gisym_bin)
    assert fine["ok"] and coarse["ok"], (fine["error"], coarse["error"])
    reports = [json.loads((tmp_path / d / "report.json").read_text()) for d in ("fine", "coarse")]
    assert len(reports[0]["eigenvalues"]) >= 30 and reports[0]["options"]["final-basis"] == 100
    assert [s["sign_sequence"] for s in reports[0]["symmetries"]] == [s["sign_sequence"] for s in reports[1]["symmetries"]]
    print("%s: within 0.05 %.1f%% (final basis 100) vs %.1f%% (60)"
          % (mesh_id, 100 * fine["within05"], 100 * coarse["within05"]))
    assert fine["within05"] >= coarse["within05"] + 0.01, (fine["within05"], coarse["within05"])


@pytest.mark.parametrize("mesh_id", ["faust_bcicp_5k/tr_reg_000.off", "tosca_bcicp_5k_iso/cat5.off"])
def test_final_projection_makes_maps_involutions(gisym_bin, data_dir, tmp_path, mesh_id):
    """--final-projection involution (the default): each round of the final refinement projects
    its functional map to the nearest symmetric orthogonal matrix, as an involution's is
    (T o T = id). Against --final-projection orthogonal: the same symmetries in the same order,
    each a map that is its own inverse on more vertices, and symmetry-0 as accurate or more.
    Measured: the involution share 0.59 -> 0.70 and 0.51 -> 0.69 (tr_reg_000), 0.35 -> 0.42 and
    0.20 -> 0.36 (cat5); pairs within 0.05 96.0% both (tr_reg_000), 92.8 -> 93.4% (cat5).
    Required: every share 0.03 higher, pairs at most 1 point lower."""
    mesh = data_dir / mesh_id
    sym = data_dir / mesh_id.replace(".off", ".sym.txt")
    if not mesh.is_file() or not sym.is_file():
        pytest.skip("%s or its ground truth not found" % mesh)
    runs = {p: evaluate_mesh(mesh, sym, tmp_path / p, extra=() if p == "involution" else ("--final-projection", p),
                             timeout=300, binary=gisym_bin) for p in ("involution", "orthogonal")}
    assert all(r["ok"] for r in runs.values()), [r["error"] for r in runs.values()]
    reports = {p: json.loads((tmp_path / p / "report.json").read_text()) for p in runs}
    assert reports["involution"]["options"]["final-projection"] == "involution"
    sym_inv, sym_orth = reports["involution"]["symmetries"], reports["orthogonal"]["symmetries"]
    assert [s["sign_sequence"] for s in sym_inv] == [s["sign_sequence"] for s in sym_orth]
    shares = [(a["involution_share"], b["involution_share"]) for a, b in zip(sym_inv, sym_orth)]
    print("%s: involution shares %s, within 0.05 %.1f%% (involution) vs %.1f%% (orthogonal)"
          % (mesh_id, shares, 100 * runs["involution"]["within05"], 100 * runs["orthogonal"]["within05"]))
    assert all(a >= b + 0.03 for a, b in shares), shares
    assert runs["involution"]["within05"] >= runs["orthogonal"]["within05"] - 0.01


def test_simplified_solve_maps_every_vertex(gisym_bin, data_dir, tmp_path):
    """--solve-vertices 5000 on FAUST-6890 tr_reg_010 (6,890 vertices): the Laplacian, the
    spectrum and the detection run on its simplification to about 5,000 vertices, the report
    says so, and the map of every input vertex, carried back and refined on the full mesh, is as
    accurate as the full solve's (measured: 99.6% of the ground-truth pairs within 0.05 *
    sqrt(area) against 99.8%; required: 95%). The simplified mesh's eigenvalues are its own:
    the cotangent ones within 5% of the full mesh's (measured: at most 4.1%, mostly under 1%)."""
    mesh_id = "faust_6890/tr_reg_010.ply"
    mesh, sym = data_dir / mesh_id, data_dir / "faust_6890/tr_reg_010.sym.txt"
    if not mesh.is_file() or not sym.is_file():
        pytest.skip("%s or its ground truth not found" % mesh)
    simplified = evaluate_mesh(mesh, sym, tmp_path / "simplified", extra=("--solve-vertices", "5000"), timeout=300,
                               binary=gisym_bin)
    assert simplified["ok"], simplified["error"]
    report = json.loads((tmp_path / "simplified" / "report.json").read_text())
    assert report["mesh"]["used_vertices"] == 6890 and abs(report["mesh"]["solved_vertices"] - 5000) <= 100
    assert any("simplification" in n for n in report["notes"]), report["notes"]
    print("%s solved on %d vertices: within 0.05 %.1f%%, median %.4f"
          % (mesh_id, report["mesh"]["solved_vertices"], 100 * simplified["within05"], simplified["median0"]))
    assert simplified["median0"] <= RANKED_FIRST_MEDIAN and simplified["within05"] >= 0.95

    runs = {}
    for name, vertices in (("cotan-full", "0"), ("cotan-simplified", "5000")):
        out = tmp_path / name
        res = run_gisym(["detect", mesh, "-o", out, "--quiet", "--laplacian", "cotan", "--solve-vertices", vertices],
                        timeout=300, binary=gisym_bin)
        assert res.returncode == 0, res.stderr
        runs[name] = json.loads((out / "report.json").read_text())
    full = runs["cotan-full"]["eigenvalues"][1:16]
    coarse = runs["cotan-simplified"]["eigenvalues"][1:16]
    assert runs["cotan-full"]["mesh"]["solved_vertices"] == 6890
    worst = max(abs(c - f) / f for c, f in zip(coarse, full))
    print("cotangent eigenvalues 1-15, simplified against full: at most %.1f%% apart" % (100 * worst))
    assert worst <= 0.05
