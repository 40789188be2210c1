"""Tait-Bryan angles (phi1, phi2, phi3) <-> rod direction u and spin axis h.

Convention (PHYSICS.md 1): ``R = Rx(phi1) Ry(phi2) Rz(phi3)``; the rod lies
along the body x axis, h is the body z axis:

    h = (sin phi2, -sin phi1 cos phi2, cos phi1 cos phi2)
    u = R x_hat

The spin is right-handed about h: du/dt = Omega_perp h x u. The angles are
singular at cos(phi2) = 0; the models integrate vectors and report angles.
All angles in rad.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "rotation_matrix",
    "spin_axis",
    "rod_direction",
    "rod_state",
    "angles_from_vectors",
    "spin_axis_angles",
]


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def rotation_matrix(phi1: float, phi2: float, phi3: float) -> np.ndarray:
    """Body-to-inertial rotation R = Rx(phi1) Ry(phi2) Rz(phi3)."""
    return _rx(phi1) @ _ry(phi2) @ _rz(phi3)


def spin_axis(phi1, phi2) -> np.ndarray:
    """h = (sin phi2, -sin phi1 cos phi2, cos phi1 cos phi2); vectorised, shape (..., 3)."""
    phi1, phi2 = np.asarray(phi1, float), np.asarray(phi2, float)
    return np.stack(
        [np.sin(phi2), -np.sin(phi1) * np.cos(phi2), np.cos(phi1) * np.cos(phi2)], axis=-1
    )


def rod_direction(phi1: float, phi2: float, phi3: float) -> np.ndarray:
    """u = R x_hat (unit vector from m1 to m2)."""
    return rotation_matrix(phi1, phi2, phi3)[:, 0]


def rod_state(
    phi1: float, phi2: float, phi3: float, spin_rate_rad_s: float
) -> tuple[np.ndarray, np.ndarray]:
    """(u, w = du/dt) for a rod spinning at Omega_perp about h (w = Omega_perp h x u)."""
    R = rotation_matrix(phi1, phi2, phi3)
    u, h = R[:, 0], R[:, 2]
    return u, spin_rate_rad_s * np.cross(h, u)


def spin_axis_angles(h) -> tuple[np.ndarray, np.ndarray]:
    """(phi1, phi2) of a unit spin axis h (inverse of :func:`spin_axis`), shape (...)."""
    h = np.asarray(h, float)
    h = h / np.linalg.norm(h, axis=-1, keepdims=True)
    phi2 = np.arcsin(np.clip(h[..., 0], -1.0, 1.0))
    phi1 = np.arctan2(-h[..., 1], h[..., 2])
    return phi1, phi2


def angles_from_vectors(u, w) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(phi1, phi2, phi3, Omega_perp) from rod direction u and its rate w = du/dt.

    h = u x w / |u x w|; phi3 is the angle of u from the body x axis about h,
    i.e. the third Tait-Bryan angle: with R12 = Rx(phi1) Ry(phi2),
    ``u = R12 (cos phi3, sin phi3, 0)``. Vectorised over leading axes.
    """
    u = np.asarray(u, float)
    w = np.asarray(w, float)
    hv = np.cross(u, w)
    om = np.linalg.norm(hv, axis=-1) / np.sum(u * u, axis=-1)
    h = hv / np.linalg.norm(hv, axis=-1, keepdims=True)
    phi1, phi2 = spin_axis_angles(h)
    # body x and y axes after the first two rotations
    c1, s1, c2, s2 = np.cos(phi1), np.sin(phi1), np.cos(phi2), np.sin(phi2)
    xb = np.stack([c2, s1 * s2, -c1 * s2], axis=-1)
    yb = np.stack([np.zeros_like(c1), c1, s1], axis=-1)
    phi3 = np.arctan2(np.sum(u * yb, axis=-1), np.sum(u * xb, axis=-1))
    return phi1, phi2, phi3, om
