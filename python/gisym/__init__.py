"""gisym: the global intrinsic symmetries of a surface mesh (Ovsjanikov, Sun & Guibas 2008).

    import gisym
    result = gisym.detect("body.off")          # a path, a trimesh.Trimesh or (V, F) arrays
    best = result.symmetries[0]                # the best symmetry
    best.map[i]                                # the image of input vertex i
    result.save("body.gisym")                  # what `gisym detect body.off -o body.gisym` writes

The package is a thin layer over gisym's C++ library, as the command line is: the same options
(`help(gisym.detect)`), the same maps, the same report. The stages are there too, on arrays:
read_mesh, laplacian, spectrum; evaluate measures a map against ground truth (`gisym eval`).
Dataset runs on Dask: gisym.batch and `python -m gisym batch` (gisym.batch's help).
"""

from __future__ import annotations

import json
import os
import threading
from typing import Any, Iterable, Sequence, Union

import numpy as np

from . import _core

__version__ = "0.1.0"
__all__ = ["detect", "Result", "Symmetry", "evaluate", "read_mesh", "laplacian", "spectrum", "batch",
           "detect_options", "Error", "InputError", "ComputationError"]

Error = _core.Error
InputError = _core.InputError
ComputationError = _core.ComputationError

# The detect options, from the library's one table: Python name -> (CLI name, value name, help,
# default as text, common).
_SPECS = {name.replace("-", "_"): (name, value, help_, default, common)
          for name, value, help_, default, common in _core.option_specs()}


def _typed(value_name: str, text: str) -> Any:
    """An option's default text as the Python value it stands for."""
    if value_name == "":
        return text == "true"
    if value_name == "N":
        return int(text)
    if value_name == "X":
        return float(text)
    if value_name == "SIZE" and text.isdigit():
        return int(text)
    return text


def detect_options() -> dict[str, Any]:
    """Every option of gisym.detect with its default (the CLI's `gisym --help-all`)."""
    return {name: _typed(spec[1], spec[3]) for name, spec in _SPECS.items()}


def _option_pairs(options: dict[str, Any]) -> list[tuple[str, str]]:
    """Keyword options as the CLI's (name, text) pairs; TypeError for an unknown one or a wrong type."""
    pairs = []
    for key, value in options.items():
        if key not in _SPECS:
            raise TypeError("detect() got an unexpected keyword argument '%s' (gisym.detect_options() lists them)" % key)
        name, value_name = _SPECS[key][0], _SPECS[key][1]
        if value_name == "":
            if not isinstance(value, (bool, np.bool_)):
                raise TypeError("%s: expected True or False, got %r" % (key, value))
            if value:
                pairs.append((name, ""))
            continue
        if isinstance(value, (bool, np.bool_)):
            raise TypeError("%s: expected %s, got %r" % (key, "a number" if value_name in "NX" else "a value", value))
        if isinstance(value, (float, np.floating)):
            text = repr(float(value))
        elif isinstance(value, (int, np.integer, str)):
            text = str(value)
        else:
            raise TypeError("%s: expected a number or a string, got %s" % (key, type(value).__name__))
        pairs.append((name, text))
    _core.options_as_used(pairs)  # ValueError naming the option if a value is out of range
    return pairs


MeshLike = Union[str, os.PathLike, tuple, list, Any]


def _mesh_arrays(V: Any, F: Any) -> tuple[np.ndarray, np.ndarray]:
    """V (n, 3) float64 and F (m, k >= 3) int32, checked: TypeError / ValueError on bad arrays.
    Arrays of those dtypes are passed on as they are, in any memory layout (no copy). F None: a
    point cloud (F of shape (0, 3))."""
    V = np.asarray(V)
    F = np.zeros((0, 3), dtype=np.int32) if F is None else np.asarray(F)
    if V.dtype.kind not in "iuf":
        raise TypeError("vertices: expected an array of numbers, got dtype %s" % V.dtype)
    if V.ndim != 2 or V.shape[1] != 3:
        raise ValueError("vertices: expected shape (n, 3), got %s" % (V.shape,))
    if V.shape[0] == 0:
        raise ValueError("vertices: empty")
    V = np.asarray(V, dtype=np.float64)
    if not np.isfinite(V).all():
        raise ValueError("vertices: %d coordinates are NaN or infinite" % int((~np.isfinite(V)).sum()))
    if F.dtype.kind not in "iu":
        raise TypeError("faces: expected an array of integers, got dtype %s" % F.dtype)
    if F.ndim != 2 or F.shape[1] < 3:
        raise ValueError("faces: expected shape (m, 3), or (m, k) for polygons of k corners; got %s" % (F.shape,))
    if F.shape[0] == 0 and F.shape[1] != 3:
        raise ValueError("faces: empty")
    bad = (F < 0) | (F >= V.shape[0])
    if bad.any():
        raise ValueError("faces: %d indices out of range [0, %d)" % (int(bad.sum()), V.shape[0]))
    return V, np.asarray(F, dtype=np.int32)


