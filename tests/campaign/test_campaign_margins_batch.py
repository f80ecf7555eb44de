"""The campaign's margins per run are step 7's, computed in batches: ``chunk_margins``
evaluates every run × frozen time of a chunk at once (``stability.evaluate_points`` ->
``margins.loop_margins_batch``), and each run's result must be exactly what step 7's
``evaluate_point`` gives that run's loop alone. Dispersed vehicles nobody tuned for: a heavy
lifter with a 2 Hz first mode under a notch near its crossovers and 30 ms of delay, and a
2.5 Hz mode near a 1 Hz crossover with 10 ms of delay, with the modes, the actuator and its
delay dispersed; and a batch of mixed loops (other orders, Padé orders, disk margins,
drift) against ``loop_margins`` loop by loop."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from reqtool.analyze.stability import ActuatorCase, evaluate_point, evaluate_points
from reqtool.analyze.stability_spec import StabilityCriteria
from reqtool.campaign.chunks import sample_inputs
from reqtool.campaign.margins import MARGIN_METRICS, chunk_margins, run_loops, run_margins
from reqtool.campaign.runner import campaign_plan
from reqtool.physics import margins as mg
from reqtool.physics import pitch_loop as pl
from tests.analyze import stability_vehicles as vehicles
from tests.analyze.helpers import write_variant
from tests.analyze.stability_helpers import vls1_loops

TWO_PI = 2.0 * math.pi
DISPERSED = {"vehicle": {"mu_alpha": {"std": "20 %"}, "mu_beta": {"std": "0.2 1/s^2"}},
             "controller": {"K_p": {"std": "10 %"}},
             "actuator": {"bandwidth": {"std": "10 %"}, "delay": {"std": "5 ms"}},
             "bending": [{"frequency": {"std": "5 %"}, "damping": {"std": "20 %"}}]}
RUNS = 30


def _same(a: float | None, b: float | None) -> bool:
    if a is None or b is None:
        return a is b
    return a == b or (math.isnan(a) and math.isnan(b)) or abs(a - b) <= 1e-9 * abs(b)


def _plan(tmp_path: Path, data: dict[str, Any], name: str) -> Any:
    data["simulation"]["flexible_body"] = True
    data["dispersions"] = {"runs": RUNS, "seed": 11, **DISPERSED}
    return campaign_plan(write_variant(tmp_path, data, name), margins=True)


@pytest.mark.parametrize("make", [vehicles.heavy_lifter, vehicles.mode_near_crossover])
def test_every_run_s_batched_margins_are_step_7_s_of_its_loop(
        tmp_path: Path, make: Any) -> None:
    plan = _plan(tmp_path, make(), "dispersed.yaml")
    mp = plan.margins
    inputs = sample_inputs(plan, 0, RUNS)
    valid = np.ones(RUNS, dtype=np.bool_)
    metrics, met = chunk_margins(mp, plan.model.actuator, inputs.columns, inputs.scales,
                                 inputs.offsets, inputs.omegas, inputs.zetas, inputs.delays,
                                 inputs.flexes, valid)
    near = delayed = with_values = 0
    for i in range(RUNS):
        loops = run_loops(mp, inputs.columns, inputs.scales[i], inputs.offsets[i],
                          None if inputs.flexes is None else inputs.flexes[i])
        actuator = ActuatorCase(plan.model.actuator, float(inputs.omegas[i]),
                                float(inputs.zetas[i]), float(inputs.delays[i]))
        alone, ok = run_margins(mp, loops, actuator)  # evaluate_point, loop by loop
        assert bool(met[i]) == ok, i
        for name in MARGIN_METRICS:
            assert _same(float(metrics[name][i]), alone[name]), (i, name)
        with_values += not math.isnan(alone["phase_margin_deg"])
        delayed += actuator.delay > 0
        for loop in loops:  # a phase crossover within ±30 % of a mode: the case
            m = evaluate_point(loop, actuator, mp.criteria, disk=False).margins
            assert m is not None
            near += any(abs(c.omega / w - 1.0) < 0.3 for c in m.phase_crossovers
                        for w, _ in loop.modes if c.omega > 0)
    assert with_values >= RUNS // 2 and delayed == RUNS and near >= 5


def test_a_mixed_batch_has_each_loop_s_own_margins() -> None:
    """Loops of different orders (ideal and second-order actuators), with and without delay
    (different Padé orders), disk margins included: every field of every loop's margins
    from one batch equals ``loop_margins`` of that loop alone."""
    _, frozen, base = vls1_loops()
    cases = []
    for loop in frozen:
        for model, hz, delay in ((base.model, base.omega / TWO_PI, 0.0),
                                 (pl.ACTUATOR_SECOND_ORDER, 11.0, 0.02),
                                 (pl.ACTUATOR_IDEAL, 0.0, 0.045),
                                 (pl.ACTUATOR_SECOND_ORDER, 4.0, 0.005)):
            cases.append((loop, ActuatorCase(model, TWO_PI * hz, 0.7, delay)))
    batch = mg.loop_margins_batch([loop.open_loop(a) for loop, a in cases],
                                  [loop.modes for loop, _ in cases],
                                  [loop.drift_time_to_double_s for loop, _ in cases])
    assert len({loop.open_loop(a).order for loop, a in cases}) >= 2
    for (loop, actuator), got in zip(cases, batch, strict=True):
        alone = mg.loop_margins(loop.open_loop(actuator), loop.modes,
                                loop.drift_time_to_double_s)
        assert got.verdict.kind == alone.verdict.kind
        assert got.pade_order == alone.pade_order
        assert (got.encirclements, got.nyquist_consistent) == (alone.encirclements,
                                                               alone.nyquist_consistent)
        for name in ("gain_margin_low_db", "gain_margin_high_db", "phase_margin_deg",
                     "delay_margin_s", "disk_gain_margin_db", "disk_phase_margin_deg",
                     "crossover"):
            assert _same(getattr(got, name), getattr(alone, name)), name
        assert got.phase_crossovers == alone.phase_crossovers
        assert got.gain_crossovers == alone.gain_crossovers
        assert [(m.peak_omega, m.gain_margin_db, m.stabilised) for m in got.modes] == [
            (m.peak_omega, m.gain_margin_db, m.stabilised) for m in alone.modes]
    points = evaluate_points(cases, StabilityCriteria(), disk=False)
    for (loop, actuator), point in zip(cases, points, strict=True):
        alone_point = evaluate_point(loop, actuator, StabilityCriteria(), disk=False)
        assert point.failures == alone_point.failures
        assert point.slack == alone_point.slack
