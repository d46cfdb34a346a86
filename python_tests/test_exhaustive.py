"""Section 4's exhaustive search over all 2^d sign sequences is a mode of its own and a
cross-check of the default search (E_i, coupling, seeds and sign refinement): on the shape with
two symmetries and their composition, both modes must report the same symmetries, and the
exhaustive ranking alone must put one of them first."""
import json

from gisym_io import run_gisym
from meshfiles import write_off
from shapes import make


def detect(gisym_bin, mesh, out, *options):
    res = run_gisym(["detect", str(mesh), "-o", str(out), "--quiet", "--dims", "10"] + list(options),
                    binary=gisym_bin, timeout=300)
    assert res.returncode == 0, res.stderr
    return json.loads((out / "report.json").read_text())


def test_exhaustive_search_agrees_with_default(gisym_bin, tmp_path):
    shape = make("two_symmetries")
    mesh = tmp_path / "two_symmetries.off"
    write_off(str(mesh), shape.V, shape.F)
    default = detect(gisym_bin, mesh, tmp_path / "default")
    exhaustive = detect(gisym_bin, mesh, tmp_path / "exhaustive", "--exhaustive", "--seed-dims", "0")
    found = sorted(s["sign_sequence"] for s in default["symmetries"])
    assert len(found) >= 3, found
    assert sorted(s["sign_sequence"] for s in exhaustive["symmetries"]) == found
    ranked = [c for c in exhaustive["candidates"] if c["source"] == "exhaustive"]
    assert ranked, "the exhaustive mode produced no candidate of its own"
    best = min(ranked, key=lambda c: c["score"])
    assert best["sign_sequence"] in found, (best, found)
    assert exhaustive["options"]["exhaustive"] is True and default["options"]["exhaustive"] is False
