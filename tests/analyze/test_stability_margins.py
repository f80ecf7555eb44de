"""Step 7's margins against closed forms, python-control and the closed-loop eigenvalues."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

from reqtool.analyze.stability import ActuatorCase, FrozenLoop, evaluate_point
from reqtool.analyze.stability_spec import StabilityCriteria
from reqtool.physics import linear_loop as ll
from reqtool.physics import margins as mg
from reqtool.physics import pitch_loop as pl
from tests.analyze.stability_helpers import (
    TWO_PI,
    notch_tf,
    reference_loop,
    row,
    second_order_tf,
    vls1_loops,
)

IDEAL = ActuatorCase(pl.ACTUATOR_IDEAL, 0.0, 0.0, 0.0)
CRITERIA = StabilityCriteria()


def _pd_rigid_row(mu_alpha: float, mu_beta: float, k_p: float, k_d: float) -> np.ndarray:
    # Z_α = Z_β = g = μ_q = 0: w = u·θ, so θ'' = μ_α θ - μ_β β, a second-order rigid body
    return row(mu_alpha=mu_alpha, mu_beta=mu_beta, k_p=k_p, k_i=0.0, k_d=k_d, z_alpha=0.0,
               z_beta=0.0, g=0.0, mu_q=0.0)


@pytest.mark.parametrize(("mu_alpha", "mu_beta", "k_p", "k_d"),
                         [(3.0, 8.2, 1.43, 0.27), (4.5, 9.9, 0.9, 0.45), (0.5, 7.1, 1.8, 0.2)])
def test_rigid_pd_loop_has_the_closed_form_margins(mu_alpha: float, mu_beta: float,
                                                   k_p: float, k_d: float) -> None:
    """L = μ_β (K_p + K_d s)/(s² - μ_α): |L| = 1 where (ω² + μ_α)² = μ_β²(K_p² + K_d² ω²),
    phase margin atan(K_d ω_c / K_p), phase -180° at ω = 0 where |L| = μ_β K_p / μ_α."""
    loop = FrozenLoop(0.0, _pd_rigid_row(mu_alpha, mu_beta, k_p, k_d), pl.no_flex(), [], 1.0)
    point = evaluate_point(loop, IDEAL, CRITERIA)
    b = 2 * mu_alpha - (mu_beta * k_d) ** 2
    c = mu_alpha ** 2 - (mu_beta * k_p) ** 2
    omega_c = math.sqrt((-b + math.sqrt(b * b - 4 * c)) / 2)
    assert point.crossover_hz == pytest.approx(omega_c / TWO_PI, rel=1e-6)
    assert point.phase_margin_deg == pytest.approx(math.degrees(math.atan(k_d * omega_c / k_p)),
                                                   abs=1e-4)
    assert point.gain_margin_low_db == pytest.approx(20 * math.log10(mu_beta * k_p / mu_alpha),
                                                     abs=1e-6)
    assert point.gain_margin_high_db is None  # the phase never returns to -180°
    assert point.delay_margin_s == pytest.approx(
        math.radians(point.phase_margin_deg) / omega_c, rel=1e-9)
    assert point.stable


def test_delay_lowers_the_phase_margin_by_omega_c_tau() -> None:
    _, loops, _ = vls1_loops()
    for loop in loops:
        base = evaluate_point(loop, IDEAL, CRITERIA)
        assert base.crossover_hz is not None and base.phase_margin_deg is not None
        for tau in (0.005, 0.02, 0.05):
            delayed = evaluate_point(loop, ActuatorCase(pl.ACTUATOR_IDEAL, 0.0, 0.0, tau),
                                     CRITERIA)
            assert delayed.crossover_hz == pytest.approx(base.crossover_hz, rel=1e-9)
            drop = math.degrees(TWO_PI * base.crossover_hz * tau)
            assert delayed.phase_margin_deg == pytest.approx(base.phase_margin_deg - drop,
                                                             abs=1e-6)


def _response(system: object, omega: np.ndarray) -> np.ndarray:
    """The python-control system's response, C (jωI - A)^-1 B + D evaluated in one batch."""
    ss = control.ss(system)
    n = ss.A.shape[0]
    x = np.linalg.solve((1j * omega)[:, None, None] * np.eye(n) - ss.A,
                        np.broadcast_to(ss.B.astype(complex), (omega.size, n, 1)))
    return np.asarray((ss.C @ x)[:, 0, 0] + ss.D[0, 0])


