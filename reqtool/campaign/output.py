"""What ``reqtool campaign`` prints: the statistics table (text) or the summary (JSON)."""

from __future__ import annotations

import json
import math
from typing import Any

from reqtool.analyze.stability import CRITERIA
from reqtool.campaign.runner import PROFILE_INPUT, CampaignResult
from reqtool.finite_json import finite_json
from reqtool.load.quantities import format_number

# Metric -> (label, unit, percentile levels shown: the tail that matters).
SHOWN = {
    "max_deflection_deg": ("max |β| at the run's wind, unsaturated", "°",
                           ("p50", "p90", "p99", "p99_7")),
    "required_slew_rate_deg_s": ("required slew rate ω_SR (at critical factor)", " °/s",
                                 ("p50", "p90", "p99", "p99_7")),
    "slew_rate_at_wind_deg_s": ("max |dβ/dt| flown at the run's wind", " °/s",
                                ("p50", "p90", "p99", "p99_7")),
    "critical_wind_factor": ("critical wind factor (multiple of the design wind)", "",
                             ("p50", "p10", "p1", "p0_3")),
    "max_attitude_error_deg": ("max attitude error flown", "°",
                               ("p50", "p90", "p99", "p99_7")),
}
# step 7 per run (--margins): the low tail matters
LOW_TAIL = ("p50", "p10", "p1", "p0_3")
MARGINS_SHOWN = {
    "gain_margin_low_db": ("step 7 gain margin below crossover (least over the frozen times)",
                           " dB", LOW_TAIL),
    "gain_margin_high_db": ("step 7 gain margin above crossover", " dB", LOW_TAIL),
    "phase_margin_deg": ("step 7 phase margin", "°", LOW_TAIL),
    "delay_margin_s": ("step 7 delay margin", " s", LOW_TAIL),
    "bending_gain_margin_db": ("step 7 bending gain margin (at each mode's resonance)", " dB",
                               LOW_TAIL),
}


def json_text(result: CampaignResult, include_timing: bool = True) -> str:
    summary = result.summary()
    if include_timing:
        summary["elapsed_s"] = result.elapsed_s
        summary["executed_on"] = result.where
    return json.dumps(finite_json(summary), indent=2, allow_nan=False)


def _n(value: float | None, digits: int = 4) -> str:
    return "—" if value is None else format_number(value, digits)


def _profile(case: dict[str, Any]) -> str:
    profile = case["inputs"].get(PROFILE_INPUT)
    return "" if profile is None else f", wind profile {profile:g}"


def _profile_lines(profiles: list[dict[str, Any]]) -> list[str]:
    """Per wind profile: its share, runs, P(loss of control) and the tails that matter."""
    lines = ["  wind profiles (each run flies one, drawn by weight):"]
    for entry in profiles:
        lines.append(f"    {entry['index']}  {entry['profile']}, weight "
                     f"{_n(100 * entry['probability'])} %: {entry['runs']} runs")
        p = entry["probabilities"]["lost_control"]
        if p["probability"] is None:
            continue
        cells = [f"P(loss of control) {_n(100 * p['probability'])} % ({p['count']} of "
                 f"{p['runs']}; 95 % CI {_n(100 * p['ci_low'])}–{_n(100 * p['ci_high'])} %)"]
        for name, short, levels in (("max_deflection_deg", "max |β|", ("p50", "p99")),
                                    ("critical_wind_factor", "critical factor", ("p50", "p1"))):
            metric = entry["metrics"][name]
            if metric["count"]:
                unit = SHOWN[name][1]
                cells.append(short + " " + " ".join(
                    f"{level} {_n(metric['percentiles'][level]['value'])}{unit}"
                    for level in levels))
        lines.append("       " + "; ".join(cells))
    return lines


