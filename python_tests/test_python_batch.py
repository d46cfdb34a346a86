"""Dataset runs with Dask: gisym.batch and `python -m gisym batch`.

Spec: every mesh gets OUT/<stem>/ with what `gisym detect` writes, complete or absent; a mesh
that fails is recorded with its message and the others go on; a worker process killed mid-mesh
gets that mesh retried elsewhere and leaves no partial output; the summary (CSV and Parquet)
lists every mesh; a rerun does no work.
"""

import json
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import shapes
from gisym_io import REPO, child_env, read_index, validate_outputs
from meshfiles import write_off

if os.environ.get("GISYM_SANITIZED"):
    pytest.skip("the Python module is not built with the sanitizers", allow_module_level=True)

import gisym  # noqa: E402

pytest.importorskip("distributed", reason="Dask's distributed is installed by scripts/setup")


def write_meshes(d, data=None):
    """About 10 meshes: the shipped examples, generated shapes, a broken file, and two meshes of
    ../shared/data when it is there. Returns (paths, the broken one)."""
    d.mkdir(parents=True, exist_ok=True)
    paths = sorted(str(p) for p in (REPO / "examples").glob("*.off"))
    for name, shape in (("plain", shapes.plain_body(4)), ("asym", shapes.asymmetric(4)),
                        ("twosym3", shapes.two_symmetries(3)), ("bent3", shapes.bent_body(3))):
        write_off(d / (name + ".off"), shape.V, shape.F)
        paths.append(str(d / (name + ".off")))
    broken = d / "broken.off"
    broken.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    paths.append(str(broken))
    if data is not None:
        rows = [r for r in read_index(data) if r["dataset"].startswith("faust") and int(r["n_vertices"]) < 10000]
        paths += [str(data / r["mesh"]) for r in rows[:2]]
    return paths, str(broken)


def all_files(d):
    return sorted(str(p.relative_to(d)) for p in d.rglob("*"))


def mtimes(d):
    return {p: os.stat(p).st_mtime_ns for p in d.rglob("*") if p.is_file()}


@pytest.fixture(scope="module")
def cluster():
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c, \
            Client(c) as client:
        yield client


def test_a_killed_worker_loses_no_mesh_and_a_rerun_does_no_work(tmp_path, cluster):
    shared = REPO.parent / "shared" / "data"
    paths, broken = write_meshes(tmp_path / "in", shared if (shared / "INDEX.tsv").is_file() else None)
    out = tmp_path / "out"
    done = {}

    def run():
        done["table"] = gisym.batch(paths, out, client=cluster, max_symmetries=2)

    runner = threading.Thread(target=run)
    runner.start()
    # Kill one worker process while it is running a mesh.
    killed = None
    deadline = time.time() + 120
    while killed is None and time.time() < deadline:
        busy = [w for w, keys in cluster.processing().items() if keys]
        if busy:
            time.sleep(1.0)  # into the mesh (each takes a few seconds on one thread)
            pids = cluster.run(os.getpid, workers=busy[:1])
            if pids:
                killed = list(pids.values())[0]
                os.kill(killed, signal.SIGKILL)
        time.sleep(0.1)
    runner.join(600)
    assert killed is not None and not runner.is_alive()
    assert killed not in cluster.run(os.getpid).values()  # the nanny started a new worker
    table = done["table"]

    assert list(table["mesh"]) == paths
    ok = table[table["status"] == "ok"]
    failed = table[table["status"] != "ok"]
    assert list(failed["mesh"]) == [broken]
    assert "InputError" in failed["error"].iloc[0] and "broken.off" in failed["error"].iloc[0]
    for _, row in ok.iterrows():
        d = tmp_path / "out" / os.path.basename(row["output"])
        report = validate_outputs(d, row["vertices"]).report
        assert row["symmetries"] == len(report["symmetries"]) >= (0 if "asym" in row["mesh"] else 1)
        if report["symmetries"]:
            assert row["score"] == report["symmetries"][0]["score"]
        assert not row["reused"]
    # No partial output anywhere: only the meshes' folders and the summary.
    names = {os.path.basename(o) for o in ok["output"]}
    assert sorted(p.name for p in out.iterdir()) == sorted(names | {"summary.csv", "summary.parquet"})
    assert not [f for f in all_files(out) if ".tmp" in f or ".partial" in f]
    import pandas

    for saved in (pandas.read_parquet(out / "summary.parquet"), pandas.read_csv(out / "summary.csv")):
        assert list(saved["mesh"]) == paths and list(saved["status"]) == list(table["status"])
        assert np.allclose(saved["score"].fillna(-1), table["score"].fillna(-1).astype(float), rtol=1e-12)

    # The rerun: every complete mesh reused, its files untouched; the failed one tried again.
    before = mtimes(out / sorted(names)[0])
    again = gisym.batch(paths, out, client=cluster, max_symmetries=2)
    assert again[again["status"] == "ok"]["reused"].all() and (again["status"] == table["status"]).all()
    assert list(again["symmetries"].fillna(-1)) == list(table["symmetries"].fillna(-1))
    assert mtimes(out / sorted(names)[0]) == before