def _control_margins(loop: object, delay: float) -> tuple[np.ndarray, np.ndarray,
                                                          np.ndarray, np.ndarray]:
    """python-control's own margins of the loop, the delay as its 8th-order Padé."""
    pade = control.tf(*control.pade(delay, 8))
    gm, pm, _, wpc, wgc, _ = control.stability_margins(loop * pade, returnall=True)
    return np.atleast_1d(gm), np.atleast_1d(pm), np.atleast_1d(wpc), np.atleast_1d(wgc)


@pytest.mark.parametrize("with_bending", [False, True])
def test_margins_agree_with_python_control(with_bending: bool) -> None:
    """The VLS-1 loop at 25 s with its notches, a second-order 11 Hz actuator and 20 ms of
    delay, built independently in python-control: margins to 0.1 dB and 0.5°."""
    _, loops, _ = vls1_loops()
    loop = loops[1]
    assert loop.time == 25.0
    modes = [(TWO_PI * 3.0, 0.005, 100.0, 0.08, 0.08), (TWO_PI * 8.0, 0.005, 80.0, -0.12, -0.12)]
    flex = loop.flex if with_bending else pl.flex_parameters(
        np.zeros((0, 5)), *_filter_chain(loop))
    ours = FrozenLoop(25.0, loop.row, flex, [m[0] for m in modes] if with_bending else [],
                      loop.fastest)
    actuator = ActuatorCase(pl.ACTUATOR_SECOND_ORDER, TWO_PI * 11.0, 0.7, 0.02)
    point = evaluate_point(ours, actuator, CRITERIA)
    reference = reference_loop(loop.row, modes if with_bending else [],
                               [notch_tf(3, 1, 30), notch_tf(8, 2.5, 25)],
                               second_order_tf(11.0, 0.7))
    with np.errstate(over="ignore"):  # python-control's polynomial evaluation
        gm, pm, wpc, wgc = _control_margins(reference, 0.02)
    assert point.crossover_hz is not None and point.phase_margin_deg is not None
    nearest = int(np.argmin(np.abs(wgc - TWO_PI * point.crossover_hz)))
    assert wgc[nearest] / TWO_PI == pytest.approx(point.crossover_hz, rel=1e-3)
    assert pm[nearest] == pytest.approx(point.phase_margin_deg, abs=0.5)
    assert point.gain_margin_low_db is not None and point.gain_margin_high_db is not None
    low = 10 ** (-point.gain_margin_low_db / 20)
    high = 10 ** (point.gain_margin_high_db / 20)
    bands = mg.mode_bands([m[0] for m in modes])  # crossings there belong to the modes
    rigid = [g for g, w in zip(gm, wpc, strict=True)
             if not with_bending or all(not lo <= w <= hi for lo, hi in bands)]
    assert 20 * math.log10(max(g for g in rigid if g < 1)) == pytest.approx(
        20 * math.log10(low), abs=0.1)
    assert 20 * math.log10(min(g for g in rigid if g > 1)) == pytest.approx(
        20 * math.log10(high), abs=0.1)
    if with_bending:
        omega = np.linspace(TWO_PI * 2.9, TWO_PI * 3.1, 20_001)
        peak = np.max(np.abs(_response(reference, omega)))
        assert point.bending[0].gain_margin_db == pytest.approx(-20 * math.log10(peak), abs=0.1)


def _filter_chain(loop: FrozenLoop) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    chain = ll.series(ll.notch(TWO_PI * 3, TWO_PI * 1, 30), ll.notch(TWO_PI * 8, TWO_PI * 2.5, 25))
    return chain.a, chain.b[:, 0], chain.c[0], chain.d


