"""No value from a diverging flight, stability over the whole window, drift is a result
(issue 17, items 2-4).

Two vehicles nobody tuned, built from VLS-1 and checked against the loop written out again
(``written_loop``: the file's tables, Eqs. 14-15, Fig. 2, numpy's eigenvalues):

* ``late``: the rate gain falls from 0.2687 s at 26 s to 0 at 30 s, so the closed loop turns
  unstable at 29.64 s (an oscillation near 0.5 Hz growing at 0.1-0.3 1/s): the issue's "a loop
  unstable late in the window", whose flights grow while its first frozen times are stable;
* ``drifting``: Z_α = 10.3 m/s²/rad at 40 s, so the normal-velocity pole is real and unstable
  (Z_β·μ_α/μ_β > Z_α) with a time to double of 80 s, longer than the 45 s window: the issue's
  drift, which the gains cannot move and which was refused at load ("raise K_p, add K_d").
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from reqtool.analyze import load_analysis, run_analysis
from reqtool.analyze.six_steps import FLOWN_RESULTS
from reqtool.analyze.stability_sweep import flight_window
from tests.analyze.helpers import vls1_data, write_variant
from tests.analyze.written_loop import closed_loop, crossing, max_real

Cli = Callable[..., tuple[int, str, str]]


def late() -> dict[str, Any]:
    data = vls1_data()
    data.pop("dispersions", None)
    gains = data["controller"]["gains"][0]
    data["controller"]["gains"] = [dict(gains), {**gains, "t": "26 s"},
                                   {**gains, "t": "30 s", "K_d": "0 s"}]
    return data


def drifting() -> dict[str, Any]:
    data = vls1_data()
    data.pop("dispersions", None)
    data["vehicle"]["table"][2]["Z_alpha"] = "10.3 m/s^2/rad"
    return data


# --- the sweep over the window (item 2) --------------------------------------------------

def test_the_sweep_finds_where_the_written_out_loop_turns_unstable(tmp_path: Path) -> None:
    """The flights' loop (rigid, no filters): unstable from the written-out loop's own
    crossing (29.638 s) to the end, bracketed to the sweep's resolution; its worst time and
    eigenvalue are the written-out loop's largest real part over the swept times."""
    data = late()
    onset = crossing(data, 26.0, 30.0)
    analysis = load_analysis(write_variant(tmp_path, data))
    window = flight_window(analysis.spec, analysis.model)
    assert window.verdict == "unstable" and len(window.unstable) == 1
    start, end = window.unstable[0].start_s, window.unstable[0].end_s
    assert 0.0 <= start - onset <= 0.03, (start, onset)
    assert end == 55.0
    independent = np.array([max_real(data, float(t)) for t in window.times_s])
    assert np.allclose(window.max_real_per_s, independent, rtol=1e-7, atol=1e-10)
    assert window.worst_time_s == pytest.approx(float(window.times_s[np.argmax(independent)]))
    assert window.worst_eigenvalue.real == pytest.approx(independent.max(), rel=1e-7)
    assert abs(window.worst_eigenvalue.imag) / (2 * math.pi) == pytest.approx(0.5, abs=0.1)
    # the sweep's density: table rows, ends and every 0.5 s at least, finer at the crossing
    assert np.max(np.diff(window.times_s)) <= 0.5 + 1e-9
    near = window.times_s[(window.times_s > onset - 0.5) & (window.times_s < onset + 0.5)]
    assert np.min(np.diff(near)) <= 0.02


def test_vls1_is_stable_over_the_whole_window(tmp_path: Path) -> None:
    data = vls1_data()
    analysis = load_analysis(write_variant(tmp_path, data))
    window = flight_window(analysis.spec, analysis.model)
    assert window.verdict == "stable" and not window.unstable and not window.drift
    assert window.max_real_per_s.max() < 0
    independent = max(max_real(data, float(t)) for t in window.times_s)
    assert window.max_real_per_s.max() == pytest.approx(independent, rel=1e-7)


# --- no value from a diverging flight (item 3) --------------------------------------------

