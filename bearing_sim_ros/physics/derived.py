"""Derived constants: everything the kernels need, computed once from the parameters.

This is where the parameter dataclasses become plain numbers (SI units): contact
constants (Eq. 18), film thickness (Eq. 33), damping law (Eq. 32), the faults (their
geometry and impacts, faults/) and the constants of the chosen formulation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import contact, formulations, lubrication
from .faults import BallDefect, Fault, InnerRaceDefect, OuterRaceDefect
from .faults.base import Strike
from .faults.outer_race import ABSENT
from .kernels.quasi_static import ball_force, ball_force_grid, quasi_static
from .kernels.types import BearingConstants, DynamicsConstants
from .kinematics import Kinematics, kinematics
from .parameters import ModelParameters

#: 'paper' calibration: K_n of a ball between both races that reproduces the N_LZ
#: switch of Fig. 10c (1 -> 2 at psi = 0.29638 rad, 100 N, 1500 rpm) with this
#: model's film thickness; see docs/validation.md for the fit.
PAPER_KN = 1.1703e11
#: 'paper' calibration: K_n of the ball on the defect edge that gives
#: x_c,max = 7.173 um in Fig. 14 (1500 rpm, 1000 N) with this model's v_0 and F_co
#: (omega_b = omega_c in Eq. 8-9; tests/physics/test_defect.py refits it).
PAPER_KN_EDGE = 7.914e10


@dataclass(frozen=True)
class DerivedConstants:
    """Derived constants of one parameter set."""

    params: ModelParameters
    kin: Kinematics
    e_eff: float
    kn_inner: float
    kn_outer: float
    kn_edge_hertz: float
    kn: float
    kn_defect: float
    kn_edge: float
    film: float
    film_load: float
    offset: float
    damping_coef: float
    formulation: formulations.Formulation
    faults: tuple[Fault, ...]
    bearing: BearingConstants
    dynamics: DynamicsConstants

    @property
    def spacing(self) -> float:
        return 2.0 * math.pi / self.params.bearing.n_balls

    @property
    def outer_race_radius(self) -> float:
        b = self.params.bearing
        return (b.pitch_diameter + b.ball_diameter) / 2.0

    @property
    def outer_race(self) -> OuterRaceDefect | None:
        """The outer-race defect, if the parameters have one."""
        return next((f for f in self.faults if isinstance(f, OuterRaceDefect)), None)

    def fault(self, name: str) -> Fault | None:
        """The fault of registry name ``name`` (faults.REGISTRY), if the parameters have it."""
        return next((f for f in self.faults if f.name == name), None)


def derive(params: ModelParameters) -> DerivedConstants:
    """Compute every derived constant of ``params``."""
    b, mat, lub, d, s = (params.bearing, params.material, params.lubricant, params.defect,
                         params.structure)
    formulation = formulations.get(params.formulation)
    kin = kinematics(params.speed_rpm, b.pitch_diameter, b.ball_diameter, b.n_balls)
    e_eff = contact.effective_modulus(mat.youngs_modulus, mat.poisson_ratio)
    ci = contact.inner_race_curvature(b.pitch_diameter, b.ball_diameter, b.inner_groove_curvature)
    co = contact.outer_race_curvature(b.pitch_diameter, b.ball_diameter, b.outer_groove_curvature)
    ce = contact.edge_curvature(b.ball_diameter, d.edge_radius, b.outer_groove_curvature)
    ei, eo, ee = (contact.ellipse_exact(c) for c in (ci, co, ce))
    kn_i = contact.load_deflection_constant(ci, e_eff, ei)
    kn_o = contact.load_deflection_constant(co, e_eff, eo)
    kn_e = contact.load_deflection_constant(ce, e_eff, ee)

    if params.contact.calibration == "paper":
        # Sec. 2.2.3: the edge changes K_n by under 5 %, so the paper's constant
        # stays on the ball while it is in the defect.
        kn, kn_def, kn_edge = PAPER_KN, PAPER_KN, PAPER_KN_EDGE
    else:
        kn = contact.series_constant(kn_i, kn_o)
        kn_def = contact.series_constant(kn_i, kn_e)
        kn_edge = kn_e
    if params.contact.load_deflection_constant > 0.0:
        scale = params.contact.load_deflection_constant / kn
        kn, kn_def = kn * scale, kn_def * scale
    if params.contact.edge_load_deflection_constant > 0.0:
        kn_edge = params.contact.edge_load_deflection_constant

    # Film of Eq. 21 at the Stribeck load of the heaviest ball, 5 F_r / Z (Harris):
    # Eq. 33 diverges as F -> 0, so a per-ball film would make the load-zone
    # boundary ill-defined (docs/model.md).
    film_load = 5.0 * params.radial_load / b.n_balls
    film = sum(lubrication.film_thickness(c, el, e_eff, lub.viscosity, lub.pressure_viscosity,
                                          kin.rolling_speed, film_load, lub.min_film)
               for c, el in ((ci, ei), (co, eo)))
    damping = lubrication.damping_coefficient([(ci, ei), (co, eo)], e_eff, lub.viscosity,
                                              lub.pressure_viscosity, kin.rolling_speed,
                                              film_load, lub.min_film)
    offset = b.clearance / 2.0 + film
    spacing = 2.0 * math.pi / b.n_balls

    healthy = BearingConstants(b.n_balls, spacing, params.radial_load, kn, offset, damping,
                               lubrication.DAMPING_LOAD_EXPONENT, ABSENT)
    faults: tuple[Fault, ...] = ()
    bearing = healthy
    if d.enabled:
        deltas = ball_deviations(params)
        outer = OuterRaceDefect(params, kin, kn_def, kn_edge,
                                BallLoad(healthy, deltas), kn)
        faults = (outer,)
        bearing = healthy._replace(outer=outer.constants)
    faults += _moving_faults(params, kin, e_eff, kn_i, kn_o, kn, bearing)
    forcing = _shaft_forcing(params, kin)
    strike = Strike(params.radial_load, params.forcing.bearing_share,
                    complex(forcing[1], forcing[2]), complex(forcing[3], forcing[4]),
                    params.structure.cross_axis, params.forcing.side_load)
    for fault in faults:
        fault.strike = strike
    kh, static_s, static_h, reaction = formulations.MODULES[formulation.name].load_path(
        params.radial_load, s.shaft_stiffness, s.housing_stiffness, _approach(bearing, 0.0))
    dynamics = DynamicsConstants(formulation.code, 1.0 / s.shaft_mass, 1.0 / s.housing_mass,
                                 s.shaft_stiffness, s.shaft_damping, s.housing_damping,
                                 params.radial_load, kh, static_s, static_h, reaction,
                                 1.5 * kn ** (2.0 / 3.0), *forcing,
                                 _load_share(params, formulation.name, forcing[0]))
    return DerivedConstants(params, kin, e_eff, kn_i, kn_o, kn_e, kn, kn_def, kn_edge, film,
                            film_load, offset, damping, formulation, faults, bearing, dynamics)


def _moving_faults(params: ModelParameters, kin: Kinematics, e_eff: float, kn_i: float,
                   kn_o: float, kn: float, bearing: BearingConstants) -> tuple[Fault, ...]:
    """The inner-race and ball defects: the load they meet is the bearing's (with its
    stationary defects) at the ball's angle. K_n while in the defect: the edge contact in
    series with the other race (Hertz), or the paper's constants (Sec. 2.2.3: the edge
    changes K_n by under 5 %)."""
    b, inner, ball = params.bearing, params.inner_defect, params.ball_defect
    paper = params.contact.calibration == "paper"
    deltas = ball_deviations(params)

    force = BallLoad(bearing, deltas)
    out: list[Fault] = []

    def edge(radius: float, groove: float) -> float:
        c = contact.edge_curvature(b.ball_diameter, radius, groove)
        return contact.load_deflection_constant(c, e_eff, contact.ellipse_exact(c))

    if inner.enabled:
        ke = PAPER_KN_EDGE if paper else edge(inner.edge_radius, b.inner_groove_curvature)
        kd = PAPER_KN if paper else contact.series_constant(ke, kn_o)
        if params.contact.edge_load_deflection_constant > 0.0:
            ke = params.contact.edge_load_deflection_constant
        out.append(InnerRaceDefect(params, kin, kd, ke, force, kn))
    if ball.enabled:
        if paper or params.contact.edge_load_deflection_constant > 0.0:
            ke = params.contact.edge_load_deflection_constant or PAPER_KN_EDGE
            edges = (ke, ke)
        else:
            edges = (edge(ball.edge_radius, b.outer_groove_curvature),
                     edge(ball.edge_radius, b.inner_groove_curvature))
        out.append(BallDefect(params, kin, kn, edges, force))
    return tuple(out)


def _shaft_forcing(params: ModelParameters, kin: Kinematics) -> tuple[int, float, float,
                                                                       float, float]:
    """(forced, f1 re, im, f2 re, im): the unbalance m_u e omega_s^2 at 1X and the
    misalignment k_c delta at 2X as phasors of the shaft angle (docs/model.md)."""
    f = params.forcing
    w = 2.0 * math.pi * kin.shaft_hz
    a1 = f.unbalance * w * w
    a2 = f.coupling_stiffness * f.misalignment if w > 0.0 else 0.0
    p1, p2 = math.radians(f.unbalance_phase_deg), math.radians(f.misalignment_phase_deg)
    forced = int(a1 > 0.0 or a2 > 0.0)
    return (forced, a1 * math.cos(p1), a1 * math.sin(p1), a2 * math.cos(p2),
            a2 * math.sin(p2))


def _load_share(params: ModelParameters, formulation: str, forced: int) -> float:
    """The share of the shaft force that the bearing's quasi-static load follows
    (DynamicsConstants.share): forcing.bearing_share in the rig load path with
    forcing.load_following, else 0 (the grounded and paper load paths split a shaft force
    between their springs by stiffness, and the table stays at F_r: docs/model.md)."""
    f = params.forcing
    if not (forced and f.load_following and formulation == "rig"):
        return 0.0
    return float(f.bearing_share)


def _approach(k: BearingConstants, psi: float) -> float:
    """Ring approach x_q (m) of Eq. 22 at cage angle psi."""
    n = k.n_balls
    return float(quasi_static(psi, k, -1.0, np.empty(n), np.empty(n), np.empty(n))[0])


def ball_deviations(params: ModelParameters) -> np.ndarray:
    """Each ball's diameter deviation (m) from bearing.ball_size_spread (seeded), or zeros."""
    b = params.bearing
    if b.ball_size_spread <= 0.0:
        return np.zeros(b.n_balls)
    rng = np.random.Generator(np.random.PCG64([b.ball_size_seed, 11]))
    return rng.standard_normal(b.n_balls) * b.ball_size_spread