def _pole_near(eigenvalues: np.ndarray, omega: float) -> float:
    """Distance of the nearest closed-loop pole from jω, relative to ω."""
    return float(np.min(np.abs(eigenvalues - 1j * omega)) / omega)


def test_gain_margins_put_a_closed_loop_pole_on_the_imaginary_axis() -> None:
    _, loops, _ = vls1_loops()
    actuator = ActuatorCase(pl.ACTUATOR_SECOND_ORDER, TWO_PI * 11.0, 0.7, 0.0)
    for loop in loops:
        point = evaluate_point(loop, actuator, CRITERIA)
        margins = loop.margins(actuator)
        assert point.gain_margin_low_db is not None
        k_low = 10 ** (-point.gain_margin_low_db / 20)
        w_low = min(margins.phase_crossovers, key=lambda w: abs(
            1 / abs(loop.loop(actuator, np.array([w]))[0]) - k_low))
        assert _pole_near(loop.eigenvalues(actuator, k_low), w_low) < 0.01
        assert point.gain_margin_high_db is not None
        k_high = 10 ** (point.gain_margin_high_db / 20)
        w_high = min(margins.phase_crossovers, key=lambda w: abs(
            1 / abs(loop.loop(actuator, np.array([w]))[0]) - k_high))
        assert _pole_near(loop.eigenvalues(actuator, k_high), w_high) < 0.01
        # without the modes (whose own crossings limit the gain first), the loop is stable
        # just inside the rigid-body margins and unstable just outside
        rigid = FrozenLoop(loop.time, loop.row, pl.flex_parameters(
            np.zeros((0, 5)), *_filter_chain(loop)), [], loop.fastest)
        rigid_point = evaluate_point(rigid, actuator, CRITERIA)
        assert rigid_point.gain_margin_low_db is not None
        assert rigid_point.gain_margin_high_db is not None
        k_low = 10 ** (-rigid_point.gain_margin_low_db / 20)
        k_high = 10 ** (rigid_point.gain_margin_high_db / 20)
        assert max(rigid.eigenvalues(actuator, k_low * 1.02).real) < 0
        assert max(rigid.eigenvalues(actuator, k_low * 0.98).real) > 0
        assert max(rigid.eigenvalues(actuator, k_high * 0.98).real) < 0
        assert max(rigid.eigenvalues(actuator, k_high * 1.02).real) > 0


def test_delay_margin_puts_a_pole_at_the_crossover() -> None:
    _, loops, _ = vls1_loops()
    for loop in loops:
        point = evaluate_point(loop, IDEAL, CRITERIA)
        assert point.delay_margin_s is not None and point.crossover_hz is not None
        at = ActuatorCase(pl.ACTUATOR_IDEAL, 0.0, 0.0, point.delay_margin_s)
        assert _pole_near(loop.eigenvalues(at), TWO_PI * point.crossover_hz) < 0.01
        below = ActuatorCase(pl.ACTUATOR_IDEAL, 0.0, 0.0, 0.97 * point.delay_margin_s)
        above = ActuatorCase(pl.ACTUATOR_IDEAL, 0.0, 0.0, 1.03 * point.delay_margin_s)
        assert max(loop.eigenvalues(below).real) < 0 < max(loop.eigenvalues(above).real)


@pytest.mark.parametrize("model", [pl.ACTUATOR_FIRST_ORDER, pl.ACTUATOR_SECOND_ORDER])
def test_actuator_response_is_the_one_models(model: int) -> None:
    """The closed-form A(jω) of the search equals the kernel's own actuator equations
    (pitch_loop.linear_loop with the actuator included)."""
    _, loops, _ = vls1_loops()
    loop = loops[2]
    omega = np.logspace(-2, 3, 500)
    lin = pl.linear_loop(loop.row, model, TWO_PI * 7.0, 0.6, loop.flex)
    full = -ll.StateSpace(lin.a, lin.b, lin.c, 0.0).response(omega)
    ours = loop.loop(ActuatorCase(model, TWO_PI * 7.0, 0.6, 0.0), omega)
    assert np.allclose(ours, full, rtol=1e-8, atol=1e-12)