def test_batch_maps_are_detects(tmp_path, cluster):
    """A mesh's outputs from a batch are those of gisym.detect (byte for byte, the report's
    facts of the run left out); a directory's batch into a folder inside it does not take its
    own outputs (coloured PLYs) for meshes on a rerun."""
    (tmp_path / "in").mkdir()
    mesh = str(tmp_path / "in" / "two_symmetries.off")
    os.symlink(REPO / "examples" / "two_symmetries.off", mesh)
    for _ in range(2):
        table = gisym.batch(tmp_path / "in", tmp_path / "in" / "out", client=cluster, max_symmetries=2, colored=True)
        assert table["mesh"].tolist() == [mesh]
    assert list((tmp_path / "in" / "out" / "two_symmetries").glob("symmetry-*.ply"))
    table = gisym.batch([mesh], tmp_path / "out", client=cluster, max_symmetries=2)
    direct = gisym.detect(mesh, max_symmetries=2, threads=1)
    d = tmp_path / "out" / "two_symmetries"
    assert table["status"].tolist() == ["ok"]
    for k, s in enumerate(direct.symmetries):
        assert (np.loadtxt(d / ("symmetry-%d.txt" % k), dtype=np.int64, comments="#") == s.map).all()
    assert json.loads((d / "report.json").read_text())["options"] == direct.report["options"]


def test_batch_command_line(tmp_path):
    """python -m gisym batch on a list file, with a local cluster of its own; exit 1 for a failed mesh."""
    paths, broken = write_meshes(tmp_path / "in")
    listing = tmp_path / "meshes.txt"
    listing.write_text("# three meshes\n%s\n%s\n%s\n" % (paths[0], os.path.relpath(paths[-2], tmp_path), broken))
    res = subprocess.run([sys.executable, "-m", "gisym", "batch", str(listing), "-o", str(tmp_path / "out"),
                          "--workers", "2", "--max-symmetries", "1", "--dims", "12"],
                         capture_output=True, text=True, env=child_env(), timeout=600)
    assert res.returncode == 1, res.stderr
    assert "2 of 3 meshes done, 1 failed" in res.stdout and "broken.off" in res.stdout
    report = json.loads((tmp_path / "out" / os.path.splitext(os.path.basename(paths[0]))[0] / "report.json")
                        .read_text())
    assert report["options"]["dims"] == 12 and report["options"]["max-symmetries"] == 1
    bad = subprocess.run([sys.executable, "-m", "gisym", "batch", str(listing), "-o", str(tmp_path / "o2"),
                          "--dims", "zero"], capture_output=True, text=True, env=child_env(), timeout=120)
    assert bad.returncode == 2 and "dims" in bad.stderr and not (tmp_path / "o2").exists()
