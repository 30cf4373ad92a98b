"""The derived model: every constant the kernels need, computed once from parameters.

This is where the parameter dataclasses become plain floats (SI units): contact
constants (Eq. 18), film thickness (Eq. 33), damping law (Eq. 32), defect
geometry (Eq. 1-3) and the impact of Eq. 9-16.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import contact, lubrication
from .defect import DefectGeometry, Impact, defect_geometry, impact
from .kernels import KernelConstants, Structure, ball_loads
from .kinematics import Kinematics, kinematics
from .parameters import ModelParameters

#: 'paper' calibration: K_n of a ball between both races that reproduces the N_LZ
#: switch of Fig. 10c (1 -> 2 at psi = 0.29638 rad, 100 N, 1500 rpm) with this
#: model's film thickness; see docs/validation.md for the fit.
PAPER_KN = 1.1703e11
#: 'paper' calibration: K_n of the ball on the defect edge that gives
#: x_c,max = 7.173 um in Fig. 14 (1500 rpm, 1000 N) with this model's v_0 and F_co.
PAPER_KN_EDGE = 8.219e10


@dataclass(frozen=True)
class Model:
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
    geometry: DefectGeometry | None
    impact: Impact | None
    impact_projection: float
    constants: KernelConstants
    structure: Structure

    @property
    def spacing(self) -> float:
        return 2.0 * math.pi / self.params.bearing.n_balls

    @property
    def outer_race_radius(self) -> float:
        b = self.params.bearing
        return (b.pitch_diameter + b.ball_diameter) / 2.0

    @property
    def defect_center(self) -> float:
        return math.radians(self.params.defect.angle_deg)


def derive(params: ModelParameters) -> Model:
    """Compute every derived constant of ``params``."""
    b, mat, lub, d, s = (params.bearing, params.material, params.lubricant, params.defect,
                         params.structure)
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
                                          kin.rolling_speed, film_load)
               for c, el in ((ci, ei), (co, eo)))
    damping = lubrication.damping_coefficient([(ci, ei), (co, eo)], e_eff, lub.viscosity,
                                              lub.pressure_viscosity, kin.rolling_speed)
    offset = b.clearance / 2.0 + film
    spacing = 2.0 * math.pi / b.n_balls
    r_o = (b.pitch_diameter + b.ball_diameter) / 2.0
    alpha = math.radians(d.angle_deg)

    healthy = KernelConstants(b.n_balls, spacing, params.radial_load, kn, kn_def, offset,
                              damping, lubrication.DAMPING_LOAD_EXPONENT, 0, 0.0, 0.0, 0.0,
                              0.0, 0.0)
    geometry = imp = None
    constants = healthy
    projection = 0.0
    if d.enabled:
        geometry = defect_geometry(b.ball_diameter, r_o, d.length, d.edge_radius)
        entry = alpha - geometry.theta_d / 2.0
        f_co = _ball_force(healthy, entry)
        imp = impact(f_co, b.ball_mass, b.ball_diameter / 2.0, r_o, b.pitch_diameter,
                     kin.cage_speed, kin.ball_spin_speed, geometry, kn_edge)
        t_half = geometry.theta_d / 2.0 / kin.cage_speed
        s_t = math.sqrt(imp.rf) * t_half if f_co > 0.0 else 0.0
        constants = healthy._replace(defect_on=1, defect_entry=entry, theta_d=geometry.theta_d,
                                     sink_st=s_t, sink_ratio=geometry.sink_ratio,
                                     sink_radius=geometry.sink_radius)
        # the edge pushes the outer ring along O_B -> O_t: eta ahead of the radius at alpha
        projection = math.cos(alpha + geometry.eta)
    structure = Structure(1.0 / s.shaft_mass, 1.0 / s.housing_mass, s.shaft_stiffness, s.shaft_damping,
                          s.housing_damping, params.radial_load)
    return Model(params, kin, e_eff, kn_i, kn_o, kn_e, kn, kn_def, kn_edge, film, film_load,
                 offset, damping, geometry, imp, projection, constants, structure)


def _ball_force(k: KernelConstants, psi: float) -> float:
    """Quasi-static load (N) of ball 1 at cage angle psi on the healthy raceway."""
    n = k.n_balls
    forces = np.zeros(n)
    ball_loads(psi, k, np.empty(n), np.empty(n), np.empty(n), forces)
    return float(forces[0])
