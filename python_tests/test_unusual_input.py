"""Unusual but valid meshes: processed (exit 0), with the input's vertex indices kept and the
report saying what was unusual. The base shape is the egg with two exact mirror symmetries."""

import numpy as np
import pytest

import shapes
from gisym_io import run_gisym, validate_outputs
from meshfiles import write_obj, write_off, write_ply_ascii, write_ply_binary


@pytest.fixture(scope="module")
def egg():
    return shapes.two_symmetries(subdivisions=3)


def detect(tmp_path, V, F, name="mesh.off", args=()):
    mesh = tmp_path / name
    write_off(mesh, V, F)
    out = tmp_path / "out"
    res = run_gisym(["detect", mesh, "-o", out, "--quiet"] + list(args), cwd=tmp_path, timeout=300)
    assert res.returncode == 0, res.stderr
    assert res.stderr == "", res.stderr
    return validate_outputs(out, len(V), len(F))


def best_agreement(T, egg, index):
    """Largest share of egg vertices v with T[index[v]] == index[S[v]] over the exact symmetries S."""
    return max(np.mean(T[index] == index[S]) for S in egg.symmetries.values())


def test_unreferenced_vertices_keep_their_index(tmp_path, egg):
    n = egg.n_vertices
    extra_at = [0, 100, 400, n + 3, n + 4]  # positions, in the written file, of vertices no face uses
    index = np.delete(np.arange(n + len(extra_at)), extra_at)  # egg vertex -> file index
    V = np.zeros((n + len(extra_at), 3))
    V[index] = egg.V
    V[extra_at] = [[5.0, 5.0, 5.0 + k] for k in range(len(extra_at))]
    out = detect(tmp_path, V, index[egg.F])
    assert out.report["mesh"]["unreferenced_vertices"] == 5
    assert "5 vertices used by no face map to themselves" in out.report["notes"]
    assert out.maps, "no symmetry found"
    for m in out.maps:
        assert np.array_equal(m[extra_at], extra_at), "an unreferenced vertex does not map to itself"
        assert np.isin(m[index], index).all(), "a used vertex maps to an unreferenced one"
    assert best_agreement(out.maps[0], egg, index) >= 0.9


def test_duplicate_vertices_are_kept(tmp_path, egg):
    """Ten vertices get an exact copy, which one of their faces uses instead (a seam)."""
    n = egg.n_vertices
    originals = np.arange(0, 200, 20)
    V = np.vstack([egg.V, egg.V[originals]])
    F = egg.F.copy()
    for k, v in enumerate(originals):
        f = np.nonzero((F == v).any(axis=1))[0][0]
        F[f][F[f] == v] = n + k
    out = detect(tmp_path, V, F)
    assert out.report["mesh"]["duplicate_vertices"] == 10
    assert out.report["mesh"]["unreferenced_vertices"] == 0
    assert any(note.startswith("10 vertices repeat the position") for note in out.report["notes"])
    assert out.maps, "no symmetry found"
    assert best_agreement(out.maps[0], egg, np.arange(n)) >= 0.8


def test_non_manifold_edge(tmp_path, egg):
    """A fin: a third face on one edge. The reader keeps every face."""
    a, b = egg.F[0][:2]
    tip = (egg.V[a] + egg.V[b]) / 2 * 1.3
    V = np.vstack([egg.V, tip])
    F = np.vstack([egg.F, [a, b, egg.n_vertices]])
    out = detect(tmp_path, V, F)
    assert out.report["mesh"]["faces"] == len(F)
    assert out.report["mesh"]["rejected_faces"] == 0 and out.report["mesh"]["degenerate_faces"] == 0
    assert out.maps, "no symmetry found"
    assert best_agreement(out.maps[0], egg, np.arange(egg.n_vertices)) >= 0.9


def test_non_manifold_vertex(tmp_path, egg):
    """A bow tie: a triangle that touches the surface at one vertex only."""
    a = egg.F[0][0]
    n = egg.n_vertices
    V = np.vstack([egg.V, egg.V[a] * 1.2 + [0.05, 0, 0], egg.V[a] * 1.2 + [0, 0.05, 0]])
    F = np.vstack([egg.F, [a, n, n + 1]])
    out = detect(tmp_path, V, F)
    assert out.report["mesh"]["faces"] == len(F)
    assert out.report["mesh"]["components"] == 1
    assert out.maps, "no symmetry found"
    assert best_agreement(out.maps[0], egg, np.arange(n)) >= 0.9


