"""The base's motion along a planar joint path, integrated (no servos, no dynamics), and the paper's
displacement measures of it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validation import as_array
from .models import ChainModel
from ..manifold.robot import MEASURING_STEP


@dataclass(frozen=True)
class BaseMotion:
    """The base's motion along a joint path: where the base goes when the joints follow it exactly
    (:func:`zpm.simulate`'s :class:`~zpm.Execution` is the same path run by servos in MuJoCo).

    Attributes
    ----------
    path : numpy.ndarray, shape (k, n)
        The joint path.
    base : numpy.ndarray, shape (k, 3)
        Simulated world pose (x, y, psi) of the base at each row.
    fraction : numpy.ndarray, shape (k,)
        Joint-path length travelled, as a fraction of the whole (0 to 1).
    displacement : numpy.ndarray, shape (k,)
        Delta d: distance of the base from its start, in body lengths.
    rotation : numpy.ndarray, shape (k,)
        Delta psi: |psi - psi_start| (rad).
    zpm_entry : int
        Row from which the path lies on the ZPM (0 if it never claims to);
        used to label the entry in figures, never to correct the base.
    """

    path: np.ndarray
    base: np.ndarray
    fraction: np.ndarray
    displacement: np.ndarray
    rotation: np.ndarray
    zpm_entry: int

    @property
    def final_drift(self) -> tuple[float, float]:
        """Base displacement (body lengths) and rotation (rad) at the end of the path."""
        return float(self.displacement[-1]), float(self.rotation[-1])


def base_motion(model: ChainModel, path, zpm_entry: int = 0, base_pose=(0.0, 0.0, 0.0)) -> BaseMotion:
    """The base integrated along ``path`` (see :func:`zpm.integrate_base`), and its displacement."""
    path = as_array(path, "path", (None, model.n_joints))
    base = model.integrate_base(path, base_pose=base_pose, max_step=MEASURING_STEP)
    lengths = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    fraction = lengths / lengths[-1] if lengths[-1] > 0 else np.zeros_like(lengths)
    moved = base - base[0]
    return BaseMotion(
        path=path,
        base=base,
        fraction=fraction,
        displacement=np.hypot(moved[:, 0], moved[:, 1]) / model.length_scale,
        rotation=np.abs(moved[:, 2]),
        zpm_entry=int(zpm_entry),
    )


def to_world(base_pose, points) -> np.ndarray:
    """Base-frame points (k, 2) into the world frame of a base at ``base_pose`` (x, y, psi)."""
    x, y, psi = base_pose
    c, s = np.cos(psi), np.sin(psi)
    points = np.asarray(points, dtype=float)
    return np.column_stack([x + c * points[:, 0] - s * points[:, 1], y + s * points[:, 0] + c * points[:, 1]])


def resample(execution: BaseMotion, fractions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Delta d and Delta psi at the given path fractions (for averaging over trials)."""
    return (
        np.interp(fractions, execution.fraction, execution.displacement),
        np.interp(fractions, execution.fraction, execution.rotation),
    )
