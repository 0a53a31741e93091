"""Write ``quickhull_reference.npz``: point sets and their hulls by :func:`quickhull`.

Run from the repository root::

    python tests/data/make_quickhull_reference.py

``tests/test_grasp_quickhull_reference.py`` rebuilds each hull and compares
every array with the stored one bit for bit, so a change to the compiled
kernels that alters a facet, its order or the last bit of a float fails it.
The point sets are stored too, so the test does not depend on the code that
made them: cubes and cross-polytopes in 2-6 dimensions, a grid with coplanar
and interior points, Gaussian clouds in 3-6 dimensions, the centred wrench
sets of 2, 3, 4, 6 and 9 frictional contacts on a sphere and of two opposite patches of 6 contacts
with nearly parallel normals, and a flat set the build refuses. Rerun it only
when the hulls are meant to change.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np

from workbench.grasp import ContactModel, primitive_wrenches
from workbench.grasp.quickhull import quickhull

FIELDS = ("simplices", "neighbors", "normals", "offsets", "vertices", "volume")
"""The :class:`~workbench.grasp.quickhull.Triangulation` fields stored per case."""


def point_sets() -> dict[str, np.ndarray]:
    """The named point sets of the reference."""
    sets = {}
    for d in range(2, 7):
        sets[f"cube{d}"] = np.array(list(itertools.product([-1.0, 1.0], repeat=d)))
        sets[f"cross{d}"] = np.vstack([np.eye(d), -np.eye(d)])
    sets["grid4"] = np.array(list(itertools.product([-1.0, 0.0, 1.0], repeat=4)))
    rng = np.random.default_rng(20)
    for d, n in ((3, 40), (4, 60), (5, 80), (6, 100)):
        sets[f"gauss{d}"] = rng.normal(size=(n, d))
    for contacts in (2, 3, 4, 6, 9):
        p = rng.normal(size=(contacts, 3))
        p /= np.linalg.norm(p, axis=1, keepdims=True)
        sets[f"wrenches{contacts}"] = _centred(
            primitive_wrenches(0.04 * p, -p, ContactModel(0.4), center_of_mass=np.zeros(3))
        )
    patch = np.column_stack([rng.uniform(-0.3, 0.3, size=(6, 2)), np.ones(6)])
    patch /= np.linalg.norm(patch, axis=1, keepdims=True)
    sets["patch"] = _centred(
        np.vstack(
            [
                primitive_wrenches(
                    0.03 * patch, -patch, ContactModel(0.5), center_of_mass=np.zeros(3)
                ),
                primitive_wrenches(
                    -0.03 * patch, patch, ContactModel(0.5), center_of_mass=np.zeros(3)
                ),
            ]
        )
    )
    sets["flat"] = np.column_stack([sets["cube3"], np.zeros(8)])
    return sets


def _centred(w: np.ndarray) -> np.ndarray:
    w = np.unique(w, axis=0)
    return w - w.mean(axis=0)


def main() -> None:
    arrays = {}
    for name, points in point_sets().items():
        arrays[f"{name}/points"] = points
        built = quickhull(points)
        arrays[f"{name}/refused"] = np.array(built is None)
        if built is not None:
            for field in FIELDS:
                arrays[f"{name}/{field}"] = np.asarray(getattr(built, field))
    np.savez_compressed(Path(__file__).with_name("quickhull_reference.npz"), **arrays)


if __name__ == "__main__":
    main()
