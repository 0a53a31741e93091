"""Haptic and force/torque logs: the wrench on a hand-held tool over time.

A haptic recording is what Lin & Sun measure to build a task wrench space
(ISRR 2013, Sec. 2.2, Eq. 6): a user manipulates a tool through a PHANTOM Omni
in a CHAI3D scene (100 Hz) and the contact wrench on the tool is logged. The
same columns hold a force/torque sensor mounted on a real tool.

Recording columns (SI): ``time_s``; the tool pose where the log has one,
``tool.x_m``, ``tool.y_m``, ``tool.z_m`` (m) and ``tool.qx``, ``tool.qy``,
``tool.qz``, ``tool.qw`` (scalar-last unit quaternion, tool to world);
the wrench ``fx_n``, ``fy_n``, ``fz_n`` (N), ``tx_nm``, ``ty_nm``, ``tz_nm``
(N·m); and ``contact`` (0 or 1, unit ``"1"``) where the log has a contact flag.
No gaps are allowed. ``extra`` holds:

- ``wrench_frame``: ``"world"`` or ``"tool"``, the axes the wrench is expressed in;
- ``wrench_point_m``: the point of the tool the torques are taken about, in tool
  coordinates (m): the tool origin ``0 0 0``, its centre of mass, a sensor's
  origin, whichever the log used;
- ``tool``: ``{"name", "mass_kg", "com_m"}``, the tool's geometry name, mass and
  centre of mass in tool coordinates (``None`` where unknown), needed for the
  gravity compensation of Lin & Sun (Sec. 2.2).

One module per format: :mod:`~workbench.io.haptic.phantom` (``haptic-csv``, the
workbench's PHANTOM / CHAI3D-style log, read and written),
:mod:`~workbench.io.haptic.ft` (``ft-csv``, ATI-style force/torque sensor logs)
and :mod:`~workbench.io.haptic.columns` (``haptic-columns``, any delimited log
described by a column map); :mod:`~workbench.io.haptic.wrench_log` holds the
columns and checks they share.

Checks beyond the data model: every tool quaternion of unit norm (within
1e-3), ``contact`` only 0 or 1, a tool mass that is not negative.

References
----------
Lin, Y. and Sun, Y. (2013). Task-oriented grasp planning based on disturbance
distribution. ISRR 2013, Sec. 2.2.
"""

from workbench.io.haptic.columns import read_haptic_columns
from workbench.io.haptic.ft import read_ft_csv
from workbench.io.haptic.phantom import read_haptic_csv, write_haptic_csv

__all__ = ["read_ft_csv", "read_haptic_columns", "read_haptic_csv", "write_haptic_csv"]
