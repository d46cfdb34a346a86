"""Every file of tests/fuzz-corpus/ (the fuzzer's seeds and each input it ever found crashing,
hanging or exhausting memory, see scripts/fuzz) through the CLI: exit 0, or exit 3 with one
'gisym: error: <file>: ...' line; never a signal, a hang or another status."""
import pytest

from gisym_io import REPO, run_gisym

CORPUS = REPO / "tests" / "fuzz-corpus"
FILES = sorted(p.name for p in CORPUS.iterdir() if p.is_file())


def test_corpus_has_seeds_of_every_format():
    assert {n.rsplit(".", 1)[-1] for n in FILES} >= {"off", "ply", "obj", "stl", "xyz"}


@pytest.mark.parametrize("name", FILES)
def test_cli_survives(gisym_bin, tmp_path, name):
    res = run_gisym(["detect", CORPUS / name, "-o", tmp_path / "out", "--quiet"], timeout=60)
    assert res.returncode in (0, 3), "exit %d on %s: %s" % (res.returncode, name, res.stderr[-2000:])
    if res.returncode == 3:
        lines = res.stderr.splitlines()
        assert len(lines) == 1 and lines[0].startswith("gisym: error: ") and name in lines[0], res.stderr[-2000:]
        assert not (tmp_path / "out").exists()