class BallLoad:
    """Quasi-static load (N) of ball ``ball`` (0-based) standing at angle psi: the bearing's
    balls at psi + (j - ball) phi_s (Eq. 22) under the radial load ``load`` (None: F_r), the
    BallForce the faults call. With diameter deviations, ball j's offset is smaller by
    delta_j / 2 (a larger ball closes the clearance); compiled (kernels/quasi_static.
    ball_force): a stream with varying loads solves it at every impact. :meth:`grid`: the
    same over a grid of angles and loads, in one compiled loop."""

    def __init__(self, k: BearingConstants, deltas: np.ndarray | None = None) -> None:
        self.k = k
        self.deltas = np.zeros(k.n_balls) if deltas is None else deltas

    def __call__(self, psi: float, ball: int = 0, load: float | None = None) -> float:
        k = self.k
        return float(ball_force(float(psi), k, self.deltas, int(ball),
                                float(k.radial_load if load is None else load)))

    def grid(self, psis: np.ndarray, loads: np.ndarray, ball: int = 0) -> np.ndarray:
        """[load, angle] -> the load of ball ``ball`` at each angle under each load."""
        psis, loads = (np.ascontiguousarray(v, dtype=np.float64) for v in (psis, loads))
        out = np.empty((loads.shape[0], psis.shape[0]))
        ball_force_grid(psis, loads, self.k, self.deltas, int(ball), out)
        return out
