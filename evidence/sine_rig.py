"""The synthetic actuator rig both evidence generators run (``generate_*_evidence.py``).

A second-order position loop with a rate limit, x'' = ω_n² (g·u - x) - 2ζω_n x' and |x'|
clipped to the rate limit, integrated by fixed-step semi-implicit Euler; a sine test reads
the gain and phase of the fundamental of the output over the last four of eight periods (a
describing function, so the rate limit lowers the gain at large amplitudes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Rig:
    """The loop's natural frequency (rad/s), damping, rate limit (deg/s), step (s) and
    static gain (the load stiffness: 1 for none)."""

    omega_n: float
    zeta: float
    rate_limit: float
    dt: float
    static_gain: float = 1.0

    def simulate(self, command: np.ndarray) -> np.ndarray:
        """Actuator position (deg) for a command sampled every ``dt`` (deg)."""
        x = v = 0.0
        out = np.empty_like(command)
        for i, u in enumerate(command):
            acc = (self.omega_n**2 * (self.static_gain * u - x)
                   - 2 * self.zeta * self.omega_n * v)
            v = max(-self.rate_limit, min(self.rate_limit, v + acc * self.dt))
            x += v * self.dt
            out[i] = x
        return out

    def sine_test(self, amplitude: float, frequency: float) -> tuple[float, float]:
        """Gain (dB) and phase (deg) of the fundamental, after settling."""
        periods = 8
        t = np.arange(0.0, periods / frequency, self.dt)
        command = amplitude * np.sin(2 * math.pi * frequency * t)
        position = self.simulate(command)
        last = t >= (periods - 4) / frequency
        basis = np.exp(-2j * math.pi * frequency * t[last])
        ratio = np.sum(position[last] * basis) / np.sum(command[last] * basis)
        phase = math.degrees(math.atan2(ratio.imag, ratio.real))
        if phase > 0:
            phase -= 360.0
        return 20 * math.log10(abs(ratio)), phase

    def frequency_response_rows(self, amplitudes: tuple[float, ...],
                                frequencies: np.ndarray) -> list[str]:
        """The CSV rows (header first) of a sine test at every amplitude and frequency."""
        rows = ["frequency [Hz],amplitude [deg],gain [dB],phase [deg]"]
        for amplitude in amplitudes:
            for frequency in frequencies:
                gain, phase = self.sine_test(amplitude, float(frequency))
                rows.append(f"{frequency:.4g},{amplitude:g},{gain:.3f},{phase:.2f}")
        return rows
