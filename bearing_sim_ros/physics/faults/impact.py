"""The impact of a ball at a defect's trailing edge (Eq. 4-16), for every fault type: the
outer race as printed, the inner race and a ball's defect with their own radii and
velocities (docs/model.md "Other faults").

Angles in rad, lengths in m, forces in N, times in s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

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


@njit(cache=True)
def _pivot(contact_force, ball_mass, ball_radius, pivot_radius, omega_b, theta_d):
    """(rf, omega_f): Eq. 5's F_co R / J (J = 2/5 m_b R_b^2) and Eq. 9's angular velocity
    about the leading edge at impact."""
    j = 0.4 * ball_mass * ball_radius ** 2
    rf = contact_force * pivot_radius / j
    return rf, math.sqrt(omega_b ** 2 + rf * (theta_d / 2.0) ** 2)


@njit(cache=True)
def _strike(contact_force, ball_mass, ball_radius, pivot_radius, v2, omega_b, eta, theta_d,
            edge_constant, static, nodes, weights):
    """(rf, omega_f, v0, x_cmax, force, duration) of Eq. 9-16 (compiled: a stream computes
    one per impact when the balls' loads differ, forcing.bearing_share, ball_size_spread).
    ``static`` 1: Eq. 16 as printed; 0: without its static term A x (the kinetic reading,
    contact.impact_load). x_cmax is the root of g(x) = v0^2 + A x - B x^2.5, g concave with
    g(0) > 0: Newton's
    method from the right of the root (where g < 0) converges monotonically from above;
    a bisection step guards it, and it ends when the bracket is within 4 ulp, at the float
    in it with the smallest residual."""
    rf, omega_f = _pivot(contact_force, ball_mass, ball_radius, pivot_radius, omega_b, theta_d)
    v1 = omega_f * ball_radius
    v_net = math.sqrt(v1 * v1 + v2 * v2 + 2.0 * v1 * v2 * math.cos(eta))
    theta_net = math.atan2(v2 * math.sin(eta), v1 + v2 * math.cos(eta))
    v0 = v_net * math.cos(theta_net + math.pi / 2.0 - 2.0 * eta)
    if v0 <= 0.0:
        return rf, omega_f, v0, 0.0, 0.0, 0.0
    a = static * 10.0 * contact_force * math.cos(eta) / (7.0 * ball_mass)
    b = 4.0 * edge_constant / (7.0 * ball_mass)
    v2_0 = v0 * v0
    lo = 0.0
    hi = max((v2_0 / b) ** 0.4, (a / b) ** (1 / 1.5)) * 2.0 + 1e-12
    while v2_0 + a * hi - b * hi ** 2.5 > 0.0:
        lo = hi
        hi *= 2.0
    x = hi
    for _ in range(200):
        gx = v2_0 + a * x - b * x ** 2.5
        if gx > 0.0:
            lo = x
        else:
            hi = x
        if hi - lo <= 4.0 * np.spacing(hi):
            break
        slope = a - 2.5 * b * x ** 1.5
        step = x - gx / slope if slope < 0.0 else 0.5 * (lo + hi)
        x = step if lo < step < hi else 0.5 * (lo + hi)
    x_max, best, x = lo, abs(v2_0 + a * lo - b * lo ** 2.5), lo
    while x < hi:  # the float of the bracket's few with the smallest residual
        x = np.nextafter(x, np.inf)
        r = abs(v2_0 + a * x - b * x ** 2.5)
        if r < best:
            x_max, best = x, r
    # t_c with x = x_max (1 - u^2): dx = 2 x_max u du, and g ~ u^2 near u = 0
    t_c = 0.0
    for i in range(nodes.shape[0]):
        u = 0.5 * (nodes[i] + 1.0)
        xi = x_max * (1.0 - u * u)
        gv = v2_0 + a * xi - b * xi ** 2.5
        if u > 0.0 and gv > 0.0:
            t_c += weights[i] * 2.0 * x_max * u / math.sqrt(gv)
        elif u > 0.0:
            t_c += weights[i] * 2.0 * x_max * u
    t_c *= 0.5
    return rf, omega_f, v0, x_max, edge_constant * x_max ** 1.5, 2.0 * t_c


#: int_0^1 ds / sqrt(s - s^2.5) = 2 int_0^1 dv / sqrt(1 - v^3) = (2/3) B(1/3, 1/2): the
#: compression time of the static reading, t_c = STATIC_SHAPE x_cmax^(-1/4) / sqrt(B)
STATIC_SHAPE = 2.0 / 3.0 * math.gamma(1.0 / 3.0) * math.gamma(0.5) / math.gamma(5.0 / 6.0)


def _static_pulse(load: float, ball_mass: float, eta: float, edge_constant: float
                  ) -> tuple[float, float, float]:
    """(x_cmax, F_imp, duration) of the static reading's pulse for ``load`` put back on the
    edge: 0 = A x - B x^2.5 (zeros for no load)."""
    if load <= 0.0:
        return 0.0, 0.0, 0.0
    a = 10.0 * load * math.cos(eta) / (7.0 * ball_mass)
    b = 4.0 * edge_constant / (7.0 * ball_mass)
    x_max = (a / b) ** (2.0 / 3.0)
    t_c = STATIC_SHAPE * x_max ** -0.25 / math.sqrt(b)
    return x_max, edge_constant * x_max ** 1.5, 2.0 * t_c


def relieved_load(contact_force: float, kn: float, kn_defect: float, depth: float) -> float:
    """The part of a ball's load F_co that a defect of depth h takes off it with the rings
    held: F_co - K_d (delta - h)_+^1.5, delta = (F_co / K_n)^(2/3) the ball's Hertz approach
    on the race (K_n) and K_d its constant in the defect (Eq. 17, 22): a defect shallower than
    the approach (delta > h) relieves about 1.5 K_n^(2/3) F_co^(1/3) h when K_d = K_n, a
    deeper one the whole F_co."""
    if contact_force <= 0.0:
        return 0.0
    approach = (contact_force / kn) ** (2.0 / 3.0)
    return max(contact_force - kn_defect * max(approach - depth, 0.0) ** 1.5, 0.0)


def impact(contact_force: float, ball_mass: float, ball_radius: float, pivot_radius: float,
           v2: float, omega_b: float, geometry: DefectGeometry, edge_constant: float,
           reading: str = "paper", stiffness: tuple[float, float] | None = None) -> Impact:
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

    ``reading`` (contact.impact_load) 'paper': Eq. 16 as printed. 'kinetic': A = 0, the
    Hertz impact of v_0 alone, x_cmax = (7 m_b v_0^2 / (4 k_c))^(2/5), F_imp = k_c
    x_cmax^1.5, t_c = 1.47 x_cmax / v_0 (Johnson 1985, Sec. 11.4): the ball's static load
    comes back through the
    quasi-static solve as the sink's exit half restores it, not as a dead weight on the
    ball (docs/model.md).

    'static': Eq. 16 without the striking velocity, v_0 = 0: the ball meets the trailing
    edge at the rings' approach, with no fall of its own (it leaves the inner ring at the
    entry; its centrifugal force moves it about a nanometre in a crossing), and the pulse is
    its load put back on the edge's Hertz contact: 0 = A x - B x^2.5, x_cmax = (A / B)^(2/3),
    F_imp = k_c x_cmax^1.5 = 2.5 F_co cos(eta), t_c = STATIC_SHAPE x_cmax^(-1/4) / sqrt(B);
    the reported velocity is 0 (docs/model.md, the impact's static term).

    'unloaded': the static reading on the load the defect took off the ball rather than its
    whole load, :func:`relieved_load` with ``stiffness`` = (K_n, K_d) and h the defect's
    depth at its centre (``geometry.max_sink``): what the exit puts back is what the entry
    took, the rest of the ball's load having stayed on it. x_cmax, F_imp and the pulse are
    the static reading's for that load; F_co, rf and omega_f (the sink's profile) stay the
    whole load's (docs/model.md).
    """
    if reading in ("static", "unloaded"):
        if reading == "unloaded" and stiffness is None:
            raise ValueError("the 'unloaded' reading needs stiffness = (K_n, K_d)")
        rf, omega_f = _pivot(float(contact_force), float(ball_mass), float(ball_radius),
                             float(pivot_radius), float(omega_b), geometry.theta_d)
        load = (float(contact_force) if reading == "static" else
                relieved_load(float(contact_force), stiffness[0], stiffness[1],
                              geometry.max_sink))
        return Impact(contact_force, rf, omega_f, 0.0,
                      *_static_pulse(load, float(ball_mass), geometry.eta, edge_constant))
    nodes, weights = _GAUSS
    rf, omega_f, v0, x_max, force, duration = _strike(
        float(contact_force), float(ball_mass), float(ball_radius), float(pivot_radius),
        float(v2), float(omega_b), geometry.eta, geometry.theta_d, float(edge_constant),
        1.0 if reading == "paper" else 0.0, nodes, weights)
    return Impact(contact_force, rf, omega_f, v0, x_max, force, duration)


def warm() -> None:
    """Load the compiled strike and pivot (numba reads them from its cache at their first
    call; the static and unloaded readings call the pivot from Python)."""
    _strike(1.0, 1e-3, 1e-3, 1e-2, 1.0, 1.0, 0.1, 0.1, 1e10, 1.0, *_GAUSS)
    _pivot(1.0, 1e-3, 1e-3, 1e-2, 1.0, 0.1)


__all__ = ["STATIC_SHAPE", "Impact", "impact", "relieved_load", "warm"]
