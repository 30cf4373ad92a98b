"""The impact of a ball at a defect's trailing edge (Eq. 4-16), for every fault type: the
outer race as printed, the inner race and a ball's defect with their own radii and
velocities (docs/model.md "Other faults").

Angles in rad, lengths in m, forces in N, times in s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from ..geometry import DefectGeometry

#: Gauss-Legendre nodes and weights of the compression-time quadrature (computed once)
_GAUSS = np.polynomial.legendre.leggauss(48)


@dataclass(frozen=True)
class Impact:
    """The ball striking the trailing edge (Eq. 9-16) and the force pulse it gives."""

    contact_force: float     # F_co, the ball's load on the leading edge (N)
    rf: float                # F_co R_o / J, Eq. 5 (1/s^2)
    omega_f: float           # angular velocity about the leading edge at impact, Eq. 9
    velocity: float          # striking velocity v_0 along the impact line, Eq. 12 (m/s)
    x_cmax: float            # maximum compression, Eq. 16 (m)
    force: float             # F_imp = K_edge x_cmax^1.5 (N)
    duration: float          # length of the force pulse: twice the compression time (s)


def impact(contact_force: float, ball_mass: float, ball_radius: float, pivot_radius: float,
           v2: float, omega_b: float, geometry: DefectGeometry, edge_constant: float) -> Impact:
    """Impact kinematics and force of a ball arriving at the defect centre.

    The outer race (Eq. 5-16 as printed): ``pivot_radius`` = R_o, ``v2`` = omega_c D_p / 2,
    ``omega_b`` = omega_c; other faults put their own radius and relative velocities in
    (faults/inner_race.py, faults/rolling_element.py).

    Eq. 9: omega_f^2 = omega_b^2 + rf (theta_d/2)^2, rf = F_co R_o / J, J = 2/5 m_b R_b^2;
    omega_b = d theta / dt outside the defect, theta about the bearing centre as Eq. 4-8
    define it, i.e. the cage speed omega_c (docs/model.md).
    Eq. 12-14: v_0 = v_net cos(theta_net + pi/2 - 2 eta), v_1 = omega_f R_b,
    v_2 = omega_c D_p / 2. Eq. 16: 0 = v_0^2 + A x - B x^2.5 with
    A = 10 F_co cos(eta) / (7 m_b), B = 4 k_c / (7 m_b); F_imp = k_c x_cmax^1.5.
    The compression time is t_c = int_0^x_cmax dx / xdot(x) from Eq. 15.
    """
    eta = geometry.eta
    j = 0.4 * ball_mass * ball_radius ** 2
    rf = contact_force * pivot_radius / j
    omega_f = math.sqrt(omega_b ** 2 + rf * (geometry.theta_d / 2.0) ** 2)
    v1 = omega_f * ball_radius
    v_net = math.sqrt(v1 * v1 + v2 * v2 + 2.0 * v1 * v2 * math.cos(eta))
    theta_net = math.atan2(v2 * math.sin(eta), v1 + v2 * math.cos(eta))
    v0 = v_net * math.cos(theta_net + math.pi / 2.0 - 2.0 * eta)
    if v0 <= 0.0:
        return Impact(contact_force, rf, omega_f, v0, 0.0, 0.0, 0.0)
    a = 10.0 * contact_force * math.cos(eta) / (7.0 * ball_mass)
    b = 4.0 * edge_constant / (7.0 * ball_mass)

    def g(x: float) -> float:
        return v0 * v0 + a * x - b * x ** 2.5

    hi = max((v0 * v0 / b) ** 0.4, (a / b) ** (1 / 1.5)) * 2.0 + 1e-12
    while g(hi) > 0.0:
        hi *= 2.0
    x_max = optimize.brentq(g, 0.0, hi, xtol=1e-18, rtol=1e-14)
    # t_c with x = x_max (1 - u^2): dx = 2 x_max u du, and g ~ u^2 near u = 0
    nodes, weights = _GAUSS
    u = 0.5 * (nodes + 1.0)
    x = x_max * (1.0 - u * u)
    gv = np.maximum(v0 * v0 + a * x - b * x ** 2.5, 0.0)
    integrand = np.where(u > 0, 2.0 * x_max * u / np.sqrt(np.where(gv > 0, gv, 1.0)), 0.0)
    t_c = 0.5 * float(np.sum(weights * integrand))
    force = edge_constant * x_max ** 1.5
    return Impact(contact_force, rf, omega_f, v0, x_max, force, 2.0 * t_c)


__all__ = ["Impact", "impact"]
