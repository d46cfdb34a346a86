"""Run gisym on a mesh with ground-truth pairs and measure its maps (tests and scripts/accuracy)."""

from __future__ import annotations

import subprocess
import time
from pathlib import Path

import numpy as np

from geodesic import HeatGeodesics, PairEvaluator
from gisym_io import run_gisym, validate_outputs
from meshfiles import read_mesh, read_sym

RANKED_FIRST_MEDIAN = 0.10  # "left-right ranked first": symmetry-0's median pair error <= this
ELEMENT_FOUND_MEDIAN = 0.05  # a group element is found: a map's median error against it <= this
ELEMENT_SAMPLE = 200  # vertices a map is compared with a group element's exact map on (strided)


def evaluate_mesh(mesh, sym, outdir, extra=(), timeout=600, binary=None, max_pairs=500):
    """Returns a dict with the run's status and, per output map, GT pair errors / sqrt(area)."""
    mesh = Path(mesh)
    r = {"mesh": str(mesh), "ok": False, "error": "", "seconds": None, "n_symmetries": 0}
    V, F = read_mesh(mesh)
    r["vertices"] = len(V)
    pairs = read_sym(sym)
    t0 = time.time()
    try:
        res = run_gisym(["detect", mesh, "-o", outdir, "--quiet"] + list(extra),
                        timeout=timeout, binary=binary)
    except subprocess.TimeoutExpired:
        r["error"] = "timeout after %d s" % timeout
        r["seconds"] = time.time() - t0
        return r
    r["seconds"] = time.time() - t0
    if res.returncode != 0:
        r["error"] = "exit %d: %s" % (res.returncode, res.stderr.strip()[-300:])
        return r
    try:
        out = validate_outputs(outdir, len(V))
    except (AssertionError, OSError, ValueError, KeyError) as exc:
        r["error"] = "invalid outputs: %s" % exc
        return r
    r["ok"] = True
    r["n_symmetries"] = len(out.maps)
    r["scores"] = [s["score"] for s in out.symmetries]
    r["area"] = out.report["mesh"]["area"]
    r["errors"] = []
    if out.maps:
        ev = PairEvaluator(V, F, pairs, max_pairs=max_pairs)
        r["errors"] = [ev.errors(m) for m in out.maps]
    summarize(r)
    return r


def summarize(r):
    errs = r.get("errors") or []
    if errs:
        e0 = errs[0]
        r["median0"] = float(np.median(e0))
        r["mean0"] = float(np.mean(e0))
        r["within05"] = float(np.mean(e0 <= 0.05))
        r["within10"] = float(np.mean(e0 <= 0.10))
        meds = [float(np.median(e)) for e in errs]
        k = int(np.argmin(meds))
        r["best_k"] = k
        r["best_median"] = meds[k]
        r["best_within10"] = float(np.mean(errs[k] <= 0.10))
    else:
        # no symmetry reported: count as a miss with the largest possible error
        r.update(median0=np.inf, mean0=np.inf, within05=0.0, within10=0.0,
                 best_k=None, best_median=np.inf, best_within10=0.0)
    r["ranked_first"] = bool(r["median0"] <= RANKED_FIRST_MEDIAN)
    r["best_ok"] = bool(r["best_median"] <= RANKED_FIRST_MEDIAN)
    return r


def match_elements(V, F, maps, elements, defined=None):
    """For each map: (the name of the element of `elements` ({name: exact vertex map}) it is
    nearest to, or None when its median geodesic error / sqrt(area) against every element
    exceeds ELEMENT_FOUND_MEDIAN; that median), on ELEMENT_SAMPLE vertices evenly strided among
    `defined` (default: every vertex)."""
    solver = HeatGeodesics(V, F)
    scale = np.sqrt(solver.area)
    defined = np.arange(len(V)) if defined is None else np.asarray(defined)
    sample = defined[np.linspace(0, len(defined) - 1, min(ELEMENT_SAMPLE, len(defined))).astype(np.int64)]
    out = []
    for T in maps:
        field = solver.distances(np.asarray(T)[sample])  # row r: distance from T(sample[r])
        best, best_err = None, np.inf
        for name, G in elements.items():
            err = float(np.median(field[np.arange(len(sample)), np.asarray(G)[sample]])) / scale
            if err < best_err:
                best, best_err = name, err
        out.append((best if best_err <= ELEMENT_FOUND_MEDIAN else None, best_err))
    return out
