"""What ``reqtool analyze`` writes: the steps table, JSON, CSV time series, written atomically.

Every file is written to a temporary file in the output directory and then moved into place
with ``os.replace``, so a reader never sees a half-written file.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from reqtool.analyze import AnalysisResult
from reqtool.analyze.flight import Run
from reqtool.atomic_write import write_atomic
from reqtool.load.quantities import format_number
from reqtool.physics import pitch_loop as pl
from reqtool.physics.units import DEG

RUN_TITLES = {
    "nominal": "step 1: no wind",
    "wind": "step 2: wind",
    "critical": "step 4: critical wind factor",
    "loss": "step 4: loss-of-control wind factor",
}


def _finite(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError("non-finite result")  # never NaN in the output
    return value


def result_json(result: AnalysisResult, files: list[str]) -> dict[str, Any]:
    steps = {key: _finite(value) for key, value in result.steps_dict().items()}
    runs = {
        name: {"wind_factor": run.wind_factor, "status": _STATUS[run.status],
               "end_time_s": run.end_time, "max_deflection_deg": run.max_beta_deg,
               "max_attitude_error_deg": run.max_error_deg,
               "max_slew_rate_deg_s": run.max_rate_deg_s,
               # the β_max it was flown with; None: without saturation (steps 1-2's demand)
               "saturation_deg": run.beta_max_deg if math.isfinite(run.beta_max_deg) else None}
        for name, run in result.runs.items()
    }
    data = {"file": result.file, "analysis": result.title, "fingerprint": result.fingerprint,
            "steps": steps, "runs": runs, "notes": list(result.model.notes), "outputs": files}
    if result.stability is not None:
        from reqtool.analyze.stability_search import stability_json

        data["stability"] = _checked(stability_json(result.stability))
    if result.loads is not None:
        loads = result.loads
        data["loads"] = _checked(loads.critical)
        data["loads_with_margins"] = _checked(loads.with_margins())
        data["wind_loads"] = _checked(loads.wind)
    return data


def _checked(value: Any) -> Any:
    """``value`` with every float finite (never NaN in the output)."""
    if isinstance(value, dict):
        return {k: _checked(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_checked(v) for v in value]
    return _finite(value)


_STATUS = {pl.STATUS_OK: "ok", pl.STATUS_LOST_CONTROL: "lost_control",
           pl.STATUS_BLOW_UP: "blow_up"}


def steps_table(result: AnalysisResult) -> str:
    s = result.steps

    def n(value: float | None, digits: int = 3, unit: str = "") -> str:
        return "—" if value is None else format_number(value, digits) + unit

    flown = f"flown with saturation ±{n(s.beta_max_deg)}°"
    if s.rate_limit_deg_s is not None:
        flown += f" and rate limit {n(s.rate_limit_deg_s)} °/s"
    error = (f"max attitude error {n(s.wind_max_attitude_error_deg)}°, limit "
             f"{n(s.attitude_error_limit_deg)}°")
    held = ("—" if s.wind_control_holds is None else f"control holds ({error})"
            if s.wind_control_holds else
            f"CONTROL LOST at t = {n(s.wind_loss_of_control_time_s, 4)} s ({error})")
    rows = [
        ("1", "max nozzle deflection, no wind", n(s.nominal_max_deflection_deg, unit="°")),
        ("2", f"max nozzle deflection, wind × {n(s.wind_factor)}, no saturation",
         n(s.wind_max_deflection_deg, unit="°")),
        ("2", flown, held),
        ("3", "nozzle saturation β_max", f"±{n(s.beta_max_deg)}°"),
        ("4", "wind factor at which max |β| reaches β_max",
         f"{n(s.critical_wind_factor, 4)} (± {n(s.factor_resolution)})"
         if s.critical_wind_factor_reason is None else
         "—" if s.no_value_reason is not None else s.critical_wind_factor_reason),
        ("4", "wind factor at which control is lost",
         f"{n(s.loss_of_control_wind_factor, 4)} (at t = {n(s.loss_of_control_time_s, 4)} s)"
         if s.loss_of_control_reason is None else
         "—" if s.no_value_reason is not None else s.loss_of_control_reason),
        ("5", "minimum required slew rate ω_SR = max |dβ/dt|",
         n(s.required_slew_rate_deg_s, unit=" °/s")),
        ("6", "design point D_P = B_w,min = ω_SR / (2π β_max)",
         n(s.design_point_hz, unit=" Hz")),
    ]
    if s.slew_rate_margin_factor != 1.0:
        rows.append(("6", f"with margins × {n(s.slew_rate_margin_factor)}",
                     f"ω_SR {n(s.required_slew_rate_with_margins_deg_s, unit=' °/s')}, "
                     f"D_P {n(s.design_point_with_margins_hz, unit=' Hz')}"))
    if s.rate_limit_deg_s is not None:
        rows.append(("4'", f"with rate limit {n(s.rate_limit_deg_s)} °/s: critical / loss",
                     f"{n(s.rate_limited_critical_wind_factor, 4)} / "
                     f"{n(s.rate_limited_loss_of_control_wind_factor, 4)}"))
    width = max(len(r[1]) for r in rows)
    lines = [f"{result.title}  ({result.file})", ""]
    if s.no_value_reason is not None:
        lines += [f"  NO VALUES from steps 1-6 (from t = {n(s.no_value_time_s, 4)} s): "
                  f"{s.no_value_reason}; a value from a diverging flight would be worse "
                  "than none", ""]
    elif s.flight_loop == "drift":
        from reqtool.analyze.flex import has_flex

        # step 7 judges another loop when the flights leave out modes or filters it has
        other = (result.stability is not None and bool(result.stability.loops)
                 and has_flex(result.stability.loops[0].flex)
                 and not has_flex(result.model.flex))
        which = ("the rigid loop the flights fly (simulation.flexible_body: false; step 7's "
                 "loop, with the modes and filters, has its own poles)" if other
                 else "the loop the flights fly")
        lines += [f"  note: {which} drifts (a real unstable pole, time to "
                  f"double ≥ {n(s.flight_loop_drift_time_to_double_s, 3)} s, longer than "
                  "the drift threshold): flown, and the values hold", ""]
    lines += [f"  {step:<3} {what:<{width}}  {value}" for step, what, value in rows]
    if result.loads is not None:
        lines.append(loads_table(result))
    if result.stability is not None:
        from reqtool.analyze.stability_output import stability_table

        lines.append(stability_table(result.stability, s.design_point_hz))
    lines += [f"  note: {note}" for note in result.model.notes]
    lines += ["", f"  inputs sha256 {result.fingerprint}"]
    return "\n".join(lines)


def loads_table(result: AnalysisResult) -> str:
    """The loads of the critical-factor and design-wind flights, with units."""
    from reqtool.analyze.flight_loads import TITLES, UNITS
    from reqtool.load.quantities import format_si

    loads = result.loads
    assert loads is not None
    margins = loads.with_margins()
    columns = [("critical factor", loads.critical), ("design wind", loads.wind)]
    if margins is not None and loads.margin != 1.0:
        columns.insert(1, (f"× {format_number(loads.margin, 3)} margin", margins))
    width = max(len(t) for t in TITLES.values())
    lines = ["", "  loads of one actuator (nozzle_load: M = J β̈ + C β̇ + K β + M_0 sgn β, "
                 "F = M / L)",
             f"  {'':<{width}}  " + "  ".join(f"{title:>16}" for title, _ in columns)]
    for name, title in TITLES.items():
        unit = UNITS[name]
        cells = ["—" if values is None else format_si(values[name], unit)
                 for _, values in columns]
        lines.append(f"  {title:<{width}}  " + "  ".join(f"{c:>16}" for c in cells))
    return "\n".join(lines)


def run_csv(result: AnalysisResult, run: Run) -> bytes:
    """Time series of one run: t, β, β_cmd, dβ/dt, θ_ref, θ, error, q, w, α, wind, h."""
    assert run.times is not None and run.series is not None
    model = result.model
    count = run.times.size
    series = run.series
    beta = series[:, pl.OUT_BETA]
    rate = np.zeros(count)
    rate[1:] = np.diff(beta) / model.dt
    columns = {
        "t_s": run.times,
        "beta_deg": beta / DEG,
        "beta_cmd_deg": series[:, pl.OUT_BETA_CMD] / DEG,
        "beta_rate_deg_s": rate / DEG,
        "theta_ref_deg": model.grid[: 2 * count : 2, pl.THETA_REF] / DEG,
        "theta_deg": series[:, pl.OUT_THETA] / DEG,
        "attitude_error_deg": series[:, pl.OUT_ERROR] / DEG,
        "q_deg_s": series[:, pl.OUT_Q] / DEG,
        "w_m_s": series[:, pl.OUT_W],
        "alpha_deg": series[:, pl.OUT_ALPHA] / DEG,
        "wind_m_s": series[:, pl.OUT_WIND],
        "altitude_m": model.altitude[:count],
    }
    text = io.StringIO()
    csv.writer(text, lineterminator="\n").writerow(columns)
    table = np.column_stack(list(columns.values()))
    # One %-format per row (a number in %.9g never needs CSV quoting): the same text as a
    # csv.writer row of f"{value:.9g}" fields, three times faster (~70 ms of each analyze).
    line = ",".join(["%.9g"] * table.shape[1]) + "\n"
    text.write("".join([line % row for row in map(tuple, table.tolist())]))
    return text.getvalue().encode()


def write_outputs(result: AnalysisResult, out_dir: Path, plots: bool = True,
                  suffix: str = "") -> list[str]:
    """CSV time series of every recorded run, plus SVG plots; returns the paths written.
    ``suffix`` keeps a campaign case's files apart from the nominal ones (``_case12``)."""
    stem = Path(result.file).stem + suffix
    written: list[str] = []
    for name, run in result.runs.items():
        path = out_dir / f"{stem}_{name}.csv"
        write_atomic(path, run_csv(result, run))
        written.append(str(path))
    if plots:
        from reqtool.analyze.plots import render_plots

        for name, data in render_plots(result).items():
            path = out_dir / f"{stem}_{name}.svg"
            write_atomic(path, data)
            written.append(str(path))
    return written


def json_text(result: AnalysisResult, files: list[str]) -> str:
    return json.dumps(result_json(result, files), indent=2, allow_nan=False)
