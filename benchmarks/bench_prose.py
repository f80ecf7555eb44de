"""Benchmark: `reqtool check` on 10,000 `kind: text` requirements vs 10,000 typed ones.

Target (issue 11): checking the prose (reading the parameters from it and the language
rules) takes at most 3x the time of checking the same requirements typed, both measured
here side by side on the same values. The prose is written in several phrasings per
parameter, so the reader's patterns are exercised, and the reading cache is cleared between
runs (each run reads every text). Run: python benchmarks/bench_prose.py [--files 100]
"""

from __future__ import annotations

import argparse
import random
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from reqtool.check.config import load_config
from reqtool.check.runner import check_paths
from reqtool.load import prose

TARGET = 3.0

# (kind, typed fields, prose phrasings) with the same values
TEMPLATES: list[tuple[str, str, tuple[str, ...]]] = [
    ("vector_angle", "    max: {a:.2f} deg\n",
     ("The actuator shall provide a vector angle of ±{a:.2f}°.",
      "The TVC shall deflect the nozzle up to ±{a:.2f}° in any direction.",
      "The omni-axis vector angle capability shall not exceed {a:.2f} deg.")),
    ("slew_rate", "    min: {r:.1f} deg/s\n",
     ("The actuator shall provide a slew rate of at least {r:.1f} °/s.",
      "The minimum vector slew rate shall be {r:.1f} deg/s.",
      "Slew rate: {r:.1f} deg/sec minimum, with both actuators operating.")),
    ("bandwidth", "    min: {f:.1f} Hz\n    amplitude: {s:.2f} deg\n",
     ("The bandwidth shall be at least {f:.1f} Hz at an amplitude of ±{s:.2f}°.",
      "The closed-loop bandwidth (−3 dB, ±{s:.2f}°) shall be not less than {f:.1f} Hz.")),
    ("duty_cycle", "    amplitude: {s:.2f} deg\n    frequency: {d:.2f} Hz\n    duration: 40 s\n",
     ("The actuator shall perform a duty cycle of ±{s:.2f}° at {d:.2f} Hz for 40 s.",)),
    ("operating_time", "    min: {t} s\n",
     ("The operating time shall be at least {t} s, starting 5 s after ignition.",
      "The actuator shall operate for at least {t} s.")),
    ("steady_state_error", "    max: 2 %\n",
     ("The steady-state error shall not exceed 2 % of the command.",)),
    ("overshoot", "    max: 10 %\n",
     ("The percentage overshoot of the commanded signal shall be less than 10 %.",)),
    ("stability_margin", "    gain_margin: 6 dB\n    phase_margin: 45 deg\n",
     ("The actuator loop shall have a gain margin of at least 6 dB and a phase margin of "
      "at least 45°.",)),
]


def generate(folder: Path, files: int, per_file: int, *, text: bool, seed: int = 1
             ) -> list[Path]:
    rng = random.Random(seed)
    paths = []
    folder.mkdir(parents=True, exist_ok=True)
    for i in range(files):
        lines = [f"document: Generated system {i}\n", "source: benchmark\n", "requirements:\n"]
        for j in range(per_file):
            kind, body, phrasings = TEMPLATES[j % len(TEMPLATES)]
            values = {"a": rng.uniform(3, 6), "r": rng.uniform(10, 30), "f": rng.uniform(1, 10),
                      "s": rng.uniform(0.05, 0.2), "d": rng.uniform(0.5, 2),
                      "t": rng.randint(60, 200)}
            if j % 25 == 0:
                lines.append(f"  - heading: {j // 25 + 1} Section {j // 25 + 1}\n")
            lines.append(f"  - id: G{i}-R{j}\n    title: Requirement {j} of system {i}\n")
            if text:
                sentence = phrasings[j % len(phrasings)].format(**values)
                lines.append(f"    kind: text\n    text: >-\n      {sentence}\n")
            else:
                lines.append(f"    kind: {kind}\n" + body.format(**values))
        path = folder / f"system_{i:03d}.yaml"
        path.write_text("".join(lines), encoding="utf-8")
        paths.append(path)
    return paths


def best_of(runs: int, *actions: Callable[[], object]) -> list[float]:
    """The best time of each action, the actions run in turn (so that a busy machine slows
    both alike), the reading cache cleared before each run."""
    times: list[list[float]] = [[] for _ in actions]
    for _ in range(runs):
        for action, measured in zip(actions, times, strict=True):
            prose._cached.cache_clear()
            start = time.perf_counter()
            action()
            measured.append(time.perf_counter() - start)
    return [min(t) for t in times]


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--files", type=int, default=100)
    parser.add_argument("--per-file", type=int, default=100)
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        (root / "reqtool.toml").write_text("required = []\n", encoding="utf-8")
        config = load_config(root / "reqtool.toml")
        typed = generate(root / "typed", args.files, args.per_file, text=False)
        texts = generate(root / "text", args.files, args.per_file, text=True)
        total = args.files * args.per_file
        typed_result = check_paths([root / "typed"], config=config)
        text_result = check_paths([root / "text"], config=config)
        inferred = sum(f.rule == "inferred-from-text" for f in text_result.findings)
        assert len(typed_result.files) == len(typed) and len(text_result.files) == len(texts)
        t_typed, t_text = best_of(args.runs,
                                  lambda: check_paths([root / "typed"], config=config),
                                  lambda: check_paths([root / "text"], config=config))
    ratio = t_text / t_typed
    print(f"requirements per variant: {total} in {args.files} files")
    print(f"text requirements with parameters read: {inferred} of {total}")
    print(f"check, typed:     {t_typed:7.3f} s  ({1e6 * t_typed / total:6.1f} µs/requirement)")
    print(f"check, kind text: {t_text:7.3f} s  ({1e6 * t_text / total:6.1f} µs/requirement)")
    verdict = "OK" if ratio <= TARGET else "OVER TARGET"
    print(f"ratio text/typed: {ratio:.2f}x (target <= {TARGET:g}x): {verdict}")


if __name__ == "__main__":
    main()
