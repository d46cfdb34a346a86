"""gisym eval (geodesic error of maps against ground-truth pairs), detect --colored and scripts/show.

* CGAL's heat-method distances (through `gisym eval`, whose identity-map floor is the mean of
  d(i, j) over the pairs) agree with great circles on a sphere and with the independent heat
  method of geodesic.py on a bent body, band by band;
* the true map of a shape with an exact symmetry has zero error, wrong maps have the errors
  the independent geodesics give them; a directory of maps names the best one;
* a fin on an edge and a bow tie at a vertex, parts of their own once CGAL cuts them open: their
  vertices get edge-path distances, the body keeps the clean mesh's (classic/suzanne on real data);
* bad input: one-line errors, exit 3; usage errors, exit 2;
* --colored PLYs open in trimesh with per-vertex colours shared by v and T(v); scripts/show
  writes a PNG;
* on real meshes (skipped without ../shared/data): the ground truth as a map has zero error, the
  identity floor matches geodesic.py on FAUST, and stays just below the edge-path distance on a
  TOSCA cat full of obtuse triangles (where geodesic.py's plain cotangent heat method does not).
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import shapes
from geodesic import HeatGeodesics, total_area
from gisym_io import REPO, child_env, run_gisym
from meshfiles import read_mesh, read_sym, write_off, write_sym

PREFIX = "gisym: error: "
# Agreement of CGAL's heat method with great circles / geodesic.py, relative, on band means
# (measured: within 1.3% on the sphere, 0.4% on the bent body, 0.01% on FAUST).
BAND_TOL = 0.02


def write_map(path, T, header="# test map\n"):
    with open(path, "w") as fh:
        fh.write(header + "".join("%d\n" % t for t in T))


def eval_json(gisym_bin, mesh, maps, truth, *extra):
    res = run_gisym(["eval", mesh, *maps, "--truth", truth, "--json", *extra], binary=gisym_bin)
    assert res.returncode == 0, res.stderr
    return json.loads(res.stdout)


def check_error(res, code, must_name):
    assert res.returncode == code, (res.returncode, res.stderr)
    lines = [l for l in res.stderr.splitlines() if l.strip()]
    assert len(lines) == 1 and lines[0].startswith(PREFIX), res.stderr
    assert must_name in lines[0], lines[0]
    assert res.stdout == ""


@pytest.fixture(scope="module")
def bent(tmp_path_factory):
    d = tmp_path_factory.mktemp("bent")
    s = shapes.bent_body(3)
    write_off(d / "bent.off", s.V, s.F)
    T = s.symmetries["x_mirror"]
    write_sym(d / "bent.sym.txt", shapes.map_to_pairs(T), "exact mirror x -> -x")
    write_map(d / "true.txt", T)
    write_map(d / "identity.txt", np.arange(len(T)))
    return d, s, T


def bands(distances, n_bands=4):
    """Pair indices split into bands of increasing distance (equal counts)."""
    order = np.argsort(distances)
    return np.array_split(order, n_bands)


def test_sphere_distances_match_great_circles(gisym_bin, tmp_path):
    r = 1.7
    U, F = shapes.icosphere(4)
    V = r * U
    write_off(tmp_path / "sphere.off", V, F)
    write_map(tmp_path / "identity.txt", np.arange(len(V)))
    rng = np.random.default_rng(7)
    pairs = rng.integers(0, len(V), size=(1200, 2))
    exact = r * np.arccos(np.clip(np.einsum("ij,ij->i", U[pairs[:, 0]], U[pairs[:, 1]]), -1, 1))
    scale = np.sqrt(total_area(V, F))
    for k, band in enumerate(bands(exact)[1:]):  # the shortest band holds near-zero distances
        write_sym(tmp_path / ("band%d.txt" % k), pairs[band], "band %d" % k)
        out = eval_json(gisym_bin, tmp_path / "sphere.off", [tmp_path / "identity.txt"], tmp_path / ("band%d.txt" % k))
        got = out["identity"]["mean"] * scale
        want = exact[band].mean()
        assert abs(got - want) < BAND_TOL * want, (k, got, want)
        assert out["maps"][0]["errors"] == out["identity"]


def test_bent_body_distances_match_independent_heat_method(gisym_bin, bent, tmp_path):
    d, s, _ = bent
    rng = np.random.default_rng(11)
    pairs = rng.integers(0, s.n_vertices, size=(900, 2))
    H = HeatGeodesics(s.V, s.F)
    targets, inverse = np.unique(pairs[:, 1], return_inverse=True)
    reference = H.distances(targets)[inverse.ravel(), pairs[:, 0]].astype(float)
    scale = np.sqrt(total_area(s.V, s.F))
    for k, band in enumerate(bands(reference)[1:]):
        write_sym(tmp_path / ("band%d.txt" % k), pairs[band], "band %d" % k)
        out = eval_json(gisym_bin, d / "bent.off", [d / "identity.txt"], tmp_path / ("band%d.txt" % k))
        got, want = out["identity"]["mean"] * scale, reference[band].mean()
        assert abs(got - want) < BAND_TOL * want, (k, got, want)


def test_true_map_has_zero_error_and_wrong_maps_known_errors(gisym_bin, bent, tmp_path):
    d, s, T = bent
    out = eval_json(gisym_bin, d / "bent.off", [d / "true.txt", d / "identity.txt"], d / "bent.sym.txt", "--max-pairs", "0")
    true, ident = out["maps"][0]["errors"], out["maps"][1]["errors"]
    assert true["mean"] == 0 and true["median"] == 0
    assert all(v == 1 for v in true["within"].values())
    assert set(true["within"]) == {"0.025", "0.05", "0.1", "0.25"}
    assert ident == out["identity"]
    # The identity's error of pair (i, T i) is d(i, T i): geodesic.py gives the same mean.
    H = HeatGeodesics(s.V, s.F)
    ref = H.distances(np.arange(s.n_vertices))[T, np.arange(s.n_vertices)] / np.sqrt(total_area(s.V, s.F))
    assert ident["mean"] > 0.1
    assert abs(ident["mean"] - ref.mean()) < BAND_TOL * ref.mean(), (ident["mean"], ref.mean())
    assert abs(ident["median"] - np.median(ref)) < BAND_TOL * np.median(ref)
    assert out["truth"] == {"path": str(d / "bent.sym.txt"), "truth_pairs": s.n_vertices,
                            "pairs": s.n_vertices, "targets": s.n_vertices}
    assert out["best"] == str(d / "true.txt")
    assert out["mesh"]["vertices"] == s.n_vertices and out["mesh"]["components"] == 1


def test_second_symmetry_as_wrong_map(gisym_bin, tmp_path):
    s = shapes.two_symmetries(3)
    write_off(tmp_path / "egg.off", s.V, s.F)
    Tx, Ty, Txy = (s.symmetries[k] for k in ("x_mirror", "y_mirror", "xy_half_turn"))
    write_sym(tmp_path / "x.sym.txt", shapes.map_to_pairs(Tx), "x mirror")
    write_map(tmp_path / "y.txt", Ty)
    out = eval_json(gisym_bin, tmp_path / "egg.off", [tmp_path / "y.txt"], tmp_path / "x.sym.txt", "--max-pairs", "0")
    # Pair (i, Tx i) under Ty: d(Ty i, Tx i) = d(i, Txy i), the half turn's displacement.
    H = HeatGeodesics(s.V, s.F)
    idx = np.arange(s.n_vertices)
    ref = H.distances(idx)[Txy, idx] / np.sqrt(total_area(s.V, s.F))
    got = out["maps"][0]["errors"]["mean"]
    assert abs(got - ref.mean()) < BAND_TOL * ref.mean(), (got, ref.mean())


def test_directory_mode_names_the_best(gisym_bin, bent, tmp_path):
    d, s, T = bent
    maps = tmp_path / "out"
    maps.mkdir()
    write_map(maps / "symmetry-0.txt", np.arange(len(T)))
    write_map(maps / "symmetry-1.txt", T)
    write_map(maps / "symmetry-10.txt", np.roll(T, 7))
    (maps / "report.json").write_text("{}")
    res = run_gisym(["eval", d / "bent.off", maps, "--truth", d / "bent.sym.txt"], binary=gisym_bin)
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    assert lines[-1] == "best (lowest mean error): %s" % (maps / "symmetry-1.txt")
    rows = [l.split()[0] for l in lines[3:-1]]
    assert rows == [str(maps / n) for n in ("symmetry-0.txt", "symmetry-1.txt", "symmetry-10.txt")] + ["identity"]
    out = eval_json(gisym_bin, d / "bent.off", [maps], d / "bent.sym.txt")
    assert out["best"] == str(maps / "symmetry-1.txt")
    assert [m["file"] for m in out["maps"]] == rows[:3]


def test_max_pairs_samples(gisym_bin, bent):
    d, s, _ = bent
    out = eval_json(gisym_bin, d / "bent.off", [d / "identity.txt"], d / "bent.sym.txt", "--max-pairs", "50")
    assert out["truth"]["pairs"] == 50 and out["truth"]["truth_pairs"] == s.n_vertices
    assert out["seconds"] >= 0


def test_several_components(gisym_bin, tmp_path):
    U, F = shapes.icosphere(3)
    V = np.concatenate([U, U + [5.0, 0, 0]])
    F2 = np.concatenate([F, F + len(U)])
    n = len(U)
    write_off(tmp_path / "two.off", V, F2)
    swap = np.concatenate([np.arange(n) + n, np.arange(n)])  # each sphere onto the other
    write_map(tmp_path / "swap.txt", swap)
    write_sym(tmp_path / "self.txt", np.stack([np.arange(2 * n), np.arange(2 * n)], 1), "identity")
    out = eval_json(gisym_bin, tmp_path / "two.off", [tmp_path / "swap.txt"], tmp_path / "self.txt")
    assert out["mesh"]["components"] == 2
    assert out["identity"]["mean"] == 0
    assert out["maps"][0]["errors"]["mean"] is None  # infinite: no path between the spheres
    assert out["maps"][0]["errors"]["within"]["0.25"] == 0
    assert out["maps"][0]["errors"]["infinite"] == out["truth"]["pairs"] and out["identity"]["infinite"] == 0
    assert out["maps"][0]["errors"]["finite_mean"] is None and out["identity"]["finite_mean"] == 0
    text = run_gisym(["eval", tmp_path / "two.off", tmp_path / "swap.txt", "--truth", tmp_path / "self.txt"], binary=gisym_bin)
    assert text.returncode == 0, text.stderr
    assert ("%s: %d of %d pairs of infinite error (the image in another component than the true one)\n"
            % (tmp_path / "swap.txt", out["truth"]["pairs"], out["truth"]["pairs"]) in text.stdout), text.stdout
    assert "identity: " not in text.stdout  # the identity has none


def test_best_map_with_pairs_in_another_component(gisym_bin, tmp_path):
    """Two spheres, the identity as truth. Maps that move the first sphere onto the second all have
    an infinite mean: the best is the one with the fewest such pairs, then the lowest mean error
    of its other pairs. `far` sends the second sphere to its antipodes, `near` keeps it in place,
    `more` also moves half of the second sphere onto the first."""
    U, F = shapes.icosphere(3)
    n = len(U)
    write_off(tmp_path / "two.off", np.concatenate([U, U + [5.0, 0, 0]]), np.concatenate([F, F + n]))
    antipode = shapes.reflection_map(U, [0, 1, 2])
    far = np.concatenate([np.arange(n) + n, antipode + n])
    near = np.concatenate([np.arange(n) + n, np.arange(n) + n])
    more = near.copy()
    more[n: n + n // 2] = 0
    for name, T in (("far", far), ("more", more), ("near", near)):
        write_map(tmp_path / (name + ".txt"), T)
    write_sym(tmp_path / "self.txt", np.stack([np.arange(2 * n), np.arange(2 * n)], 1), "identity")
    maps = [tmp_path / "far.txt", tmp_path / "more.txt", tmp_path / "near.txt"]
    out = eval_json(gisym_bin, tmp_path / "two.off", maps, tmp_path / "self.txt", "--max-pairs", "0")
    errors = {m["file"]: m["errors"] for m in out["maps"]}
    assert [errors[str(m)]["mean"] for m in maps] == [None] * 3
    assert errors[str(maps[0])]["infinite"] == errors[str(maps[2])]["infinite"] == n
    assert errors[str(maps[1])]["infinite"] > n
    assert errors[str(maps[2])]["finite_mean"] == 0 < errors[str(maps[0])]["finite_mean"]
    assert out["best"] == str(maps[2]), out["best"]
    text = run_gisym(["eval", tmp_path / "two.off"] + maps + ["--truth", tmp_path / "self.txt", "--max-pairs", "0"],
                     binary=gisym_bin)
    assert text.returncode == 0, text.stderr
    lines = text.stdout.splitlines()
    assert ("%s: %d of %d pairs of infinite error (the image in another component than the true one); mean error of "
            "the other %d: 0.0000" % (maps[2], n, 2 * n, n)) in lines, text.stdout
    assert lines[-1] == ("best (fewest pairs of infinite error, then lowest mean error of the others): %s" % maps[2])


def test_non_manifold_parts_get_edge_path_distances(gisym_bin, bent, tmp_path):
    """A fin on an edge (a third face) and a bow tie at a vertex: CGAL's halfedge mesh cuts each
    open into a part of its own, which the heat from the body never reaches (eval used to fail
    there, exit 4). Their vertices get edge-path distances from the body; the body's own distances
    stay those of the clean mesh, also from the vertices the cut duplicates."""
    d, s, T = bent
    n = s.n_vertices
    a, b = s.F[0][:2]
    c = s.F[len(s.F) // 2][0]
    centre = s.V.mean(axis=0)
    edge = np.linalg.norm(s.V[a] - s.V[b])
    tip = (s.V[a] + s.V[b]) / 2 + edge * (((s.V[a] + s.V[b]) / 2 - centre) / np.linalg.norm((s.V[a] + s.V[b]) / 2 - centre))
    out_c = (s.V[c] - centre) / np.linalg.norm(s.V[c] - centre)
    bow = [s.V[c] + edge * out_c + edge * np.cross(out_c, [0, 0, 1.0]), s.V[c] + edge * out_c - edge * np.cross(out_c, [0, 0, 1.0])]
    V = np.vstack([s.V, tip, *bow])
    F = np.vstack([s.F, [a, b, n], [c, n + 1, n + 2]])
    write_off(tmp_path / "fins.off", V, F)
    write_map(tmp_path / "fins_identity.txt", np.arange(n + 3))

    def floor(mesh, name, pairs):  # the identity's mean error over `pairs`, in the mesh's units
        write_sym(tmp_path / name, np.asarray(pairs), name)
        identity = tmp_path / "fins_identity.txt" if mesh.name == "fins.off" else d / "identity.txt"
        out = eval_json(gisym_bin, mesh, [identity], tmp_path / name, "--max-pairs", "0")
        assert out["mesh"]["components"] == 1
        assert out["identity"]["mean"] is not None, out  # finite
        return out["identity"]["mean"] * np.sqrt(out["mesh"]["area"])

    # The body: mirror pairs, among them pairs whose target is a vertex the cuts duplicate.
    body = [(i, T[i]) for i in range(0, n, 7)] + [(T[v], v) for v in (a, b, c)]
    assert abs(floor(tmp_path / "fins.off", "body_fins.txt", body) / floor(d / "bent.off", "body_clean.txt", body) - 1) < 1e-3
    # The fin's tip and the bow tie's corners, from the vertex each hangs on: one edge away.
    for corner, base in ((n, a), (n + 1, c), (n + 2, c)):
        got = floor(tmp_path / "fins.off", "corner.txt", [(corner, base)])
        assert abs(got - np.linalg.norm(V[corner] - V[base])) < 1e-6 * got, (corner, got)  # JSON's digits
    # From the tip (heat on the fin's own triangle) to far body vertices: through a or b, as edge
    # paths (a few per cent longer than geodesics).
    far = [int(i) for i in range(0, n, 97)]
    via_a = floor(d / "bent.off", "to_a.txt", [(i, a) for i in far])
    to_tip = floor(tmp_path / "fins.off", "to_tip.txt", [(i, n) for i in far])
    assert 0.95 * via_a - edge < to_tip < 1.15 * (via_a + 2 * edge), (to_tip, via_a, edge)


def test_bad_input(gisym_bin, bent, tmp_path):
    d, s, T = bent
    n = s.n_vertices
    mesh, truth, good = d / "bent.off", d / "bent.sym.txt", d / "true.txt"
    write_map(tmp_path / "short.txt", T[:-1])
    write_map(tmp_path / "range.txt", np.concatenate([T[:-1], [n]]))
    (tmp_path / "word.txt").write_text("# map\n" + "".join("%d\n" % t for t in T[:5]) + "x\n")
    write_sym(tmp_path / "pairs_range.txt", [(0, 1), (2, n + 3)], "bad")
    (tmp_path / "pairs_one.txt").write_text("0 1\n2\n")
    (tmp_path / "pairs_empty.txt").write_text("# nothing\n")
    (tmp_path / "empty_dir").mkdir()
    cases = [
        ([tmp_path / "nomesh.off", good, "--truth", truth], "nomesh.off"),
        ([mesh, tmp_path / "nomap.txt", "--truth", truth], "nomap.txt"),
        ([mesh, good, "--truth", tmp_path / "notruth.txt"], "notruth.txt"),
        ([mesh, tmp_path / "short.txt", "--truth", truth], "short.txt"),
        ([mesh, tmp_path / "range.txt", "--truth", truth], "range.txt"),
        ([mesh, tmp_path / "word.txt", "--truth", truth], "word.txt"),
        ([mesh, good, "--truth", tmp_path / "pairs_range.txt"], "pairs_range.txt"),
        ([mesh, good, "--truth", tmp_path / "pairs_one.txt"], "pairs_one.txt"),
        ([mesh, good, "--truth", tmp_path / "pairs_empty.txt"], "pairs_empty.txt"),
        ([mesh, tmp_path / "empty_dir", "--truth", truth], "empty_dir"),
    ]
    for args, name in cases:
        check_error(run_gisym(["eval"] + args, binary=gisym_bin), 3, name)
    usage = [
        ([], "eval"),
        ([mesh, good], "--truth"),
        ([mesh, "--truth", truth], "MAP"),
        ([mesh, good, "--truth"], "--truth"),
        ([mesh, good, "--truth", truth, "--frobnicate"], "--frobnicate"),
        ([mesh, good, "--truth", truth, "--max-pairs", "-3"], "--max-pairs"),
        ([mesh, good, "--truth", truth, "--max-pairs"], "--max-pairs"),
    ]
    for args, name in usage:
        check_error(run_gisym(["eval"] + args, binary=gisym_bin), 2, name)


def test_colored_ply_and_show(gisym_bin, bent, tmp_path):
    import trimesh

    d, s, T = bent
    out = tmp_path / "out"
    res = run_gisym(["detect", d / "bent.off", "-o", out, "--colored", "--quiet"], binary=gisym_bin)
    assert res.returncode == 0, res.stderr
    report = json.loads((out / "report.json").read_text())
    assert report["options"]["colored"] is True
    assert report["symmetries"], "the bent body has a symmetry"
    for k in range(len(report["symmetries"])):
        m = trimesh.load(out / ("symmetry-%d.ply" % k), process=False, force="mesh")
        assert m.visual.kind == "vertex"
        colors = np.asarray(m.visual.vertex_colors)[:, :3]
        assert np.allclose(m.vertices, s.V) and np.array_equal(m.faces, s.F)
        Tk = np.loadtxt(out / ("symmetry-%d.txt" % k), comments="#", dtype=np.int64)
        assert np.array_equal(colors, colors[Tk]), "v and T(v) differ in colour"
        if k == 0:  # the true mirror: orbits are pairs (wrong maps have long orbits of one colour)
            assert len(np.unique(colors, axis=0)) > len(T) // 4, "colours do not vary over the mesh"
    # symmetry-0 is the true mirror: its colours follow the true map too
    colors0 = np.asarray(trimesh.load(out / "symmetry-0.ply", process=False).visual.vertex_colors)[:, :3].astype(float)
    mirrored = np.abs(colors0 - colors0[T]).mean()
    shuffled = np.abs(colors0 - colors0[np.random.default_rng(3).permutation(len(T))]).mean()
    assert mirrored < 0.25 * shuffled, (mirrored, shuffled)
    assert not any(p.name.endswith(".tmp") for p in out.iterdir())

    png = tmp_path / "show.png"
    show = subprocess.run([sys.executable, REPO / "scripts" / "show", out, "-o", png],
                          capture_output=True, text=True, env=child_env(), timeout=300)
    assert show.returncode == 0, show.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20000
    png2 = tmp_path / "show2.png"
    show = subprocess.run([sys.executable, REPO / "scripts" / "show", d / "bent.off", out / "symmetry-0.txt",
                           "-o", png2, "--truth", d / "bent.sym.txt"], capture_output=True, text=True,
                          env=child_env(), timeout=300)
    assert show.returncode == 0 and png2.stat().st_size > 20000, show.stderr

    # Without --colored the pictures of an earlier run go (they would show other maps).
    res = run_gisym(["detect", d / "bent.off", "-o", out, "--quiet"], binary=gisym_bin)
    assert res.returncode == 0 and not list(out.glob("*.ply"))
    show = subprocess.run([sys.executable, REPO / "scripts" / "show", out, "-o", tmp_path / "x.png"],
                          capture_output=True, text=True, env=child_env(), timeout=300)
    assert show.returncode == 3 and "--colored" in show.stderr


def real_mesh(data_dir, name):
    """(mesh path, truth path, V, F, pairs) of data_dir/name (no extension); skips when absent."""
    mesh, truth = data_dir / (name + ".off"), data_dir / (name + ".sym.txt")
    if not (mesh.is_file() and truth.is_file()):
        pytest.skip("%s not in %s" % (name, data_dir))
    V, F = read_mesh(mesh)
    return mesh, truth, V, F, read_sym(truth)


def test_real_mesh(gisym_bin, data_dir, tmp_path):
    mesh, truth, V, F, pairs = real_mesh(data_dir, "faust_bcicp_5k/tr_reg_000")
    T = np.arange(len(V))
    T[pairs[:, 0]] = pairs[:, 1]
    write_map(tmp_path / "truth.txt", T)
    out = eval_json(gisym_bin, mesh, [tmp_path / "truth.txt"], truth, "--max-pairs", "400")
    assert out["maps"][0]["errors"]["mean"] == 0
    assert out["truth"]["truth_pairs"] == len(pairs) and out["truth"]["pairs"] == 400
    # The same strided sample, measured by geodesic.py.
    sample = pairs[(np.arange(400) * len(pairs)) // 400]
    H = HeatGeodesics(V, F)
    targets, inverse = np.unique(sample[:, 1], return_inverse=True)
    ref = H.distances(targets)[inverse.ravel(), sample[:, 0]] / np.sqrt(total_area(V, F))
    assert abs(out["identity"]["mean"] - ref.mean()) < BAND_TOL * ref.mean(), (out["identity"]["mean"], ref.mean())


def test_real_mesh_with_bad_triangles(gisym_bin, data_dir, tmp_path):
    """TOSCA's 5k cat has many obtuse triangles (15% of its cotangent weights are negative): the
    plain-cotangent heat method of geodesic.py falls far below the edge-path distance there, the
    intrinsic Delaunay one of gisym eval stays just below it, as true geodesics do."""
    import scipy.sparse as sp
    from scipy.sparse.csgraph import dijkstra

    mesh, truth, V, F, pairs = real_mesh(data_dir, "tosca_bcicp_5k_iso/cat1")
    write_map(tmp_path / "identity.txt", np.arange(len(V)))
    out = eval_json(gisym_bin, mesh, [tmp_path / "identity.txt"], truth, "--max-pairs", "400")
    sample = pairs[(np.arange(400) * len(pairs)) // 400]
    E = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    G = sp.coo_matrix((np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1), (E[:, 0], E[:, 1])), shape=(len(V),) * 2)
    G = G.tocsr().maximum(G.tocsr().T)
    targets, inverse = np.unique(sample[:, 1], return_inverse=True)
    edge_path = dijkstra(G, indices=targets)[inverse.ravel(), sample[:, 0]].mean() / np.sqrt(total_area(V, F))
    ratio = out["identity"]["mean"] / edge_path
    assert 0.8 < ratio < 1.0, (out["identity"]["mean"], edge_path)


def test_real_mesh_with_a_non_manifold_edge(gisym_bin, data_dir, tmp_path):
    """classic/suzanne: a head with a non-manifold edge (four faces on it) and two eyes, separate
    components that its mirror swaps. detect --largest-component maps the head and leaves the eyes
    in place; eval measures it (it failed on the cut edge before): the eyes' pairs have infinite
    error (their truth lies in the other eye), the head's are right."""
    mesh, truth = data_dir / "classic" / "suzanne.obj", data_dir / "classic" / "suzanne.sym.txt"
    if not (mesh.is_file() and truth.is_file()):
        pytest.skip("classic/suzanne not in %s" % data_dir)
    res = run_gisym(["detect", mesh, "--largest-component", "-o", tmp_path / "out", "--quiet"], binary=gisym_bin)
    assert res.returncode == 0, res.stderr
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert report["mesh"]["components"] == 3 and report["mesh"]["used_largest_component"]
    head = report["mesh"]["used_vertices"] / report["mesh"]["vertices"]  # 441 of 507
    out = eval_json(gisym_bin, mesh, [tmp_path / "out" / "symmetry-0.txt"], truth, "--max-pairs", "0")
    errors = out["maps"][0]["errors"]
    assert errors["mean"] is None  # infinite: the eyes
    # The map keeps every component in place, as the identity does: the same pairs cross
    # components: the eyes' 66 vertices, and one head vertex whose true image is in an eye.
    eyes = report["mesh"]["vertices"] - report["mesh"]["used_vertices"]
    assert errors["infinite"] == out["identity"]["infinite"] >= eyes, (errors, out["identity"], eyes)
    # The head's pairs: right, unlike the identity's.
    assert errors["finite_mean"] < 0.05 < out["identity"]["finite_mean"], (errors, out["identity"])
    assert 0.8 <= errors["within"]["0.05"] <= head, (errors, head)


