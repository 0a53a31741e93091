"""Motion capture: one module per format, read and written.

- :mod:`~workbench.io.mocap.motive`: ``motive-csv``, OptiTrack Motive CSV
  exports (format 1.2x), :func:`read_motive_csv` and :func:`write_motive_csv`;
- :mod:`~workbench.io.mocap.c3d`: ``c3d``, C3D marker files through the ``c3d``
  package, :func:`read_c3d` and :func:`write_c3d`.

Both produce the columns of :mod:`workbench.data.pose_columns` (rigid bodies
``<body>.qx .. .qw .x_m .y_m .z_m``, markers ``<marker>.x_m .y_m .z_m``, NaN
where occluded). What a take says about a grasp, the pose of one body in the
frame of another and the thumb placement on the object, is computed by
:mod:`workbench.geometry.body_frames`.
"""

from workbench.io.mocap.c3d import read_c3d, write_c3d
from workbench.io.mocap.motive import read_motive_csv, write_motive_csv

__all__ = ["read_c3d", "read_motive_csv", "write_c3d", "write_motive_csv"]
