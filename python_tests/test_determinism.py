"""The same input and options give byte-identical maps and the same report (timings aside):
Spectra starts from a fixed vector, eigenvector signs are fixed, and every subsample is strided."""
import json

import pytest

from gisym_io import run_gisym
from meshfiles import write_off
from shapes import make


@pytest.mark.parametrize("lap", ["belkin", "cotan"])
def test_two_runs_are_identical(gisym_bin, tmp_path, lap):
    shape = make("bent_body")
    mesh = tmp_path / "bent.off"
    write_off(str(mesh), shape.V, shape.F)
    outs = []
    for k in range(2):
        out = tmp_path / ("run%d" % k)
        res = run_gisym(["detect", mesh, "-o", out, "--quiet", "--laplacian", lap], binary=gisym_bin, timeout=300)
        assert res.returncode == 0, res.stderr
        outs.append(out)
    files = sorted(p.name for p in outs[0].glob("symmetry-*.txt"))
    assert files and files == sorted(p.name for p in outs[1].glob("symmetry-*.txt"))
    for name in files:
        assert (outs[0] / name).read_bytes() == (outs[1] / name).read_bytes(), name
    reports = [json.loads((o / "report.json").read_text()) for o in outs]
    for r in reports:
        r.pop("timings")
    assert reports[0] == reports[1]
