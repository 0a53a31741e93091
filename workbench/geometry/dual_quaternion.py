"""Planar rigid motions as 4-value dual quaternions, and a distribution of pose errors.

A rotation by ``phi`` about z followed by a translation ``(t1, t2)`` in the
xy-plane is the unit dual quaternion (paper 002, Sec. 3.2)::

    d_t d_r = (cos(phi/2) + sin(phi/2) k) + eps/2 [(c t1 + s t2) i + (-s t1 + c t2) j]

with ``c, s = cos(phi/2), sin(phi/2)``. Only four of its eight components can be
non-zero, so a planar motion is stored as::

    d = [d1, d2, d3, d4] = [c, s, (c t1 + s t2)/2, (-s t1 + c t2)/2]

and recovered as ``phi = 2 atan2(d2, d1)`` (``atan2(d2, d1)`` as printed in the paper is the
half angle), ``t1 = 2 (d1 d3 - d2 d4)``, ``t2 = 2 (d2 d3 + d1 d4)``. As 3-D dual quaternions these are
``real = (0, 0, d2, d1)`` and ``dual = (d3, d4, 0, 0)`` in scalar-last order,
which is how :class:`scipy.spatial.transform.RigidTransform` stores them, and
products are computed there.

``d`` and ``-d`` are the same motion; functions here return the representative
with ``d1 > 0``, or ``d1 = 0, d2 > 0`` (``phi = pi``), so ``phi`` is in
``(-pi, pi]``.

Pose errors follow the distribution of paper 002, Eq. 4 (after Gilitschenski et
al.): a density ``f(x) ∝ exp(x^T C x)`` on ``x = d in S^1 x R^2``. Writing
``C = [[C1, C12], [C12^T, C3]]`` in 2 x 2 blocks with ``C3`` negative definite,
the dual part given the real part ``r = (d1, d2)`` is Gaussian with covariance
``Sigma = -(2 C3)^-1`` and mean ``M r``, ``M = -C3^-1 C12^T``, and ``r`` is
Bingham distributed with matrix ``A = C1 - C12 C3^-1 C12^T``; on the circle
this makes ``phi`` von Mises distributed. :class:`PlanarPoseDistribution`
samples it exactly from that factorisation.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import RigidTransform, Rotation

__all__ = [
    "PlanarPoseDistribution",
    "dq_apply",
    "dq_compose",
    "dq_from_planar",
    "dq_identity",
    "dq_inverse",
    "dq_to_planar",
    "dq_to_pose3d",
]


def _as_dq(dq: np.ndarray) -> np.ndarray:
    array = np.asarray(dq, dtype=float)
    if array.ndim == 0 or array.shape[-1] != 4:
        raise ValueError(f"planar dual quaternions must have shape (..., 4), got {array.shape}")
    return array


def _canonical(dq: np.ndarray) -> np.ndarray:
    """Normalise the real part and pick the sign with d1 > 0 (or d1 = 0, d2 > 0)."""
    norm = np.linalg.norm(dq[..., :2], axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        unit = dq / norm
    flip = (unit[..., 0] < 0) | ((unit[..., 0] == 0) & (unit[..., 1] < 0))
    return np.where(flip[..., None], -unit, unit)


def _to_rigid(dq: np.ndarray) -> RigidTransform:
    flat = dq.reshape(-1, 4)
    zeros = np.zeros(len(flat))
    eight = np.column_stack(
        [zeros, zeros, flat[:, 1], flat[:, 0], flat[:, 2], flat[:, 3], zeros, zeros]
    )
    return RigidTransform.from_dual_quat(eight)


def _from_rigid(transform: RigidTransform, shape: tuple[int, ...]) -> np.ndarray:
    eight = np.atleast_2d(transform.as_dual_quat())
    return _canonical(eight[:, [3, 2, 4, 5]].reshape(shape + (4,)))


def dq_identity(shape: tuple[int, ...] = ()) -> np.ndarray:
    """The identity motion ``[1, 0, 0, 0]``, repeated to ``shape + (4,)``."""
    return np.broadcast_to(np.array([1.0, 0.0, 0.0, 0.0]), tuple(shape) + (4,)).copy()


def dq_from_planar(
    x: np.ndarray | float, y: np.ndarray | float, phi: np.ndarray | float
) -> np.ndarray:
    """Planar motion ``p -> R(phi) p + (x, y)`` as a 4-value dual quaternion.

    Parameters
    ----------
    x, y
        Translation, m (applied after the rotation).
    phi
        Rotation angle about z, rad. The three arguments broadcast.

    Returns
    -------
    numpy.ndarray
        ``broadcast(x, y, phi).shape + (4,)``, canonical sign.

    References
    ----------
    Paper 002, Sec. 3.2 (the product ``d_t d_r`` and its four values).
    """
    x, y, phi = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (x, y, phi)))
    c, s = np.cos(phi / 2), np.sin(phi / 2)
    return _canonical(np.stack([c, s, (c * x + s * y) / 2, (-s * x + c * y) / 2], axis=-1))


def dq_to_planar(dq: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Recover ``(x, y, phi)`` from 4-value dual quaternions.

    Parameters
    ----------
    dq
        ``(..., 4)``; the real part ``(d1, d2)`` need not be normalised (it is
        normalised first, scaling the dual part with it).

    Returns
    -------
    x, y, phi : numpy.ndarray
        Each of shape ``dq.shape[:-1]``; ``phi`` in ``(-pi, pi]``. NaN where
        the real part is zero.

    References
    ----------
    Paper 002, Sec. 3.2: ``t1 = 2 (d1 d3 - d2 d4)``, ``t2 = 2 (d2 d3 + d1 d4)``.
    """
    d1, d2, d3, d4 = np.moveaxis(_canonical(_as_dq(dq)), -1, 0)
    return 2 * (d1 * d3 - d2 * d4), 2 * (d2 * d3 + d1 * d4), 2 * np.arctan2(d2, d1)


