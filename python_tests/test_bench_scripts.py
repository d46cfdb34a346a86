"""The parts of the benchmark scripts that need no benchmark run (benchmarks never run in tests):
scripts/speed reads its committed table back and draws the growth plot from it; scripts/accuracy
sorts SHREC'07 meshes into their classes and counts how each one missed."""
import importlib.machinery
import importlib.util
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SPEED = REPO / "scripts" / "speed"


def load_script(name):
    loader = importlib.machinery.SourceFileLoader("gisym_" + name, str(REPO / "scripts" / name))
    spec = importlib.util.spec_from_loader("gisym_" + name, loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def load_speed():
    return load_script("speed")


def test_accuracy_class_table_counts_each_kind_of_miss():
    accuracy = load_script("accuracy")
    assert [accuracy.mesh_class("shrec07_bim/%d.off" % i) for i in (1, 20, 21, 185, 400)] == [
        "human", "human", "cup", "hand", "four-legged"]

    def run(medians, ok=True):  # one configuration's outcome: the median error of each reported map
        return {"ok": ok, "maps": medians, "seconds": 1.0, "largest_component": False,
                "errors": [{"median": m, "mean": m, "within": {"0.05": 1.0 if m < 0.05 else 0.0, "0.1": 1.0}}
                           for m in medians]}

    outcomes = {1: [0.01], 5: [0.5, 0.02], 9: [0.5, 0.4], 13: [], 401: [0.01]}  # 401: another dataset's
    results = {"shrec07_bim": [{"rel": "shrec07_bim/%d.off" % i, "pairs": 10, "eval_seconds": 0.1,
                                "configs": {n: run(m) for n, _, _ in accuracy.CONFIGS}}
                               for i, m in outcomes.items() if i < 400],
               "faust": [{"rel": "faust/401.off", "pairs": 10, "eval_seconds": 0.1, "configs": {n: run([0.01]) for n, _, _ in accuracy.CONFIGS}}]}
    rows = accuracy.class_table(results)
    assert len(rows) == 2 and rows[1][:7] == ["human", "4", "1", "1", "1", "1", "25.0%"], rows


def test_speed_table_reads_back():
    rows = load_speed().read_table(REPO / "benchmarks" / "speed.md")
    assert {lap for _, _, lap, _ in rows} == {"belkin", "cotan"}
    for lap in ("belkin", "cotan"):
        sizes = [(n, med) for _, n, l, med in rows if l == lap]
        assert len(sizes) >= 3 and any(30000 < n < 50000 for n, _ in sizes), sizes
        assert all(med["total"] > 0 for _, med in sizes)
        # the stages run one after another but for the overlapped Laplacian and basis: never more
        # than the whole run without those two
        for _, med in sizes:
            serial = sum(v for s, v in med.items() if s not in ("total", "laplacian", "refinement basis"))
            assert serial <= med["total"] * 1.05, med


def test_speed_plot_from_table(tmp_path):
    png = tmp_path / "speed.png"
    res = subprocess.run([sys.executable, SPEED, "--plot-from", REPO / "benchmarks" / "speed.md", "--plot", png],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20000
    empty = tmp_path / "empty.md"
    empty.write_text("# no table here\n")
    res = subprocess.run([sys.executable, SPEED, "--plot-from", empty, "--plot", tmp_path / "x.png"],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode != 0 and "no table" in res.stderr and not (tmp_path / "x.png").exists()
