"""Exit codes, error messages and 'no partial output' for bad command lines and bad meshes.

Spec: exit 2 = usage error, 3 = unreadable/invalid input; an error is ONE line on
stderr starting 'gisym: error: ' (naming the file for input errors); a failed run
leaves no output files.
"""

import json
import subprocess

import numpy as np
import pytest

import shapes
from gisym_io import REPO, run_gisym, validate_outputs
from meshfiles import write_off

PREFIX = "gisym: error: "

TETRA_V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
TETRA_F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])


def off_text(V, F):
    lines = ["OFF", "%d %d 0" % (len(V), len(F))]
    lines += ["%r %r %r" % tuple(map(float, p)) for p in V]
    lines += ["3 %d %d %d" % tuple(f) for f in F]
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def small_mesh():
    """A valid, small, symmetric mesh (642 vertices) used for the command-line cases."""
    return shapes.two_symmetries(subdivisions=3)


@pytest.fixture
def good_off(tmp_path, small_mesh):
    p = tmp_path / "in" / "good.off"
    p.parent.mkdir()
    write_off(p, small_mesh.V, small_mesh.F)
    return p


def listing(d):
    return sorted(str(p.relative_to(d)) for p in d.rglob("*"))


def check_error(res, code, must_name=None):
    assert res.returncode == code, (
        "exit code %d, expected %d; stderr: %r" % (res.returncode, code, res.stderr))
    lines = [l for l in res.stderr.splitlines() if l.strip()]
    assert len(lines) == 1, "stderr must be exactly one line, got %d: %r" % (len(lines), res.stderr)
    assert lines[0].startswith(PREFIX), "stderr does not start with %r: %r" % (PREFIX, lines[0])
    assert len(lines[0]) > len(PREFIX) + 3, "error line says nothing: %r" % lines[0]
    if must_name is not None:
        assert must_name in lines[0], "error line does not name %r: %r" % (must_name, lines[0])


# --------------------------------------------------------------------------- usage (exit 2)


def test_help_exits_zero(gisym_bin):
    res = run_gisym(["--help"])
    assert res.returncode == 0, res.stderr
    assert "detect" in res.stdout


def help_options(args):
    """The detect options a help text lists: {name: its default in brackets}."""
    res = run_gisym(args)
    assert res.returncode == 0, res.stderr
    out = {}
    for line in res.stdout.splitlines():
        if line.startswith("  --") and line.rstrip().endswith("]"):
            out[line.split()[0][2:]] = line.rstrip().rsplit("[", 1)[1][:-1]
    return out


def test_help_lists_the_common_options_and_help_all_every_one(gisym_bin, tmp_path):
    """--help lists a dozen common options, --help-all every option the report records, each with
    the default the report records when it is not given (--max-memory: this machine's)."""
    res = run_gisym(["detect", str(REPO / "examples" / "bent_body.off"), "-o", str(tmp_path / "out"), "--quiet"])
    assert res.returncode == 0, res.stderr
    recorded = json.loads((tmp_path / "out" / "report.json").read_text())["options"]
    common, every = help_options(["--help"]), help_options(["--help-all"])
    assert help_options(["detect", "--help-all"]) == every
    assert set(common) < set(every) and 8 <= len(common) <= 15, sorted(common)
    assert {"laplacian", "max-symmetries", "max-memory", "threads", "largest-component"} <= set(common)
    assert set(recorded) == set(every), "recorded, not in --help-all: %s; the reverse: %s" % (
        sorted(set(recorded) - set(every)), sorted(set(every) - set(recorded)))
    for name, default in every.items():
        if not isinstance(recorded[name], (dict, list)):
            value = recorded[name]
            text = ("true" if value else "false") if isinstance(value, bool) else str(value)
            assert text == default or _same_number(text, default), "%s: report %s, --help-all [%s]" % (name, text, default)


def _same_number(a, b):
    try:
        return float(a) == float(b)
    except ValueError:
        return False


def test_no_arguments(gisym_bin, tmp_path):
    res = run_gisym([], cwd=tmp_path)
    check_error(res, 2)
    assert listing(tmp_path) == []


