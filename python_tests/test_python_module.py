"""The Python package gisym (python/gisym, the module gisym._core) against the binary.

Spec: the module and the binary give byte-identical maps on the same mesh and options, and
Result.save writes what `gisym detect -o` writes; a path, (V, F) arrays and a trimesh.Trimesh
give the same maps; every option is a keyword with the CLI's name and default; every bad input
the CLI refuses raises the matching exception (exit 3: InputError), and bad arrays and options
raise TypeError / ValueError, never crash the interpreter; Ctrl-C stops a run; the stages
(read_mesh, laplacian, spectrum, evaluate) agree with what detect and eval compute.
"""

import json
import os
import signal
import subprocess
import sys
import threading

import numpy as np
import pytest
import scipy.sparse
import scipy.sparse.linalg

from gisym_io import REPO, RUN_FACTS, child_env, output_digests, run_gisym
from test_bad_input import BAD_INPUTS, USAGE_CASES, make_bad_input

if os.environ.get("GISYM_SANITIZED"):
    pytest.skip("the Python module is not built with the sanitizers", allow_module_level=True)

import gisym  # noqa: E402  (scripts/setup installs it into .venv)

EXAMPLES = REPO / "examples"


def cli_outputs(tmp_path, mesh, args=()):
    out = tmp_path / ("cli-" + mesh.stem)
    res = run_gisym(["detect", mesh, "-o", out, "--quiet"] + list(args))
    assert res.returncode == 0, res.stderr
    return out, res


def cli_maps(out):
    maps = []
    for k in range(len(json.loads((out / "report.json").read_text())["symmetries"])):
        maps.append(np.loadtxt(out / ("symmetry-%d.txt" % k), dtype=np.int64, comments="#"))
    return maps


@pytest.fixture(scope="module")
def bent_body():
    return EXAMPLES / "bent_body.off"


def test_import_and_options_match_the_cli(gisym_bin):
    """Every CLI option is a keyword (dashes as underscores) with the CLI's default."""
    res = run_gisym(["--help-all"])
    cli = {}
    for line in res.stdout.splitlines():
        if line.startswith("  --") and line.rstrip().endswith("]"):
            name = line.split()[0][2:]
            cli[name.replace("-", "_")] = line.rsplit("[", 1)[1][:-1]
    options = gisym.detect_options()
    assert set(options) == set(cli) and len(options) > 40
    for key, default in options.items():
        text = ("true" if default else "false") if isinstance(default, bool) else str(default)
        if isinstance(default, float):
            assert float(text) == float(cli[key]), key
        else:
            assert text == cli[key], key
    for key in ("laplacian", "max_symmetries", "largest_component", "max_memory", "threads"):
        assert key in gisym.detect.__doc__


@pytest.mark.parametrize("args", [[], ["--laplacian", "cotan", "--max-symmetries", "2"]], ids=["defaults", "cotan"])
def test_module_maps_and_saved_outputs_are_the_binarys(tmp_path, bent_body, args):
    out, _ = cli_outputs(tmp_path, bent_body, args)
    kwargs = {}
    for k in range(0, len(args), 2):
        kwargs[args[k][2:].replace("-", "_")] = args[k + 1]
    result = gisym.detect(bent_body, **kwargs)
    maps = cli_maps(out)
    assert len(result.symmetries) == len(maps) >= 1
    for sym, m in zip(result.symmetries, maps):
        assert sym.map.shape == m.shape and (sym.map == m).all()
        assert sym.sign_sequence and sym.score >= 0 and sym.orientation in ("reflection", "rotation", "not compared")
    saved = tmp_path / "saved"
    result.save(saved)
    assert output_digests(saved, 0, "") == output_digests(out, 0, "")
    report = json.loads((saved / "report.json").read_text())
    assert {k: v for k, v in report.items() if k not in RUN_FACTS} == \
        {k: v for k, v in result.report.items() if k not in RUN_FACTS}
    assert np.allclose(result.eigenvalues, report["eigenvalues"], rtol=1e-9)


