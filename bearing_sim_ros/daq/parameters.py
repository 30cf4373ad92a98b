"""DAQ parameters (virtual acquisition and sensor), declared like the model's."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping

from .. import specs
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


@dataclass(frozen=True)
class DaqParameters:
    """Sampling of the virtual DAQ."""

    daq_rate: float = _p(51.2e3, "DAQ sample rate (any rate in the range; at most 1/dt)",
                         "Hz", 640.0, 2e6, "NI-9250 class DAQ; 640 Hz is the paper's (Sec. 4.1)")
    sensor: Sensor = field(default_factory=Sensor)

    def __post_init__(self) -> None:
        specs.validate_ranges(self)

    def to_flat(self) -> dict[str, Any]:
        return specs.to_flat(self)

    def with_updates(self, updates: Mapping[str, Any]) -> "DaqParameters":
        return specs.with_updates(self, updates)


def parameter_specs() -> list[ParameterEntry]:
    return specs.parameter_specs(DaqParameters)


def from_flat(values: Mapping[str, Any]) -> DaqParameters:
    return specs.from_flat(values, DaqParameters)
