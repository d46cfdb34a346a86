"""The symmetry group: generated shapes whose every element's map is known (group_shapes.py).

* The generators: every element is an exact isometry of the mesh (edge lengths kept to 1e-9),
  the group has the order its name says, the maps are permutations and compose as the group does.
* gisym detect --max-symmetries 64 on a star (C3v), a pinwheel (C5, rotations only) and the egg of
  shapes.py (C2v): every element is found (some map's median
  geodesic error against its exact map at most 0.05 sqrt(area); the found ones measure 0.00-0.01
  here, so the margin is five times the error), no map matches no element, and report.json's
  group section has the group's order and name, and its products compose as the exact maps do.
"""

import json

import gisym
import numpy as np
import pytest

import group_shapes
import shapes
from evaluate import match_elements
from gisym_io import run_gisym
from meshfiles import read_symmetry_file, write_off


@pytest.mark.parametrize("name", list(group_shapes.GROUP_SHAPES))
def test_generated_groups_are_exact(name):
    sh, group, order = group_shapes.group_shape(name)
    assert len(sh.symmetries) == order - 1
    E = np.sort(np.concatenate([sh.F[:, [0, 1]], sh.F[:, [1, 2]], sh.F[:, [2, 0]]]), axis=1)
    length = np.linalg.norm(sh.V[E[:, 0]] - sh.V[E[:, 1]], axis=1)
    maps = list(sh.symmetries.values())
    for T in maps:
        assert sorted(T) == list(range(len(sh.V)))
        moved = np.linalg.norm(sh.V[T[E[:, 0]]] - sh.V[T[E[:, 1]]], axis=1)
        assert np.abs(moved - length).max() < 1e-9
    # closed: each product is the identity or an element
    identity = np.arange(len(sh.V))
    for A in maps[:6]:
        for B in maps[:6]:
            P = shapes.compose(A, B)
            assert np.array_equal(P, identity) or any(np.array_equal(P, T) for T in maps)


CASES = [
    # (shape, its group's name, order)
    ("star3", "C3v", 6),
    ("pinwheel5", "C5", 5),
    ("two_symmetries", "C2v", 4),
]
# Not here: shapes.py's bent body, whose one mirror is found with two near-symmetries that pass
# every gate (benchmarks/groups.md), as they did before the group search.


def make_case(name):
    if name in group_shapes.GROUP_SHAPES:
        sh, _, _ = group_shapes.group_shape(name)
    else:
        sh = shapes.make(name)
    return sh


@pytest.mark.parametrize("name,group,order", CASES)
def test_every_element_found(tmp_path, name, group, order):
    sh = make_case(name)
    assert len(sh.symmetries) == order - 1
    mesh = tmp_path / (name + ".off")
    write_off(mesh, sh.V, sh.F)
    out = tmp_path / "out"
    res = run_gisym(["detect", mesh, "-o", out, "--quiet", "--max-symmetries", "64"], timeout=600)
    assert res.returncode == 0, res.stderr
    report = json.loads((out / "report.json").read_text())
    maps = [np.asarray(read_symmetry_file(out / s["file"])[1]) for s in report["symmetries"]]
    matched = match_elements(sh.V, sh.F, maps, sh.symmetries)
    names = [m for m, _ in matched]
    assert None not in names, "maps that are no element: %s" % matched
    assert sorted(names) == sorted(sh.symmetries), "elements found: %s" % matched
    g = report["group"]
    assert g["searched"] and g["closed"]
    assert (g["order"], g["name"]) == (order, group)
    # The table composes as the exact maps do.
    exact = [sh.symmetries[m] for m in names]
    identity = np.arange(len(sh.V))
    for i, row in enumerate(g["products"]):
        for j, k in enumerate(row):
            P = shapes.compose(exact[i], exact[j])
            assert np.array_equal(P, identity if k == -1 else exact[k]), (i, j, k)
    for e, T in zip(g["elements"], exact):
        assert (e["type"], e["order"]) == kind_of(sh.F, T), e


def kind_of(F, T):
    """(type, order) of an exact vertex map of a closed oriented mesh: 'rotation' when it keeps
    the triangles' orientation, else 'reflection' (order 2) or 'rotoreflection'."""
    identity = np.arange(len(T))
    order, P = 1, np.asarray(T)
    while not np.array_equal(P, identity):
        P, order = np.asarray(T)[P], order + 1
    oriented = {tuple(f) for f in F} | {(f[1], f[2], f[0]) for f in F} | {(f[2], f[0], f[1]) for f in F}
    keeps = tuple(np.asarray(T)[F[0]]) in oriented
    return ("rotation" if keeps else "reflection" if order == 2 else "rotoreflection"), order


def test_python_result_has_the_group():
    sh, group, order = group_shapes.group_shape("star3")
    result = gisym.detect((sh.V, sh.F), max_symmetries=2)
    assert len(result.symmetries) == 2
    assert (result.group["name"], result.group["order"]) == (group, order)
    assert [e["file"] for e in result.group["elements"]][2:] == [None] * (order - 3)
