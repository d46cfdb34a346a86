"""Point clouds: read from .xyz / .pts text, a PLY of vertices (ASCII or binary, with normals and
colours as other tools write them) and any mesh with --as-points; a surface is reconstructed
over the points and every point gets its image, in the input's order. Scored on the shipped
bent body (examples/, made by scripts/make_examples), whose ground truth is its exact mirror:
its mesh's symmetry-0 has 100% of its pairs within 0.05·√area, and so does each clean cloud
here (the margins below leave 5 points)."""

import json

import numpy as np
import pytest
import trimesh

from clouds import make_cloud
from gisym_io import REPO, run_gisym, validate_outputs
from meshfiles import read_symmetry_file

BODY = REPO / "examples" / "bent_body.off"
TRUTH = REPO / "examples" / "bent_body.sym.txt"
WITHIN = 0.95  # least share of ground-truth pairs within 0.05·√area for symmetry-0


@pytest.fixture(scope="module")
def body():
    mesh = trimesh.load(BODY, process=False)
    return np.asarray(mesh.vertices, dtype=np.float64), np.asarray(mesh.faces)


def detect(tmp_path, path, args=(), name="out"):
    out = tmp_path / name
    res = run_gisym(["detect", path, "-o", out, "--quiet"] + list(args), timeout=300)
    assert res.returncode == 0, res.stderr
    return out, res


def within(mesh_map, tmp_path):
    """Share of the body's ground-truth pairs (i, j) whose image of i is within 0.05·√area of j
    (geodesics, gisym eval on the body's mesh; 500 pairs)."""
    path = tmp_path / "mesh_map.txt"
    np.savetxt(path, mesh_map, fmt="%d")
    res = run_gisym(["eval", BODY, path, "--truth", TRUTH, "--json", "--max-pairs", "500"], timeout=300)
    assert res.returncode == 0, res.stderr
    return json.loads(res.stdout)["maps"][0]["errors"]["within"]["0.05"]


def write_xyz(path, P):
    np.savetxt(path, P, fmt="%.17g")


def test_every_cloud_format_gives_the_mirror(tmp_path, body):
    V, F = body
    n = len(V)
    write_xyz(tmp_path / "body.xyz", V)
    (tmp_path / "body.pts").write_text("%d\n" % n + "\n".join("%.17g, %.17g, %.17g, 0.5" % tuple(p) for p in V) + "\n")
    cloud = trimesh.PointCloud(V, colors=np.tile([200, 10, 10, 255], (n, 1)))
    (tmp_path / "body_binary.ply").write_bytes(trimesh.exchange.ply.export_ply(cloud, encoding="binary"))
    normals = trimesh.Trimesh(V, F, process=False).vertex_normals
    with open(tmp_path / "body_normals.ply", "w") as fh:
        fh.write("ply\nformat ascii 1.0\ncomment written by hand\nelement vertex %d\nproperty double x\nproperty double y\n"
                 "property double z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty uchar red\n"
                 "property uchar green\nproperty uchar blue\nend_header\n" % n)
        for p, q in zip(V, normals):
            fh.write("%.17g %.17g %.17g %.5f %.5f %.5f 10 20 30\n" % (*p, *q))
    maps = {}
    for name, path, args in [("xyz", tmp_path / "body.xyz", []), ("pts", tmp_path / "body.pts", []),
                             ("binary ply", tmp_path / "body_binary.ply", []),
                             ("ply with normals", tmp_path / "body_normals.ply", []),
                             ("--as-points", BODY, ["--as-points"])]:
        out, _ = detect(tmp_path, path, args, name=name.replace(" ", "_"))
        o = validate_outputs(out, n)
        assert o.report["mesh"]["point_cloud"] is True, name
        assert o.report["mesh"]["surface_faces"] > n, name  # a closed surface has about 2 triangles a point
        assert any("point cloud" in note for note in o.report["notes"]), o.report["notes"]
        _, T = read_symmetry_file(out / "symmetry-0.txt")
        assert len(T) == n and T.min() >= 0 and T.max() < n, name
        assert within(T, tmp_path) >= WITHIN, name
        maps[name] = T
    # The same doubles give the same map; the binary PLY's float coordinates nearly always.
    for name in ("pts", "ply with normals", "--as-points"):
        assert np.array_equal(maps[name], maps["xyz"]), name
    assert np.mean(maps["binary ply"] == maps["xyz"]) >= 0.9


def test_cloud_map_is_in_the_input_order(tmp_path, body):
    V, _ = body
    order = np.random.default_rng(7).permutation(len(V))  # point k of the file is vertex order[k]
    write_xyz(tmp_path / "shuffled.xyz", V[order])
    out, _ = detect(tmp_path, tmp_path / "shuffled.xyz")
    _, T = read_symmetry_file(out / "symmetry-0.txt")
    mesh_map = np.empty(len(V), dtype=int)
    mesh_map[order] = order[T]
    assert within(mesh_map, tmp_path) >= WITHIN
    # read as the file's order, the map is wrong: the test can tell
    assert within(T, tmp_path) < 0.5