def test_unknown_subcommand(gisym_bin, tmp_path, good_off):
    work = tmp_path / "work"
    work.mkdir()
    res = run_gisym(["frobnicate", good_off], cwd=work)
    check_error(res, 2)
    assert listing(work) == []


def test_detect_without_mesh(gisym_bin, tmp_path):
    res = run_gisym(["detect"], cwd=tmp_path)
    check_error(res, 2)
    assert listing(tmp_path) == []


USAGE_CASES = {
    "unknown_option": ["--frobnicate"],
    "unknown_option_value": ["--frobnicate", "3"],
    "laplacian_bad": ["--laplacian", "fem"],
    "dims_not_int": ["--dims", "abc"],
    "dims_zero": ["--dims", "0"],
    "dims_fraction": ["--dims", "2.5"],
    "eigenpairs_negative": ["--eigenpairs", "-4"],
    "repeat_tol_not_number": ["--repeat-tol", "x"],
    "max_score_not_number": ["--max-score", "lots"],
    "max_symmetries_negative": ["--max-symmetries", "-1"],
    "negative_threshold_nan": ["--negative-threshold", "nan"],
    "missing_value": ["--dims"],
    "solve_vertices_below_dims": ["--solve-vertices", "17"],  # the default d = 15 needs 18
    "solve_vertices_negative": ["--solve-vertices", "-1"],
}


@pytest.mark.parametrize("case", sorted(USAGE_CASES))
def test_usage_errors(gisym_bin, tmp_path, good_off, case):
    work = tmp_path / "work"
    work.mkdir()
    out = work / "out"
    res = run_gisym(["detect", good_off, "-o", out] + USAGE_CASES[case], cwd=work)
    check_error(res, 2)
    assert listing(work) == [], "a usage error left files behind: %s" % listing(work)


# --------------------------------------------------------------------------- bad input (exit 3)


def _garbage(n=4096, seed=3):
    return np.random.default_rng(seed).integers(0, 256, size=n, dtype=np.uint8).tobytes()


