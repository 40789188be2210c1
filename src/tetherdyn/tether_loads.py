"""Gravitational force and torque on the tether, integrated along it (PHYSICS.md 2).

    M dv/dt = INT g(r + s u) dm          T = INT (s u) x g(r + s u) dm

The integral is a sum over mass nodes (end masses + Gauss-Legendre nodes of
the cable, :meth:`tetherdyn.tether.Tether.mass_nodes`). Written for any backend
(NumPy arrays or heyoka expressions): ``field(x, y, z) -> (gx, gy, gz)``.
Returned per unit total mass: acceleration [km/s^2] and torque/M [km^2/s^2].
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

__all__ = ["tether_acceleration_and_torque", "rod_angular_acceleration", "end_tensions_per_mass"]


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def tether_acceleration_and_torque(
    r: Sequence, u: Sequence, s_nodes: Sequence, f_nodes: Sequence, field: Callable
):
    """(a_com, T/M, g_at_nodes): CoM acceleration, torque per unit mass, and g at each node.

    ``a_com = sum_j f_j g(r + s_j u)``, ``T/M = sum_j f_j s_j u x g(r + s_j u)``.
    """
    ax = ay = az = 0.0
    tx = ty = tz = 0.0
    g_nodes = []
    for s, f in zip(s_nodes, f_nodes):
        g = field(r[0] + s * u[0], r[1] + s * u[1], r[2] + s * u[2])
        g_nodes.append(g)
        ax, ay, az = ax + f * g[0], ay + f * g[1], az + f * g[2]
        c = _cross(u, g)
        fs = f * s
        tx, ty, tz = tx + fs * c[0], ty + fs * c[1], tz + fs * c[2]
    return (ax, ay, az), (tx, ty, tz), g_nodes


def rod_angular_acceleration(u: Sequence, w: Sequence, torque_per_mass: Sequence, inertia_per_mass):
    """dw/dt = (T/I) x u - |w|^2 u for a rod of zero axial inertia (PHYSICS.md 2)."""
    w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2]
    k = 1.0 / inertia_per_mass
    tu = _cross(torque_per_mass, u)
    return (k * tu[0] - w2 * u[0], k * tu[1] - w2 * u[1], k * tu[2] - w2 * u[2])


def end_tensions_per_mass(u, w, s1, s2, g1, g2, a_com):
    """Cable tension at the two attachment points divided by the end mass [km/s^2].

    From the end masses' equations of motion (rigid rod, u.dw/dt = -|w|^2):
    T_1/m_1 = |s1| |w|^2 - u.(g(r1) - a_com),  T_2/m_2 = s2 |w|^2 + u.(g(r2) - a_com).
    The cable is slack when either is <= 0.
    """
    w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2]
    d1 = u[0] * (g1[0] - a_com[0]) + u[1] * (g1[1] - a_com[1]) + u[2] * (g1[2] - a_com[2])
    d2 = u[0] * (g2[0] - a_com[0]) + u[1] * (g2[1] - a_com[1]) + u[2] * (g2[2] - a_com[2])
    return (-s1) * w2 - d1, s2 * w2 + d2
