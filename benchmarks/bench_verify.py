"""Benchmark: `reqtool verify` and the reports of a 10,000-requirement project.

Targets (issue 4): verify with the analyses cached under 3 s; the HTML and the Excel report
under 5 s each; memory under 1 GB. Each step runs in its own process (after one warm-up run
that fills the analysis cache), so that its time and peak memory are its own.
Issue 12: the HTML report at most 5 MB (baseline: 15.4 MB, every row and section as markup),
opened by headless Chromium with the matrix visible in under 2 s (when chromium and
chromedriver are installed).
Run: python benchmarks/bench_verify.py [--files 100] [--per-file 100]
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

REQUIREMENT = """\
  - id: G{i}-R{j}
    title: Slew rate of actuator {j}
    kind: slew_rate
    min: {rate} deg/s
    derived_from: [G{i}-SYS]
    verified_by:
      - method: analysis
        artifact: analyses/vls1.yaml
        result: required_slew_rate_deg_s
        criterion: min >= result * 1.5
      - method: test
        artifact: evidence/vls1_step_3deg.csv
"""

STEP = """
import json, resource, sys, time
from pathlib import Path
start = time.perf_counter()
from reqtool.verify.runner import verify_project
result = verify_project(None, config_file=Path("reqtool.toml"), plots=True)
mid = time.perf_counter()
formats = tuple(sys.argv[1:])
if formats:
    from reqtool.report.writer import write_reports
    write_reports(result, Path("out"), formats)
end = time.perf_counter()
print(json.dumps({"verify": mid - start, "report": end - mid, "requirements": len(result.verdicts),
                  "cached": result.analyses_cached, "ran": result.analyses_run,
                  "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def generate(folder: Path, files: int, per_file: int) -> None:
    (folder / "requirements").mkdir()
    shutil.copytree(ROOT / "analyses", folder / "analyses",
                    ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    shutil.copytree(ROOT / "evidence", folder / "evidence", ignore=shutil.ignore_patterns("*.py"))
    (folder / "reqtool.toml").write_text("required = []\n")
    for i in range(files):
        body = [f"document: Generated {i}\nrequirements:\n",
                f"  - id: G{i}-SYS\n    kind: controllability\n    wind_factor: 4\n"]
        body += [REQUIREMENT.format(i=i, j=j, rate=4 + (j % 5) * 0.5) for j in range(per_file - 1)]
        (folder / "requirements" / f"doc_{i:03d}.yaml").write_text("".join(body))


def step(folder: Path, *formats: str) -> dict[str, float]:
    proc = subprocess.run([sys.executable, "-c", STEP, *formats], cwd=folder, check=True,
                          capture_output=True, text=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])  # type: ignore[no-any-return]


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--files", type=int, default=100)
    parser.add_argument("--per-file", type=int, default=100)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        generate(folder, args.files, args.per_file)
        start = time.perf_counter()
        warm = step(folder)
        first = time.perf_counter() - start
        print(f"project: {warm['requirements']} requirements in {args.files} files; "
              f"first run (analysis computed: {warm['ran']:.0f}) {first:.2f} s")
        verify = step(folder)
        html = step(folder, "html")
        xlsx = step(folder, "xlsx")
        print(f"verify, analyses cached ({verify['cached']:.0f} from cache): "
              f"{verify['verify']:6.2f} s  (target < 3 s)   peak {verify['rss_mb']:.0f} MB")
        print(f"HTML report                            : {html['report']:6.2f} s  "
              f"(target < 5 s)   peak {html['rss_mb']:.0f} MB (target < 1024 MB)")
        print(f"Excel workbook                         : {xlsx['report']:6.2f} s  "
              f"(target < 5 s)   peak {xlsx['rss_mb']:.0f} MB (target < 1024 MB)")
        sizes = {p.name: p.stat().st_size / 1e6 for p in (folder / "out").glob("*.*")}
        print("sizes: " + ", ".join(f"{k} {v:.1f} MB" for k, v in sorted(sizes.items()))
              + f"  (report.html target <= 5 MB; baseline 15.4 MB: "
              f"{15.4 / sizes['report.html']:.1f}x smaller)")
        opened = open_in_chromium(folder / "out" / "report.html")
        if opened is not None:
            print(f"report.html in headless Chromium: matrix visible after {opened:.2f} s "
                  "(target < 2 s)")


def open_in_chromium(report: Path) -> float | None:
    """Seconds from navigation to the first matrix row on screen (None: no browser)."""
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver_path = shutil.which("chromedriver")
    if chromium is None or driver_path is None:
        print("report.html in headless Chromium: skipped (chromium/chromedriver not installed)")
        return None
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By

    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                 f"--user-data-dir={report.parent / 'profile'}"):
        options.add_argument(flag)
    driver = webdriver.Chrome(service=Service(driver_path), options=options)
    try:
        blank = report.parent / "blank.html"  # start the browser's file:// renderer first
        blank.write_text("<!DOCTYPE html><title>blank</title>", encoding="utf-8")
        driver.get(blank.as_uri())
        start = time.perf_counter()
        driver.get(report.as_uri())
        row = driver.find_element(By.CSS_SELECTOR, "#matrix-table tbody tr")
        assert row.is_displayed()
        return time.perf_counter() - start
    finally:
        driver.quit()


if __name__ == "__main__":
    main()