def _without_value(undefined: int, name: str, s: dict[str, Any], search_max: float) -> str:
    """'N runs without a value', with why for the counted reasons."""
    counters = s["counters"]
    why = []
    if name in ("critical_wind_factor", "required_slew_rate_deg_s") and counters[
            "no_critical_factor"]:
        why.append(f"{counters['no_critical_factor']} with no critical factor up to the "
                   f"search's maximum {search_max:g}")
    if counters["unstable"]:
        why.append(f"{counters['unstable']} unstable")
    if counters["lost_control_without_wind"]:
        why.append(f"{counters['lost_control_without_wind']} lost control without wind")
    if counters["blew_up"]:
        why.append(f"{counters['blew_up']} blew up")
    return f"{undefined} runs without a value" + (": " + ", ".join(why) if why else "")


def _redraw_lines(result: CampaignResult, s: dict[str, Any]) -> list[str]:
    """The draws outside a physical range, redrawn (the truncated distribution)."""
    bounded = {p.name: p for p in result.plan.parameters
               if p.bounds[0] > -math.inf or p.bounds[2] < math.inf}
    if not bounded:
        return []
    counts = s["redraws"]
    cells = [f"{name} {p.range_text()}: {counts.get(name, 0)} redrawn"
             for name, p in bounded.items()]
    return ["  physical ranges (a draw outside is redrawn, never clipped: the truncated "
            "distribution): " + "; ".join(cells)]


# The loads of the critical-factor flight (a file with nozzle_load:), as chunks records them.
LOAD_SHOWN = {
    "loads.peak_hinge_moment_knm": ("peak hinge moment", " kN·m"),
    "loads.peak_force_kn": ("peak force", " kN"),
    "loads.rms_force_kn": ("RMS force", " kN"),
    "loads.peak_speed_m_s": ("peak speed", " m/s"),
    "loads.peak_power_kw": ("peak power", " kW"),
    "loads.energy_kj": ("energy (positive work)", " kJ"),
    "loads.stroke_used_m": ("stroke used", " m"),
}


def _load_lines(s: dict[str, Any]) -> list[str]:
    present = [name for name in LOAD_SHOWN if s["metrics"].get(name, {}).get("count")]
    if not present:
        return []
    lines = ["  actuator loads of the critical-factor flight (one actuator)"]
    for name in present:
        label, unit = LOAD_SHOWN[name]
        cells = []
        for level in ("p50", "p99", "p99_7"):
            p = s["metrics"][name]["percentiles"][level]
            cells.append(f"{level.replace('_', '.')} {_n(p['value'])}{unit} "
                         f"[{_n(p['ci_low'])}, {_n(p['ci_high'])}]")
        lines.append(f"    {label:<23}" + "   ".join(cells))
    return lines


def _failing_lines(result: CampaignResult, met: dict[str, Any]) -> list[str]:
    """Which of step 7's criteria the runs with margins fail (at some frozen time), with
    the file's bound: so that a low P(criteria met) says why."""
    failing = {k: n for k, n in met.get("failing", {}).items() if n}
    plan = result.plan.margins
    if not failing or plan is None:
        return []
    c = plan.criteria
    bounds = {"gain_margin_low": f" ≥ {c.gain_margin.value:g} dB",
              "gain_margin_high": f" ≥ {c.gain_margin.value:g} dB",
              "phase_margin": f" ≥ {c.phase_margin.value:g}°",
              "bending": f" (≥ {c.bending_gain_margin.value:g} dB at the resonance"
                         + (f" or ≥ {c.bending_phase_margin.value:g}° phase"
                            if c.bending_phase_margin else "") + ")",
              "nyquist": ""}
    cells = [f"{CRITERIA[key]}{bounds[key]}: {count} run{'' if count == 1 else 's'}"
             for key, count in failing.items()]
    return ["      not met by runs with margins (a run may fail several): " + "; ".join(cells)]


