"""The same input and options give byte-identical maps and the same report (timings aside):
Spectra starts from a fixed vector, eigenvector signs are fixed, and every subsample is strided.
The threads only share out work, so their number changes nothing either."""
import json

import pytest

from gisym_io import run_gisym
from meshfiles import write_off
from shapes import make


def detect_runs(gisym_bin, tmp_path, option_sets):
    """gisym detect on bent_body once per option set; asserts byte-identical maps, returns the reports."""
    shape = make("bent_body")
    mesh = tmp_path / "bent.off"
    write_off(str(mesh), shape.V, shape.F)
    outs = []
    for k, options in enumerate(option_sets):
        out = tmp_path / ("run%d" % k)
        res = run_gisym(["detect", mesh, "-o", out, "--quiet"] + options, binary=gisym_bin, timeout=300)
        assert res.returncode == 0, res.stderr
        outs.append(out)
    files = sorted(p.name for p in outs[0].glob("symmetry-*.txt"))
    assert files
    for out in outs[1:]:
        assert files == sorted(p.name for p in out.glob("symmetry-*.txt"))
        for name in files:
            assert (outs[0] / name).read_bytes() == (out / name).read_bytes(), name
    reports = [json.loads((o / "report.json").read_text()) for o in outs]
    for r in reports:
        r.pop("timings")
    return reports


@pytest.mark.parametrize("lap", ["belkin", "cotan"])
def test_two_runs_are_identical(gisym_bin, tmp_path, lap):
    reports = detect_runs(gisym_bin, tmp_path, [["--laplacian", lap]] * 2)
    assert reports[0] == reports[1]


def test_threads_do_not_change_the_results(gisym_bin, tmp_path):
    """--threads 1 and --threads 3 (more than this machine's 2 cores: the work is still split)."""
    reports = detect_runs(gisym_bin, tmp_path, [["--threads", "1"], ["--threads", "3"]])
    assert [r["threads"] for r in reports] == [1, 3]
    assert [r["options"]["threads"] for r in reports] == [1, 3]
    for r in reports:
        r.pop("threads")
        r["options"].pop("threads")
    assert reports[0] == reports[1]
