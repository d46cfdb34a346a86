"""Batch mode (several meshes, --list), --max-memory, interrupted and concurrent runs."""
import json
import os
import re
import signal
import subprocess
import time

import numpy as np
import pytest

import shapes
from gisym_io import REPO, child_env, run_gisym, validate_outputs
from meshfiles import write_off, write_ply_binary


@pytest.fixture(scope="module")
def egg():
    return shapes.two_symmetries(subdivisions=3)


@pytest.fixture
def inputs(tmp_path, egg):
    src = tmp_path / "src"
    (src / "other").mkdir(parents=True)
    write_off(src / "egg.off", egg.V, egg.F)
    write_off(src / "other" / "egg.off", egg.V, egg.F)  # same stem
    write_ply_binary(src / "egg2.ply", egg.V, egg.F)
    (src / "broken.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")
    work = tmp_path / "work"
    work.mkdir()
    return src, work


def stderr_lines(res):
    return [l for l in res.stderr.splitlines() if l.strip()]


def test_batch_goes_on_past_a_failure(gisym_bin, inputs, egg):
    src, work = inputs
    res = run_gisym(["detect", src / "egg.off", src / "broken.off", src / "egg2.ply", "--quiet"], cwd=work, timeout=300)
    assert res.returncode == 3, res.stderr
    lines = res.stdout.splitlines()
    assert len(lines) == 4, res.stdout
    assert re.fullmatch(r"ok +%s -> egg\.gisym/ \(\d+ symmetr(y|ies)\)" % re.escape(str(src / "egg.off")), lines[0])
    assert lines[1] == "failed  %s (exit 3)" % (src / "broken.off")
    assert lines[2].startswith("ok      %s -> egg2.gisym/" % (src / "egg2.ply"))
    assert lines[3] == "2 of 3 meshes done, 1 failed"
    errors = stderr_lines(res)
    assert errors == ["gisym: error: %s: face 0 refers to vertex 7, which does not exist" % (src / "broken.off")]
    assert sorted(p.name for p in work.iterdir()) == ["egg.gisym", "egg2.gisym"]
    a = validate_outputs(work / "egg.gisym", egg.n_vertices)
    b = validate_outputs(work / "egg2.gisym", egg.n_vertices)
    assert a.maps and len(a.maps) == len(b.maps)


def test_batch_output_dirs_with_o_and_repeated_stems(gisym_bin, inputs, egg):
    src, work = inputs
    out = work / "results"
    res = run_gisym(["detect", src / "egg.off", src / "other" / "egg.off", "-o", out, "--quiet"],
                    cwd=work, timeout=300)
    assert res.returncode == 0, res.stderr
    assert sorted(p.name for p in out.iterdir()) == ["egg", "egg-2"]
    first, second = (validate_outputs(out / d, egg.n_vertices) for d in ("egg", "egg-2"))
    assert first.report["mesh"]["path"] == str(src / "egg.off")
    assert second.report["mesh"]["path"] == str(src / "other" / "egg.off")
    assert all(np.array_equal(m, n) for m, n in zip(first.maps, second.maps))
    assert res.stdout.splitlines()[-1] == "2 of 2 meshes done, 0 failed"


def test_list_file(gisym_bin, inputs, egg):
    src, work = inputs
    listing = work / "meshes.txt"
    listing.write_text("# meshes to process\n%s\n\n   %s  \n" % (src / "egg.off", src / "egg2.ply"))
    res = run_gisym(["detect", "--list", listing, "-o", work / "out", "--quiet"], cwd=work, timeout=300)
    assert res.returncode == 0, res.stderr
    assert sorted(p.name for p in (work / "out").iterdir()) == ["egg", "egg2"]
    assert len(res.stdout.splitlines()) == 3


def test_list_file_errors(gisym_bin, inputs):
    src, work = inputs
    res = run_gisym(["detect", "--list", work / "nope.txt"], cwd=work)
    assert res.returncode == 3
    assert stderr_lines(res) == ["gisym: error: %s: cannot read the mesh list" % (work / "nope.txt")]
    (work / "empty.txt").write_text("# nothing\n\n")
    res = run_gisym(["detect", "--list", work / "empty.txt"], cwd=work)
    assert res.returncode == 2
    assert stderr_lines(res) == ["gisym: error: the list %s names no mesh" % (work / "empty.txt")]
    assert sorted(p.name for p in work.iterdir()) == ["empty.txt"]


