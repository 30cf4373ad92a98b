"""DAQ parameters (virtual acquisition and sensor), declared like the model's."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping

from .. import specs
from ..errors import ParameterError
from ..specs import ParameterEntry
from ..specs import param as _p

#: rates a DAQ user expects to work; any rate in the range does
COMMON_RATES = (640.0, 12e3, 25.6e3, 48e3, 51.2e3, 102.4e3, 2e6)


@dataclass(frozen=True)
class Sensor:
    """Accelerometer + ADC model (off: an ideal sensor)."""

    enabled: bool = _p(False, "Apply the sensor and ADC model", "")
    sensitivity: float = _p(0.0102, "Accelerometer sensitivity", "V/(m/s^2)", 1e-6, 10.0,
                            "PCB 353B01 (Sec. 4.1) nominal 100 mV/g", lo_open=True)
    noise_density: float = _p(2.5e-4, "Broadband noise density", "(m/s^2)/sqrt(Hz)", 0.0, 1.0,
                              "typical ICP accelerometer, ~25 ug/sqrt(Hz)")
    bias: float = _p(0.0, "Offset added to the acceleration", "m/s^2", -1e4, 1e4)
    adc_range: float = _p(5.0, "ADC full scale, +/-", "V", 1e-3, 100.0,
                          "NI-9250 (Sec. 4.1): +/- 5 V", lo_open=True)
    adc_bits: int = _p(24, "ADC resolution", "bit", 8, 32, "NI-9250: 24 bit")
    seed: int = _p(0, "Seed of the noise generator", "", 0, 2 ** 31 - 1)


_MODE_SRC = ("no source: a structure between the bearing and the sensor; the CWRU drive-end "
             "record rings at 3-4 kHz (docs/validation.md)")


def _hz(k: int, hz: float):
    return _p(hz, f"Frequency of transmission-path mode {k}", "Hz", 10.0, 1e6, _MODE_SRC,
              lo_open=True)


def _damping(k: int, damping: float):
    return _p(damping, f"Damping ratio of mode {k}", "1", 1e-4, 1.0,
              "no source: 0.01-0.05 is usual for bolted steel structures (Harris' Shock and "
              "Vibration Handbook, Ch. 36)")


def _participation(k: int):
    return _p(0.0, f"Participation of mode {k} in the sensor's reading (0: off); the sensor "
                   "reads g a + sum p_k M_k(a), M_k = T_k or R_k (mode_reading)", "1", -100.0,
              100.0, "off")


@dataclass(frozen=True)
class Transmission:
    """Structural modes between the outer ring and the accelerometer, and the machine's own
    broadband vibration (daq/transmission.py); off by default."""

    direct: float = _p(1.0, "Part g of the housing's own acceleration in the sensor's reading "
                       "(1: the sensor on the outer ring, the paper's model)", "1", 0.0, 10.0,
                       "1: the paper's model")
    mode_reading: str = _p(
        "absolute", "What the sensor reads of mode k: 'absolute', the absolute acceleration "
        "of the mode's mass, T_k(s) = (2 zeta_k w_k s + w_k^2) / (s^2 + 2 zeta_k w_k s + "
        "w_k^2) (1 below f_k, falling as (f_k / f)^2 above it): an accelerometer on a "
        "base-excited structure; 'relative', its motion relative to the housing, R_k(s) = "
        "s^2 / (s^2 + 2 zeta_k w_k s + w_k^2) = 1 - T_k (0 below f_k, 1 above it), the form "
        "until 2026-12-21 (daq/transmission.py)", "", choices=("absolute", "relative"),
        source="base excitation: Rao, Mechanical Vibrations (2011), Sec. 3.6; Harris' Shock "
        "and Vibration Handbook (2002), Ch. 2")
    mode1_hz: float = _hz(1, 3400.0)
    mode1_damping: float = _damping(1, 0.03)
    mode1_participation: float = _participation(1)
    mode2_hz: float = _hz(2, 1200.0)
    mode2_damping: float = _damping(2, 0.05)
    mode2_participation: float = _participation(2)
    mode3_hz: float = _hz(3, 8000.0)
    mode3_damping: float = _damping(3, 0.05)
    mode3_participation: float = _participation(3)
    machine_noise: float = _p(0.0, "Broadband vibration of the running machine at the housing "
                              "(white, before the transmission path)", "(m/s^2)/sqrt(Hz)",
                              0.0, 10.0, "off; machines run at 1e-3-1e-2 (m/s^2)/sqrt(Hz) "
                              "(docs/validation.md, A real machine)")
    noise_modulation: float = _p(
        0.0, "Depth m of a once-per-revolution modulation of the machine's vibration, "
        "n (1 + m cos(theta_s - phase)): rotor-borne sources (coupling, fan, rotor bars) vary "
        "with the shaft angle theta_s", "1", 0.0, 1.0,
        "off; no source for a value: identified per machine (docs/validation.md)")
    noise_modulation_phase_deg: float = _p(0.0, "Shaft angle of the modulation's maximum",
                                           "deg", -180.0, 180.0)
    band_noise: float = _p(0.0, "Machine vibration in a band at the sensor (the density at "
                           "the band's centre, through R_n(s) = 2 zeta_n w_n s / (s^2 + "
                           "2 zeta_n w_n s + w_n^2)); modulated like machine_noise",
                           "(m/s^2)/sqrt(Hz)", 0.0, 10.0,
                           "off; components elsewhere in the machine ring through their own "
                           "path. The CWRU files' value stands in for the normal record's "
                           "four lines at 4.0-4.4 kHz, 6x its broadband floor there "
                           "(docs/validation.md, the path measured from the records)")
    band_noise_hz: float = _p(4200.0, "Centre f_n of the band of band_noise", "Hz", 10.0, 1e6,
                              "no source: where the CWRU normal record's lines are (4.0-4.4 kHz)",
                              lo_open=True)
    band_noise_damping: float = _p(0.03, "Damping ratio zeta_n of the band (its noise "
                                   "bandwidth is pi zeta_n f_n at order 1, half that at "
                                   "order 2)", "1", 1e-4, 1.0,
                                   "no source: the CWRU normal record's lines span 360 Hz")
    band_noise_order: int = _p(
        1, "Order of the band's filter: its section R_n(s) applied this many times in "
        "cascade, R_n^order (the density at f_n the same; above and below the band it falls "
        "as (2 zeta_n f_n / f)^order in amplitude: 1, one pole's skirt, 2, two)", "1", 1, 2,
        "1: the band as one resonance; lines such as the CWRU baseline's have no skirt, and "
        "one pole's lifts its floor above 6 kHz (docs/validation.md, the baseline above 6 "
        "kHz)")
    rotor_harmonics: float = _p(
        0.0, "The machine's rotor-borne harmonics at the sensor: the rms of sum_k A_k "
        "cos(k theta_s + phi_k) over the orders rotor_harmonics_low .. _high, the A_k and "
        "phi_k random (seed) (daq/rotor.py)", "m/s^2", 0.0, 1000.0,
        "off; the CWRU rig's records: 0.3-40 % of their power in 10-25X, about 0.3-2 m/s^2 "
        "(docs/validation.md, the part below 1 kHz)")
    rotor_harmonics_low: int = _p(10, "Lowest shaft order of rotor_harmonics", "1", 1, 1000,
                                  "the CWRU records' lines: 10-25X")
    rotor_harmonics_high: int = _p(25, "Highest shaft order of rotor_harmonics (at least "
                                   "rotor_harmonics_low)", "1", 1, 1000,
                                   "the CWRU records' lines: 10-25X")
    seed: int = _p(0, "Seed of the machine's vibration", "", 0, 2 ** 31 - 1)


@dataclass(frozen=True)
class DaqParameters:
    """Sampling of the virtual DAQ."""

    daq_rate: float = _p(51.2e3, "DAQ sample rate (any rate in the range; at most 1/dt)",
                         "Hz", 640.0, 2e6, "NI-9250 class DAQ; 640 Hz is the paper's (Sec. 4.1)")
    sensor: Sensor = field(default_factory=Sensor)
    transmission: Transmission = field(default_factory=Transmission)

    def __post_init__(self) -> None:
        specs.validate_ranges(self)
        t = self.transmission
        if t.rotor_harmonics_high < t.rotor_harmonics_low:
            raise ParameterError("transmission.rotor_harmonics_high", t.rotor_harmonics_high,
                                 f">= transmission.rotor_harmonics_low "
                                 f"({t.rotor_harmonics_low})")

    def to_flat(self) -> dict[str, Any]:
        return specs.to_flat(self)

    def with_updates(self, updates: Mapping[str, Any]) -> "DaqParameters":
        return specs.with_updates(self, updates)


def parameter_specs() -> list[ParameterEntry]:
    return specs.parameter_specs(DaqParameters)


def from_flat(values: Mapping[str, Any]) -> DaqParameters:
    return specs.from_flat(values, DaqParameters)
