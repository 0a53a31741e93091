"""Region and punctual quality of tactile frames (paper 004 Sec. V)."""

from __future__ import annotations

import numpy as np
import pytest
from test_tactile_contacts import LAYOUT, SIDE_4, patches

from workbench.geometry.iobject import CENTER_OF_MASS_M, shell_point
from workbench.grasp import ContactModel, quality_measures
from workbench.tactile import TactileQuality, region_contacts

CONTACT = ContactModel(0.4, torque_scale=1.0)
OPTIONS = dict(center_of_mass=CENTER_OF_MASS_M)


def _quality(n_contacts: int) -> TactileQuality:
    return TactileQuality(LAYOUT, n_contacts, shell_point, CONTACT, CENTER_OF_MASS_M)


def test_two_punctual_contacts_give_zero_q1_while_their_regions_do_not():
    opposed = patches(np.array([[0.05, 0.06], [0.15, 0.06]]), radius=0.011)
    row, contacts = _quality(2).frame(opposed)
    assert contacts.n_contacts == 2
    assert (
        row["q1_punctual"] == 0.0
        and row["q2_punctual"] == 0.0
        and not row["force_closure_punctual"]
    )
    assert row["q1_region"] > 0 and row["force_closure_region"]


def test_region_q1_is_invariant_to_relabelling_tactels():
    pressure = patches(SIDE_4, radius=0.011)
    points, normals = region_contacts(pressure, LAYOUT)
    reference = quality_measures(points, normals, CONTACT, **OPTIONS)
    for seed in range(3):
        order = np.random.default_rng(seed).permutation(len(points))
        shuffled = quality_measures(points[order], normals[order], CONTACT, **OPTIONS)
        assert shuffled.q1 == pytest.approx(reference.q1, rel=1e-12)
        assert shuffled.q2 == pytest.approx(reference.q2, rel=1e-9)


def test_the_region_dominates_its_punctual_approximation():
    row, _ = _quality(4).frame(patches(SIDE_4, radius=0.011))
    assert 0 < row["q1_punctual"] <= row["q1_region"]
    assert 0 < row["q2_punctual"] <= row["q2_region"]
    assert row["n_active"] > row["n_contacts"] == 4


def test_hold_quality_picks_frames_spread_over_the_hold():
    frame = patches(SIDE_4, radius=0.011)
    envelope = np.concatenate([np.linspace(0, 1, 20), np.ones(40), np.linspace(1, 0, 20)])
    pressure = envelope[:, None] * frame[None, :]
    time_s = np.arange(len(envelope)) / 300
    result = _quality(4).hold(pressure, time_s, n_frames=5)
    assert len(result.table) == len(result.contacts) == 5
    assert (
        result.table.frame.min() >= 16 and result.table.frame.max() <= 63
    )  # inside the >= 80 % run
    assert np.allclose(
        result.table.q1_region, result.table.q1_region.iloc[0]
    )  # scaled frames: same region
    empty = _quality(4).hold(np.zeros((10, LAYOUT.n_tactels)), time_s[:10])
    assert empty.table.empty and empty.contacts == []


def test_the_q1_only_path_gives_the_same_q1():
    pressure = patches(SIDE_4, radius=0.011)
    full, _ = _quality(4).frame(pressure)
    fast, _ = _quality(4).frame(pressure, q1_only=True)
    for key in ("q1_region", "q1_punctual"):
        assert fast[key] == pytest.approx(full[key], rel=1e-9, abs=1e-15)
    assert fast["force_closure_region"] == full["force_closure_region"]
    assert np.isnan(fast["q2_region"]) and np.isnan(fast["q5"])