def _as_mesh(mesh: MeshLike) -> tuple[str, np.ndarray | None, np.ndarray | None]:
    """(name, V, F) of a path (V, F None: the library reads it), a trimesh.Trimesh or
    trimesh.PointCloud, a (V, F) pair, or the (n, 3) points of a cloud (F then has no rows)."""
    if isinstance(mesh, (str, os.PathLike)):
        return os.fspath(mesh), None, None
    if hasattr(mesh, "vertices"):
        V, F = _mesh_arrays(mesh.vertices, getattr(mesh, "faces", None))
        return "<trimesh>", V, F
    if isinstance(mesh, (tuple, list)) and len(mesh) == 2:
        V, F = _mesh_arrays(*mesh)
        return "<arrays>", V, F
    if isinstance(mesh, np.ndarray):
        V, F = _mesh_arrays(mesh, None)
        return "<points>", V, F
    raise TypeError("mesh: expected a path, a trimesh.Trimesh or PointCloud, a pair (vertices, faces) or an (n, 3) "
                    "array of points, got %s" % type(mesh).__name__)


def _stoppable(call, *args):
    """call(*args, stop) on a thread of its own, so that Ctrl-C (KeyboardInterrupt) here sets
    `stop` and the run ends within about a second; the C++ run holds no GIL meanwhile."""
    stop = _core.StopFlag()
    done = threading.Event()
    box: dict[str, Any] = {}

    def target():
        try:
            box["value"] = call(*args, stop)
        except BaseException as e:  # re-raised on the caller's thread
            box["error"] = e
        finally:
            done.set()

    worker = threading.Thread(target=target, name="gisym", daemon=True)
    worker.start()
    # Waits on an Event, not on Thread.join: a KeyboardInterrupt inside join() can leave the thread
    # marked as finished while it still runs (CPython before 3.13).
    try:
        while not done.wait(0.05):
            pass
    except KeyboardInterrupt:
        stop.set()
        while True:  # a second Ctrl-C meanwhile changes nothing: the run ends within a second
            try:
                if done.wait(0.05):
                    break
            except KeyboardInterrupt:
                continue
        worker.join()
        raise
    worker.join()
    if "error" in box:
        raise box["error"]
    return box["value"]


class Symmetry:
    """One symmetry found: `map[i]` is the image of input vertex i (in the input's own order).

    The other attributes are report.json's for this symmetry (docs/formats.md): id, file,
    sign_sequence, score, energy, consistency, retention, refined, orientation ("reflection",
    "rotation" or "not compared"), distortion (None: not measured), fixed_share,
    involution_share, margins (how far it passed each gate); `entry` is that dict itself.
    """

    def __init__(self, entry: dict, map: np.ndarray):
        self.entry = entry
        self.map = map
        for key, value in entry.items():
            setattr(self, key, value)

    def __repr__(self) -> str:
        return "<gisym.Symmetry %s %s, score %.4g, fixed %.1f%%>" % (
            self.entry.get("id"), self.entry.get("sign_sequence"), self.entry.get("score", float("nan")),
            100 * self.entry.get("fixed_share", 0))