def test_a_loop_unstable_late_in_the_window_gives_no_values(cli: Cli, tmp_path: Path) -> None:
    """analyze exits 0 (a result); JSON: every flown value null, the reason and the time;
    step 7's window says unstable; the text says so above step 1 and shows no value."""
    path = write_variant(tmp_path, late())
    onset = crossing(late(), 26.0, 30.0)
    status, out, err = cli("analyze", str(path), "--format", "json", "--no-plots",
                           "--out", str(tmp_path / "out"))
    assert status == 0 and "Traceback" not in err, err
    data = json.loads(out)
    steps = data["steps"]
    for name in FLOWN_RESULTS:
        assert steps[name] is None, name
    assert steps["no_value_time_s"] == pytest.approx(onset, abs=0.03)
    assert re.search(r"unstable at t = 29\.6\d?-55 s", steps["no_value_reason"])
    assert steps["flight_loop"] == "unstable"
    assert steps["beta_max_deg"] == 3.0 and steps["wind_factor"] == 1.0  # inputs, not flown
    window = data["stability"]["window"]
    assert window["verdict"] == "unstable" and window["unstable_intervals_s"][0][1] == 55.0
    assert window["max_eigenvalue_real_per_s"] > 0.2  # step 7's loop, with the filters
    status, text, err = cli("analyze", str(path), "--no-plots", "--out", str(tmp_path / "o"))
    assert status == 0, err
    lines = text.splitlines()
    assert lines[2].startswith("  NO VALUES from steps 1-6 (from t = 29.6"), lines[:4]
    step5 = next(line for line in lines if line.startswith("  5 "))
    assert step5.rstrip().endswith("—")
    assert "UNSTABLE — the closed loop is unstable at t = " in text


def test_the_flights_of_that_loop_grow_and_the_monitor_sees_it(tmp_path: Path) -> None:
    """Without saturation both flights of the pair grow after the onset (their swing over
    the last 5 s is over twice the one over 35-40 s); the divergence monitor fires after the
    onset, before the end, in both."""
    model = load_analysis(write_variant(tmp_path, late())).model
    onset = crossing(late(), 26.0, 30.0)
    for factor in (0.0, 1.0):
        run = model.run(factor, saturate=False, record=True)
        assert run.times is not None and run.series is not None
        beta = run.series[:, 0]

        def swing(low: float, high: float, times: Any = run.times, beta: Any = beta) -> float:
            chosen = (times >= low) & (times <= high)
            return float(np.ptp(beta[chosen]))

        assert swing(50.0, 55.0) > 2 * swing(35.0, 40.0)
        assert run.diverged_time_s is not None and onset < run.diverged_time_s < 55.0


def test_the_monitor_never_fires_on_vls1_up_to_its_loss_of_control_factor(
        tmp_path: Path) -> None:
    """VLS-1 as bundled, with a 1.5 °/s rate limit, and flown flexible (modes and notches):
    every flight from factor 0 to just below the loss-of-control factor, with and without
    saturation."""
    base = vls1_data()
    limited = vls1_data()
    limited["actuator"]["rate_limit"] = "1.5 deg/s"
    flexible = vls1_data()
    flexible["simulation"]["flexible_body"] = True
    for name, data, rate_limited in (("vls1", base, False), ("limited", limited, True),
                                     ("flexible", flexible, False)):
        path = write_variant(tmp_path, data, f"{name}.yaml")
        result = run_analysis(path)
        loss = result.steps.loss_of_control_wind_factor
        assert loss is not None
        model = result.model
        for factor in np.arange(0.0, loss - 0.01, 0.25):
            for saturate in (False, True):
                run = model.run(float(factor), saturate=saturate, rate_limited=rate_limited)
                assert run.diverged_time_s is None, (name, factor, saturate)


# --- drift is a result, and an unstable loop at load is no input error (item 4) -----------

