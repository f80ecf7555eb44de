"""Bode and Nichols plots of the loop L(jω) at every frozen time (SVG, matplotlib Agg).

The margins are marked: the gain crossover with its phase margin, the phase crossovers with
their gain margins, and the bending peaks; the bytes are deterministic (``plots.svg_text``).
"""

from __future__ import annotations

import math

import numpy as np

from reqtool.analyze.stability_output import gain_margins_text, gain_text
from reqtool.analyze.stability_search import StabilityResult
from reqtool.analyze.svg import svg_text
from reqtool.load.quantities import format_number

TWO_PI = 2.0 * math.pi


def _tag(time_s: float) -> str:
    return f"t{time_s:g}".replace(".", "_")


def _pm(value: float | None) -> str:
    return "none" if value is None else f"{format_number(value, 3)}°"


def render_stability_plots(result: StabilityResult) -> dict[str, bytes]:
    """SVG bytes by name: ``bode_t25``, ``nichols_t25``, ... (one pair per frozen time)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    assert result.actuator is not None
    plots: dict[str, bytes] = {}
    for loop, point in zip(result.loops, result.points, strict=True):
        response = loop.loop(result.actuator)
        hz = loop.omega / TWO_PI
        keep = (hz >= 1e-3) & (hz <= 200.0)
        hz, response = hz[keep], response[keep]
        gain_db = 20.0 * np.log10(np.abs(response))
        phase = np.degrees(np.unwrap(np.angle(response)))
        # show the phase in the branch where the rigid crossover's phase lies in (-360, 0]
        if point.crossover_hz is not None:
            index = int(np.argmin(np.abs(hz - point.crossover_hz)))
            phase -= 360.0 * math.floor((phase[index] + 360.0) / 360.0)
        title = f"t = {point.time_s:g} s"
        figure = Figure(figsize=(8, 6))
        top, bottom = figure.subplots(2, 1, sharex=True)
        top.semilogx(hz, gain_db)
        top.axhline(0.0, color="k", linewidth=0.8)
        bottom.semilogx(hz, phase)
        for level in (-180.0, -540.0, 180.0):
            bottom.axhline(level, color="k", linestyle=":", linewidth=0.8)
        if point.crossover_hz is not None and point.phase_margin_deg is not None:
            top.axvline(point.crossover_hz, color="g", linestyle="--", linewidth=0.8)
            bottom.annotate(f"PM {point.phase_margin_deg:.3g}° at {point.crossover_hz:.3g} Hz",
                            (point.crossover_hz, -180.0 + point.phase_margin_deg),
                            fontsize=8, color="g")
        for number, mode in enumerate(point.bending):  # in the legend: labels never overlap
            top.plot([mode.peak_hz], [-mode.gain_margin_db], "v", color=f"C{number + 1}",
                     label=f"mode {format_number(mode.frequency_hz, 3)} Hz: GM "
                           f"{gain_text(mode.gain_margin_db)}")
        if point.bending:
            top.legend(loc="lower left", fontsize=8)
        w = point.worst_eigenvalue
        summary = (f"GM {gain_margins_text(point)}, PM {_pm(point.phase_margin_deg)}"
                   if point.stable else
                   f"closed loop UNSTABLE (eigenvalue {w.real:.3g}{w.imag:+.3g}j 1/s): "
                   "no margins")
        top.set(ylabel="|L| (dB)", title=f"Loop broken at the nozzle command, {title}\n"
                + summary)
        bottom.set(xlabel="frequency (Hz)", ylabel="∠L (deg)")
        top.grid(alpha=0.3, which="both")
        bottom.grid(alpha=0.3, which="both")
        plots[f"bode_{_tag(point.time_s)}"] = svg_text(figure).encode("utf-8")

        figure = Figure(figsize=(7, 6))
        axes = figure.subplots()
        axes.plot(phase, gain_db)
        axes.plot([-180.0], [0.0], "r+", markersize=12)
        if point.phase_margin_deg is not None:
            axes.plot([-180.0 + point.phase_margin_deg], [0.0], "go")
        axes.set(xlabel="∠L (deg)", ylabel="|L| (dB)",
                 title=f"Nichols chart, {title}: critical point −180°, 0 dB")
        axes.grid(alpha=0.3)
        plots[f"nichols_{_tag(point.time_s)}"] = svg_text(figure).encode("utf-8")
    return plots