class Result:
    """What gisym.detect found: `symmetries` (best first), `group` (the symmetry group they form:
    report.json's "group", with its name, order, elements and composition table; every element
    is listed, `symmetries` holds the first max_symmetries), `report` (the dict of report.json),
    `eigenvalues` (of the area-1 mesh solved on, ascending), `eigenvectors` (with
    detect(..., eigenvectors=True), else None), and save(dir).

    `eigenvectors` is (n, len(eigenvalues)), row i at input vertex i: the Laplacian's
    eigenfunctions (M-orthonormal on the area-1 mesh solved on), interpolated from the
    simplification on a mesh of more than solve_vertices vertices, NaN on the vertices of the
    components left out."""

    def __init__(self, run: Any, eigenvectors: bool = False):
        self._run = run
        self.report: dict = json.loads(run.report_json)
        self.eigenvalues: np.ndarray = np.asarray(run.eigenvalues)
        self.eigenvectors: np.ndarray | None = run.eigenvectors if eigenvectors else None
        self.symmetries: list[Symmetry] = [Symmetry(entry, np.asarray(m))
                                           for entry, m in zip(self.report["symmetries"], run.maps)]
        self.group: dict = self.report["group"]
        self.note: str = run.stray_note  # the components left out as stray, as the CLI notes them ("" if none)

    def save(self, dir: Union[str, os.PathLike]) -> None:
        """Writes into `dir` exactly what `gisym detect MESH -o dir` writes (report.json,
        symmetry-<k>.txt; symmetry-<k>.ply with colored=True), all files complete or none."""
        self._run.save(os.fspath(dir))

    def __repr__(self) -> str:
        return "<gisym.Result %s: %d vertices, %d symmetr%s>" % (
            self.report["mesh"]["path"] if "path" in self.report.get("mesh", {}) else "",
            self.report.get("mesh", {}).get("vertices", 0), len(self.symmetries),
            "y" if len(self.symmetries) == 1 else "ies")


def detect(mesh: MeshLike, *, eigenvectors: bool = False, **options: Any) -> Result:
    """The global intrinsic symmetries of `mesh`: a path (OFF, PLY, OBJ, STL; .xyz, .pts or a PLY of
    vertices for a point cloud), a trimesh.Trimesh, or a pair (V, F) of arrays (V: (n, 3) numbers;
    F: (m, 3) vertex indices, or (m, k) polygons, fan-triangulated). A point cloud: an (n, 3) array,
    (V, None) or a trimesh.PointCloud; its surface is reconstructed over its points (as_points). Returns a Result; raises InputError (invalid mesh: the CLI's exit 3),
    ComputationError (exit 4), TypeError / ValueError (bad arrays or options), KeyboardInterrupt
    (Ctrl-C stops the run within about a second). Maps are the CLI's, byte for byte.
    eigenvectors=True keeps the eigenvectors in Result.eigenvectors.

    Every option of `gisym detect` is a keyword of the same name, dashes as underscores, with the
    same default (gisym.detect_options()); flags take True / False:
    """
    name, V, F = _as_mesh(mesh)
    pairs = _option_pairs(options)
    if not isinstance(eigenvectors, (bool, np.bool_)):
        raise TypeError("eigenvectors: expected True or False, got %r" % (eigenvectors,))
    return Result(_stoppable(_core.detect, name, V, F, pairs, bool(eigenvectors)), bool(eigenvectors))


def _options_doc() -> str:
    lines = []
    for key, (_, value_name, help_, default, common) in _SPECS.items():
        lines.append("    %s%s = %s: %s" % (key, "" if common else " (advanced)", _typed(value_name, default) if value_name
                                            else "False", help_))
    return "\n".join(lines)


detect.__doc__ = (detect.__doc__ or "") + "\n" + _options_doc() + "\n"


def read_mesh(path: Union[str, os.PathLike]) -> tuple[np.ndarray, np.ndarray]:
    """(V, F) of a mesh file as gisym reads it: V (n, 3) float64 in the file's vertex order, F (m, 3)
    int32, polygons fan-triangulated. Raises InputError naming the file."""
    V, F, _, _ = _core.read_mesh(os.fspath(path))
    return V, F


def _arrays_of(mesh: MeshLike) -> tuple[str, np.ndarray, np.ndarray]:
    name, V, F = _as_mesh(mesh)
    if V is None:
        V, F = read_mesh(name)
    return name, V, F


def laplacian(V: Any, F: Any, kind: str = "belkin"):
    """(K, M) of the mesh: K the stiffness (n x n, symmetric positive semidefinite), M the lumped
    mass diag(A), both scipy.sparse, so that K phi = lambda M phi. kind: "belkin"
    (Belkin-Sun-Wang, gisym's default, its default constants) or "cotan". On the mesh as given
    (gisym.detect scales it to area 1 first); degenerate faces are dropped."""
    import scipy.sparse

    V, F = _mesh_arrays(V, F)
    if F.shape[1] != 3:
        raise ValueError("faces: laplacian takes triangles, shape (m, 3); got %s" % (F.shape,))
    K, A = _core.laplacian("<arrays>", V, F, kind)
    return scipy.sparse.csc_matrix(K), scipy.sparse.diags(A, format="csc")


