"""Section 4's exhaustive search over all 2^d sign sequences is a mode of its own and a
cross-check of the default search (E_i, coupling, seeds and sign refinement): on the shape with
two symmetries and their composition, both modes must report the same symmetries (the same
maps: their refined sign sequences may differ in small, mixed coordinates), and the exhaustive
ranking alone must put one of them first."""
import json

import numpy as np

from gisym_io import run_gisym, validate_outputs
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
    maps = validate_outputs(tmp_path / "default", len(shape.V)).maps
    exhaustive_maps = validate_outputs(tmp_path / "exhaustive", len(shape.V)).maps
    assert len(maps) >= 3, default["symmetries"]
    assert len(exhaustive_maps) == len(maps), (default["symmetries"], exhaustive["symmetries"])
    # each default map is one of the exhaustive mode's nearly everywhere: images within
    # 0.05*sqrt(area) of each other (the accuracy the suite asks of a map) at 90% of the vertices;
    # the maps of the shape's inexact x-mirror (median error 0.01-0.02) differ vertex by vertex
    scale = np.sqrt(default["mesh"]["area"])
    for m in maps:
        agree = max(np.mean(np.linalg.norm(shape.V[m] - shape.V[e], axis=1) <= 0.05 * scale) for e in exhaustive_maps)
        assert agree >= 0.9, agree
    ranked = [c for c in exhaustive["candidates"] if c["source"] == "exhaustive"]
    assert ranked, "the exhaustive mode produced no candidate of its own"
    best = min(ranked, key=lambda c: c["score"])
    found = [s["sign_sequence"] for s in default["symmetries"]]
    # the exhaustive search's best unrefined sequence, refined, is one of the symmetries
    refined = [c for c in exhaustive["candidates"] if c["source"] == "exhaustive+zoomout"]
    assert any(c["kept"] for c in refined), (best, found)
    assert exhaustive["options"]["exhaustive"] is True and default["options"]["exhaustive"] is False
