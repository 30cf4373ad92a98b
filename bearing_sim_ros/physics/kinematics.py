"""Rolling kinematics of a radial ball bearing with a stationary outer ring.

Pure rolling (assumption 14), zero contact angle. Frequencies in Hz, angular
speeds in rad/s. At standstill every frequency is 0 and the ball-pass period infinite.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Kinematics:
    shaft_hz: float
    ftf: float      # cage (fundamental train) frequency
    bpfo: float     # ball pass frequency, outer race
    bpfi: float     # ball pass frequency, inner race
    bsf: float      # ball spin frequency about its own axis, relative to the cage
    cage_speed: float  # omega_c, rad/s
    ball_spin_speed: float  # 2 pi bsf, rad/s
    ball_pass_period: float  # 1 / bpfo, s (inf at standstill)
    rolling_speed: float  # mean entrainment velocity u_x of Eq. 33, m/s


def kinematics(speed_rpm: float, pitch_diameter: float, ball_diameter: float,
               n_balls: int) -> Kinematics:
    """Characteristic frequencies and speeds (Table 1: BPFO = 64.38 Hz at 1500 rpm)."""
    fs = speed_rpm / 60.0
    g = ball_diameter / pitch_diameter
    ftf = fs / 2.0 * (1.0 - g)
    bpfo = n_balls * ftf
    bpfi = n_balls * fs / 2.0 * (1.0 + g)
    bsf = pitch_diameter / (2.0 * ball_diameter) * fs * (1.0 - g * g)
    omega_s = 2.0 * math.pi * fs
    return Kinematics(
        shaft_hz=fs, ftf=ftf, bpfo=bpfo, bpfi=bpfi, bsf=bsf,
        cage_speed=2.0 * math.pi * ftf, ball_spin_speed=2.0 * math.pi * bsf,
        ball_pass_period=1.0 / bpfo if bpfo > 0.0 else math.inf,
        rolling_speed=omega_s * pitch_diameter * (1.0 - g * g) / 4.0)
