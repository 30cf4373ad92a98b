"""The virtual DAQ: anti-aliasing resampler, sensor/ADC model, DaqParameters, VirtualDaq."""

__all__ = ["parameters", "resampler", "sensor", "virtual_daq"]
