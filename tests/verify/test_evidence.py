"""Measured values from test evidence, against analytic responses."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from reqtool.load.diagnostics import SourceError
from reqtool.verify.evidence import read_evidence


def first_order_csv(path: Path, fc: float, amplitudes: tuple[float, ...]) -> Path:
    rows = ["frequency [Hz],amplitude [deg],gain [dB],phase [deg]"]
    for amplitude in amplitudes:
        for k in range(61):
            f = 0.01 * 10 ** (k / 20)
            gain = -10 * math.log10(1 + (f / fc) ** 2)
            phase = -math.degrees(math.atan(f / fc))
            rows.append(f"{f:.6g},{amplitude},{gain:.6f},{phase:.6f}")
    path.write_text("\n".join(rows) + "\n", encoding="utf-8")
    return path


def test_minus_3_db_bandwidth_of_a_first_order_system(tmp_path: Path) -> None:
    fc = 2.0
    evidence = read_evidence(first_order_csv(tmp_path / "fr.csv", fc, (0.5, 1.0)), "fr.csv")
    assert evidence.kind == "frequency_response"
    exact = fc * math.sqrt(10 ** 0.3 - 1)  # where -10 log10(1 + (f/fc)^2) = -3
    for tested in evidence.bandwidths:
        assert tested.gain_3db_reached
        assert tested.gain_3db_hz == pytest.approx(exact, rel=2e-3)
        assert not tested.phase_90_reached  # a first-order lag never reaches -90°
    assert evidence.bandwidth_for(0.7) is evidence.bandwidths[1]  # next larger amplitude
    assert evidence.bandwidth_for(2.0) is None


def test_units_in_the_header_are_converted(tmp_path: Path) -> None:
    path = tmp_path / "fr.csv"
    rows = ["frequency [rad/s],amplitude [arcmin],gain [dB],phase [rad]"]
    for k in range(41):
        w = 0.1 * 10 ** (k / 10)
        rows.append(f"{w},{60},{-10 * math.log10(1 + (w / 10) ** 2)},{-math.atan(w / 10)}")
    path.write_text("\n".join(rows) + "\n")
    [tested] = read_evidence(path, "fr.csv").bandwidths
    assert tested.amplitude_deg == pytest.approx(1.0)
    assert tested.gain_3db_hz == pytest.approx(10 * math.sqrt(10 ** 0.3 - 1) / (2 * math.pi),
                                               rel=5e-3)


def test_step_response_of_an_underdamped_second_order_system(tmp_path: Path) -> None:
    zeta, wn, step = 0.5, 20.0, 2.0
    wd = wn * math.sqrt(1 - zeta**2)
    rows = ["time [s],command [deg],position [deg]"]
    for i in range(3001):
        t = i * 1e-3
        y = step * (1 - math.exp(-zeta * wn * t) * (math.cos(wd * t) + zeta / math.sqrt(
            1 - zeta**2) * math.sin(wd * t)))
        rows.append(f"{t},{step},{y}")
    path = tmp_path / "step.csv"
    path.write_text("# a comment line\n" + "\n".join(rows) + "\n")
    values = read_evidence(path, "step.csv").values
    expected_po = 100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))
    assert values["measured_overshoot_percent"].value == pytest.approx(expected_po, rel=1e-3)
    assert values["measured_steady_state_error_percent"].value < 1e-3
    # peak of dy/dt for this response: step * wn / sqrt(1-ζ²) e^{-ζ wn t*} sin(wd t*)
    t_star = math.atan(math.sqrt(1 - zeta**2) / zeta) / wd
    peak = step * wn / math.sqrt(1 - zeta**2) * math.exp(-zeta * wn * t_star) * math.sin(
        wd * t_star)
    assert values["measured_slew_rate_deg_s"].value == pytest.approx(peak, rel=1e-3)


@pytest.mark.parametrize(("text", "where", "words"), [
    ("time [s],command [deg]\n0,1\n", (1, 1), "neither the frequency-response columns"),
    ("time [s],command [deg],position [deg]\n0,1,0\n0.1,1,x\n", (3, 7), "'x' is not a finite"),
    ("time [s],command [deg],position [deg]\n0,1,0\n0.1,1\n", (3, 6), "no 'position' value"),
    ("time [parsec],command [deg],position [deg]\n0,1,0\n", (1, 1), "unknown unit"),
    ("time [s],command [deg],position\n0,1,0\n", (1, 24), "'position' has no unit"),
    ("frequency [Hz],amplitude [deg],gain [dB],phase [deg]\n1,1,nan,0\n", (2, 5), "not a finite"),
])
def test_bad_evidence_names_file_line_and_column(tmp_path: Path, text: str,
                                                  where: tuple[int, int], words: str) -> None:
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(SourceError) as caught:
        read_evidence(path, "bad.csv")
    assert caught.value.position is not None
    assert (caught.value.position.line, caught.value.position.column) == where
    assert words in str(caught.value)
    assert str(caught.value).startswith(f"bad.csv:{where[0]}:{where[1]}: ")


def test_bundled_evidence_is_marked_synthetic() -> None:
    from tests.conftest import ROOT

    for path in sorted((ROOT / "evidence").glob("*.csv")):
        evidence = read_evidence(path, path.name)
        assert evidence.synthetic, path