def spectrum(K: Any, M: Any, k: int, shift: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The k smallest eigenpairs of K phi = lambda M phi (M diagonal): eigenvalues (k, ascending)
    and eigenvectors (n x k, M-orthonormal, signs fixed), as gisym's eigensolver gives them
    (CHOLMOD shift-invert, Spectra). shift: the detect option's default."""
    import scipy.sparse

    if shift is None:
        shift = float(_SPECS["shift"][3])
    K = scipy.sparse.csc_matrix(K, dtype=np.float64)
    M = scipy.sparse.csc_matrix(M, dtype=np.float64)
    if K.shape != M.shape or K.shape[0] != K.shape[1]:
        raise ValueError("K and M: expected square matrices of one shape, got %s and %s" % (K.shape, M.shape))
    if (M - scipy.sparse.diags(M.diagonal())).count_nonzero():
        raise ValueError("M: expected a diagonal (lumped) mass matrix")
    A = M.diagonal()
    if not (np.isfinite(A).all() and (A > 0).all()) or not np.isfinite(K.data).all():
        raise ValueError("K and M: expected finite entries and a positive diagonal M")
    if not (isinstance(k, (int, np.integer)) and 1 <= k < K.shape[0]):
        raise ValueError("k: expected a count in [1, %d), got %r" % (K.shape[0], k))
    return _core.spectrum(K, A, int(k), float(shift))


def evaluate(mesh: MeshLike, maps: Any, truth: Any, max_pairs: int | None = None, surface: MeshLike | None = None) -> dict:
    """What `gisym eval --json` reports: the geodesic error (CGAL heat method, in units of
    sqrt(area)) of each map against the ground-truth pairs (i, j: j the true image of i), and
    the identity's. mesh as for detect; maps: a Symmetry, an array of n images, a
    symmetry-<k>.txt path, or a list of these; truth: a (P, 2) array or a path of 'i j' lines.
    max_pairs: at most that many pairs, evenly strided (0: all; default gisym eval's).
    surface: for a cloud sampled from a mesh (as for detect), that mesh's geodesics, each point by
    its nearest vertex (`gisym eval --surface`)."""
    name, V, F = _arrays_of(mesh)
    n = V.shape[0]
    if isinstance(maps, (Symmetry, str, os.PathLike, np.ndarray)):
        maps = [maps]
    arrays, names = [], []
    for k, m in enumerate(maps):
        if isinstance(m, Symmetry):
            arrays.append(m.map), names.append(m.entry.get("file", "symmetry %d" % k))
        elif isinstance(m, (str, os.PathLike)):
            arrays.append(_core.read_map(os.fspath(m), n)), names.append(os.fspath(m))
        else:
            a = np.asarray(m)
            if a.dtype.kind not in "iu" or a.shape != (n,):
                raise ValueError("map %d: expected %d vertex indices, got dtype %s, shape %s" % (k, n, a.dtype, a.shape))
            arrays.append(a), names.append("map %d" % k)
    arrays = [np.ascontiguousarray(a, dtype=np.int32) for a in arrays]
    if isinstance(truth, (str, os.PathLike)):
        truth_name, pairs = os.fspath(truth), _core.read_pairs(os.fspath(truth), n)
    else:
        truth_name, pairs = "truth", np.asarray(truth)
        if pairs.dtype.kind not in "iu" or pairs.ndim != 2 or pairs.shape[1] != 2 or pairs.shape[0] == 0:
            raise ValueError("truth: expected pairs of vertex indices, shape (P, 2); got dtype %s, shape %s"
                             % (pairs.dtype, pairs.shape))
    pairs = np.ascontiguousarray(pairs, dtype=np.int32)
    if max_pairs is None:
        max_pairs = _core.default_max_pairs
    if surface is not None:
        surface_name, Vs, Fs = _arrays_of(surface)
        return json.loads(_core.evaluate_on_surface(name, V, arrays, names, truth_name, pairs, int(max_pairs),
                                                    surface_name, Vs, Fs))
    return json.loads(_core.evaluate(name, V, F, arrays, names, truth_name, pairs, int(max_pairs)))


from ._batch import batch  # noqa: E402  (imports Dask only when called)
