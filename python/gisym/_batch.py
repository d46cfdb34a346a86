"""Dataset runs: gisym.detect on many meshes with Dask, on this machine or on a cluster.

Each mesh's outputs (what `gisym detect -o OUT/<stem>` writes) are written into a staging folder
OUT/.partial/<stem>-<pid> and renamed to OUT/<stem> when complete, so OUT/<stem> is there whole or
not at all; a worker killed mid-mesh leaves only staging, which Dask's retry on another worker and
the end of the run clear. A rerun skips every mesh whose OUT/<stem>/report.json exists (an
interrupted run resumes); failed meshes are tried again.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import sys
import time
from pathlib import Path
from typing import Any, Iterable, Union

MESH_SUFFIXES = (".off", ".ply", ".obj", ".stl", ".xyz", ".pts")  # meshes and point clouds
SUMMARY_COLUMNS = ["mesh", "output", "status", "error", "vertices", "symmetries", "score", "distortion", "seconds",
                   "reused"]


def mesh_paths(source: Union[str, os.PathLike, Iterable]) -> list[str]:
    """The meshes of a directory (its mesh files, sorted, subfolders included), of a list file
    (one path a line, # comments, relative to the file's folder), or of an iterable of paths."""
    if isinstance(source, (str, os.PathLike)):
        source = Path(source)
        if source.is_dir():
            return [str(p) for p in sorted(source.rglob("*")) if p.suffix.lower() in MESH_SUFFIXES and p.is_file()]
        if not source.is_file():
            raise FileNotFoundError("%s: no such mesh list or directory" % source)
        paths = []
        for line in source.read_text().splitlines():
            line = line.strip()
            if line and not line.startswith("#"):
                paths.append(str(source.parent / line) if not os.path.isabs(line) else line)
        return paths
    return [os.fspath(p) for p in source]


def output_names(meshes: list[str]) -> list[str]:
    """Each mesh's output folder name: its stem, with -2, -3, ... for a stem seen before (as the CLI's batch mode)."""
    used, names = set(), []
    for mesh in meshes:
        base = stem = Path(mesh).stem
        n = 2
        while stem in used:
            stem, n = "%s-%d" % (base, n), n + 1
        used.add(stem)
        names.append(stem)
    return names


def summary_of(mesh: str, out: Path, seconds: float | None, reused: bool) -> dict:
    """A summary row from a complete output folder."""
    report = json.loads((out / "report.json").read_text())
    best = report["symmetries"][0] if report["symmetries"] else {}
    if seconds is None:
        seconds = sum(report.get("timings", {}).values())
    return {"mesh": mesh, "output": str(out), "status": "ok", "error": "", "vertices": report["mesh"]["vertices"],
            "symmetries": len(report["symmetries"]), "score": best.get("score"), "distortion": best.get("distortion"),
            "seconds": seconds, "reused": reused}


def failed_row(mesh: str, out: str, error: BaseException, seconds: float | None) -> dict:
    """A summary row for a mesh that failed, with the error's type and message."""
    return {"mesh": mesh, "output": str(out), "status": "failed", "error": "%s: %s" % (type(error).__name__, error),
            "vertices": None, "symmetries": None, "score": None, "distortion": None, "seconds": seconds,
            "reused": False}


def detect_one(mesh: str, out: str, options: dict) -> dict:
    """One mesh, on a worker: skipped when its outputs are complete, else detected and committed."""
    from . import Error, detect  # on the worker

    out = Path(out)
    if (out / "report.json").is_file():
        return summary_of(mesh, out, None, True)
    start = time.perf_counter()
    try:
        result = detect(mesh, **options)
        staging = out.parent / ".partial" / ("%s-%d" % (out.name, os.getpid()))
        shutil.rmtree(staging, ignore_errors=True)
        result.save(staging)
        if out.exists():  # outputs of an earlier, incomplete run (no report.json)
            shutil.rmtree(out)
        os.rename(staging, out)
    except (Error, OSError, ValueError, TypeError, MemoryError) as e:
        return failed_row(mesh, out, e, time.perf_counter() - start)
    return summary_of(mesh, out, time.perf_counter() - start, False)


class _Progress:
    """A one-line progress bar on stderr, when it is a terminal."""

    def __init__(self, total: int, show: bool | None):
        self.total, self.done, self.failed = total, 0, 0
        self.show = sys.stderr.isatty() if show is None else show

    def update(self, row: dict) -> None:
        self.done += 1
        self.failed += row["status"] != "ok"
        if self.show:
            width = 30
            filled = width * self.done // max(self.total, 1)
            sys.stderr.write("\rgisym batch [%s%s] %d/%d meshes, %d failed" % (
                "#" * filled, "." * (width - filled), self.done, self.total, self.failed))
            if self.done == self.total:
                sys.stderr.write("\n")
            sys.stderr.flush()


def write_summary(rows: list[dict], out: Path):
    """OUT/summary.csv and OUT/summary.parquet (each written whole, then renamed); returns the table."""
    import pandas

    table = pandas.DataFrame(rows, columns=SUMMARY_COLUMNS)
    for name, write in (("summary.csv", lambda p: table.to_csv(p, index=False)),
                        ("summary.parquet", lambda p: table.to_parquet(p, index=False))):
        tmp = out / (".%s.tmp-%d" % (name, os.getpid()))
        write(tmp)
        os.replace(tmp, out / name)
    return table


def batch(paths: Union[str, os.PathLike, Iterable], out: Union[str, os.PathLike], client: Any = None,
          scheduler: str | None = None, workers: int | None = None, progress: bool | None = None, **options: Any):
    """gisym.detect on every mesh of `paths` (a directory, a list file, or paths), with Dask.

    Each mesh gets OUT/<stem>/ (what `gisym detect MESH -o OUT/<stem>` writes), complete or
    absent; the run writes OUT/summary.csv and OUT/summary.parquet (mesh, output, status, error,
    vertices, symmetries, symmetry-0's score and distortion, seconds, reused) and returns that
    table (pandas). A mesh that fails is recorded with its message and the others go on; a
    worker killed mid-mesh has that mesh retried on another; a rerun reuses complete outputs.

    client: a distributed.Client to run on; else scheduler: the address of a running Dask
    scheduler (tcp://host:8786); else a local cluster of `workers` processes (default: this
    machine's cores), started and stopped here. options: gisym.detect's; threads defaults to 1
    here (one mesh per worker process and core).
    """
    from . import _option_pairs

    _option_pairs(options)  # bad options fail here, not on every worker
    options.setdefault("threads", 1)
    out = Path(out)
    meshes = mesh_paths(paths)
    if isinstance(paths, (str, os.PathLike)) and Path(paths).is_dir():  # not the outputs of OUT inside it
        meshes = [m for m in meshes if out.resolve() not in Path(m).resolve().parents]
    out.mkdir(parents=True, exist_ok=True)
    dests = [str(out / name) for name in output_names(meshes)]
    own_cluster = None
    own_config = contextlib.ExitStack()
    try:
        if client is None:
            import dask
            from distributed import Client, LocalCluster

            if scheduler:
                client = Client(scheduler)
            else:
                # Dask starts its workers with MALLOC_TRIM_THRESHOLD_=65536, which makes glibc return
                # memory at once and gisym about 1.4x slower (benchmarks/python.md): left out, for as
                # long as the cluster lives (its nannies restart killed workers with the config of the time).
                environ = dict(dask.config.get("distributed.nanny.pre-spawn-environ", {}))
                environ.pop("MALLOC_TRIM_THRESHOLD_", None)
                own_config.enter_context(dask.config.set({"distributed.nanny.pre-spawn-environ": environ}))
                own_cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                                           processes=True, dashboard_address=None)
                client = Client(own_cluster)
        from distributed import as_completed

        futures = client.map(detect_one, meshes, dests, options=options, pure=False)
        rows = {}
        bar = _Progress(len(futures), progress)
        index = {f.key: k for k, f in enumerate(futures)}
        for future in as_completed(futures):
            k = index[future.key]
            try:
                row = future.result()
            except Exception as e:  # the task itself failed (its worker killed too often, say)
                row = failed_row(meshes[k], dests[k], e, None)
            rows[k] = row
            bar.update(row)
    finally:
        if own_cluster is not None:
            if client is not None:
                client.close()
            own_cluster.close()
        own_config.close()
    shutil.rmtree(out / ".partial", ignore_errors=True)
    return write_summary([rows[k] for k in range(len(meshes))], out)
