"""What the simulator returns: chunks of per-step arrays and the impacts in them."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class ImpactEvents:
    """Impacts whose contact starts in a chunk."""

    t: np.ndarray            # start of the contact: ball at the defect centre (s)
    ball: np.ndarray         # ball number, 1..Z (paper numbering)
    force: np.ndarray        # F_imp (N)
    x_cmax: np.ndarray       # maximum compression (m)
    velocity: np.ndarray     # striking velocity v_0 (m/s)
    duration: np.ndarray     # length of the force pulse (s)

    def __len__(self) -> int:
        return int(self.t.shape[0])

    @staticmethod
    def empty() -> "ImpactEvents":
        z = np.zeros(0)
        return ImpactEvents(z, np.zeros(0, dtype=np.int64), z, z, z, z)

    @staticmethod
    def concatenate(events: list["ImpactEvents"]) -> "ImpactEvents":
        if not events:
            return ImpactEvents.empty()
        return ImpactEvents(*(np.concatenate([getattr(e, f) for e in events])
                              for f in IMPACT_ARRAYS))

    def select(self, index: np.ndarray) -> "ImpactEvents":
        """The events at ``index`` (an index or mask array)."""
        return ImpactEvents(*(getattr(self, f)[index] for f in IMPACT_ARRAYS))


#: the arrays of ImpactEvents, in order
IMPACT_ARRAYS = ("t", "ball", "force", "x_cmax", "velocity", "duration")


@dataclass(frozen=True)
class Chunk:
    """Output of one call: every array has one row per RK4 step."""

    t0: float                 # time of the first step (s)
    dt: float                 # step (s)
    step0: int                # absolute index of the first step
    housing_accel: np.ndarray  # m/s^2
    shaft_accel: np.ndarray
    n_lz: np.ndarray           # balls in the load zone (quasi-static, Eq. 22)
    cage_angle: np.ndarray | None  # rad, ball 1 from the load line, unwrapped (None:
    #                                Simulator.cage_angle_output off)
    impacts: ImpactEvents = field(default_factory=ImpactEvents.empty)
    # recorded only with Simulator(record="all"), else None:
    housing_disp: np.ndarray | None = None  # m, from the unloaded position
    shaft_disp: np.ndarray | None = None
    housing_vel: np.ndarray | None = None   # m/s
    shaft_vel: np.ndarray | None = None
    squeeze_damping: np.ndarray | None = None  # total C_e on the load line (N s/m)
    #: shaft angle (rad, unwrapped) when the simulator is asked for it
    #: (Simulator.shaft_angle_output: the DAQ's once-per-revolution machine vibration), at
    #: the absolute steps of the chunk that are multiples of ``shaft_angle_stride``
    shaft_angle: np.ndarray | None = None
    shaft_angle_stride: int = 1
    #: steps whose accelerations were not finite, set to 0 (rest) before the simulator
    #: restarted at equilibrium (Simulator.step); 0 in every healthy run
    nonfinite: int = 0

    def __len__(self) -> int:
        return int(self.housing_accel.shape[0])

    @property
    def t(self) -> np.ndarray:
        return (self.step0 + np.arange(len(self))) * self.dt

    @staticmethod
    def concatenate(chunks: list["Chunk"]) -> "Chunk":
        first = chunks[0]
        arrays = {f: None if getattr(first, f) is None
                  else np.concatenate([getattr(c, f) for c in chunks]) for f in ARRAYS}
        return Chunk(first.t0, first.dt, first.step0, **arrays,
                     shaft_angle_stride=first.shaft_angle_stride,
                     impacts=ImpactEvents.concatenate([c.impacts for c in chunks]),
                     nonfinite=sum(c.nonfinite for c in chunks))


#: per-step arrays of a Chunk, in output order
ARRAYS = ("housing_accel", "shaft_accel", "n_lz", "cage_angle", "shaft_angle", "housing_disp",
          "shaft_disp", "housing_vel", "shaft_vel", "squeeze_damping")
