"""The compiled Quickhull gives, bit for bit, the hulls stored in ``tests/data``.

``tests/data/make_quickhull_reference.py`` wrote them; a change to the kernels
that moves a facet, reorders the simplices or alters the last bit of a normal,
an offset or the volume fails here.
"""

from pathlib import Path

import numpy as np
import pytest

from workbench.grasp.quickhull import quickhull

REFERENCE = np.load(Path(__file__).parent / "data" / "quickhull_reference.npz")
CASES = sorted({key.split("/")[0] for key in REFERENCE.files})
FIELDS = ("simplices", "neighbors", "normals", "offsets", "vertices", "volume")


@pytest.mark.parametrize("case", CASES)
def test_hull_is_bitwise_the_stored_one(case):
    built = quickhull(REFERENCE[f"{case}/points"])
    assert (built is None) == bool(REFERENCE[f"{case}/refused"])
    if built is None:
        return
    for field in FIELDS:
        ours, stored = np.asarray(getattr(built, field)), REFERENCE[f"{case}/{field}"]
        assert ours.dtype == stored.dtype and ours.shape == stored.shape, field
        assert ours.tobytes() == stored.tobytes(), field


def test_a_build_that_outgrows_its_hash_table_starts_again_and_ends_alike(monkeypatch):
    """A table of one row: the build stops at the first step that needs more and starts again."""
    import workbench.grasp.quickhull as quickhull_module

    points = REFERENCE["wrenches4/points"]
    monkeypatch.setattr(quickhull_module, "_table_rows", lambda capacity: 1)
    built = quickhull(points)
    for field in FIELDS:
        assert (
            np.asarray(getattr(built, field)).tobytes() == REFERENCE[f"wrenches4/{field}"].tobytes()
        )