def quads_from_triangles(F):
    """Pairs triangles (a, b, c), (b, a, d) across edge ab into quads (a, d, b, c), whose fan
    triangulation (a, d, b), (a, b, c) gives back both triangles. Returns the polygons."""
    owner = {}
    for f, (a, b, c) in enumerate(F):
        for e in ((a, b), (b, c), (c, a)):
            owner[e] = f
    used = np.zeros(len(F), dtype=bool)
    polys = []
    for f, (a, b, c) in enumerate(F):
        if used[f]:
            continue
        used[f] = True
        g = owner.get((b, a))
        if g is not None and not used[g]:
            used[g] = True
            d = [v for v in F[g] if v != a and v != b][0]
            polys.append([a, d, b, c])
        else:
            polys.append([a, b, c])
    return polys


def test_polygon_faces_are_fan_triangulated(tmp_path, egg):
    polys = quads_from_triangles(egg.F)
    quads = sum(len(p) == 4 for p in polys)
    assert quads > len(egg.F) // 3
    fan = np.array([[p[0], p[k - 1], p[k]] for p in polys for k in range(2, len(p))])
    with open(tmp_path / "quads.off", "w") as fh:
        fh.write("OFF\n%d %d 0\n" % (egg.n_vertices, len(polys)))
        fh.writelines("%.17g %.17g %.17g\n" % tuple(p) for p in egg.V)
        fh.writelines("%d %s\n" % (len(p), " ".join(map(str, p))) for p in polys)
    res = run_gisym(["detect", tmp_path / "quads.off", "-o", tmp_path / "quads", "--quiet"], timeout=300)
    assert res.returncode == 0, res.stderr
    quad_out = validate_outputs(tmp_path / "quads", egg.n_vertices, len(fan))
    assert quad_out.report["mesh"]["polygon_faces"] == quads
    assert "%d polygon faces were fan-triangulated" % quads in quad_out.report["notes"]
    # The same triangles, written as triangles in the same order, give the same maps.
    tri_out = detect(tmp_path, egg.V, fan, name="triangles.off")
    assert quad_out.maps and len(quad_out.maps) == len(tri_out.maps)
    for q, t in zip(quad_out.maps, tri_out.maps):
        assert np.array_equal(q, t)


def test_asymmetric_mesh_reports_no_symmetry_with_scores(tmp_path):
    shape = shapes.asymmetric()
    out = detect(tmp_path, shape.V, shape.F)
    rep = out.report
    # The gates named are those applied: refined maps, their distortion measured (the defaults).
    assert rep["message"] == ("no good symmetry found (no candidate passes max-score, min-retention, "
                              "max-fixed-share and max-distortion)"), rep["message"]
    assert rep["symmetries"] == [] and not out.files
    scores = [c["score"] for c in rep["candidates"]]
    assert scores and all(np.isfinite(scores)), "the candidates' scores are not all reported"
    assert not any(c["kept"] for c in rep["candidates"])


# --------------------------------------------------------------------------- files as other tools write them


def run_file(tmp_path, mesh, name, n_vertices):
    out = tmp_path / name
    res = run_gisym(["detect", mesh, "-o", out, "--quiet"], cwd=tmp_path, timeout=300)
    assert res.returncode == 0, res.stderr
    return validate_outputs(out, n_vertices)


def same_maps(a, b):
    """The two runs' symmetry files agree but for the mesh path in their headers, and their
    score and energy: the egg's symmetries are exact, so these are rounding noise near 0 (1e-26
    measured), which the coordinates' last bits change."""
    assert len(a.maps) == len(b.maps) and a.maps
    noise = ("mesh", "score", "energy")
    for ha, hb, ma, mb in zip(a.headers, b.headers, a.maps, b.maps):
        assert {k: v for k, v in ha.items() if k not in noise} == {k: v for k, v in hb.items() if k not in noise}
        assert abs(float(ha["score"]) - float(hb["score"])) < 1e-12
        assert np.array_equal(ma, mb)