def test_arrays_trimesh_and_path_give_the_same_maps(bent_body):
    import trimesh

    V, F = gisym.read_mesh(bent_body)
    assert V.dtype == np.float64 and V.shape[1] == 3 and F.dtype == np.int32 and F.shape[1] == 3
    from_path = gisym.detect(bent_body, max_symmetries=1)
    from_arrays = gisym.detect((V, F.astype(np.int64)), max_symmetries=1)  # int64 faces converted
    from_trimesh = gisym.detect(trimesh.Trimesh(V, F, process=False), max_symmetries=1)
    fortran = gisym.detect((np.asfortranarray(V), np.asfortranarray(F)), max_symmetries=1)
    wide_V, wide_F = np.zeros((2 * len(V), 5)), np.zeros((3 * len(F), 4), np.int32)
    wide_V[::2, 1:4], wide_F[::3, :3] = V, F  # views of every other row, every third: taken as they are
    strided = gisym.detect((wide_V[::2, 1:4], wide_F[::3, :3]), max_symmetries=1)
    for other in (from_arrays, from_trimesh, fortran, strided):
        assert len(other.symmetries) == len(from_path.symmetries) == 1
        assert (other.symmetries[0].map == from_path.symmetries[0].map).all()
    assert from_arrays.report["mesh"]["path"] == "<arrays>"


def test_polygon_faces_are_fan_triangulated_as_files_are(tmp_path):
    """A torus of quads as a (m, 4) array gives the maps of the same quads read from an OFF file."""
    n, m = 30, 12
    u, v = np.meshgrid(np.arange(n) * 2 * np.pi / n, np.arange(m) * 2 * np.pi / m, indexing="ij")
    V = np.stack([(2 + 0.7 * np.cos(v)) * np.cos(u), (2 + 0.7 * np.cos(v)) * np.sin(u) * 1.3, 0.7 * np.sin(v)],
                 -1).reshape(-1, 3)
    idx = np.arange(n * m).reshape(n, m)
    quads = np.array([[idx[i, j], idx[(i + 1) % n, j], idx[(i + 1) % n, (j + 1) % m], idx[i, (j + 1) % m]]
                      for i in range(n) for j in range(m)])
    path = tmp_path / "quads.off"
    with open(path, "w") as fh:
        fh.write("OFF\n%d %d 0\n" % (len(V), len(quads)))
        fh.writelines("%r %r %r\n" % tuple(map(float, p)) for p in V)
        fh.writelines("4 %d %d %d %d\n" % tuple(q) for q in quads)
    from_file = gisym.detect(path, max_symmetries=2)
    from_quads = gisym.detect((V, quads), max_symmetries=2)
    assert from_file.report["mesh"]["polygon_faces"] == from_quads.report["mesh"]["polygon_faces"] == len(quads)
    assert len(from_file.symmetries) == len(from_quads.symmetries) >= 1
    for a, b in zip(from_file.symmetries, from_quads.symmetries):
        assert (a.map == b.map).all()


@pytest.mark.parametrize("kind", sorted(BAD_INPUTS))
def test_refused_files_raise_input_error(tmp_path, kind):
    mesh = make_bad_input(kind, tmp_path)
    with pytest.raises(gisym.InputError) as raised:
        gisym.detect(mesh)
    assert str(raised.value).startswith(str(mesh)) and BAD_INPUTS[kind] in str(raised.value)
    assert isinstance(raised.value, gisym.Error) and not isinstance(raised.value, gisym.ComputationError)


@pytest.mark.parametrize("case", sorted(c for c in USAGE_CASES if c != "missing_value"))
def test_bad_options_raise_type_or_value_error(bent_body, case):
    """The CLI's usage errors (exit 2): an unknown keyword is a TypeError, a bad value a
    ValueError naming the option; neither runs anything."""
    args = USAGE_CASES[case]
    key = args[0][2:].replace("-", "_")
    expected = TypeError if case.startswith("unknown_option") else ValueError
    with pytest.raises(expected, match=key.replace("_", "[-_]") if expected is ValueError else key):
        gisym.detect(bent_body, **{key: args[1] if len(args) > 1 else True})


@pytest.mark.parametrize("value, error", [(True, TypeError), ([3], TypeError), (2.5, ValueError), (-1, ValueError)])
def test_option_types(bent_body, value, error):
    with pytest.raises(error):
        gisym.detect(bent_body, max_symmetries=value)
    with pytest.raises(TypeError):
        gisym.detect(bent_body, largest_component="yes")