def test_outliers_and_duplicates_map_like_their_neighbours(tmp_path, body):
    V, F = body
    P, origin, real = make_cloud(V, F, "outliers", seed=3)  # 1% at 0.05-0.15·√area: 2-5 point spacings
    rng = np.random.default_rng(4)
    far = V[rng.choice(len(V), 5)] + 0.4 * np.sqrt(trimesh.Trimesh(V, F, process=False).area)  # far off
    duplicated = np.flatnonzero(real)[:5]
    P = np.vstack([P, far, P[duplicated]])
    origin = np.concatenate([origin, np.zeros(len(far), int), origin[duplicated]])
    real = np.concatenate([real, np.zeros(len(far), bool), np.ones(len(duplicated), bool)])
    write_xyz(tmp_path / "noisy.xyz", P)
    out, _ = detect(tmp_path, tmp_path / "noisy.xyz")
    o = validate_outputs(out, len(P))
    near = int((~real).sum()) - len(far)
    # Every far point and duplicate is left out of the surface, and most near outliers (those at
    # two spacings can pass for surface points, and join it as small bumps).
    assert o.report["mesh"]["nearest_mapped"] >= len(far) + len(duplicated) + near // 2, o.report["mesh"]
    _, T = read_symmetry_file(out / "symmetry-0.txt")
    assert len(T) == len(P) and T.min() >= 0 and T.max() < len(P)
    assert np.array_equal(T[len(P) - len(duplicated):], T[duplicated])  # a duplicate maps as its twin
    mesh_map = np.arange(len(V))
    mesh_map[origin[real]] = origin[T[real]]
    assert within(mesh_map, tmp_path) >= WITHIN


def test_eval_reads_a_cloud(tmp_path, body):
    V, _ = body
    write_xyz(tmp_path / "body.xyz", V)
    out, _ = detect(tmp_path, tmp_path / "body.xyz")
    res = run_gisym(["eval", tmp_path / "body.xyz", out / "symmetry-0.txt", "--truth", TRUTH, "--json"], timeout=300)
    assert res.returncode == 0, res.stderr
    e = json.loads(res.stdout)
    assert e["point_cloud"] is True
    assert e["maps"][0]["errors"]["within"]["0.05"] >= WITHIN, e["maps"][0]
    assert e["identity"]["within"]["0.05"] < 0.5  # the floor is far below


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_noisy_cloud_keeps_the_mirror(tmp_path, body, seed):
    """Gaussian noise of 1% of √area on every coordinate (0.7 point spacings): the Laplacians made
    from the points' local fans keep the mirror (measured 87-96% of pairs within 0.05·√area over
    these seeds; asserted 75%), where those of the jagged surface reconstructed over them found no
    symmetry on any of the three (--cloud-laplacian-neighbors 0)."""
    V, F = body
    P, origin, real = make_cloud(V, F, "noise1", seed=seed)
    write_xyz(tmp_path / "noisy.xyz", P)
    out, _ = detect(tmp_path, tmp_path / "noisy.xyz")
    o = validate_outputs(out, len(P))
    assert o.report["mesh"]["cloud_laplacian"] is True
    _, T = read_symmetry_file(out / "symmetry-0.txt")
    mesh_map = np.arange(len(V))
    mesh_map[origin] = origin[T]
    assert within(mesh_map, tmp_path) >= 0.75


def test_large_cloud_is_solved_on_an_even_subsample(tmp_path, body):
    """A cloud of more points than --solve-vertices: its surface and Laplacians are made over a
    grid subsample of at most that many points, every other point mapping as its nearest one."""
    V, _ = body
    write_xyz(tmp_path / "body.xyz", V)
    out, _ = detect(tmp_path, tmp_path / "body.xyz", ["--solve-vertices", "1500"])
    o = validate_outputs(out, len(V))
    mesh = o.report["mesh"]
    assert 1200 <= mesh["cloud_sampled"] <= 1500 and mesh["cloud_laplacian"] is True, mesh
    assert mesh["nearest_mapped"] >= len(V) - mesh["cloud_sampled"], mesh
    _, T = read_symmetry_file(out / "symmetry-0.txt")
    assert within(T, tmp_path) >= WITHIN


