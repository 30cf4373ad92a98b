"""Hertzian point contact of a ball on a raceway or on the rounded defect edge.

Load-deflection constant K_n of Eq. 17-18, contact stiffness of Eq. 19, contact
ellipse. The ellipticity is solved exactly with scipy's complete elliptic
integrals; the Hamrock-Brewe closed forms are kept for comparison (tests).
All quantities SI: m, N, Pa, N/m^1.5.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy import optimize, special


@dataclass(frozen=True)
class Curvature:
    """Principal radii of the curvature sum: rx in the rolling direction (m)."""

    rx: float
    ry: float

    @property
    def r(self) -> float:
        """Effective radius R of Eq. 18: 1/R = 1/rx + 1/ry."""
        return 1.0 / (1.0 / self.rx + 1.0 / self.ry)


@dataclass(frozen=True)
class Ellipse:
    """Ellipticity kappa = a/b and complete elliptic integrals F (1st), eps (2nd kind)."""

    kappa: float
    first_kind: float
    second_kind: float


def effective_modulus(youngs_modulus: float, poisson_ratio: float) -> float:
    """E' (Pa) of two bodies of the same material: 2 / (2 (1 - nu^2) / E) (Hamrock)."""
    return youngs_modulus / (1.0 - poisson_ratio ** 2)


def inner_race_curvature(pitch_diameter: float, ball_diameter: float, f_i: float) -> Curvature:
    """Ball on the (convex) inner raceway, groove radius f_i * d_b."""
    rb = ball_diameter / 2.0
    race = pitch_diameter / 2.0 - rb
    return Curvature(rb * race / (rb + race), f_i * ball_diameter / (2.0 * f_i - 1.0))


def outer_race_curvature(pitch_diameter: float, ball_diameter: float, f_o: float) -> Curvature:
    """Ball on the (concave) outer raceway, groove radius f_o * d_b."""
    rb = ball_diameter / 2.0
    race = pitch_diameter / 2.0 + rb
    return Curvature(rb * race / (race - rb), f_o * ball_diameter / (2.0 * f_o - 1.0))


def edge_curvature(ball_diameter: float, edge_radius: float, f_o: float) -> Curvature:
    """Ball on the defect edge: convex radius r_d in the rolling direction (Fig. 4b),
    the outer groove radius across it (assumption 10)."""
    rb = ball_diameter / 2.0
    return Curvature(rb * edge_radius / (rb + edge_radius),
                     f_o * ball_diameter / (2.0 * f_o - 1.0))


def _ratio(log_kappa: float) -> float:
    """ry/rx implied by an ellipticity kappa (exact Hertz relation)."""
    kappa = math.exp(log_kappa)
    p = 1.0 / kappa ** 2          # 1 - m, m = e^2 the elliptic parameter
    m = 1.0 - p
    k = special.ellipkm1(p)
    e = special.ellipe(m)
    return (e / p - k) / (k - e)


def ellipse_exact(c: Curvature) -> Ellipse:
    """Solve the Hertz ellipticity from ry/rx with exact complete elliptic integrals."""
    ratio = c.ry / c.rx
    if ratio < 1.0:
        raise ValueError("rx must be the smaller principal radius")
    if ratio - 1.0 < 1e-12:
        return Ellipse(1.0, math.pi / 2.0, math.pi / 2.0)
    lo, hi = 1e-9, 1.0
    while _ratio(hi) < ratio:
        hi *= 2.0
    log_kappa = optimize.brentq(lambda lk: _ratio(lk) - ratio, lo, hi, xtol=1e-15, rtol=1e-15)
    kappa = math.exp(log_kappa)
    p = 1.0 / kappa ** 2
    return Ellipse(kappa, float(special.ellipkm1(p)), float(special.ellipe(1.0 - p)))


def ellipse_hamrock_brewe(c: Curvature) -> Ellipse:
    """Hamrock & Brewe (1983) closed-form approximations of kappa, F and eps."""
    alpha = c.ry / c.rx
    return Ellipse(1.0339 * alpha ** 0.636, 1.5277 + 0.6023 * math.log(alpha),
                   1.0003 + 0.5968 / alpha)


def load_deflection_constant(c: Curvature, e_eff: float, ellipse: Ellipse | None = None) -> float:
    """K_n (N/m^1.5) of Eq. 18: pi kappa E' sqrt(2 eps R / (9 F^3))."""
    el = ellipse or ellipse_exact(c)
    return math.pi * el.kappa * e_eff * math.sqrt(
        2.0 * el.second_kind * c.r / (9.0 * el.first_kind ** 3))


def series_constant(*constants: float) -> float:
    """K_n of contacts in series (same load, deflections add): (sum K^-2/3)^-3/2."""
    return sum(k ** (-2.0 / 3.0) for k in constants) ** -1.5


def semi_major_axis(c: Curvature, e_eff: float, load: float, ellipse: Ellipse | None = None
                    ) -> float:
    """Semi-major axis a (m) of the contact ellipse under ``load`` (N), Hamrock."""
    el = ellipse or ellipse_exact(c)
    return (6.0 * el.kappa ** 2 * el.second_kind * load * c.r / (math.pi * e_eff)) ** (1 / 3)


def contact_stiffness(kn: float, load: float) -> float:
    """Tangent contact stiffness K (N/m) of Eq. 19: 3/2 K_n^(2/3) F^(1/3)."""
    return 1.5 * kn ** (2.0 / 3.0) * load ** (1.0 / 3.0)
