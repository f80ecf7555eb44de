"""Calibrate analyses/vls1.yaml's uncertain inputs to the paper's published Section 4 outcomes.

    python analyses/calibrate_vls1.py --check          # computed vs published, as the file is
    python analyses/calibrate_vls1.py --fit            # Nelder-Mead from the file's values
    python analyses/calibrate_vls1.py --fit --write    # ... and write the result into the file

Tuned inputs (10): the synthetic wind plateau A; the gust amplitude, altitude, ramp and
plateau; K_p, K_i, K_d (bounded to the typical ranges of comparable vehicles, cited in the
file); the pitch program's two gravity-turn rate factors ε_1 (before 30 s) and ε_2
(after). The pitch program is the gravity turn dθ/dt = (1 + ε)·g·sin θ / u(t) from a 3°
kick at 10 s, tabulated every 2.5 s.
Cost: the sum of squared relative errors of the five independent outcomes (no-wind and
wind deflections, critical and loss factors, ω_SR); D_P follows from ω_SR by Eq. 16.
Every evaluation is a full six-step run (``reqtool.analyze``) at a 0.001 factor resolution.
"""

from __future__ import annotations

import argparse
import copy
import re
import sys
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from reqtool.analyze.flight import build_flight  # noqa: E402
from reqtool.analyze.six_steps import run_six_steps  # noqa: E402
from reqtool.analyze.spec import AnalysisSpec  # noqa: E402
from reqtool.load.diagnostics import SourceError  # noqa: E402
from reqtool.load.yaml_reader import LoadedYaml, read_yaml  # noqa: E402

FILE = ROOT / "analyses" / "vls1.yaml"
NAMES = ("nominal_max_deflection_deg", "wind_max_deflection_deg", "critical_wind_factor",
         "loss_of_control_wind_factor", "required_slew_rate_deg_s")
TARGETS = np.array([0.4, 0.78, 4.3, 4.7, 2.5])
PARAMS = ("peak", "gust_amplitude", "gust_altitude", "gust_ramp", "gust_plateau",
          "K_p", "K_i", "K_d", "eps1", "eps2")
BOUNDS = {"peak": (-20, 20), "gust_amplitude": (-15, 15), "gust_altitude": (1000, 15000),
          "gust_ramp": (100, 3000), "gust_plateau": (0, 3000), "K_p": (0.6, 1.8),
          "K_i": (0.02, 1.5), "K_d": (0.2, 0.5), "eps1": (-0.5, 1.5), "eps2": (-0.5, 1.5)}
KICK_DEG, KICK_TIME, SWITCH_TIME, TABLE_STEP = 3.0, 10.0, 30.0, 2.5
PROGRAM = re.compile(r"(  # BEGIN pitch program.*?\n)(.*?)(  # END pitch program)", re.S)
PROGRAM_PARAMS = re.compile(r"eps1=(?P<eps1>[-\d.e]+), eps2=(?P<eps2>[-\d.e]+)")


def pitch_program(data: dict[str, Any], eps1: float, eps2: float) -> list[dict[str, str]]:
    """The gravity turn with rate factors (1 + ε) on the vehicle table's u(t), tabulated."""
    table = data["vehicle"]["table"]
    t_u = [float(str(r["t"]).split()[0]) for r in table]
    u = [float(str(r["u"]).split()[0]) for r in table]
    end = float(str(data["simulation"]["end"]).split()[0])
    dt = 0.001
    theta = np.radians(KICK_DEG)
    rows = []
    steps = round((end - KICK_TIME) / dt)
    every = round(TABLE_STEP / dt)
    for k in range(steps + 1):
        t = KICK_TIME + k * dt
        if k % every == 0:
            rows.append({"t": f"{t:g} s", "theta": f"{np.degrees(theta):.4f} deg"})
        eps = eps1 if t < SWITCH_TIME else eps2
        theta += dt * (1 + eps) * 9.81 * np.sin(theta) / float(np.interp(t, t_u, u))
    return rows


def current(data: dict[str, Any], text: str) -> dict[str, float]:
    def number(value: Any) -> float:
        return float(str(value).split()[0])

    gust = data["wind"]["gust"]
    gains = data["controller"]["gains"][0]
    match = PROGRAM_PARAMS.search(text)
    assert match is not None, "the pitch-program parameter comment is missing"
    return {"peak": number(data["wind"]["profile"]["synthetic"]["peak"]),
            "gust_amplitude": number(gust["amplitude"]), "gust_altitude": number(gust["altitude"]),
            "gust_ramp": number(gust["ramp"]), "gust_plateau": number(gust["plateau"]),
            "K_p": number(gains["K_p"]), "K_i": number(gains["K_i"]),
            "K_d": number(gains["K_d"]), "eps1": float(match["eps1"]),
            "eps2": float(match["eps2"])}


