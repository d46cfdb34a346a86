"""The library is usable from another C++ project: cmake --install exports gisym::gisym, and a
consumer that find_package(gisym)s it builds, links and runs every stage without the CLI."""
import os
import subprocess

import pytest

from shapes import make
from meshfiles import write_off

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.join(ROOT, "build")


def run(cmd, **kw):
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert p.returncode == 0, "%s failed:\n%s\n%s" % (" ".join(cmd), p.stdout[-3000:], p.stderr[-3000:])
    return p


@pytest.mark.slow
def test_find_package_consumer(tmp_path):
    if not os.path.exists(os.path.join(BUILD, "CMakeCache.txt")):
        pytest.fail("build/ is not configured: run scripts/setup")
    prefix = tmp_path / "prefix"
    run(["cmake", "--install", BUILD, "--prefix", str(prefix)])
    assert (prefix / "lib" / "cmake" / "gisym" / "gisymConfig.cmake").exists() or any(
        prefix.glob("lib*/cmake/gisym/gisymConfig.cmake"))
    consumer = tmp_path / "consumer"
    run(["cmake", "-S", os.path.join(ROOT, "tests", "consumer"), "-B", str(consumer),
         "-DCMAKE_PREFIX_PATH=" + str(prefix), "-DCMAKE_BUILD_TYPE=Release"])
    run(["cmake", "--build", str(consumer)])
    shape = make("two_symmetries")
    mesh = tmp_path / "shape.off"
    write_off(str(mesh), shape.V, shape.F)
    out = run([str(consumer / "consumer"), str(mesh)]).stdout.split()
    assert len(out) == 2, out
    signs, n = out
    assert set(signs) <= {"+", "-"} and "-" in signs, "the consumer found no non-identity symmetry: %s" % signs
    assert int(n) == len(shape.V)
