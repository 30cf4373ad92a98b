"""Model parameters: frozen dataclasses in SI units, validated on construction.

The dataclass fields are the single source of truth for every model parameter:
their default, unit, valid range, description and the source of the default.
The CLI and the ROS node both read them through :func:`parameter_specs`, and
parameter files use the flat dotted names it yields (``speed_rpm``,
``defect.length``, ``bearing.clearance``, ...).

Defaults are the paper's Table 1 (SKF BB1B420204) and Table 2 (defect); values
the paper does not give carry their own source in ``Spec.source``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping

from .. import specs
from ..errors import DefectModelError, ParameterError
from ..specs import ParameterEntry
from ..specs import param as _p
from . import geometry

TABLE1 = "paper Table 1 (SKF BB1B420204)"
#: names of the formulations (physics/formulations/, whose registry a test checks against
#: this list; kept here so that parameters import without the compiled kernels)
FORMULATIONS = ("rig", "grounded", "paper")
#: geometry of Table 1, to which the 'paper' contact calibration is fitted
TABLE1_GEOMETRY = {"bearing.pitch_diameter": 32.94e-3, "bearing.ball_diameter": 8.7e-3,
                   "bearing.n_balls": 7, "bearing.clearance": 10e-6,
                   "bearing.inner_groove_curvature": 0.52,
                   "bearing.outer_groove_curvature": 0.52, "defect.edge_radius": 1e-5}
TABLE2 = "paper Table 2"


@dataclass(frozen=True)
class BearingGeometry:
    """Deep-groove ball bearing geometry (paper Table 1)."""

    pitch_diameter: float = _p(32.94e-3, "Pitch diameter D_p", "m", 1e-3, 2.0, TABLE1)
    ball_diameter: float = _p(8.7e-3, "Ball diameter d_b", "m", 1e-4, 0.5, TABLE1)
    n_balls: int = _p(7, "Number of balls Z", "1", 3, 60, TABLE1)
    clearance: float = _p(10e-6, "Diametral clearance p_d", "m", -50e-6, 1e-3, TABLE1)
    ball_mass: float = _p(
        0.0, "Mass of one ball m_b; 0: from the ball diameter and material.density "
        "(2.707 g for Table 1's 8.7 mm ball, whose mass Table 1 gives as 2.7 g)", "kg", 0.0, 50.0,
        "derived; " + TABLE1 + " gives 0.0027 for its ball (the paper's scenarios set it)")
    ball_size_spread: float = _p(
        0.0, "Standard deviation of the balls' effective diameters (size, waviness): each "
        "ball then carries its own load, so the impacts vary once per cage revolution (FTF); "
        "it acts on the impacts (the load distribution's table keeps nominal balls)", "m",
        0.0, 20e-6, "off; ISO 3290-1:2014 Table 1, the lot diameter variation V_DwL (the "
        "range of a bearing's balls, about 3 standard deviations for nine): grade G10 "
        "0.5 um, G28 1.4 um (docs/model.md)")
    ball_size_seed: int = _p(0, "Seed of the balls' diameter deviations", "", 0, 2 ** 31 - 1)
    inner_groove_curvature: float = _p(
        0.52, "Inner groove radius / ball diameter f_i", "1", 0.5, 0.6,
        "not in the paper; 0.52 is the usual deep-groove value (Harris & Kotzalas, "
        "Rolling Bearing Analysis, 5th ed., Vol. 1, Ch. 2: 0.515-0.53)", lo_open=True)
    outer_groove_curvature: float = _p(
        0.52, "Outer groove radius / ball diameter f_o", "1", 0.5, 0.6,
        "not in the paper; as inner_groove_curvature", lo_open=True)


@dataclass(frozen=True)
class Material:
    """Elastic constants of rings and balls (the same through-hardened steel)."""

    youngs_modulus: float = _p(
        208e9, "Young's modulus E of rings and balls", "Pa", 1e9, 1e12,
        "not in the paper; AISI 52100 bearing steel (Harris & Kotzalas, Vol. 1, Table 5.1)")
    poisson_ratio: float = _p(
        0.3, "Poisson ratio nu of rings and balls", "1", 0.0, 0.5,
        "not in the paper; AISI 52100 bearing steel (Harris & Kotzalas, Vol. 1, Table 5.1)")
    density: float = _p(
        7830.0, "Density of the balls (bearing.ball_mass = 0 derives the mass from it)",
        "kg/m^3", 1000.0, 20000.0,
        "not in the paper; AISI 52100 bearing steel, 7.83 g/cm^3 (Harris & Kotzalas, Vol. 1, "
        "Table 5.1)")


@dataclass(frozen=True)
class Lubricant:
    """Lubricant of the EHL film (Eq. 32-33)."""

    viscosity: float = _p(
        0.098, "Dynamic viscosity eta_0 at atmospheric pressure", "Pa s", 1e-4, 10.0,
        "not in the paper (lithium NLGI-2 grease, Sec. 4.1); base oil of a general-purpose "
        "lithium NLGI-2 grease, 110 mm^2/s at 40 C x 890 kg/m^3 (SKF LGMT 2 data sheet)",
        lo_open=True)
    pressure_viscosity: float = _p(
        2.2e-8, "Pressure-viscosity coefficient xi", "m^2/N", 1e-9, 1e-7,
        "not in the paper; mineral oil, Hamrock, Schmid & Jacobson, Fundamentals of Machine "
        "Elements (1.5-2.5e-8 m^2/N)")
    min_film: float = _p(
        0.1e-6, "Smallest film thickness of one contact in Eq. 32-33: the film does not thin "
        "below the composite surface roughness, so the squeeze-film damping stays finite as "
        "the speed goes to zero (docs/model.md, standstill)", "m", 1e-9, 1e-5,
        "not in the paper; composite roughness of ground races and balls, 0.05-0.2 um "
        "(Harris & Kotzalas, Vol. 2, Ch. 4)")


@dataclass(frozen=True)
class Defect:
    """Localized outer-race defect (paper Table 2, Eq. 1-3)."""

    enabled: bool = _p(True, "Outer-race defect present", "", source=TABLE2)
    angle_deg: float = _p(30.0, "Angle alpha of the defect centre from the load line, "
                          "in the direction of cage rotation", "deg", -180.0, 180.0, TABLE2)
    length: float = _p(1e-3, "Defect length a_d (circumferential)", "m", 1e-6, 20e-3, TABLE2)
    depth: float = _p(0.5e-3, "Defect depth h_d; must exceed the critical depth of Eq. 3",
                      "m", 1e-7, 20e-3,
                      "Table 2 says only > h_d,crit; 0.5 mm is the EDM depth of Sec. 4.1")
    edge_radius: float = _p(1e-5, "Radius r_d of the rounded defect edges", "m", 1e-7, 1e-3,
                            TABLE2)
    count: int = _p(1, "Number of outer-race defects of this size (several spalls)", "1", 1, 8,
                    "one, as in the paper; more: docs/model.md, several defects")
    spacing_deg: float = _p(90.0, "Angle between neighbouring outer-race defects (count > 1), "
                            "in the direction of cage rotation", "deg", 0.1, 359.9,
                            "no source: a user's choice (Tandon & Choudhury 1999 review two "
                            "spalls as two sources at their own angles)")


_SIZE = ("as the outer race (defect.*); the 0.007 in (0.178 mm) seeded faults of the CWRU rig "
         "are the common dataset size")


def _length(direction: str):
    return _p(1e-3, f"Defect length ({direction})", "m", 1e-6, 20e-3, _SIZE)


def _depth(body: str):
    return _p(0.5e-3, f"Defect depth; must exceed the deepest sink of {body}", "m", 1e-7,
              20e-3, "as defect.depth")


def _edge_radius():
    return _p(1e-5, "Radius of the rounded defect edges", "m", 1e-7, 1e-3,
              "as defect.edge_radius (" + TABLE2 + ")")


@dataclass(frozen=True)
class InnerDefect:
    """Localized inner-race defect: it turns with the shaft (docs/model.md, inner race)."""

    enabled: bool = _p(False, "Inner-race defect present", "",
                       source="off: the paper models the outer race only")
    angle_deg: float = _p(0.0, "Angle of the defect centre from the load line at t = 0, in the "
                          "direction of shaft rotation (it turns with the shaft)", "deg",
                          -180.0, 180.0, "no source: a user's choice")
    length: float = _length("circumferential")
    depth: float = _depth("the ball")
    edge_radius: float = _edge_radius()
    count: int = _p(1, "Number of inner-race defects of this size", "1", 1, 8, "one")
    spacing_deg: float = _p(90.0, "Angle between neighbouring inner-race defects (count > 1)",
                            "deg", 0.1, 359.9, "no source: a user's choice")


#: the shortest sweep of a wandering spin axis (s): a few of the ball's spin turns at speed
MIN_AXIS_SWEEP = 0.01


@dataclass(frozen=True)
class BallDefect:
    """Localized defect on one rolling element: it strikes both races (docs/model.md)."""

    enabled: bool = _p(False, "Rolling-element (ball) defect present", "",
                       source="off: the paper models the outer race only")
    ball: int = _p(1, "Which ball carries the defect (1 .. Z, ball 1 on the load line at t = 0)",
                   "1", 1, 60, "no source: a user's choice")
    angle_deg: float = _p(90.0, "Spin angle of the defect from the ball's outer-race contact at "
                          "t = 0", "deg", -180.0, 180.0, "no source: a user's choice")
    length: float = _length("along the rolling direction")
    depth: float = _depth("a race into it")
    edge_radius: float = _edge_radius()
    axis_sweep: float = _p(
        0.0, "Time in which the ball's wandering spin axis carries the defect once across "
        "the ball (back and forth, at a seeded rate that changes every sweep): the defect "
        "meets the races only while it lies on the rolling track (its half-length of the "
        "track's equator); 0: a fixed axis, the defect on the track at every turn; else at "
        "least 0.01 s", "s", 0.0, 100.0,
        "0: a fixed axis, as the models of a ball defect assume; a ball's spin axis is not "
        "fixed, so its defect need not meet the races at every turn (Smith & Randall, MSSP "
        "64-65 (2015) 100-131, on the CWRU ball records); no source for the time "
        "(docs/model.md, ball)")
    roughness: float = _p(
        0.0, "Rough rolling of the damaged ball: white noise in the housing's acceleration "
        "while the ball is loaded, of this density at its most loaded position and as the "
        "cube root of its quasi-static load elsewhere (the contact's Hertzian stiffness)",
        "(m/s^2)/sqrt(Hz)", 0.0, 10.0,
        "off; no model gives one: identified from the CWRU ball record (docs/validation.md, "
        "A real machine)")
    seed: int = _p(0, "Seed of the spin axis' wander and of the rough rolling", "", 0,
                   2 ** 31 - 1)


@dataclass(frozen=True)
class Slip:
    """Random fluctuation of the cage speed: impact spacing jitters (cyclostationary)."""

    std: float = _p(0.0, "Relative standard deviation of the cage speed (0: pure rolling, as the "
                    "paper's assumption 14); 0.01-0.02 is typical", "1", 0.0, 0.1,
                    "off as in the paper; 1-2 %: Randall & Antoni, MSSP 25 (2011) 485-520, "
                    "Sec. 2.1; Ho & Randall, MSSP 14 (2000) 763-788")
    correlation_time: float = _p(
        0.1, "Time over which the cage speed keeps one random value (piecewise constant)", "s",
        1e-3, 10.0, "no source: of the order of a cage revolution (0.1 s at 1500 rpm); "
        "longer than a ball pass, so the impact-interval spread equals slip.std")
    seed: int = _p(0, "Seed of the slip sequence", "", 0, 2 ** 31 - 1)


@dataclass(frozen=True)
class Forcing:
    """Forces of the rotor on the shaft along the load line (docs/model.md, shaft forcing)."""

    unbalance: float = _p(0.0, "Unbalance m_u e (mass times eccentricity): a 1X force "
                          "m_u e omega_s^2", "kg m", 0.0, 1.0,
                          "off; ISO 21940-11 grade G 6.3 allows e omega = 6.3 mm/s")
    unbalance_phase_deg: float = _p(0.0, "Angle of the unbalance from the load line at t = 0",
                                    "deg", -180.0, 180.0)
    misalignment: float = _p(0.0, "Parallel misalignment delta of the coupling: a 2X force "
                             "k_c delta", "m", 0.0, 1e-2,
                             "off; lumped 2X coupling reaction, Redmond & Al-Hussain, "
                             "J. Sound Vib. 249 (2002) 483-498")
    coupling_stiffness: float = _p(1e6, "Lateral stiffness k_c of the flexible coupling",
                                   "N/m", 0.0, 1e10,
                                   "not in the paper; jaw/elastomer couplings 1e5-1e7 N/m "
                                   "(manufacturers' data)")
    misalignment_phase_deg: float = _p(0.0, "Angle of the 2X force from the load line at t = 0",
                                       "deg", -180.0, 180.0)
    side_load: float = _p(
        0.0, "Static load across the load line where a defect strikes (+ toward 90 deg): "
        "the impacts and the rough rolling meet the resultant of F_r and it", "N",
        -1e6, 1e6, "off; a coupling's static misalignment reaction or a belt's pull")
    bearing_share: float = _p(
        0.0, "Share of the shaft forcing in the bearing's load where a defect strikes: the "
        "impacts meet F_r + share x the 1X/2X force (0: the impacts meet F_r, as before)",
        "1", 0.0, 1.0,
        "off; a rotor on two bearings carries its forces through them (statics: the other "
        "bearing's span share), which the 2-DOF model's shaft spring k_s does not represent "
        "(docs/model.md, shaft forcing)")
    load_following: bool = _p(
        True, "In the rig load path, the bearing's quasi-static load follows the rotor's "
        "force too: Eq. 22 (the load zone, a defect's sink) solved at F_r + share x the "
        "1X/2X force, the other share on the shaft's support (false: Eq. 22 at F_r, the "
        "share in the impacts only, as before 2026-12-21)", "",
        source="docs/model.md, the load that turns: the statics of a rotor on two "
        "bearings; Harris & Kotzalas, Rolling Bearing Analysis (2007), Ch. 7 (the load "
        "distribution at the applied load)")


@dataclass(frozen=True)
class Ramp:
    """How a commanded speed or load change is applied (docs/model.md, ramps)."""

    speed_rate: float = _p(0.0, "Rate of a commanded speed change (0: a step at the next "
                           "chunk, as before)", "rpm/s", 0.0, 1e6,
                           "no source: a motor drive's acceleration ramp is set by the user")
    load_rate: float = _p(0.0, "Rate of a commanded load change (0: a step at the next chunk)",
                          "N/s", 0.0, 1e9, "no source: the user's load actuator")
    interval: float = _p(0.02, "Step of the staircase on which the load, the film and the "
                         "impacts follow a ramp (the shaft and cage phases follow it "
                         "continuously)", "s", 1e-3, 1.0,
                         "no source: a drive's speed loop runs at 1-10 ms; 20 ms keeps the "
                         "table rebuilds below the cost of simulating the ramp")


@dataclass(frozen=True)
class Growth:
    """Defect growth with time, for run-to-failure streams (docs/model.md)."""

    law: str = _p("none", "How every defect's length grows: 'none', 'linear' "
                  "(L0 + rate t) or 'exponential' (L0 exp(t / time_constant))", "",
                  choices=("none", "linear", "exponential"), source="off")
    rate: float = _p(1e-6, "Growth rate of the linear law", "m/s", 0.0, 1.0,
                     "no source: accelerated-life tests grow spalls by mm over hours")
    time_constant: float = _p(3600.0, "Time constant of the exponential law", "s", 1.0, 1e9,
                              "no source: spall growth is roughly exponential (Paris law), "
                              "Kotzalas & Harris, STLE Tribol. Trans. 44 (2001) 609-615")
    max_length: float = _p(5e-3, "Length at which growth stops", "m", 1e-6, 20e-3,
                           "no source: the multi-impact regime begins near the ball size")
    interval: float = _p(1.0, "Time between updates of the defect size", "s", 1e-2, 3600.0,
                         "no source: the size changes slowly next to a ball pass")


@dataclass(frozen=True)
class Structure:
    """Lumped shaft and housing of the 2-DOF model (Fig. 7b, Table 1).

    The housing stiffness k_h ties the housing to the ground in the 'grounded' and 'paper'
    formulations; in the 'rig' the housing carries the dead load F_r and hangs on the balls,
    and k_h has no effect there (docs/model.md, Eq. 30).
    """

    shaft_mass: float = _p(0.375, "Mass m_s of inner ring and overhung shaft", "kg",
                           1e-3, 1e4, TABLE1 + ": 0.210 + 0.165")
    housing_mass: float = _p(1.335, "Mass m_h of outer ring and housing", "kg",
                             1e-3, 1e4, TABLE1 + ": 0.445 + 0.890")
    shaft_stiffness: float = _p(4.667e8, "Shaft stiffness k_s", "N/m", 1e3, 1e13, TABLE1)
    housing_stiffness: float = _p(
        1.451e10, "Housing stiffness k_h to the ground (formulations 'grounded' and 'paper')",
        "N/m", 1e3, 1e14, TABLE1)
    shaft_damping: float = _p(24.76, "Shaft material damping c_s (Eq. 31)", "N s/m",
                              0.0, 1e7, TABLE1)
    housing_damping: float = _p(769.78, "Housing material damping c_h (Eq. 31)", "N s/m",
                                0.0, 1e7, TABLE1)
    cross_axis: float = _p(
        0.0, "Cross-axis transmission kappa: how much of an impact's part across the load "
        "line the housing carries to it (the load-line pulse is sqrt(cos^2 + kappa^2 sin^2) "
        "of the impact; 0: the 1-D projection cos, the paper's model)", "1", 0.0, 1.0,
        "0: the paper; a real housing's two radial directions ring through different modes "
        "(docs/model.md, cross-axis transmission)")


@dataclass(frozen=True)
class Contact:
    """Load-deflection constants of the ball contacts (Eq. 17-18)."""

    calibration: str = _p(
        "hertz", "Where the load-deflection constants come from: 'hertz' computes them "
        "from geometry and material (Eq. 18); 'paper' uses the constants calibrated to "
        "Fig. 10c and Fig. 14 (docs/validation.md)", "", choices=("hertz", "paper"))
    load_deflection_constant: float = _p(
        0.0, "Override of K_n of a ball between both races (inner and outer contact in "
        "series); 0 keeps the calibration's value", "N/m^1.5", 0.0, 1e14)
    edge_load_deflection_constant: float = _p(
        0.0, "Override of K_n of the ball on the rounded defect edge (Eq. 10, 16); "
        "0 keeps the calibration's value", "N/m^1.5", 0.0, 1e14)
    impact_load: str = _p(
        "paper", "What the trailing-edge impact's force pulse carries (Eq. 16): 'paper', Eq. 16 "
        "as printed, the ball's static load F_co working through the compression as a dead "
        "weight (F_imp >= 2.5 F_co however slow the strike) on top of the load the sink's exit "
        "restores; 'kinetic', the Hertz impact of the striking velocity v_0 alone (Johnson, "
        "Contact Mechanics, 1985, Sec. 11.4), the static load being the quasi-static solve's "
        "(docs/model.md, the impact's static term); 'static', Eq. 16 without the striking "
        "velocity, the ball's load put back on the edge's Hertz contact: F_imp = 2.5 F_co "
        "cos(eta), an impact that vanishes with the ball's load (docs/model.md); "
        "'unloaded', the static reading on the part of the load the defect takes off the "
        "ball, F_co - K_d (delta - h)_+^1.5 with delta = (F_co / K_n)^(2/3): a defect "
        "shallower than the ball's approach strikes with a load growing as F_co^(1/3) h "
        "(K_d = K_n), a deeper one with the whole F_co (docs/model.md)", "",
        choices=("paper", "kinetic", "static", "unloaded"),
        source="docs/model.md")


@dataclass(frozen=True)
class ModelParameters:
    """Every input of the physics model. Construct, then it is valid."""

    speed_rpm: float = _p(1500.0, "Shaft (inner ring) speed N_s; 0 is standstill (static load, "
                          "no impacts)", "rpm", 0.0, 20000.0, TABLE1)
    radial_load: float = _p(100.0, "Radial load F_r on the housing", "N", 0.0, 1e6,
                            TABLE1, lo_open=True)
    dt: float = _p(5e-7, "RK4 time step (up to 2 us for offline runs at DAQ rates of tens "
                   "of kHz: docs/benchmarks.md, a longer step)", "s", 1e-9, 2e-6,
                   "paper Sec. 3: 0.5 us")
    formulation: str = _p(
        "rig", "Equations of motion and load path (docs/model.md, Eq. 30): 'rig', the paper's "
        "dead-weight rig, the housing hanging on the balls; 'grounded', the housing on k_h to "
        "the ground and F_r through the shaft (most machines); 'paper', Eq. 30 as printed, "
        "switched linear ball springs (paper replication, not physical)", "",
        choices=FORMULATIONS, source="docs/model.md")
    bearing: BearingGeometry = field(default_factory=BearingGeometry)
    material: Material = field(default_factory=Material)
    lubricant: Lubricant = field(default_factory=Lubricant)
    defect: Defect = field(default_factory=Defect)
    inner_defect: InnerDefect = field(default_factory=InnerDefect)
    ball_defect: BallDefect = field(default_factory=BallDefect)
    slip: Slip = field(default_factory=Slip)
    forcing: Forcing = field(default_factory=Forcing)
    ramp: Ramp = field(default_factory=Ramp)
    growth: Growth = field(default_factory=Growth)
    structure: Structure = field(default_factory=Structure)
    contact: Contact = field(default_factory=Contact)

    def __post_init__(self) -> None:
        specs.validate_ranges(self)
        _check_consistency(self)

    # -- flat-name access -------------------------------------------------
    def to_flat(self) -> dict[str, Any]:
        """All parameters as ``{dotted_name: value}``."""
        return specs.to_flat(self)

    def with_updates(self, updates: Mapping[str, Any]) -> "ModelParameters":
        """A new validated instance with the given flat names changed."""
        return specs.with_updates(self, updates)


def parameter_specs(cls: type | None = None) -> list[ParameterEntry]:
    """Every model parameter (flat dotted name, default, type, spec)."""
    return specs.parameter_specs(cls or ModelParameters)


def from_flat(values: Mapping[str, Any]) -> ModelParameters:
    """Validated ModelParameters from ``{dotted_name: value}``; missing names keep defaults."""
    return specs.from_flat(values, ModelParameters)


def critical_depth(ball_diameter: float, length: float, edge_radius: float) -> float:
    """Critical defect depth h_d,crit (m): the ball's maximum sink, Eq. 1-3 and Eq. 23.

    Eq. 3 writes R_b (1 - cos eta_s); the sink of Eq. 23 at its deepest point is
    (R_b + r_d)(1 - cos eta_s). The larger of the two is used so that a valid
    depth is never reached by the sink.
    """
    rb = ball_diameter / 2.0
    s = (length / 2.0 + edge_radius) / (rb + edge_radius)
    if s >= 1.0:
        return math.inf
    eta = math.asin(s)
    return (rb + edge_radius) * (1.0 - math.cos(eta))


def ball_mass(p: ModelParameters) -> float:
    """m_b (kg): bearing.ball_mass, or from the diameter and the density when it is 0."""
    b = p.bearing
    if b.ball_mass > 0.0:
        return b.ball_mass
    return p.material.density * math.pi * b.ball_diameter ** 3 / 6.0


def describe_faults(p: ModelParameters) -> str:
    """The faults and imperfections of ``p`` in words (CLI and node messages)."""
    out = []
    for group, label in (("defect", "outer race"), ("inner_defect", "inner race"),
                         ("ball_defect", "rolling element")):
        d = getattr(p, group)
        if d.enabled:
            at = f"on ball {d.ball}" if group == "ball_defect" else f"at {d.angle_deg:g} deg"
            n = getattr(d, "count", 1)
            out.append(f"{label} {'x%d ' % n if n > 1 else ''}{at}, {d.length * 1e3:g} mm")
    if p.slip.std > 0.0:
        out.append(f"slip {p.slip.std * 100:g} %")
    if p.forcing.unbalance > 0.0 or p.forcing.misalignment > 0.0:
        out.append("shaft forcing")
    if p.growth.law != "none":
        out.append(f"{p.growth.law} growth")
    return "; ".join(out) or "none (healthy)"


def _check_consistency(p: ModelParameters) -> None:
    if p.contact.calibration == "paper":
        for name, value in TABLE1_GEOMETRY.items():
            got = specs.get_flat(p, name)
            if not math.isclose(got, value, rel_tol=1e-9):
                raise ParameterError(
                    "contact.calibration", "paper",
                    f"'hertz' with {name} = {got:g} (the 'paper' constants are fits to "
                    f"Table 1's bearing, {name} = {value:g})",
                    "they mean nothing for another geometry")
    b = p.bearing
    if b.ball_diameter >= b.pitch_diameter / 2.0:
        raise ParameterError(
            "bearing.ball_diameter", b.ball_diameter,
            f"< pitch_diameter / 2 = {b.pitch_diameter / 2:g} m",
            "the inner race radius D_p/2 - d_b/2 would not exceed the ball radius")
    spacing = b.pitch_diameter * math.sin(math.pi / b.n_balls)
    if b.ball_diameter >= spacing:
        raise ParameterError(
            "bearing.n_balls", b.n_balls,
            f"small enough that balls of {b.ball_diameter:g} m fit on the pitch circle "
            f"(chord {spacing:g} m)", "neighbouring balls would overlap")
    for group, kind in (("defect", geometry.OUTER), ("inner_defect", geometry.INNER),
                        ("ball_defect", geometry.BALL_OUTER), ("ball_defect", geometry.BALL_INNER)):
        _check_defect(p, group, kind)
    if p.ball_defect.enabled and p.ball_defect.ball > b.n_balls:
        raise ParameterError("ball_defect.ball", p.ball_defect.ball,
                             f"1 .. bearing.n_balls = {b.n_balls}")
    if 0.0 < p.ball_defect.axis_sweep < MIN_AXIS_SWEEP:
        raise ParameterError("ball_defect.axis_sweep", p.ball_defect.axis_sweep,
                             f"0 (a fixed axis) or {MIN_AXIS_SWEEP:g} .. 100 s",
                             "faster than a few spin turns per sweep is no wander")


def _check_defect(p: ModelParameters, group: str, kind: str) -> None:
    """A defect the model can represent: the body does not fall in (Eq. 1), one ball at a
    time per defect, defects of one group apart, deeper than the deepest sink (Eq. 3)."""
    d, b = getattr(p, group), p.bearing
    if not d.enabled:
        return
    try:
        g = geometry.defect_geometry(kind, b.pitch_diameter, b.ball_diameter, d.length,
                                     d.edge_radius)
    except ValueError:
        raise DefectModelError(
            f"{group}.length", d.length, f"< ball diameter {b.ball_diameter:g} m",
            "Eq. 1 has no solution: the ball would fall into the defect") from None
    phi_s = 2.0 * math.pi / b.n_balls
    if kind in (geometry.OUTER, geometry.INNER) and g.theta_d >= phi_s:
        raise DefectModelError(
            f"{group}.length", d.length,
            f"an angular span below the ball spacing {math.degrees(phi_s):.2f} deg",
            "two balls would be in the defect at once")
    count = getattr(d, "count", 1)
    if count > 1 and math.radians(d.spacing_deg) * (count - 1) + g.theta_d > 2.0 * math.pi:
        raise ParameterError(f"{group}.spacing_deg", d.spacing_deg,
                             f"<= {math.degrees(2 * math.pi - g.theta_d) / (count - 1):.4g} deg "
                             f"for {count} defects", "the defects would overlap")
    if count > 1 and math.radians(d.spacing_deg) <= g.theta_d:
        raise ParameterError(f"{group}.spacing_deg", d.spacing_deg,
                             f"> the span of one defect, {math.degrees(g.theta_d):.4g} deg",
                             "the defects would overlap")
    h_crit = (critical_depth(b.ball_diameter, d.length, d.edge_radius)
              if kind == geometry.OUTER else g.max_sink)
    if d.depth <= h_crit:
        raise DefectModelError(
            f"{group}.depth", d.depth, f"> critical depth {h_crit:.4g} m (Eq. 3)",
            "the ball would touch the defect bottom: the multi-impact regime of Sec. 2.1.2, "
            "which the paper does not model")
