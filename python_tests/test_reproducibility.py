"""The same maps on every CPU: the default build is compiled for one instruction set
(x86-64-v3) on every machine, so every CPU that runs it must write the same bytes. The digests of
the outputs (maps, report.json less its timings and machine facts, exit status) were recorded by
`scripts/cross_target --record-reference` on one machine (reference_digests.json names it); this
test recomputes them here, with this machine's default thread count. A difference is a map that
depends on the CPU: `scripts/cross_target` compares builds for several targets on one machine.
A build for another instruction set (-DGISYM_ARCH=native or x86-64-v2) is skipped: its maps may
differ (README, Reproducibility)."""
import json

import pytest

from gisym_io import REPO, output_digests, run_gisym

REFERENCE = REPO / "python_tests" / "reference_digests.json"


def reference():
    return json.loads(REFERENCE.read_text())


def built_for(gisym_bin):
    res = run_gisym(["--version"], binary=gisym_bin)
    assert res.returncode == 0, res.stderr
    return res.stdout.split("compiled for ", 1)[-1].rstrip(")\n")


def reference_runs(kind):
    return [k for k, run in sorted(reference()["runs"].items()) if run["kind"] == kind]


def check_run(gisym_bin, tmp_path, key, base):
    ref = reference()
    arch = built_for(gisym_bin)
    if arch != ref["instruction_set"]:
        pytest.skip("this build is compiled for %s; the digests are of %s builds" % (arch, ref["instruction_set"]))
    run = ref["runs"][key]
    out = tmp_path / "out"
    # The mesh named relative to its folder, as recorded: its path is in the outputs.
    res = run_gisym(["detect", run["mesh"], "-o", out, "--quiet"] + run["options"], cwd=base, binary=gisym_bin, timeout=600)
    got = output_digests(out, res.returncode, res.stderr)
    differing = sorted(n for n in set(got) | set(run["digests"]) if got.get(n) != run["digests"].get(n))
    assert not differing, "%s: %s differ from the reference (%s): the answer depends on the CPU" % (
        key, ", ".join(differing), ref["recorded_on"])


@pytest.mark.parametrize("key", reference_runs("example"))
def test_examples_match_the_reference(gisym_bin, tmp_path, key):
    check_run(gisym_bin, tmp_path, key, REPO)


@pytest.mark.data
@pytest.mark.parametrize("key", reference_runs("data"))
def test_real_meshes_match_the_reference(gisym_bin, data_dir, tmp_path, key):
    mesh = data_dir / reference()["runs"][key]["mesh"]
    if not mesh.is_file():
        pytest.skip("%s not found" % mesh)
    check_run(gisym_bin, tmp_path, key, data_dir)
