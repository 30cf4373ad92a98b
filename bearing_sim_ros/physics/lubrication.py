"""EHL film thickness (Hamrock-Dowson, Eq. 33) and squeeze-film damping (Eq. 32).

SI units: m, N, Pa, Pa s, m^2/N, N s/m.
"""

from __future__ import annotations

import math

from .contact import Curvature, Ellipse, semi_major_axis

#: exponent p of c_e(F) = C F^p: a ~ F^(1/3) and h_min ~ F^(-0.073) in Eq. 32
DAMPING_LOAD_EXPONENT = 1.0 / 3.0 + 1.5 * 0.073


#: load exponent of Eq. 33: h_min ~ F^-0.073
FILM_LOAD_EXPONENT = -0.073


def film_thickness(c: Curvature, ellipse: Ellipse, e_eff: float, viscosity: float,
                   pressure_viscosity: float, rolling_speed: float, load: float,
                   min_film: float = 0.0) -> float:
    """Minimum film thickness h_min (m), Hamrock-Dowson, Eq. 33, not below ``min_film``.

    H = 3.63 U^0.68 G^0.49 W^-0.073 (1 - exp(-0.68 kappa)), h_min = H R_x, with
    U = eta_0 u_x / (E' R_x), G = xi E', W = F / (E' R_x^2). At standstill U = 0 and the
    film would vanish; it stays at the composite roughness ``min_film`` (docs/model.md).
    """
    return max(_hamrock_dowson(c, ellipse, e_eff, viscosity, pressure_viscosity,
                               rolling_speed, load), min_film)


def _hamrock_dowson(c: Curvature, ellipse: Ellipse, e_eff: float, viscosity: float,
                    pressure_viscosity: float, rolling_speed: float, load: float) -> float:
    u = viscosity * rolling_speed / (e_eff * c.rx)
    g = pressure_viscosity * e_eff
    w = load / (e_eff * c.rx ** 2)
    h = 3.63 * u ** 0.68 * g ** 0.49 * w ** -0.073 * (1.0 - math.exp(-0.68 * ellipse.kappa))
    return h * c.rx


def squeeze_damping(c: Curvature, ellipse: Ellipse, e_eff: float, viscosity: float,
                    film: float, load: float) -> float:
    """Squeeze-film damping c_e (N s/m) of one contact under ``load`` with film ``film``,
    Eq. 32: 3 pi / sqrt(2) (R_x / h_min)^1.5 eta_0 (2 a)."""
    a = semi_major_axis(c, e_eff, load, ellipse)
    return 3.0 * math.pi / math.sqrt(2.0) * (c.rx / film) ** 1.5 * viscosity * 2.0 * a


def damping_coefficient(contacts: list[tuple[Curvature, Ellipse]], e_eff: float,
                        viscosity: float, pressure_viscosity: float,
                        rolling_speed: float, ref_load: float, min_film: float = 0.0) -> float:
    """C of c_ball(F) = C F^p for one ball whose contacts are in series (p above).

    Eq. 32 with Eq. 33 makes each contact's damping proportional to F^p; the ball
    sits between its inner and outer contact, so their dampers add in series. The film of
    each contact is Eq. 33's at ``ref_load`` (not below ``min_film``), carried to other
    loads by Eq. 33's F^-0.073, so the law keeps its exponent when the floor holds.
    """
    inv = 0.0
    for c, el in contacts:
        h_ref = film_thickness(c, el, e_eff, viscosity, pressure_viscosity, rolling_speed,
                               ref_load, min_film)
        h_1n = h_ref * ref_load ** -FILM_LOAD_EXPONENT  # the film at 1 N
        inv += 1.0 / squeeze_damping(c, el, e_eff, viscosity, h_1n, 1.0)
    return 1.0 / inv
