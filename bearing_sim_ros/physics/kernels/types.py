"""The compiled kernels' arguments, bundled: plain numbers and arrays in SI units.

Each tuple is built once per parameter set (``physics.derived``) or per call
(``physics.simulator``) and passed whole, so a kernel signature reads as what it uses.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class OuterRaceConstants(NamedTuple):
    """A localized outer-race defect as the quasi-static solve sees it (faults.outer_race)."""

    on: int                 # 1 when the defect is modelled
    kn: float               # K_n of a ball whose outer contact is the defect edge (N/m^1.5)
    entry: float            # psi_l = alpha - theta_d / 2 (rad)
    theta_d: float          # angular span of the defect (rad)
    sink_st: float          # sqrt(rf) * T of Eq. 29, <= 0 for an unloaded ball
    sink_ratio: float       # (R_o + r_d)/(R_b + r_d), Eq. 24
    sink_radius: float      # R_b + r_d, Eq. 23


class BearingConstants(NamedTuple):
    """The quasi-static bearing of Eq. 20-22 and Eq. 32 at one parameter set."""

    n_balls: int
    spacing: float          # phi_s = 2 pi / Z (rad)
    radial_load: float      # F_r (N)
    kn: float               # K_n of a ball on both raceways (N/m^1.5)
    offset: float           # p_d/2 + film thickness (m), Eq. 21
    damping_coef: float     # C of c_e,ball = C F^p (N s/m / N^p), Eq. 32-33
    damping_exp: float      # p
    outer: OuterRaceConstants


class DynamicsConstants(NamedTuple):
    """Constants of the equations of motion of one formulation (formulations/)."""

    formulation: int  # code of the formulation (formulations.REGISTRY)
    inv_ms: float     # 1 / m_s (1/kg): the kernels multiply, never divide
    inv_mh: float
    ks: float
    cs: float
    ch: float
    fr: float
    kh: float         # housing's spring to the ground (0 in the rig)
    static_s: float   # constant force on the shaft (N): -F_r (rig), k_s x_ref (grounded), 0
    static_h: float   # constant force on the housing (N): 0 (rig), F_r (grounded), -F_r (paper)
    reaction: float   # 1: F_imp acts between the rings; 0: on the housing alone (paper)
    k_ball: float     # 1.5 K_n^(2/3): the switched ball spring is k_ball (F_r/N_LZ)^(1/3) (paper)


class Phase(NamedTuple):
    """The cage's timeline (physics.schedule): step n starts at t = n dt with cage angle
    psi_ref + w_dt (n - n_ref)."""

    dt: float
    n_ref: int
    psi_ref: float
    w_dt: float             # omega_c dt (rad per step)


class Pulses(NamedTuple):
    """Impact force pulses: start (s), duration (s), load-line peak (N), sorted by start."""

    t0: np.ndarray
    duration: np.ndarray
    peak: np.ndarray

    @staticmethod
    def empty() -> "Pulses":
        z = np.zeros(0)
        return Pulses(z, z, z)

    @staticmethod
    def concatenate(parts: list["Pulses"]) -> "Pulses":
        parts = [p for p in parts if p.t0.shape[0]]
        if len(parts) <= 1:
            return parts[0] if parts else Pulses.empty()
        return Pulses(*(np.concatenate([p[i] for p in parts]) for i in range(3)))


class Tables(NamedTuple):
    """Quasi-static coefficients on a phase grid, and the RK4 step maps (linear_map)."""

    spacing: float          # phi_s: the tables cover one ball spacing
    table: np.ndarray       # (n_grid + 1, 4): the formulation's c0, c1, c2 (= C_e), N_LZ
    n_grid: int
    maps: np.ndarray        # (n_map + 1, MAP_COLUMNS)
    n_map: int


class Outputs(NamedTuple):
    """Per-step output arrays; displacements, velocities and C_e only when ``full``."""

    full: bool
    xs: np.ndarray
    vs: np.ndarray
    xh: np.ndarray
    vh: np.ndarray
    a_s: np.ndarray
    a_h: np.ndarray
    n_lz: np.ndarray
    ce: np.ndarray