@pytest.fixture(scope="module")
def egg_reference(tmp_path_factory, egg):
    d = tmp_path_factory.mktemp("reference")
    write_off(d / "egg.off", egg.V, egg.F)
    return run_file(d, d / "egg.off", "out", egg.n_vertices)


def test_off_comments(tmp_path, egg, egg_reference):
    """'#' comments where a line may start and after the values of a line (as Geomview's and
    trimesh's readers take them) are read, and the mesh is the same."""
    lines = ["# written by a scanner", "OFF # the header", "", "# counts:",
             "%d %d 0  # vertices faces edges" % (egg.n_vertices, len(egg.F)), "# the vertices"]
    lines += ["%.17g %.17g %.17g%s" % (*p, "  # vertex %d" % k if k % 7 == 0 else "") for k, p in enumerate(egg.V)]
    lines += ["#", "# the faces"] + ["3 %d %d %d" % tuple(f) + ("#face" if k % 5 == 0 else "")
                                      for k, f in enumerate(egg.F)]
    lines += ["# the end"]
    mesh = tmp_path / "comments.off"
    mesh.write_text("\n".join(lines) + "\n")
    same_maps(run_file(tmp_path, mesh, "out", egg.n_vertices), egg_reference)


WRITERS = {"off": (".off", write_off), "obj": (".obj", write_obj), "ply_ascii": (".ply", write_ply_ascii),
           "ply_binary_double": (".ply", write_ply_binary)}
# Beyond single precision: 1e-150 and 1e150 are out of float's range; a 6.5e6 offset (a scan in
# geographic coordinates, in metres) leaves float a resolution of 0.5 on a shape of size 2.
TRANSFORMS = {"scale_1e-150": lambda V: V * 1e-150, "scale_1e150": lambda V: V * 1e150,
              "offset_6.5e6": lambda V: V + np.array([6.5e6, -6.5e6, 6.5e6])}


@pytest.mark.parametrize("transform", sorted(TRANSFORMS))
@pytest.mark.parametrize("fmt", sorted(WRITERS))
def test_coordinates_in_double_precision(tmp_path, egg, egg_reference, fmt, transform):
    """Every ASCII format, and binary PLY with double properties, is read in double precision,
    and the detector normalises any scale exactly: the maps are the scale-1 mesh's."""
    ext, write = WRITERS[fmt]
    mesh = tmp_path / ("egg" + ext)
    write(mesh, TRANSFORMS[transform](egg.V), egg.F)
    same_maps(run_file(tmp_path, mesh, "out", egg.n_vertices), egg_reference)


def test_stray_triangle_beside_the_body(tmp_path, egg, egg_reference):
    """A floating triangle (a scan's debris) before the egg: the egg is processed alone (the
    triangle holds 0.05% of the area, below --stray-area 0.01), its maps are the egg's own, the
    triangle maps to itself, and the report and one stderr line (also with --quiet) say so."""
    stray = np.array([[5, 0, 0], [5.1, 0, 0], [5, 0.1, 0]])
    mesh = tmp_path / "stray.off"
    write_off(mesh, np.vstack([stray, egg.V]), np.vstack([[[0, 1, 2]], egg.F + 3]))
    res = run_gisym(["detect", mesh, "-o", tmp_path / "out", "--quiet"], cwd=tmp_path, timeout=300)
    assert res.returncode == 0, res.stderr
    lines = res.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("gisym: note: %s: the largest of 2 components was processed" % mesh), lines
    out = validate_outputs(tmp_path / "out", egg.n_vertices + 3)
    m = out.report["mesh"]
    assert m["components"] == 2 and m["used_largest_component"] is True and m["stray_components"] == 1
    assert 0 < m["stray_area_share"] < 0.001
    assert out.report["options"]["stray-area"] == 0.01
    assert any("others being stray" in note and "3 vertices of the others map to themselves" in note
               for note in out.report["notes"]), out.report["notes"]
    assert len(out.maps) == len(egg_reference.maps)
    for m, r in zip(out.maps, egg_reference.maps):
        assert np.array_equal(m[:3], [0, 1, 2])
        assert np.array_equal(m[3:] - 3, r)