def test_a_drift_pole_is_flown_and_reported_not_refused(cli: Cli, tmp_path: Path) -> None:
    """Time to double 80 s (the written-out loop's real pole at 40 s), longer than the 45 s
    window: analyze flies it and gives every value, says it drifts; step 7's window too."""
    data = drifting()
    values = np.linalg.eigvals(closed_loop(data, 40.0))
    pole = values[np.argmax(values.real)]
    assert pole.imag == 0 and math.log(2) / pole.real == pytest.approx(80.1, abs=0.1)
    path = write_variant(tmp_path, data)
    status, out, err = cli("analyze", str(path), "--format", "json", "--no-plots",
                           "--out", str(tmp_path / "out"))
    assert status == 0 and "Traceback" not in err, err
    result = json.loads(out)
    steps = result["steps"]
    assert steps["no_value_reason"] is None
    assert steps["critical_wind_factor"] > 4 and steps["required_slew_rate_deg_s"] > 2
    assert steps["flight_loop"] == "drift"
    assert steps["flight_loop_drift_time_to_double_s"] == pytest.approx(
        math.log(2) / pole.real, rel=2e-3)
    window = result["stability"]["window"]
    assert window["verdict"] == "drift" and window["only_drift"] is True
    assert window["unstable_intervals_s"] == []
    status, text, _ = cli("analyze", str(path), "--no-plots", "--out", str(tmp_path / "o"))
    # the flights fly the rigid loop (flexible_body: false), step 7 the one with modes and
    # filters: the note says which, so that its time to double and step 7's are not read
    # as two figures of one loop
    assert status == 0 and "the rigid loop the flights fly (simulation.flexible_body: " \
        "false; step 7's loop, with the modes and filters, has its own poles) drifts" in text
    assert "raise K_p" not in text
    # without modes and filters step 7 judges the loop the flights fly: no such remark
    plain = {k: v for k, v in data.items() if k != "bending"}
    plain["controller"] = {k: v for k, v in data["controller"].items() if k != "filters"}
    status, text, _ = cli("analyze", str(write_variant(tmp_path, plain, "plain.yaml")),
                          "--no-plots", "--out", str(tmp_path / "p"))
    assert status == 0 and "note: the loop the flights fly drifts" in text, text
    assert "has its own poles" not in text
    # with a stricter threshold (100 s) the same pole is an instability: no values
    data["stability"]["criteria"]["min_time_to_double"] = "100 s"
    strict = run_analysis(write_variant(tmp_path, data, "strict.yaml"))
    assert strict.steps.critical_wind_factor is None
    assert "unstable at t = " in (strict.steps.no_value_reason or "")


def test_a_closed_loop_unstable_everywhere_is_a_result_not_an_input_error(
        cli: Cli, tmp_path: Path) -> None:
    """K_p = 0.1 (below μ_α/μ_β at every time) was exit 2 at load with advice; it is flown
    (its flights diverge), gives no values, and step 7 reports every time unstable."""
    data = vls1_data()
    data["controller"]["gains"][0]["K_p"] = "0.1 deg/deg"
    assert all(max_real(data, t) > 0.1 for t in (10.0, 25.0, 40.0, 55.0))
    path = write_variant(tmp_path, data)
    status, out, err = cli("analyze", str(path), "--format", "json", "--no-plots",
                           "--out", str(tmp_path / "out"))
    assert status == 0 and "Traceback" not in err, err
    result = json.loads(out)
    assert result["steps"]["critical_wind_factor"] is None
    assert "unstable at t = 10-55 s" in result["steps"]["no_value_reason"]
    assert result["stability"]["unstable_times_s"] == [10.0, 25.0, 40.0, 55.0]
    assert result["runs"]["nominal"]["status"] in ("ok", "lost_control", "blow_up")


REQUIREMENTS = """\
document: diverging flights
source: test
requirements:
  - id: LATE-1
    title: Slew rate
    kind: slew_rate
    min: 5 deg/s
    verified_by:
      - method: analysis
        artifact: analyses/late.yaml
        result: required_slew_rate_deg_s
  - id: LATE-2
    title: Window stability
    kind: stability_margin
    gain_margin: 6 dB
    phase_margin: 30 deg
    verified_by:
      - method: analysis
        artifact: analyses/late.yaml
        result: stability.min_gain_margin_db
"""


def test_verify_fails_the_links_to_the_values_of_a_diverging_flight(
        cli: Cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    project = tmp_path / "project"
    (project / "analyses").mkdir(parents=True)
    write_variant(project / "analyses", late(), "late.yaml")
    (project / "requirements").mkdir()
    (project / "requirements" / "late.yaml").write_text(REQUIREMENTS, encoding="utf-8")
    (project / "reqtool.toml").write_text("required = []\n", encoding="utf-8")
    monkeypatch.chdir(project)
    status, out, err = cli("verify", "--no-plots", "--format", "json")
    assert "Traceback" not in err and status == 1, err
    verdicts = {r["id"]: r for r in json.loads(out)["requirements"]}
    assert verdicts["LATE-1"]["verdict"] == "failed"
    text = json.dumps(verdicts["LATE-1"])
    assert "no value: the closed loop is unstable at t = 29.6" in text
    assert verdicts["LATE-2"]["verdict"] == "failed"
