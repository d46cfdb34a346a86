"""Running `gisym detect` and reading/validating what it writes (shared by tests and scripts)."""

from __future__ import annotations

import hashlib
import json
import os
import platform
import re
import subprocess
from pathlib import Path

import numpy as np

from meshfiles import read_symmetry_file

REPO = Path(__file__).resolve().parent.parent


def gisym_bin():
    return Path(os.environ.get("GISYM_BIN", REPO / "build" / "gisym"))


def data_dir():
    return Path(os.environ.get("GISYM_DATA", REPO.parent / "shared" / "data"))


def child_env():
    env = dict(os.environ)
    env.setdefault("OPENBLAS_NUM_THREADS", "1")
    env.setdefault("OMP_NUM_THREADS", "1")
    return env


def run_gisym(args, cwd=None, timeout=600, binary=None):
    binary = str(binary or gisym_bin())
    return subprocess.run(
        [binary] + [str(a) for a in args],
        cwd=cwd,
        capture_output=True,
        text=True,
        errors="replace",
        timeout=timeout,
        env=child_env(),
    )


def machine_description():
    """The CPU (its family, model and clock: a virtual machine may name only the vendor), cores
    and memory, for a benchmark's table."""
    model = platform.processor() or "unknown CPU"
    info = {}
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                key, _, value = line.partition(":")
                info.setdefault(key.strip(), value.strip())  # the first CPU's
    except OSError:
        pass
    model = info.get("model name", model)
    if "cpu family" in info and "model" in info:
        model += " (family %s, model %s)" % (info["cpu family"], info["model"])
    if "cpu MHz" in info:
        model += " at %.1f GHz" % (float(info["cpu MHz"]) / 1000)
    try:
        with open("/proc/meminfo") as f:
            mem = int(f.readline().split()[1]) / 2**20
    except OSError:
        mem = float("nan")
    return "%s, %d cores, %.0f GiB memory" % (model, os.cpu_count() or 0, mem)