def test_long_tube_beyond_heat_underflow(gisym_bin, tmp_path):
    """An open tube 800 rings long (9,600 vertices, ~800 edges end to end): from one end, CGAL's
    heat (time step: the mean edge squared) underflows to zero at the other, where its distances
    come out as the largest double. eval then solves on simplifications (half the vertices at a
    time) until every distance is finite, says so (geodesic_vertices), and the distances along a
    generator line, where the geodesic is the axial distance, match it: measured on 4,804
    vertices, 0.9% above it on the mean and the median; required within 3%."""
    around, rings = 12, 800
    radius = 1.0
    spacing = 2 * np.pi * radius / around
    k, a = np.meshgrid(np.arange(rings), np.arange(around), indexing="ij")
    angle = 2 * np.pi * (a + 0.5 * (k % 2)) / around
    V = np.stack([radius * np.cos(angle), radius * np.sin(angle), spacing * k], axis=-1).reshape(-1, 3)
    F = []
    for r in range(rings - 1):
        for c in range(around):
            p, q = r * around + c, r * around + (c + 1) % around
            s, t = p + around, q + around
            F += [[p, q, s], [q, t, s]] if r % 2 == 0 else [[p, q, t], [p, t, s]]
    F = np.array(F)
    write_off(tmp_path / "tube.off", V, F)
    write_map(tmp_path / "identity.txt", np.arange(len(V)))
    sources = np.arange(0, rings, 20) * around  # vertex 0 of every 20th ring, to vertex 0 of ring 0
    (tmp_path / "tube.sym.txt").write_text("".join("%d 0\n" % i for i in sources))
    ev = eval_json(gisym_bin, tmp_path / "tube.off", [tmp_path / "identity.txt"], tmp_path / "tube.sym.txt",
                   "--max-pairs", "0")
    area = total_area(V, F)
    axial = V[sources, 2] / np.sqrt(area)
    got = ev["maps"][0]["errors"]
    print("tube: geodesics on %d of %d vertices; mean %.4f (axial %.4f), median %.4f (axial %.4f)"
          % (ev["geodesic_vertices"], len(V), got["mean"], axial.mean(), got["median"], np.median(axial)))
    assert 0 < ev["geodesic_vertices"] < len(V)
    assert got["mean"] is not None and abs(got["mean"] - axial.mean()) <= 0.03 * axial.mean()
    assert abs(got["median"] - np.median(axial)) <= 0.03 * np.median(axial)