def test_batch_exit_status_is_the_worst(gisym_bin, inputs):
    src, work = inputs
    res = run_gisym(["detect", src / "missing.off", src / "egg.off", "--max-memory", "1M", "--quiet"], cwd=work)
    assert res.returncode == 4, res.stderr
    assert [l.split()[0] for l in res.stdout.splitlines()[:2]] == ["failed", "failed"]
    assert "(exit 3)" in res.stdout.splitlines()[0] and "(exit 4)" in res.stdout.splitlines()[1]
    assert list(work.iterdir()) == []


# --------------------------------------------------------------------------- --max-memory


def test_tiny_max_memory_refuses_early(gisym_bin, inputs):
    src, work = inputs
    res = run_gisym(["detect", src / "egg.off", "-o", work / "out", "--max-memory", "1M"], cwd=work)
    assert res.returncode == 4, res.stderr
    lines = stderr_lines(res)
    assert len(lines) == 1, res.stderr
    assert re.fullmatch(r"gisym: error: %s: needs an estimated [0-9.]+ MiB of memory, more than --max-memory 1 MiB"
                        % re.escape(str(src / "egg.off")), lines[0]), lines[0]
    assert res.stdout == ""
    assert list(work.iterdir()) == [], "a refused run wrote output"


def machine_default():
    limit = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    try:
        with open("/sys/fs/cgroup/memory.max") as fh:
            cgroup = fh.read().strip()
        if cgroup.isdigit() and 0 < int(cgroup) < limit:
            limit = int(cgroup)
    except OSError:
        pass
    return limit // 5 * 4


@pytest.mark.parametrize("value,expected", [(None, None), ("8G", 8 << 30), ("1.5G", 3 << 29),
                                            ("500M", 500 << 20), ("123456", 123456), ("64MiB", 64 << 20)])
def test_max_memory_is_recorded(gisym_bin, inputs, value, expected):
    src, work = inputs
    args = ["detect", src / "egg.off", "-o", work / "out", "--quiet"] + ([] if value is None else ["--max-memory", value])
    res = run_gisym(args, cwd=work, timeout=300)
    if expected is not None and expected < 20 << 20:
        assert res.returncode == 4  # too little for any mesh
        return
    assert res.returncode == 0, res.stderr
    report = json.loads((work / "out" / "report.json").read_text())
    assert report["options"]["max-memory"] == (machine_default() if value is None else expected)
    assert report["memory"]["limit"] == report["options"]["max-memory"]
    assert 0 < report["memory"]["estimate"] < report["memory"]["limit"]


@pytest.mark.parametrize("value", ["8X", "0", "-1G", "G", "1.5.5G", "nan"])
def test_bad_max_memory_is_a_usage_error(gisym_bin, inputs, value):
    src, work = inputs
    res = run_gisym(["detect", src / "egg.off", "--max-memory", value], cwd=work)
    assert res.returncode == 2
    assert stderr_lines(res) == ["gisym: error: --max-memory: expected a size such as 500M, 8G or 1.5G "
                                 "(K, M, G, T: powers of 1024), got '%s'" % value]


def test_help_shows_the_default(gisym_bin):
    res = run_gisym(["--help"])
    line = [l for l in res.stdout.splitlines() if l.lstrip().startswith("--max-memory")]
    assert line and line[0].endswith("[%d]" % machine_default()), line


def test_estimate_is_close_to_the_measured_peak(gisym_bin, tmp_path):
    """The model against the peak resident memory that GNU time measures (a 2.5k-vertex mesh,
    both Laplacians; docs/method.md, "Resource limits", gives the ratios on 5k and 60k meshes)."""
    if os.environ.get("GISYM_SANITIZED"):
        pytest.skip("a sanitizer's shadow memory and redzones are not in the model")
    for lap in ("belkin", "cotan"):
        out = tmp_path / lap
        res = subprocess.run(["/usr/bin/time", "-f", "%M", str(gisym_bin), "detect", str(REPO / "examples" / "bent_body.off"),
                              "-o", str(out), "--quiet", "--laplacian", lap], env=child_env(), capture_output=True, text=True)
        assert res.returncode == 0, res.stderr
        measured = int(res.stderr.split()[-1]) * 1024
        estimate = json.loads((out / "report.json").read_text())["memory"]["estimate"]
        assert 0.6 < estimate / measured < 2.0, "%s: estimate %.1f MiB, measured %.1f MiB" % (
            lap, estimate / 2**20, measured / 2**20)


# --------------------------------------------------------------------------- interrupted and concurrent runs


def tree(d):
    """Every path under d with the bytes of each file."""
    return {str(p.relative_to(d)): (p.read_bytes() if p.is_file() else None) for p in sorted(d.rglob("*"))}


