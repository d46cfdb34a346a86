"""Exit codes, error messages and 'no partial output' for bad command lines and bad meshes.

Spec: exit 2 = usage error, 3 = unreadable/invalid input; an error is ONE line on
stderr starting 'gisym: error: ' (naming the file for input errors); a failed run
leaves no output files.
"""

import subprocess

import numpy as np
import pytest

import shapes
from gisym_io import run_gisym, validate_outputs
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
        p = d / "mesh.xyz"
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
    if kind == "no_faces":
        p = d / "nofaces.off"
        p.write_text(off_text(V, np.zeros((0, 3), dtype=int)))
        return p
    if kind == "two_components":
        p = d / "twocomp.off"
        write_two_components(p)
        return p
    if kind == "tetrahedron":
        p = d / "tetra.off"
        p.write_text(off_text(TETRA_V, TETRA_F))
        return p
    raise KeyError(kind)


BAD_INPUTS = [
    "missing", "directory", "unknown_extension", "no_extension", "empty", "garbage_off",
    "garbage_ply", "garbage_obj", "garbage_stl", "truncated_off", "header_only_off",
    "face_index_out_of_range", "negative_face_index", "nan_coordinate", "inf_coordinate",
    "degenerate_only", "no_faces", "two_components", "tetrahedron",
]


@pytest.mark.parametrize("with_output_dir", [False, True], ids=["default_out", "dash_o"])
@pytest.mark.parametrize("kind", BAD_INPUTS)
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