def test_eval_on_the_surface_a_cloud_was_sampled_from(tmp_path, body):
    """gisym eval CLOUD MAP --truth PAIRS --surface MESH: the cloud's map and pairs (in its own
    order) measured on MESH's geodesics, each point by its nearest vertex: a noisy cloud's map
    scores as it does carried to the mesh by hand (within 3 points: the noise, 0.35 spacings,
    moves a few points nearer another vertex), and the same shuffled scores the same exactly."""
    V, F = body
    P, origin, _ = make_cloud(V, F, "noise0.5", seed=5)  # point k stands for vertex k
    assert np.array_equal(origin, np.arange(len(V)))
    write_xyz(tmp_path / "noisy.xyz", P)
    out, _ = detect(tmp_path, tmp_path / "noisy.xyz")
    _, T = read_symmetry_file(out / "symmetry-0.txt")
    by_hand = within(T, tmp_path)  # the map as a map of the mesh's vertices

    def on_surface(cloud, map_file, truth):
        res = run_gisym(["eval", cloud, map_file, "--truth", truth, "--surface", BODY, "--json", "--max-pairs", "500"],
                        timeout=300)
        assert res.returncode == 0, res.stderr
        e = json.loads(res.stdout)
        assert e["cloud"] == str(cloud) and e["mesh"]["path"] == str(BODY) and e["mesh"]["vertices"] == len(V), e
        assert e["point_cloud"] is True
        return e["maps"][0]["errors"]["within"]["0.05"]

    measured = on_surface(tmp_path / "noisy.xyz", out / "symmetry-0.txt", TRUTH)
    assert by_hand >= WITHIN and abs(measured - by_hand) <= 0.03, (measured, by_hand)
    order = np.random.default_rng(6).permutation(len(V))  # point k of the file is point order[k]
    rank = np.argsort(order)
    write_xyz(tmp_path / "shuffled.xyz", P[order])
    np.savetxt(tmp_path / "shuffled_map.txt", rank[T[order]], fmt="%d")
    pairs = np.loadtxt(TRUTH, dtype=int, comments="#")
    np.savetxt(tmp_path / "shuffled_truth.txt", rank[pairs], fmt="%d")
    assert on_surface(tmp_path / "shuffled.xyz", tmp_path / "shuffled_map.txt", tmp_path / "shuffled_truth.txt") == measured
    gisym = pytest.importorskip("gisym", reason="the Python package is not installed (scripts/setup)")
    e = gisym.evaluate(P, T, TRUTH, max_pairs=500, surface=str(BODY))  # the Python module, the same
    assert e["maps"][0]["errors"]["within"]["0.05"] == measured and e["mesh"]["path"] == str(BODY), e
    bad = run_gisym(["eval", tmp_path / "noisy.xyz", out, "--truth", TRUTH, "--surface", tmp_path / "noisy.xyz"], timeout=60)
    assert bad.returncode == 3 and "--surface needs a mesh" in bad.stderr, bad.stderr


@pytest.mark.parametrize("text, problem", [
    ("0 0 0\n1 0 0\n0 1 zero\n", "line 3: expected x y z"),
    ("0 0 0\n1 0 nan\n", "line 2: a coordinate is not finite"),
    ("".join("%d 0 0\n" % k for k in range(40)), "span no surface"),  # collinear
])
def test_bad_point_files_get_one_line_errors(tmp_path, text, problem):
    path = tmp_path / "bad.xyz"
    path.write_text(text)
    res = run_gisym(["detect", path, "-o", tmp_path / "out", "--quiet"], timeout=60)
    assert res.returncode == 3, (res.returncode, res.stderr)
    assert res.stderr.count("\n") == 1 and str(path) in res.stderr and problem in res.stderr, res.stderr
    assert not (tmp_path / "out").exists()


def test_python_detects_a_cloud_as_the_cli_does(tmp_path, body):
    gisym = pytest.importorskip("gisym", reason="the Python package is not installed (scripts/setup)")
    V, _ = body
    write_xyz(tmp_path / "body.xyz", V)
    out, _ = detect(tmp_path, tmp_path / "body.xyz")
    _, T = read_symmetry_file(out / "symmetry-0.txt")
    for given in (V, (V, None), trimesh.PointCloud(V)):
        r = gisym.detect(given)
        assert r.report["mesh"]["point_cloud"] is True
        assert np.array_equal(r.symmetries[0].map, T)


@pytest.mark.data
def test_faust_cloud_within_a_few_points_of_its_mesh(tmp_path, data_dir):
    mesh = data_dir / "faust_bcicp_5k" / "tr_reg_000.off"
    V = trimesh.load(mesh, process=False).vertices
    write_xyz(tmp_path / "faust.xyz", V)
    out, _ = detect(tmp_path, tmp_path / "faust.xyz")
    res = run_gisym(["eval", mesh, out, "--truth", data_dir / "faust_bcicp_5k" / "tr_reg_000.sym.txt", "--json",
                     "--max-pairs", "500"], timeout=300)
    assert res.returncode == 0, res.stderr
    first = json.loads(res.stdout)["maps"][0]["errors"]
    # The mesh: 95.0% of pairs within 0.05·√area; the cloud measured 94-95%; FAUST-5k's ground
    # truth caps both near 95% (scripts/bench gt-floor).
    assert first["within"]["0.05"] >= 0.88 and first["median"] <= 0.04, first
