"""The compiled kernels' arguments, bundled: plain numbers and arrays in SI units.

Each tuple is built once per parameter set (``physics.derived``) or per call
(``physics.simulator``) and passed whole, so a kernel signature reads as what it uses.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

#: most defects of one kind on the outer race (``defect.count``)
MAX_OUTER = 8


class OuterRaceConstants(NamedTuple):
    """Localized outer-race defects as the quasi-static solve sees them (faults.outer_race):
    ``count`` defects of one size, at the entries ``entry[:count]`` (tuples of MAX_OUTER)."""

    count: int              # defects modelled (0: none)
    kn: float               # K_n of a ball whose outer contact is the defect edge (N/m^1.5)
    entry: tuple            # psi_l = alpha - theta_d / 2 of each defect (rad)
    theta_d: float          # angular span of a defect (rad)
    sink_st: tuple          # sqrt(rf) * T of Eq. 29 per defect, <= 0 for an unloaded ball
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
    forced: int       # 1 when a shaft force acts (forcing.*)
    f1_re: float      # 1X shaft force: Re(f1 e^(i theta)) N, theta the shaft angle
    f1_im: float
    f2_re: float      # 2X shaft force: Re(f2 e^(2 i theta)) N
    f2_im: float
    #: share of the shaft force the bearing's quasi-static load follows (forcing.
    #: load_following, rig only; 0: Eq. 22 at F_r): the load is F_r + share x the force
    share: float


class Phase(NamedTuple):
    """The timeline (physics.schedule): step n starts at t = n dt with cage angle
    psi_ref + w_dt m + w_acc m^2 / 2 + w_dt slip (U(n) - u_ref), m = n - n_ref, and shaft
    angle th_ref + ws_dt m + ws_acc m^2 / 2."""

    dt: float
    n_ref: int
    psi_ref: float
    w_dt: float             # omega_c dt (rad per step)
    w_acc: float            # alpha_c dt^2 (rad per step^2; 0 but during a speed ramp)
    slip: float             # sigma of the cage speed (0: no slip)
    knot_steps: int         # steps per knot of the slip clock
    knot0: int              # first knot in cum, xi
    u_ref: float            # U(n_ref)
    cum: np.ndarray         # U at the start of knots knot0, knot0 + 1, ...
    xi: np.ndarray          # slope of U over those knots
    th_ref: float           # shaft angle at n_ref (rad)
    ws_dt: float            # omega_s dt
    ws_acc: float           # alpha_s dt^2


#: intervals of a window's coefficient table (a window lasts 0.1-1 ms: 2-20 steps per point)
WINDOW_GRID = 512


class Windows(NamedTuple):
    """Intervals in which a moving defect (inner race, ball) holds a ball: Eq. 22 is solved
    directly there with the defect's sink on that ball (faults/). Sorted by start."""

    t0: np.ndarray          # entry (s)
    t1: np.ndarray          # exit (s)
    ball: np.ndarray        # ball index (0-based: at psi + ball phi_s), int64
    theta_d: np.ndarray     # angular span crossed between t0 and t1 (rad)
    s_t: np.ndarray         # sqrt(rf) T of Eq. 29 (<= 0: no sink)
    ratio: np.ndarray       # sin beta = ratio sin theta
    q: np.ndarray           # h = q (1 - cos beta) + p (1 - cos theta)
    p: np.ndarray
    kn: np.ndarray          # K_n of the ball while in the defect
    #: (n, WINDOW_GRID + 1, 4): the formulation's c0, c1, c2, N_LZ over each window (Eq. 22
    #: solved with the sink, kernels/quasi_static.fill_window_tables), for the fast paths
    table: np.ndarray

    @staticmethod
    def empty() -> "Windows":
        z = np.zeros(0)
        return Windows(z, z, np.zeros(0, dtype=np.int64), z, z, z, z, z, z,
                       np.zeros((0, WINDOW_GRID + 1, 4)))

    @staticmethod
    def concatenate(parts: list["Windows"]) -> "Windows":
        parts = [w for w in parts if w.t0.shape[0]]
        if len(parts) <= 1:
            return parts[0] if parts else Windows.empty()
        cat = [np.concatenate([w[i] for w in parts]) for i in range(len(Windows._fields))]
        order = np.argsort(cat[0], kind="stable")
        return Windows(*(a[order] for a in cat))

    def select(self, keep: np.ndarray) -> "Windows":
        return Windows(*(a[keep] for a in self))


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


class Events(NamedTuple):
    """What makes a step explicit: impact pulses, moving-defect windows, and both merged into
    the intervals ``busy`` (t0, duration) that the fast path steps around."""

    pulses: Pulses
    windows: Windows
    busy: Pulses


class Tables(NamedTuple):
    """Quasi-static coefficients on a phase grid, and the RK4 step maps (linear_map)."""

    spacing: float          # phi_s: the tables cover one ball spacing
    table: np.ndarray       # (n_grid + 1, 4): the formulation's c0, c1, c2 (= C_e), N_LZ
    n_grid: int
    maps: np.ndarray        # (n_map + 1, MAP_COLUMNS)
    n_map: int
    forced: np.ndarray      # (n_map + 1, 4): the step's response to a unit shaft force
    #: with a load that follows the shaft force (DynamicsConstants.share): the step's
    #: response to a unit force between the rings (+1 on the housing, -1 on the shaft;
    #: n_map + 1, 4), and the shifts of c0, c1, c2
    #: (x_q, K_b, C_e) from F_r to F_r + L on a grid of n_shift + 1 cage phases over the
    #: spacing x the loads L = load_min + i load_step, i = 0 .. n_loads - 1
    #: (quasi_static.build_shift_table)
    between: np.ndarray
    shift: np.ndarray       # (n_shift + 1, n_loads + 2, 4): the ends extended
    n_shift: int
    load_min: float
    load_step: float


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

    def between(self, i: int, j: int) -> "Outputs":
        """Rows i..j-1 (views: a kernel writing them writes these arrays)."""
        cut = [a[i:j] if self.full else a for a in (self.xs, self.vs, self.xh, self.vh)]
        return Outputs(self.full, *cut, self.a_s[i:j], self.a_h[i:j], self.n_lz[i:j],
                       self.ce[i:j] if self.full else self.ce)