def make_bad_input(kind, d):
    """Create the bad input of the given kind in directory d; return its path."""
    V, F = shapes.icosphere(2)
    if kind == "missing":
        return d / "does_not_exist.off"
    if kind == "directory":
        p = d / "adirectory.off"
        p.mkdir()
        return p
    if kind == "unknown_extension":
        p = d / "mesh.vtk"
        p.write_text(off_text(V, F))
        return p
    if kind == "no_extension":
        p = d / "meshfile"
        p.write_text(off_text(V, F))
        return p
    if kind == "empty":
        p = d / "empty.off"
        p.write_bytes(b"")
        return p
    if kind == "garbage_off":
        p = d / "garbage.off"
        p.write_bytes(_garbage())
        return p
    if kind == "garbage_ply":
        p = d / "garbage.ply"
        p.write_bytes(_garbage(seed=4))
        return p
    if kind == "garbage_obj":
        p = d / "garbage.obj"
        p.write_bytes(_garbage(seed=5))
        return p
    if kind == "garbage_stl":
        p = d / "garbage.stl"
        p.write_bytes(_garbage(seed=6))
        return p
    if kind == "truncated_off":
        text = off_text(V, F)
        p = d / "truncated.off"
        p.write_text(text[: len(text) // 2])
        return p
    if kind == "header_only_off":
        p = d / "header.off"
        p.write_text("OFF\n")
        return p
    if kind == "face_index_out_of_range":
        F2 = F.copy()
        F2[5, 1] = len(V) + 7
        p = d / "badindex.off"
        p.write_text(off_text(V, F2))
        return p
    if kind == "negative_face_index":
        F2 = F.copy()
        F2[3, 2] = -1
        p = d / "negindex.off"
        p.write_text(off_text(V, F2))
        return p
    if kind == "nan_coordinate":
        V2 = V.copy()
        V2[10, 1] = np.nan
        p = d / "nan.off"
        p.write_text(off_text(V2, F))
        return p
    if kind == "inf_coordinate":
        V2 = V.copy()
        V2[4, 2] = np.inf
        p = d / "inf.off"
        p.write_text(off_text(V2, F))
        return p
    if kind == "degenerate_only":
        # every face is either zero-area (collinear points) or repeats a vertex
        n = 40
        Vd = np.stack([np.linspace(0, 1, n), np.zeros(n), np.zeros(n)], axis=1)
        Fd = [(i, i + 1, i + 2) for i in range(n - 2)] + [(i, i, i + 1) for i in range(n - 1)]
        p = d / "degenerate.off"
        p.write_text(off_text(Vd, np.array(Fd)))
        return p
    if kind == "no_faces":  # read as a point cloud, but too few points for one
        p = d / "nofaces.off"
        p.write_text(off_text(V[:3], np.zeros((0, 3), dtype=int)))
        return p
    if kind == "two_components":
        p = d / "twocomp.off"
        write_two_components(p)
        return p
    if kind == "tetrahedron":
        p = d / "tetra.off"
        p.write_text(off_text(TETRA_V, TETRA_F))
        return p
    for ext, cases in ((".ply", PLY_CASES), (".off", OFF_CASES), (".stl", STL_CASES), (".obj", OBJ_CASES)):
        if kind in cases:
            p = d / (kind + ext)
            p.write_bytes(cases[kind](V, F))
            return p
    raise KeyError(kind)


def ply_bytes(V, F, fmt="binary_little_endian", n_v=None, n_f=None, list_count=None, version="1.0"):
    """A PLY file of V, F whose header may lie: n_v, n_f replace the counts in the header,
    list_count replaces the corner count of the first face."""
    head = ("ply\nformat %s %s\nelement vertex %d\nproperty float x\nproperty float y\n"
            "property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n"
            % (fmt, version, len(V) if n_v is None else n_v, len(F) if n_f is None else n_f)).encode()
    counts = np.full(len(F), 3)
    if list_count is not None:
        counts[0] = list_count
    if fmt == "ascii":
        body = "".join("%r %r %r\n" % tuple(map(float, p)) for p in V)
        body += "".join("%d %d %d %d\n" % (c, *f) for c, f in zip(counts, F))
        return head + body.encode()
    faces = np.empty(len(F), dtype=[("n", "u1"), ("idx", "<i4", (3,))])
    faces["n"] = np.minimum(counts, 255)
    faces["idx"] = F
    return head + np.asarray(V, dtype="<f4").tobytes() + faces.tobytes()


def _binary_off(V, F, n_v=None, n_f=None):
    head = b"OFF BINARY\n" + np.array([len(V) if n_v is None else n_v, len(F) if n_f is None else n_f, 0],
                                       dtype="<u4").tobytes()
    faces = np.hstack([np.full((len(F), 1), 3), F]).astype("<u4")
    return head + np.asarray(V, dtype="<f4").tobytes() + faces.tobytes()


def _off_header_lies(V, F, counts):
    text = off_text(V, F).split("\n", 2)
    return ("OFF\n%s\n%s" % (counts, text[2])).encode()


PLY_CASES = {
    "ply_truncated_binary": lambda V, F: ply_bytes(V, F)[:-100],
    "ply_truncated_ascii": lambda V, F: ply_bytes(V, F, fmt="ascii")[:-100],
    "ply_vertex_count_too_small": lambda V, F: ply_bytes(V, F, n_v=len(V) - 3),
    "ply_face_count_too_small": lambda V, F: ply_bytes(V, F, n_f=len(F) - 3),
    "ply_face_count_too_small_ascii": lambda V, F: ply_bytes(V, F, fmt="ascii", n_f=len(F) - 3),
    "ply_vertex_count_negative": lambda V, F: ply_bytes(V, F, n_v=-5),
    "ply_vertex_count_huge": lambda V, F: ply_bytes(V, F, n_v=4000000000),
    "ply_face_count_huge_ascii": lambda V, F: ply_bytes(V, F, fmt="ascii", n_f=999999999),
    "ply_list_count_lies": lambda V, F: ply_bytes(V, F, list_count=200),
    "ply_list_count_huge_ascii": lambda V, F: ply_bytes(V, F, fmt="ascii", list_count=200000000),
    "ply_bad_version": lambda V, F: ply_bytes(V, F, version="!.0"),
}
OFF_CASES = {
    "off_counts_huge": lambda V, F: _off_header_lies(V, F, "900000000 900000000 0"),
    "off_counts_negative": lambda V, F: _off_header_lies(V, F, "-5 %d 0" % len(F)),
    "off_face_count_too_small": lambda V, F: _off_header_lies(V, F, "%d %d 0" % (len(V), len(F) - 3)),
    "off_vertex_count_too_small": lambda V, F: _off_header_lies(V, F, "%d %d 0" % (len(V) - 3, len(F))),
    "off_counts_on_header_line": lambda V, F: b"OFF " + off_text(V, F).split("\n", 1)[1].encode(),
    "off_face_corner_count_huge": lambda V, F: off_text(V, F).replace("\n3 ", "\n100000000 ", 1).encode(),
    "off_binary_counts_huge": lambda V, F: _binary_off(V, F, n_v=900000000, n_f=900000000),
    "off_binary_truncated": lambda V, F: _binary_off(V, F)[:-10],
    "off_binary_after_comment": lambda V, F: b"# a comment\n" + _binary_off(V, F),
    "off_coordinate_beyond_double": lambda V, F: off_text(V, F).replace("\n", "\n1e400 ", 7)
                                                                 .replace("\n1e400 ", "\n", 6).encode(),
    "off_area_overflows": lambda V, F: off_text(V * 1e160, F).encode(),
}


def _binary_stl(V, F, count=None, extra=b""):
    rec = np.zeros(len(F), dtype=[("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
    rec["corners"] = V[F]
    return b"binary".ljust(80, b"\0") + np.uint32(len(F) if count is None else count).tobytes() + rec.tobytes() + extra


STL_CASES = {
    "stl_count_too_large": lambda V, F: _binary_stl(V, F, count=len(F) + 5),
    "stl_trailing_bytes": lambda V, F: _binary_stl(V, F, extra=b"\0" * 7),
    "stl_shorter_than_header": lambda V, F: b"\x01" * 40,
}


def _obj_text(V, F):
    return "".join("v %r %r %r\n" % tuple(map(float, p)) for p in V) + "".join("f %d %d %d\n" % tuple(f + 1) for f in F)


OBJ_CASES = {
    "obj_vertex_not_a_number": lambda V, F: _obj_text(V, F).replace("v ", "v x", 3).replace("v x", "v ", 2).encode(),
    "obj_vertex_two_values": lambda V, F: _obj_text(V, F).replace("\nv ", "\nv 1 2 #", 1).encode(),
}

# Every refused input and the problem its one-line error must state.
BAD_INPUTS = {
    "missing": "no such file",
    "directory": "is a directory, not a mesh file",
    "unknown_extension": "unknown mesh format '.vtk'",
    "no_extension": "unknown mesh format ''",
    "empty": "empty file",
    "garbage_off": "not an OFF file",
    "garbage_ply": "not a PLY file",
    "garbage_obj": "no vertices",
    "garbage_stl": "binary STL header counts 2652194325 triangles (84 + 50 x 2652194325 = 132609716334 bytes), but the file has 4096 bytes",
    "truncated_off": "vertex 119 has 2 values, expected 3",
    "header_only_off": "truncated OFF header (no vertex and face counts)",
    "face_index_out_of_range": "face 5 refers to vertex 169, which does not exist",
    "negative_face_index": "face 3 refers to vertex -1, which does not exist",
    "nan_coordinate": "vertex 10 has a NaN or infinite coordinate",
    "inf_coordinate": "vertex 4 has a NaN or infinite coordinate",
    "degenerate_only": "all 77 faces are degenerate (zero area)",
    "no_faces": "its 3 points span no surface",
    "two_components": "has 2 connected components, the largest holding 97.5% of the area (use --largest-component",
    "tetrahedron": "has 4 usable vertices; at least 18 are needed for 15 eigenpairs",
    "ply_truncated_binary": "face 312: list 'vertex_indices' claims 3 values, more than the file holds",
    "ply_truncated_ascii": "line 483: list 'vertex_indices' announces more values than the line holds",
    "ply_vertex_count_too_small": "truncated: the file ends inside face 256",
    "ply_face_count_too_small": "39 bytes after the last element (a count in the header is too small?)",
    "ply_face_count_too_small_ascii": "line 489: data after the last element (a count is too small?)",
    "ply_vertex_count_negative": "element 'vertex' has a negative count",
    "ply_vertex_count_huge": "PLY header claims 4000000000 vertex elements, more than the file can hold",
    "ply_face_count_huge_ascii": "PLY header claims 999999999 face elements, more than the file can hold",
    "ply_list_count_lies": "truncated: the file ends inside face 156",
    "ply_list_count_huge_ascii": "list 'vertex_indices' announces more values than the line holds",
    "ply_bad_version": "unknown format 'format binary_little_end",
    "off_counts_huge": "OFF header claims 900000000 vertices and 900000000 faces, more than the file can hold",
    "off_counts_negative": "OFF header has negative counts",
    "off_face_count_too_small": "data after the header's 162 vertices and 317 faces (a count is too small?)",
    "off_vertex_count_too_small": "face 0 announces '-0.9510565162951536' corners but lists 2 values",
    "off_counts_on_header_line": "the vertex and face counts must be on the line after 'OFF'",
    "off_face_corner_count_huge": "face 0 announces '100000000' corners but lists 3 values",
    "off_binary_counts_huge": "binary OFF header claims 900000000 vertices and 900000000 faces",
    "off_binary_truncated": "the file ends inside face 319 (truncated, or its corner count 3 is wrong)",
    "off_binary_after_comment": "binary OFF: the header must be the first line, not a comment",
    "off_coordinate_beyond_double": "vertex 5 has a NaN or infinite coordinate",
    "off_area_overflows": "its surface area overflows double precision (coordinates up to 1e+160)",
    "stl_count_too_large": "binary STL header counts 325 triangles (84 + 50 x 325 = 16334 bytes), but the file has 16084 bytes",
    "stl_trailing_bytes": "binary STL header counts 320 triangles (84 + 50 x 320 = 16084 bytes), but the file has 16091 bytes",
    "stl_shorter_than_header": "truncated binary STL: 40 bytes, less than its 84-byte header",
    "obj_vertex_not_a_number": "line 3: 'x-0.5257311121191336' is not a coordinate",
    "obj_vertex_two_values": "line 2: vertex 1 has 2 values, expected 3",
}


@pytest.mark.parametrize("with_output_dir", [False, True], ids=["default_out", "dash_o"])
@pytest.mark.parametrize("kind", sorted(BAD_INPUTS))
def test_bad_input(gisym_bin, tmp_path, kind, with_output_dir):
    src = tmp_path / "src"
    src.mkdir()
    work = tmp_path / "work"
    work.mkdir()
    mesh = make_bad_input(kind, src)
    before = listing(src)
    args = ["detect", mesh]
    if with_output_dir:
        args += ["-o", work / "out"]
    try:
        res = run_gisym(args, cwd=work, timeout=60)
    except subprocess.TimeoutExpired:
        pytest.fail("gisym did not finish within 60 s on %s input" % kind)
    check_error(res, 3, must_name=mesh.name)
    assert mesh.name + ": " in res.stderr and BAD_INPUTS[kind] in res.stderr, res.stderr
    assert res.stdout.strip() == "", "stdout on failure: %r" % res.stdout
    assert listing(work) == [], "a failed run left output behind: %s" % listing(work)
    assert listing(src) == before


def test_failed_run_keeps_no_stale_outputs(gisym_bin, tmp_path):
    """A failing run into an existing -o directory must not leave symmetry/report files there."""
    src = tmp_path / "src"
    src.mkdir()
    out = tmp_path / "out"
    out.mkdir()
    mesh = make_bad_input("face_index_out_of_range", src)
    res = run_gisym(["detect", mesh, "-o", out], cwd=tmp_path)
    check_error(res, 3, must_name=mesh.name)
    assert not (out / "report.json").exists()
    assert not list(out.glob("symmetry-*.txt"))


@pytest.mark.parametrize("where", ["file", "below_a_file"])
def test_unwritable_output_fails_before_the_run(gisym_bin, tmp_path, good_off, where):
    """-o at an existing file, or below one: exit 4 (output not writable), before any stage runs
    (without --quiet every stage prints progress; the only line on stderr is the error), the
    file untouched and nothing created."""
    blocker = tmp_path / "taken"
    blocker.write_text("not a directory\n")
    out = blocker if where == "file" else blocker / "sub"
    res = run_gisym(["detect", good_off, "-o", out], cwd=tmp_path)
    check_error(res, 4, must_name=str(out))
    assert "cannot create output directory" in res.stderr
    assert blocker.read_text() == "not a directory\n"
    assert listing(tmp_path) == ["in", "in/good.off", "taken"]


# --------------------------------------------------------------------------- components


def write_two_components(path):
    """A small icosahedron (vertices 0..11) and, after it, a symmetric egg (642 vertices)."""
    import trimesh

    ico = trimesh.creation.icosahedron()
    Vs = np.asarray(ico.vertices) * 0.3 + np.array([6.0, 0.0, 0.0])
    Fs = np.asarray(ico.faces)
    big = shapes.two_symmetries(subdivisions=3)
    V = np.vstack([Vs, big.V])
    F = np.vstack([Fs, big.F + len(Vs)])
    write_off(path, V, F)
    return len(Vs), big


def test_stray_area_zero_refuses_a_stray_triangle(gisym_bin, tmp_path):
    """--stray-area 0: even a floating triangle (0.05% of the area) is a second component."""
    egg = shapes.two_symmetries(subdivisions=3)
    mesh = tmp_path / "stray.off"
    write_off(mesh, np.vstack([egg.V, [[5, 0, 0], [5.1, 0, 0], [5, 0.1, 0]]]),
              np.vstack([egg.F, [[egg.n_vertices, egg.n_vertices + 1, egg.n_vertices + 2]]]))
    res = run_gisym(["detect", mesh, "-o", tmp_path / "out", "--stray-area", "0"], cwd=tmp_path)
    check_error(res, 3, must_name=mesh.name)
    assert "has 2 connected components, the largest holding 100.0% of the area (use --largest-component" in res.stderr
    assert listing(tmp_path) == ["stray.off"]


def test_largest_component(gisym_bin, tmp_path):
    mesh = tmp_path / "twocomp.off"
    n_small, big = write_two_components(mesh)
    n = n_small + big.n_vertices
    res = run_gisym(["detect", mesh, "-o", tmp_path / "out", "--largest-component"],
                    cwd=tmp_path, timeout=300)
    assert res.returncode == 0, res.stderr
    out = validate_outputs(tmp_path / "out", n)
    assert out.report["mesh"]["components"] == 2
    assert out.report["mesh"]["used_largest_component"] is True
    assert any("largest of 2 components" in note and "%d vertices" % n_small in note
               for note in out.report["notes"]), out.report["notes"]
    assert out.maps, "no symmetry found on the largest component (an exactly symmetric egg)"
    small = np.arange(n_small)
    for m in out.maps:
        assert np.array_equal(m[small], small), "small-component vertices must map to themselves"
        assert m[n_small:].min() >= n_small, "a large-component vertex maps into the small one"
    # the best map is one of the egg's exact symmetries
    best = out.maps[0][n_small:] - n_small
    agree = max(np.mean(best == T) for T in big.symmetries.values())
    assert agree >= 0.9, "symmetry-0 agrees with an exact symmetry on only %.1f%%" % (100 * agree)