def dq_compose(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """Dual-quaternion product ``first * second``: apply ``second``, then ``first``.

    This equals the SE(2) product of homogeneous matrices ``T_first @ T_second``.

    Parameters
    ----------
    first, second
        ``(..., 4)`` planar dual quaternions; leading shapes broadcast.

    Returns
    -------
    numpy.ndarray
        ``(..., 4)``, canonical sign.
    """
    first, second = np.broadcast_arrays(_as_dq(first), _as_dq(second))
    shape = first.shape[:-1]
    return _from_rigid(_to_rigid(first) * _to_rigid(second), shape)


def dq_inverse(dq: np.ndarray) -> np.ndarray:
    """Inverse motion, ``dq_compose(dq, dq_inverse(dq)) = identity``; shape ``(..., 4)``."""
    dq = _as_dq(dq)
    return _from_rigid(_to_rigid(dq).inv(), dq.shape[:-1])


def dq_apply(dq: np.ndarray, points_xy: np.ndarray) -> np.ndarray:
    """Apply planar motions to 2-D points.

    Parameters
    ----------
    dq
        ``(..., 4)`` motions.
    points_xy
        ``(..., 2)`` points, m; leading shapes broadcast against ``dq``.

    Returns
    -------
    numpy.ndarray
        ``(..., 2)`` moved points, ``R(phi) p + t``.
    """
    points = np.asarray(points_xy, dtype=float)
    if points.ndim == 0 or points.shape[-1] != 2:
        raise ValueError(f"points_xy must have shape (..., 2), got {points.shape}")
    x, y, phi = dq_to_planar(dq)
    c, s = np.cos(phi), np.sin(phi)
    return np.stack(
        [c * points[..., 0] - s * points[..., 1] + x, s * points[..., 0] + c * points[..., 1] + y],
        -1,
    )


def dq_to_pose3d(dq: np.ndarray, z: np.ndarray | float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Planar motions as 3-D poses on the plane at height ``z``.

    Parameters
    ----------
    dq
        ``(..., 4)`` planar dual quaternions.
    z
        Height of the plane, m; broadcast against ``dq.shape[:-1]``.

    Returns
    -------
    position : numpy.ndarray
        ``(..., 3)``: ``(x, y, z)``, m.
    quaternion : numpy.ndarray
        ``(..., 4)`` scalar-last rotation about z by ``phi``.
    """
    x, y, phi = dq_to_planar(dq)
    z = np.broadcast_to(np.asarray(z, dtype=float), x.shape)
    quaternion = Rotation.from_rotvec(
        np.stack([np.zeros_like(phi), np.zeros_like(phi), phi], -1).reshape(-1, 3)
    )
    return np.stack([x, y, z], -1), quaternion.as_quat().reshape(x.shape + (4,))


@dataclass(frozen=True, eq=False)
class PlanarPoseDistribution:
    """Distribution of planar poses ``f(d) ∝ exp(d^T C d)`` on ``S^1 x R^2`` (paper 002, Eq. 4).

    Stored in the factorised form of the module docstring: the rotation angle
    ``phi`` is von Mises with mean ``mean_phi`` and concentration ``kappa``
    (``inf``: exactly ``mean_phi``), and the dual part ``(d3, d4)`` given the
    real part ``r = (cos(phi/2), sin(phi/2))`` is Gaussian with mean
    ``gain @ r`` and covariance ``dual_cov`` (all zeros: exactly the mean).

    Parameters
    ----------
    mean_phi
        Mode of the rotation angle, rad.
    kappa
        Von Mises concentration of ``phi``, ``>= 0`` (0: uniform angle).
    gain
        ``(2, 2)`` matrix ``M`` of the conditional mean of ``(d3, d4)``.
    dual_cov
        ``(2, 2)`` symmetric positive semi-definite covariance of ``(d3, d4)``.

    References
    ----------
    Paper 002, Sec. 3.2, Eq. 4-5; Gilitschenski, Kurz, Julier and Hanebeck,
    *A new probability distribution for simultaneous representation of
    uncertain position and orientation*, FUSION 2014.
    """

    mean_phi: float = 0.0
    kappa: float = np.inf
    gain: np.ndarray = field(default_factory=lambda: np.zeros((2, 2)))
    dual_cov: np.ndarray = field(default_factory=lambda: np.zeros((2, 2)))

    def __post_init__(self) -> None:
        if not np.isfinite(self.mean_phi):
            raise ValueError(f"mean_phi must be finite, got {self.mean_phi!r}")
        if np.isnan(self.kappa) or self.kappa < 0:
            raise ValueError(f"kappa must be >= 0, got {self.kappa!r}")
        gain = np.asarray(self.gain, dtype=float)
        cov = np.asarray(self.dual_cov, dtype=float)
        if gain.shape != (2, 2) or not np.all(np.isfinite(gain)):
            raise ValueError(f"gain must be a finite 2 x 2 matrix, got {self.gain!r}")
        if cov.shape != (2, 2) or not np.all(np.isfinite(cov)) or not np.allclose(cov, cov.T):
            raise ValueError(f"dual_cov must be a symmetric 2 x 2 matrix, got {self.dual_cov!r}")
        if np.linalg.eigvalsh(cov).min() < -1e-15 * max(1.0, np.abs(cov).max()):
            raise ValueError("dual_cov must be positive semi-definite")
        for name, value in (("gain", gain), ("dual_cov", cov)):
            value = value.copy()
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        object.__setattr__(self, "mean_phi", float(np.angle(np.exp(1j * self.mean_phi))))
        object.__setattr__(self, "kappa", float(self.kappa))

    @classmethod
    def from_parameter_matrix(cls, C: np.ndarray) -> PlanarPoseDistribution:
        """Distribution with density ``∝ exp(d^T C d)`` (Eq. 4).

        Parameters
        ----------
        C
            ``(4, 4)`` symmetric matrix whose lower-right 2 x 2 block is
            negative definite.

        Returns
        -------
        PlanarPoseDistribution
        """
        C = np.asarray(C, dtype=float)
        if C.shape != (4, 4) or not np.all(np.isfinite(C)) or not np.allclose(C, C.T):
            raise ValueError("C must be a finite symmetric 4 x 4 matrix")
        c1, c12, c3 = C[:2, :2], C[:2, 2:], C[2:, 2:]
        if np.linalg.eigvalsh(c3).max() >= 0:
            raise ValueError("the lower-right 2 x 2 block of C must be negative definite")
        c3_inv = np.linalg.inv(c3)
        bingham = c1 - c12 @ c3_inv @ c12.T
        # r^T A r = const + kappa cos(phi - mean_phi) for r = (cos(phi/2), sin(phi/2)).
        half_difference = (bingham[0, 0] - bingham[1, 1]) / 2
        return cls(
            mean_phi=float(np.arctan2(bingham[0, 1], half_difference)),
            kappa=float(np.hypot(half_difference, bingham[0, 1])),
            gain=-c3_inv @ c12.T,
            dual_cov=-0.5 * c3_inv,
        )

    @classmethod
    def from_std(cls, sigma_x: float, sigma_y: float, sigma_phi: float) -> PlanarPoseDistribution:
        """Zero-mean pose errors with standard deviations in ``x``, ``y`` and ``phi``.

        Sets ``kappa = 1 / sigma_phi^2`` (von Mises, close to a Gaussian of
        standard deviation ``sigma_phi`` for small angles), ``gain = 0`` and
        ``dual_cov = diag(sigma_x^2, sigma_y^2) / 4``. The translation is then
        ``t = 2 R(phi/2) (d3, d4)``: exactly Gaussian with covariance
        ``sigma^2 I`` when ``sigma_x = sigma_y = sigma``, and rotated by
        ``phi/2`` otherwise. Zero standard deviations give exact zeros.

        Parameters
        ----------
        sigma_x, sigma_y
            Translation standard deviations, m, ``>= 0``.
        sigma_phi
            Rotation standard deviation, rad, ``>= 0``.

        Returns
        -------
        PlanarPoseDistribution
        """
        sigmas = np.array([sigma_x, sigma_y, sigma_phi], dtype=float)
        if not np.all(np.isfinite(sigmas)) or np.any(sigmas < 0):
            raise ValueError(f"standard deviations must be finite and >= 0, got {tuple(sigmas)}")
        with np.errstate(divide="ignore"):
            kappa = 1.0 / sigmas[2] ** 2
        return cls(
            mean_phi=0.0, kappa=kappa, gain=np.zeros((2, 2)), dual_cov=np.diag(sigmas[:2] ** 2) / 4
        )

    def parameter_matrix(self) -> np.ndarray:
        """The matrix ``C`` of Eq. 4, up to adding a multiple of the identity to ``C1``.

        Returns
        -------
        numpy.ndarray
            ``(4, 4)`` symmetric matrix.

        Raises
        ------
        ValueError
            If the distribution is degenerate (``kappa = inf`` or a singular
            ``dual_cov``), which no finite ``C`` represents.
        """
        if not np.isfinite(self.kappa) or np.linalg.eigvalsh(self.dual_cov).min() <= 0:
            raise ValueError(
                "a degenerate distribution (kappa = inf or singular dual_cov) has no finite C"
            )
        c3 = -0.5 * np.linalg.inv(self.dual_cov)
        c12 = (-c3 @ self.gain).T
        cos_m, sin_m = np.cos(self.mean_phi), np.sin(self.mean_phi)
        bingham = self.kappa * np.array([[cos_m, sin_m], [sin_m, -cos_m]])
        c1 = bingham + c12 @ np.linalg.inv(c3) @ c12.T
        return np.block([[c1, c12], [c12.T, c3]])

    def sample(self, n: int, seed: int | np.random.Generator | None = None) -> np.ndarray:
        """Draw ``n`` planar poses as 4-value dual quaternions.

        Parameters
        ----------
        n
            Number of samples, ``>= 0``.
        seed
            Seed or generator.

        Returns
        -------
        numpy.ndarray
            ``(n, 4)``, canonical sign. To perturb a nominal pose ``d_x`` by
            measurement-style noise ``d_v`` as in Eq. 5, use
            ``dq_compose(samples, d_x)``.
        """
        if n < 0:
            raise ValueError(f"n must be non-negative, got {n}")
        rng = np.random.default_rng(seed)
        if np.isinf(self.kappa):
            phi = np.full(n, self.mean_phi)
        else:
            phi = rng.vonmises(self.mean_phi, self.kappa, size=n)
        real = np.column_stack([np.cos(phi / 2), np.sin(phi / 2)])
        dual = real @ self.gain.T + rng.multivariate_normal(
            np.zeros(2), self.dual_cov, size=n, method="eigh"
        )
        return _canonical(np.column_stack([real, dual]))