def text_report(result: CampaignResult) -> str:
    s = result.summary()
    search_max = result.plan.model.search[1]
    state = "complete" if s["complete"] else (
        f"INTERRUPTED: partial statistics of {s['runs_done']} of {s['runs_requested']} runs")
    lines = [f"{s['analysis']}  ({s['file']})",
             f"  campaign: {s['runs_done']} runs, seed {s['seed']} ({state})",
             "  dispersed: " + "; ".join(s["dispersions"]),
             *_redraw_lines(result, s),
             *(f"  note: {note}" for note in s["notes"]), ""]
    metrics_shown = {**SHOWN, **{k: v for k, v in MARGINS_SHOWN.items() if k in s["metrics"]}}
    for name, (label, unit, levels) in metrics_shown.items():
        metric = s["metrics"][name]
        if not metric["count"] and name in MARGINS_SHOWN:
            lines.append(f"  {label}: no values ({metric['undefined']} runs without margins:"
                         " unstable, blown up, or no such margin)")
            continue
        if not metric["count"]:
            why = _without_value(metric["undefined"], name, s, search_max)
            lines.append(f"  {label}: no values ({why})")
            continue
        cells = []
        for level in levels:
            p = metric["percentiles"][level]
            cells.append(f"{level.replace('_', '.')} {_n(p['value'])}{unit} "
                         f"[{_n(p['ci_low'])}, {_n(p['ci_high'])}]")
        lines.append(f"  {label}")
        lines.append("      " + "   ".join(cells))
        if metric["undefined"]:
            lines.append(f"      ({_without_value(metric['undefined'], name, s, search_max)})")
    lines += _load_lines(s)
    lines.append("")
    for name in ("lost_control", "saturated", "unstable", "margins_met"):
        if name not in s["probabilities"]:
            continue
        p = s["probabilities"][name]
        what = {"lost_control": "loss of control", "saturated": "saturation at β_max",
                "unstable": "unstable closed loop",
                "margins_met": "step 7's criteria met at every frozen time"}[name]
        if p["probability"] is None or (name == "unstable" and not p["count"]):
            continue
        lines.append(f"  P({what}) = {_n(100 * p['probability'])} % ({p['count']} of "
                     f"{p['runs']}; 95 % CI {_n(100 * p['ci_low'])}–{_n(100 * p['ci_high'])} %)")
        unstable = s["counters"]["lost_control_without_wind"]
        if name == "lost_control" and unstable:
            lines.append(f"      of which {unstable} lost control without wind (no value of "
                         "theirs enters a metric)")
        if name == "margins_met":
            lines.append("      the run's own loop at step 7's frozen times against "
                         "stability.criteria; an unstable or blown-up run does not meet them")
            lines += _failing_lines(result, p)
        if name == "unstable":
            lines.append("      the run's own loop unstable at a time of the window, or its "
                         "response growing: no value of theirs enters a metric")
    if s["counters"]["blew_up"]:
        lines.append(f"  numerical failures (blow-up): {s['counters']['blew_up']}")
    if "wind_profiles" in s:
        lines.append("")
        lines += _profile_lines(s["wind_profiles"])
    lines.append("  [brackets: 95 % confidence intervals; — = needs more runs]")
    lines.append("")
    lines.append("  worst cases (re-run one alone: reqtool analyze "
                 f"{s['file']} --case N --seed {s['seed']}):")
    for name, (label, unit, _) in metrics_shown.items():  # with --margins, theirs too
        worst = s["metrics"][name]["worst"][:3]
        if worst:
            shown = ", ".join(f"case {c['case']} ({_n(c['value'])}{unit}{_profile(c)})"
                              for c in worst)
            lines.append(f"    {label}: {shown}")
    if s["lost_control_cases"]:
        lines.append("    loss of control: " + ", ".join(
            f"case {i}" for i in s["lost_control_cases"]))
    if s["unstable_cases"]:
        lines.append("    unstable: " + ", ".join(
            f"case {c['case']}" + ("" if c["from_s"] is None else
                                   f" (from t = {_n(c['from_s'])} s)")
            for c in s["unstable_cases"]))
    lines.append("")
    rate = s["runs_done"] / result.elapsed_s if result.elapsed_s > 0 else 0.0
    lines.append(f"  {s['runs_done']} runs in {result.elapsed_s:.2f} s ({rate:.0f} runs/s, "
                 f"{result.where}); inputs sha256 {s['fingerprint']}")
    return "\n".join(lines)