def apply(data: dict[str, Any], p: dict[str, float], resolution: float | None = None,
          ) -> dict[str, Any]:
    d = copy.deepcopy(data)
    d["wind"]["profile"]["synthetic"]["peak"] = f"{p['peak']:.4f} m/s"
    d["wind"]["gust"] = {"amplitude": f"{p['gust_amplitude']:.4f} m/s",
                         "altitude": f"{p['gust_altitude']:.1f} m",
                         "ramp": f"{p['gust_ramp']:.1f} m",
                         "plateau": f"{p['gust_plateau']:.1f} m"}
    d["controller"]["gains"] = [{"t": "10 s", "K_p": f"{p['K_p']:.4f} deg/deg",
                                 "K_i": f"{p['K_i']:.4f} 1/s", "K_d": f"{p['K_d']:.4f} s"}]
    d["trajectory"]["pitch_program"] = pitch_program(d, p["eps1"], p["eps2"])
    if resolution is not None:
        d["criteria"]["wind_factor_search"]["resolution"] = resolution
    return d


def outcomes(data: dict[str, Any]) -> np.ndarray:
    spec = AnalysisSpec.model_validate(data)
    loaded = LoadedYaml(str(FILE), data)
    steps = run_six_steps(spec, loaded, build_flight(spec, loaded, FILE.parent)).steps
    return np.array([getattr(steps, name) for name in NAMES])


def fit(data: dict[str, Any], start: dict[str, float], evaluations: int) -> dict[str, float]:
    from scipy.optimize import minimize

    def cost(x: np.ndarray) -> float:
        p = dict(zip(PARAMS, map(float, x), strict=True))
        if any(not lo <= p[k] <= hi for k, (lo, hi) in BOUNDS.items()):
            return 1e3
        try:
            values = outcomes(apply(data, p, resolution=0.001))
        except SourceError:
            return 1e2
        return float(np.sum(((values - TARGETS) / TARGETS) ** 2))

    result = minimize(cost, np.array([start[k] for k in PARAMS]), method="Nelder-Mead",
                      options={"maxfev": evaluations, "xatol": 1e-5, "fatol": 1e-10,
                               "adaptive": True})
    print(f"cost {result.fun:.3g} after {result.nfev} evaluations")
    return dict(zip(PARAMS, map(float, result.x), strict=True))


def write(text: str, data: dict[str, Any], p: dict[str, float]) -> str:
    d = apply(data, p)
    gust, gains = d["wind"]["gust"], d["controller"]["gains"][0]
    peak = d["wind"]["profile"]["synthetic"]["peak"]
    text = re.sub(r"(synthetic: \{peak: )[^,]+", rf"\g<1>{peak}", text)
    text = re.sub(r"  gust: \{.*\}", "  gust: {" + ", ".join(f"{k}: {v}" for k, v in gust.items())
                  + "}", text)
    text = re.sub(r"    - \{t: 10 s, K_p: .*\}", "    - {" + ", ".join(
        f"{k}: {v}" for k, v in gains.items()) + "}", text)
    rows = "".join(f"    - {{t: {r['t']}, theta: {r['theta']}}}\n" for r in d["trajectory"]
                   ["pitch_program"])
    block = (f"  # pitch-program: kick={KICK_DEG:g} deg, eps1={p['eps1']:.4f}, "
             f"eps2={p['eps2']:.4f}, switch={SWITCH_TIME:g} s\n  pitch_program:\n{rows}")
    return PROGRAM.sub(lambda m: m.group(1) + block + m.group(3), text)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true")
    parser.add_argument("--fit", action="store_true")
    parser.add_argument("--write", action="store_true")
    parser.add_argument("--evaluations", type=int, default=1500)
    args = parser.parse_args()
    text = FILE.read_text(encoding="utf-8")
    data = read_yaml(FILE).data
    params = current(data, text)
    if args.fit:
        params = fit(data, params, args.evaluations)
        print("calibrated inputs:", {k: round(v, 4) for k, v in params.items()})
        if args.write:
            FILE.write_text(write(text, data, params), encoding="utf-8")
            print(f"wrote {FILE}")
            data = read_yaml(FILE).data
    values = outcomes(data if not args.fit or args.write else apply(data, params))
    for name, value, target in zip(NAMES, values, TARGETS, strict=True):
        print(f"  {name:<30} computed {value:8.4f}   paper {target:g}")


if __name__ == "__main__":
    main()
