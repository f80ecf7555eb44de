"""Issue 21: the first ``reqtool verify --report`` after an install, with an empty numba cache.

Copies the bundled project (requirements, analyses, evidence) into a scratch
folder and runs ``reqtool verify --report out`` there as a new user's first run does: numba's
cache folder empty (``XDG_CACHE_HOME`` a new folder), no analysis cache. Then once more, as
the second run (compiled kernels in numba's cache, the analyses in ``out/cache``), and once
with numba's cache warm but no analysis cache (what the work itself costs: six steps, step 7,
plots, the 10,000-run campaign, the reports). Prints wall and CPU seconds of each process and
the part of the first run that is numba's compile. Target: the first run ≤ 60 s on a quiet
2-core machine. Run: ``python benchmarks/bench_first_run.py``.
"""

from __future__ import annotations

import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PROJECT = ("requirements", "analyses", "evidence")


def _run(folder: Path, cache: Path) -> tuple[float, float, int]:
    """Wall and CPU seconds (this process's children) of one verify, and its exit status."""
    env = {**os.environ, "XDG_CACHE_HOME": str(cache)}
    env.pop("NUMBA_CACHE_DIR", None)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    begin = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "reqtool", "verify", "--report", "out"],
                          cwd=folder, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - begin
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if done.returncode not in (0, 1):  # 1: the bundled project has failed requirements
        sys.exit(f"reqtool verify failed ({done.returncode}):\n{done.stderr[-2000:]}")
    return wall, cpu, done.returncode


def main() -> int:
    with tempfile.TemporaryDirectory(prefix="reqtool-first-run-") as scratch:
        folder = Path(scratch) / "project"
        folder.mkdir()
        for name in PROJECT:
            source = ROOT / name
            if source.is_dir():
                shutil.copytree(source, folder / name)
            elif source.exists():
                shutil.copy2(source, folder / name)
        cache = Path(scratch) / "cache"
        cache.mkdir()
        first = _run(folder, cache)
        second = _run(folder, cache)
        shutil.rmtree(folder / "out")
        work = _run(folder, cache)
    print(f"first verify --report (empty numba cache): {first[0]:.1f} s wall, "
          f"{first[1]:.1f} s CPU (target <= 60 s wall)")
    print(f"second run (kernels and analyses cached): {second[0]:.1f} s wall, "
          f"{second[1]:.1f} s CPU")
    print(f"kernels cached, no analysis cache (the work itself): {work[0]:.1f} s wall, "
          f"{work[1]:.1f} s CPU")
    print(f"so numba's first compile costs about {first[0] - work[0]:.1f} s wall, "
          f"{first[1] - work[1]:.1f} s CPU")
    return 0


if __name__ == "__main__":
    sys.exit(main())
