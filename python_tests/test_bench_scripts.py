"""The parts of the benchmark scripts that need no benchmark run (benchmarks never run in tests):
scripts/speed reads its committed table back and draws the growth plot from it."""
import importlib.machinery
import importlib.util
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SPEED = REPO / "scripts" / "speed"


def load_speed():
    loader = importlib.machinery.SourceFileLoader("gisym_speed", str(SPEED))
    spec = importlib.util.spec_from_loader("gisym_speed", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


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