def test_too_much_memory_raises_computation_error(bent_body):
    with pytest.raises(gisym.ComputationError, match="memory"):
        gisym.detect(bent_body, max_memory="1M")


GOOD_V, GOOD_F = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float), np.array(
    [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
BAD_ARRAYS = {
    "vertices_2d": (GOOD_V[:, :2], GOOD_F, ValueError, "shape"),
    "vertices_1d": (GOOD_V.ravel(), GOOD_F, ValueError, "shape"),
    "vertices_empty": (np.zeros((0, 3)), GOOD_F, ValueError, "empty"),
    "vertices_nan": (np.where(GOOD_V == 1, np.nan, GOOD_V), GOOD_F, ValueError, "NaN"),
    "vertices_inf": (np.where(GOOD_V == 1, np.inf, GOOD_V), GOOD_F, ValueError, "infinite"),
    "vertices_strings": (GOOD_V.astype(str), GOOD_F, TypeError, "dtype"),
    "vertices_ragged": ([[0, 0, 0], [1, 0]], GOOD_F, (TypeError, ValueError), None),
    "faces_float": (GOOD_V, GOOD_F.astype(float), TypeError, "integers"),
    "faces_out_of_range": (GOOD_V, GOOD_F + 1, ValueError, "out of range"),
    "faces_negative": (GOOD_V, GOOD_F - 1, ValueError, "out of range"),
    "faces_huge_index": (GOOD_V, np.where(GOOD_F == 3, 2**40, GOOD_F), ValueError, "out of range"),
    "faces_two_corners": (GOOD_V, GOOD_F[:, :2], ValueError, "shape"),
    "faces_empty": (GOOD_V, np.zeros((0, 4), int), ValueError, "empty"),  # (0, 3): a point cloud
    "too_few_vertices": (GOOD_V, GOOD_F, gisym.InputError, "at least 18 are needed"),
}


@pytest.mark.parametrize("case", sorted(BAD_ARRAYS))
def test_bad_arrays_raise(case):
    V, F, error, words = BAD_ARRAYS[case]
    with pytest.raises(error, match=words):
        gisym.detect((V, F))
    if not isinstance(error, tuple) and error is not gisym.InputError:
        with pytest.raises(error, match=words):
            gisym.laplacian(V, F)


def test_mesh_of_another_type_raises_type_error():
    for mesh in (42, None, [GOOD_V], {"V": GOOD_V}):
        with pytest.raises(TypeError, match="mesh"):
            gisym.detect(mesh)


FUZZ = r"""
import sys, numpy as np, trimesh, gisym
rng = np.random.default_rng(int(sys.argv[1]))
allowed = (TypeError, ValueError, gisym.Error)
sphere = trimesh.creation.icosphere(1)  # 42 vertices: past the array checks, into the library
for trial in range(int(sys.argv[2])):
    if trial % 2:  # random arrays: wrong sizes, NaN, huge and out-of-range values
        n = int(rng.integers(0, 40))
        V = rng.normal(size=(n, 3)) * 10.0 ** rng.integers(-300, 300)
        if n and rng.random() < 0.2:
            V[rng.integers(0, n, size=2)] = rng.choice([np.nan, np.inf, 1e308])
        F = rng.integers(-2, n + 2, size=(int(rng.integers(0, 60)), int(rng.choice([3, 3, 3, 4, 2]))))
        if n and rng.random() < 0.5:
            F = np.abs(F) % n
    else:  # a valid sphere, damaged: scaled to extremes, vertices merged, faces repeated, flipped, fins
        V = np.array(sphere.vertices) * 10.0 ** rng.integers(-320, 320)
        F = np.array(sphere.faces)
        k = int(rng.integers(0, 5))
        V[rng.integers(0, len(V), size=k)] = V[rng.integers(0, len(V), size=k)]
        F = np.vstack([F, F[rng.integers(0, len(F), size=int(rng.integers(0, 4)))]])
        flip = rng.random(len(F)) < rng.random() * 0.3
        F[flip] = F[flip][:, ::-1]
        if rng.random() < 0.3:
            F = np.vstack([F, [[F[0, 0], F[0, 1], int(rng.integers(0, len(V)))]]])
    for call in (lambda: gisym.detect((V, F), max_symmetries=1, solve_vertices=0),
                 lambda: gisym.laplacian(V, F, "cotan"), lambda: gisym.laplacian(V, F, "belkin")):
        try:
            call()
        except allowed:
            pass
print("ok")
"""


@pytest.mark.parametrize("seed", [1, 2])
def test_random_arrays_never_crash_the_interpreter(tmp_path, seed):
    """Random, mostly invalid arrays (wrong sizes, NaN, huge and out-of-range values) into
    detect and laplacian, in a child interpreter: each call returns or raises TypeError,
    ValueError or gisym.Error; the process ends normally."""
    res = subprocess.run([sys.executable, "-c", FUZZ, str(seed), "60"], capture_output=True, text=True,
                         timeout=600, env=child_env())
    assert res.returncode == 0 and res.stdout.strip() == "ok", res.stderr[-2000:]


def test_ctrl_c_stops_a_run(tmp_path):
    """SIGINT during detect: KeyboardInterrupt in the caller, and the interpreter goes on."""
    # Python's own SIGINT handler, also where the test runs with SIGINT ignored (a background job).
    script = r"""
import signal, sys, threading, gisym
signal.signal(signal.SIGINT, signal.default_int_handler)
print("started", flush=True)
try:
    gisym.detect(sys.argv[1], solve_vertices=0)
    print("finished")
except KeyboardInterrupt:
    print("interrupted")
print(len([t for t in threading.enumerate() if t.name == "gisym"]))  # the run has ended, not only its wait
print(gisym.detect(sys.argv[1], max_symmetries=1).symmetries[0].sign_sequence)
"""
    proc = subprocess.Popen([sys.executable, "-c", script, str(EXAMPLES / "articulated_body.off")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=child_env())
    assert proc.stdout.readline().strip() == "started"
    threading.Event().wait(0.5)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=300)
    lines = out.split()
    assert proc.returncode == 0 and lines[:2] == ["interrupted", "0"] and len(lines) == 3, (out, err)
    assert "terminate" not in err and "leaked" not in err, err


def test_threads_run_meshes_at_once_with_the_same_maps():
    """Two Python threads run detect at the same time (the GIL is released): the maps are
    those of one run at a time."""
    meshes = [EXAMPLES / "bent_body.off", EXAMPLES / "two_symmetries.off"]
    alone = [gisym.detect(m, max_symmetries=2, threads=1) for m in meshes]
    together = [None, None]

    def run(k):
        together[k] = gisym.detect(meshes[k], max_symmetries=2, threads=1)

    workers = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    for a, b in zip(alone, together):
        assert [s.map.tolist() for s in a.symmetries] == [s.map.tolist() for s in b.symmetries]


def test_laplacian_and_spectrum_are_the_detectors(bent_body):
    """laplacian gives K (symmetric, rows summing to 0) and M (diagonal, the area); spectrum's
    eigenpairs solve K phi = lambda M phi as scipy's do, and on the area-1 mesh they are the
    eigenvalues that detect reports for the cotangent Laplacian."""
    V, F = gisym.read_mesh(bent_body)
    for kind in ("cotan", "belkin"):
        K, M = gisym.laplacian(V, F, kind)
        assert scipy.sparse.issparse(K) and K.shape == (len(V), len(V)) == M.shape
        assert abs(K - K.T).max() < 1e-12 * abs(K).max()
        assert np.abs(K @ np.ones(len(V))).max() < 1e-9 * abs(K).max()
        assert M.diagonal().min() > 0 and (M - scipy.sparse.diags(M.diagonal())).count_nonzero() == 0
    K, M = gisym.laplacian(V, F, "cotan")
    area = M.diagonal().sum()
    evals, evecs = gisym.spectrum(K, M, 12)
    assert evals.shape == (12,) and evecs.shape == (len(V), 12)
    ref = scipy.sparse.linalg.eigsh(K, 12, M, sigma=-1e-3, which="LM")[0]
    assert np.allclose(np.sort(ref), evals, rtol=1e-7, atol=1e-9)
    assert np.allclose(evecs.T @ (M @ evecs), np.eye(12), atol=1e-8)
    K1, M1 = gisym.laplacian(V / np.sqrt(area), F, "cotan")
    detected = gisym.detect(bent_body, laplacian="cotan", max_symmetries=1)
    k = len(detected.eigenvalues)
    assert np.allclose(gisym.spectrum(K1, M1, k)[0], detected.eigenvalues, rtol=1e-8, atol=1e-10)
    with pytest.raises(ValueError):
        gisym.spectrum(K, K, 4)  # M not diagonal
    with pytest.raises(ValueError):
        gisym.spectrum(K, M, len(V))
    with pytest.raises(ValueError, match="kind"):
        gisym.laplacian(V, F, "fem")


def test_eigenvectors_on_request(bent_body):
    """eigenvectors=True: (n, len(eigenvalues)) in the input's order, solving K phi = lambda M phi
    on the area-1 mesh (relative residuals under 1e-6; measured 1e-11) and M-orthonormal; on a
    simplified mesh interpolated to every vertex, the first 10 still near-orthonormal (within 0.1;
    measured 0.024, where rows in another order are off by about 1); NaN on a stray component's
    vertices; None by default."""
    V, F = gisym.read_mesh(bent_body)
    K, M = gisym.laplacian(V, F, "cotan")
    K1, M1 = gisym.laplacian(V / np.sqrt(M.diagonal().sum()), F, "cotan")
    assert gisym.detect(bent_body, max_symmetries=1).eigenvectors is None
    result = gisym.detect(bent_body, laplacian="cotan", max_symmetries=1, eigenvectors=True)
    phi, lam = result.eigenvectors, result.eigenvalues
    assert phi.shape == (len(V), len(lam)) and np.isfinite(phi).all()
    residual = np.linalg.norm(K1 @ phi - (M1 @ phi) * lam, axis=0) / np.linalg.norm(K1 @ phi, axis=0)
    assert lam[0] < 1e-9 and residual[1:].max() < 1e-6  # the constant one has K phi = 0
    assert np.allclose(phi.T @ (M1 @ phi), np.eye(len(lam)), atol=1e-8)
    coarse = gisym.detect(bent_body, laplacian="cotan", max_symmetries=1, solve_vertices=1000, eigenvectors=True)
    assert coarse.report["mesh"]["solved_vertices"] < 1100
    phi = coarse.eigenvectors[:, :10]
    assert phi.shape[0] == len(V) and np.abs(phi.T @ (M1 @ phi) - np.eye(10)).max() < 0.1
    stray = np.array([[10.0, 10, 10], [10.01, 10, 10], [10, 10.01, 10]])  # a tiny triangle far off
    with_stray = gisym.detect((np.vstack([V, stray]), np.vstack([F, [len(V), len(V) + 1, len(V) + 2]])),
                              laplacian="cotan", max_symmetries=1, eigenvectors=True)
    assert np.isnan(with_stray.eigenvectors[len(V):]).all() and np.isfinite(with_stray.eigenvectors[:len(V)]).all()
    assert np.array_equal(with_stray.eigenvectors[:len(V)], result.eigenvectors)
    with pytest.raises(TypeError, match="eigenvectors"):
        gisym.detect(bent_body, eigenvectors="yes")


def test_evaluate_gives_gisym_evals_numbers(tmp_path, bent_body):
    out, _ = cli_outputs(tmp_path, bent_body)
    truth = EXAMPLES / "bent_body.sym.txt"
    res = run_gisym(["eval", bent_body, out, "--truth", truth, "--json"])
    assert res.returncode == 0, res.stderr
    cli = json.loads(res.stdout)
    result = gisym.detect(bent_body)
    from_files = gisym.evaluate(bent_body, sorted(out.glob("symmetry-*.txt")), truth)
    pairs = np.loadtxt(truth, dtype=np.int64, comments="#")
    from_arrays = gisym.evaluate(gisym.read_mesh(bent_body), result.symmetries, pairs)
    for got in (from_files, from_arrays):
        assert [m["errors"] for m in got["maps"]] == [m["errors"] for m in cli["maps"]]
        assert got["identity"] == cli["identity"] and got["truth"]["pairs"] == cli["truth"]["pairs"] == 2000
    assert from_arrays["maps"][0]["errors"]["median"] < 0.05  # bent_body's symmetry-0 is its mirror
    with pytest.raises(ValueError, match="map 0"):
        gisym.evaluate(bent_body, np.zeros(5, int), pairs)
    with pytest.raises(gisym.InputError):
        gisym.evaluate(bent_body, result.symmetries, pairs + 10**6)
