"""A planned grasp: what a planner hands on to execution and robustness studies.

:class:`PlannedGrasp` holds the wrist pose in the object frame, the spread,
every finger's motor value, the grasp type and the thumb placement, built
from a row of a thumb-constrained search; :meth:`PlannedGrasp.dynamic` turns
it into the descriptors of a dynamic simulation (paper 002 Sec. 4).

References
----------
.. [1] Paper 003, Sec. 4 and 5.4; paper 002, Sec. 4 (grasp descriptors).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd

from workbench.geometry import pose_matrix
from workbench.sim.grasp_types import GraspType, grasp_type
from workbench.sim.hand_spec import HandSpec
from workbench.sim.uncertainty import DynamicGrasp

__all__ = ["PlannedGrasp"]


@dataclass(frozen=True)
class PlannedGrasp:
    """A grasp chosen by a planner.

    Parameters
    ----------
    wrist
        ``(4, 4)`` wrist pose in the object frame.
    spread
        Spread angle, rad.
    thetas
        Planned motor value of every finger, rad.
    gtype
        The robot grasp type (thumb, closing fingers, palm rule).
    thumb_point
        ``(3,)`` thumb placement on the object, m.
    """

    wrist: np.ndarray
    spread: float
    thetas: Mapping[str, float]
    gtype: GraspType
    thumb_point: np.ndarray

    @classmethod
    def from_record(
        cls, record: pd.Series | dict, gtype: str | GraspType, hand: HandSpec
    ) -> PlannedGrasp:
        """From a thumb-constrained search row (pose, ``spread_deg``, ``theta_<finger>_deg``, ``px_m ...``)."""
        wrist = pose_matrix(
            [record[k] for k in ("x_m", "y_m", "z_m")],
            [record[k] for k in ("qx", "qy", "qz", "qw")],
        )
        thetas = {f: float(np.radians(record[f"theta_{f}_deg"])) for f in hand.finger_names}
        return cls(
            wrist,
            float(np.radians(record["spread_deg"])),
            thetas,
            grasp_type(gtype),
            np.array([record[k] for k in ("px_m", "py_m", "pz_m")], dtype=float),
        )

    def preshape(self, hand: HandSpec, open_margin: float) -> dict[str, float]:
        """Motor values before closing: the thumb as planned, the others ``open_margin`` more open."""
        thumb = self.gtype.thumb_finger(hand)
        lo = hand.theta_limits[0]
        return {f: t if f == thumb else max(lo, t - open_margin) for f, t in self.thetas.items()}

    def dynamic(self, hand: HandSpec, open_margin: float = np.radians(20.0)) -> DynamicGrasp:
        """The same grasp as a :class:`~workbench.sim.uncertainty.DynamicGrasp` (preshaped, its fingers closing)."""
        thumb = self.gtype.thumb_finger(hand)
        return DynamicGrasp(
            self.wrist,
            self.spread,
            self.preshape(hand, open_margin),
            (thumb, *self.gtype.closing_fingers(hand)),
        )