@pytest.mark.parametrize("out_dir", ["absent", "empty", "earlier_outputs"])
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_interrupted_run_leaves_nothing(gisym_bin, tmp_path, sig, out_dir):
    """SIGINT or SIGTERM during a run (here after its Laplacian began, on a 2562-vertex egg
    that takes seconds) ends it by the signal and leaves the files as they were: no -o DIR
    created, a DIR created empty still empty, an earlier run's outputs untouched, and no
    temporary file anywhere."""
    egg = shapes.two_symmetries(subdivisions=4)
    write_off(tmp_path / "egg.off", egg.V, egg.F)
    out = tmp_path / "out"
    if out_dir != "absent":
        out.mkdir()
    if out_dir == "earlier_outputs":
        (out / "report.json").write_text('{"status": "ok"}\n')
        (out / "symmetry-0.txt").write_text("# gisym symmetry map\n0\n")
    before = tree(tmp_path)
    proc = subprocess.Popen([str(gisym_bin), "detect", tmp_path / "egg.off", "-o", out], cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=child_env())
    for line in proc.stderr:
        if line.startswith("gisym: Laplacian"):
            break
    else:
        pytest.fail("the run ended before its Laplacian (exit %s)" % proc.wait())
    proc.send_signal(sig)
    proc.communicate(timeout=60)
    assert proc.returncode == -sig, "exit %s, expected the signal %d" % (proc.returncode, sig)
    assert tree(tmp_path) == before


def test_concurrent_runs_into_one_dir_leave_one_complete_output(gisym_bin, tmp_path, egg):
    """Two runs on different meshes (642 and 645 vertices) into the same -o DIR at once, three
    times: DIR ends with exactly one run's outputs, complete (each commit holds a lock on DIR)."""
    write_off(tmp_path / "a.off", egg.V, egg.F)
    write_off(tmp_path / "b.off", np.vstack([egg.V, [[5, 0, 0], [5.1, 0, 0], [5, 0.1, 0]]]),
              np.vstack([egg.F, [[egg.n_vertices, egg.n_vertices + 1, egg.n_vertices + 2]]]))
    out = tmp_path / "out"
    for _ in range(3):
        procs = [subprocess.Popen([str(gisym_bin), "detect", tmp_path / m, "-o", out, "--quiet"], cwd=tmp_path,
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=child_env())
                 for m in ("a.off", "b.off")]
        for p in procs:
            p.communicate(timeout=300)
            assert p.returncode == 0
        with open(out / "report.json") as fh:
            report = json.load(fh)
        n = report["mesh"]["vertices"]
        assert report["mesh"]["path"] in (str(tmp_path / "a.off"), str(tmp_path / "b.off"))
        result = validate_outputs(out, n)
        assert len(result.maps) == len(report["symmetries"]) > 0
        for header, m in zip(result.headers, result.maps):
            assert header["mesh"] == report["mesh"]["path"] and len(m) == n
        names = sorted(p.name for p in out.iterdir())
        assert names == sorted(["report.json"] + ["symmetry-%d.txt" % k for k in range(len(result.maps))]), names


def test_interrupt_during_the_commit_waits_for_it(gisym_bin, tmp_path, egg):
    """The commit into DIR waits for the lock on DIR, which the test holds; a SIGINT then
    (seen in /proc/locks: the run waits for the lock) ends the run only once its commit is done:
    DIR holds its complete outputs and no temporary file, and the exit is by the signal."""
    import fcntl

    write_off(tmp_path / "egg.off", egg.V, egg.F)
    out = tmp_path / "out"
    out.mkdir()
    fd = os.open(out, os.O_RDONLY | os.O_DIRECTORY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        proc = subprocess.Popen([str(gisym_bin), "detect", tmp_path / "egg.off", "-o", out, "--quiet"], cwd=tmp_path,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=child_env())

        def waiting():
            with open("/proc/locks") as fh:
                return any("->" in line and " %d " % proc.pid in line for line in fh)

        for _ in range(1200):
            if waiting() or proc.poll() is not None:
                break
            time.sleep(0.1)
        assert waiting(), "the run did not wait for the lock on its output directory (exit %s)" % proc.poll()
        proc.send_signal(signal.SIGINT)
        time.sleep(0.5)
        assert proc.poll() is None, "the interrupt ended the run inside its commit"
        assert os.listdir(out) == []
    finally:
        os.close(fd)  # releases the lock
    proc.communicate(timeout=60)
    assert proc.returncode == -signal.SIGINT
    result = validate_outputs(out, egg.n_vertices)
    assert result.maps
    assert sorted(p.name for p in out.iterdir()) == sorted(
        ["report.json"] + ["symmetry-%d.txt" % k for k in range(len(result.maps))])