def source_revision():
    """The repository's commit (with -dirty for uncommitted changes), for a benchmark's table."""
    try:
        return subprocess.run(["git", "-C", str(REPO), "describe", "--always", "--dirty"], capture_output=True,
                              text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


REPORT_MESH_KEYS = ("path", "vertices", "faces", "area", "components", "point_cloud", "surface_faces", "nearest_mapped")
REPORT_TOP_KEYS = ("status", "mesh", "options", "eigenvalues", "repeated", "pair_rotations", "eigenfunctions",
                   "groups", "candidates", "symmetries", "timings")
EIGENFUNCTION_KEYS = ("index", "eigenvalue", "E", "E_normalized", "negative")
CANDIDATE_KEYS = ("sign_sequence", "score", "energy", "source", "kept")
SYMMETRY_KEYS = ("id", "file", "sign_sequence", "energy", "score", "fixed_share",
                 "involution_share", "orientation")
ORIENTATIONS = ("reflection", "rotation", "not compared")
OPTION_KEYS = ("laplacian", "eigenpairs", "dims", "repeat-tol", "negative-threshold",
               "coupling-threshold", "max-score", "max-symmetries", "largest-component",
               "exhaustive")

SYM_FILE_RE = re.compile(r"^symmetry-(\d+)\.txt$")
# report.json's facts of the run's machine and clock, not of its answer: left out of output_digests.
RUN_FACTS = ("timings", "threads")
MACHINE_OPTIONS = ("threads", "max-memory")
MACHINE_MEMORY = ("limit",)


def output_digests(out_dir, returncode, stderr):
    """SHA-256 of each output of one `gisym detect` run (the exit status and its message too), with
    report.json's facts of the machine and clock left out: what must be the same on every CPU."""
    digests = {"exit": "%d %s" % (returncode, stderr.strip().rsplit("gisym: ", 1)[-1] if returncode else "")}
    out_dir = Path(out_dir)
    if out_dir.is_dir():
        for path in sorted(out_dir.iterdir()):
            if path.name == "report.json":
                report = json.loads(path.read_text())
                for key in RUN_FACTS:
                    report.pop(key, None)
                for key in MACHINE_OPTIONS:
                    report.get("options", {}).pop(key, None)
                for key in MACHINE_MEMORY:
                    report.get("memory", {}).pop(key, None)
                data = json.dumps(report, sort_keys=True).encode()
            else:
                data = path.read_bytes()
            digests[path.name] = hashlib.sha256(data).hexdigest()
    return digests


class Outputs:
    """Parsed outputs of one `gisym detect` run."""

    def __init__(self, outdir):
        self.dir = Path(outdir)
        with open(self.dir / "report.json") as fh:
            self.report = json.load(fh)
        self.files = sorted(
            (p for p in self.dir.iterdir() if SYM_FILE_RE.match(p.name)),
            key=lambda p: int(SYM_FILE_RE.match(p.name).group(1)),
        )
        self.headers = []
        self.maps = []
        for p in self.files:
            h, m = read_symmetry_file(p)
            self.headers.append(h)
            self.maps.append(m)

    @property
    def symmetries(self):
        return self.report["symmetries"]

    def option(self, name):
        opts = self.report["options"]
        for k in (name, name.replace("-", "_")):
            if k in opts:
                return opts[k]
        raise KeyError(name)


def _option_present(opts, name):
    return name in opts or name.replace("-", "_") in opts


def validate_outputs(outdir, n_vertices, n_faces=None):
    """Check everything documented about the outputs; return Outputs. Raises AssertionError."""
    out = Outputs(outdir)
    rep = out.report
    for k in REPORT_TOP_KEYS:
        assert k in rep, "report.json lacks %r" % k
    assert rep["status"] == "ok", rep["status"]
    for k in REPORT_MESH_KEYS:
        assert k in rep["mesh"], "report.json mesh lacks %r" % k
    assert rep["mesh"]["vertices"] == n_vertices, (rep["mesh"]["vertices"], n_vertices)
    if n_faces is not None:
        assert rep["mesh"]["faces"] == n_faces, (rep["mesh"]["faces"], n_faces)
    assert rep["mesh"]["area"] > 0
    for k in OPTION_KEYS:
        assert _option_present(rep["options"], k), "report.json options lacks %r" % k
    ev = rep["eigenvalues"]
    assert isinstance(ev, list) and len(ev) > 0
    assert all(np.isfinite(ev)), "non-finite eigenvalue"
    assert all(b >= a - 1e-9 * max(1.0, abs(a)) for a, b in zip(ev, ev[1:])), \
        "eigenvalues not ascending"
    assert isinstance(rep["repeated"], list)
    assert all(isinstance(i, int) for i in rep["repeated"])
    # Each rotated pair: consecutive coordinates of close eigenvalues, neither negative before
    # the rotation, the first one negative after it.
    for p in rep["pair_rotations"]:
        a, b = p["coordinates"]
        assert b == a + 1 and 0 <= a and b < len(rep["signature"]), p
        la, lb = (ev[rep["signature"][c]] for c in (a, b))
        assert (lb - la) / lb < out.option("pair-gap"), (p, la, lb)
        assert 0 < p["angle_degrees"] < 180, p
        assert p["E_normalized"] <= out.option("negative-threshold") < p["E_unrotated"], p
        assert p["E_normalized"] <= out.option("pair-gain") * p["E_unrotated"], p
    assert isinstance(rep["eigenfunctions"], list) and rep["eigenfunctions"]
    for ef in rep["eigenfunctions"]:
        for k in EIGENFUNCTION_KEYS:
            assert k in ef, "eigenfunction entry lacks %r" % k
        assert isinstance(ef["negative"], bool)
        assert ef["index"] not in rep["repeated"], "a repeated eigenvalue is used"
    assert isinstance(rep["groups"], list)
    assert isinstance(rep["candidates"], list)
    for c in rep["candidates"]:
        for k in CANDIDATE_KEYS:
            assert k in c, "candidate lacks %r" % k
        assert set(c["sign_sequence"]) <= set("+-"), c["sign_sequence"]
    assert isinstance(rep["timings"], dict) and rep["timings"]
    syms = rep["symmetries"]
    assert isinstance(syms, list)
    assert len(syms) == len(out.files), \
        "%d symmetries in report.json but %d symmetry files" % (len(syms), len(out.files))
    max_score = out.option("max-score")
    n_dims = len(rep["eigenfunctions"])
    for k, (s, h, m, p) in enumerate(zip(syms, out.headers, out.maps, out.files)):
        for key in SYMMETRY_KEYS:
            assert key in s, "symmetry entry lacks %r" % key
        assert p.name == "symmetry-%d.txt" % k, "symmetry files are not numbered 0..n-1"
        assert Path(s["file"]).name == p.name, (s["file"], p.name)
        assert s["score"] <= max_score + 1e-12, "kept symmetry above max-score"
        assert "mesh" in h and "symmetry" in h and "sign_sequence" in h and "score" in h, \
            "%s: header lacks a documented field (%s)" % (p.name, sorted(h))
        assert int(h["symmetry"]) == k
        assert h["sign_sequence"] == s["sign_sequence"]
        assert set(h["sign_sequence"]) <= set("+-")
        assert len(h["sign_sequence"]) == n_dims, \
            "sign sequence length %d, %d eigenfunctions" % (len(h["sign_sequence"]), n_dims)
        assert abs(float(h["score"]) - s["score"]) <= 1e-6 * max(1.0, abs(s["score"]))
        assert s["orientation"] in ORIENTATIONS and h["orientation"] == s["orientation"], \
            (s["orientation"], h.get("orientation"))
        assert len(m) == n_vertices, "%s: %d map lines for %d vertices" % (p.name, len(m), n_vertices)
        assert m.min() >= 0 and m.max() < n_vertices, "%s: index out of range" % p.name
    measured = [rep["candidates"][s["candidate"]]["distortion"] for s in syms]
    if syms and all(s["refined"] for s in syms):  # refined maps: the highest retention (less the fixed-share penalty) first
        if rep["options"]["distortion-sources"] > 0:  # ... each within max-distortion
            assert 0 <= max(measured) <= rep["options"]["max-distortion"] + 1e-12, \
                "kept symmetry above max-distortion: %s" % measured
        penalty = rep["options"]["fixed-share-penalty"]
        ranked = [rep["candidates"][s["candidate"]] for s in syms]  # the query shares it was ranked by
        # ... by the fixed region, measured when there are several, else by the fixed share
        measured_region = [c["fixed_region"] >= 0 for c in ranked]
        assert all(measured_region) == (len(ranked) > 1) and len(set(measured_region)) == 1, measured_region
        ranking = [c["retention"] - penalty * (c["fixed_region"] if c["fixed_region"] >= 0 else c["fixed_share"])
                   for c in ranked]
        # The sign sequences' symmetries first, then those of the group search only, each part ranked.
        found_later = [s.get("group_search_only", False) for s in syms]
        assert found_later == sorted(found_later), found_later
        for part in (False, True):
            keys = [k for k, later in zip(ranking, found_later) if later == part]
            assert keys == sorted(keys, reverse=True), \
                "symmetries not ranked by retention - fixed-share-penalty * fixed region: %s" % ranking
        gap = rep["options"]["max-retention-gap"]
        best = max(s["retention"] for s in syms)
        assert all(s["retention"] >= best - gap - 1e-12 for s in syms), \
            "a symmetry outside the retention gap"
    else:
        scores = [s["score"] for s in syms]
        assert scores == sorted(scores) or rep["options"].get("rank", "score") != "score", \
            "symmetries not ranked by score"
    return out


def read_index(data):
    """Rows of INDEX.tsv as dicts."""
    rows = []
    with open(Path(data) / "INDEX.tsv") as fh:
        head = fh.readline().rstrip("\n").split("\t")
        for line in fh:
            if not line.strip():
                continue
            vals = line.rstrip("\n").split("\t")
            vals += [""] * (len(head) - len(vals))
            rows.append(dict(zip(head, vals)))
    return rows
