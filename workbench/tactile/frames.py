"""The pressure frames of a tactile recording, in a layout's tactel order."""

from __future__ import annotations

import numpy as np

from workbench.data import Recording
from workbench.data.layout import TactileLayout


def pressure_frames(recording: Recording, layout: TactileLayout) -> tuple[np.ndarray, np.ndarray]:
    """Pressures of every frame and the frame times.

    Parameters
    ----------
    recording : Recording
        A tactile recording with one column per tactel of ``layout``.
    layout : TactileLayout
        The layout whose tactel order the columns take.

    Returns
    -------
    pressure : numpy.ndarray, shape (T, n_tactels)
        As recorded (kPa for the iObject).
    time_s : numpy.ndarray, shape (T,)
    """
    return recording.samples[layout.tactels].to_numpy(), recording.time_s
