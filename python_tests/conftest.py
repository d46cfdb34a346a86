import os
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import gisym_io  # noqa: E402

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")


@pytest.fixture(scope="session")
def gisym_bin():
    path = gisym_io.gisym_bin()
    if not (path.is_file() and os.access(path, os.X_OK)):
        pytest.fail(
            "gisym binary not found at %s: build it first with scripts/setup "
            "(or point $GISYM_BIN at it)" % path,
            pytrace=False,
        )
    return path


@pytest.fixture(scope="session")
def data_dir():
    d = gisym_io.data_dir()
    if not (d / "INDEX.tsv").is_file():
        pytest.skip("shared test data not found at %s (set $GISYM_DATA)" % d)
    return d
