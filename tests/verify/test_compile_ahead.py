"""After an install or an upgrade, ``reqtool verify`` compiles the campaign's kernels in a
second process while it analyzes (issue 21: the first ``verify --report`` of the bundled
project compiled the analysis's kernels, then the campaign's, one after the other)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any, ClassVar

import pytest

from reqtool.verify import artifacts
from reqtool.verify.runner import verify_project
from tests.conftest import ROOT


def test_kernels_cached_says_no_for_an_empty_cache_and_yes_once_compiled(tmp_path: Path
                                                                           ) -> None:
    code = ("import reqtool.physics\n"
            "from reqtool.campaign import kernel\n"
            "from reqtool.physics.jit_cache import kernels_cached\n"
            "print(kernels_cached(kernel))\n")
    env = {"NUMBA_CACHE_DIR": str(tmp_path / "empty")}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True, cwd=ROOT, timeout=300, env={**os.environ, **env})
    assert done.stdout.strip() == "False"  # nothing compiled there (and nothing compiles)
    from reqtool.campaign import kernel
    from reqtool.campaign.runner import compile_kernels
    from reqtool.physics.jit_cache import kernels_cached

    compile_kernels(ROOT / "analyses" / "vls1.yaml")
    assert kernels_cached(kernel)  # all of them: the pairs and the saturated flights'
    assert kernel._pairs.signatures and kernel._flights.signatures
    from reqtool.physics import closed_loop_batch

    assert closed_loop_batch.ring_eigenvalues_of.signatures  # and the stability screen's


class _Recorded:
    started: ClassVar[list[list[str]]] = []
    waited = 0

    def __init__(self, command: list[str], **_: Any) -> None:
        _Recorded.started.append(command)

    def wait(self, timeout: float | None = None) -> int:
        _Recorded.waited += 1
        return 0


class _Hung(_Recorded):
    """A compile process that never ends: waited for in bounded time, then killed."""

    timeouts: ClassVar[list[float | None]] = []
    killed = 0

    def wait(self, timeout: float | None = None) -> int:
        _Hung.timeouts.append(timeout)
        if _Hung.killed == 0:
            raise subprocess.TimeoutExpired("compile", timeout or 0.0)
        return -9

    def kill(self) -> None:
        _Hung.killed += 1


def _verify(project: Path, monkeypatch: pytest.MonkeyPatch, process: type[_Recorded],
            cached: bool) -> tuple[Any, list[str]]:
    """``verify`` of the project with nothing in its analysis cache, ``process`` standing
    for the compile process, numba's cache said to hold the campaign's kernels or not."""
    shutil.rmtree(project / "out")  # the analysis and the campaign run
    monkeypatch.setattr(_Recorded, "started", [])
    monkeypatch.setattr(_Recorded, "waited", 0)
    monkeypatch.setattr(artifacts.subprocess, "Popen", process)
    monkeypatch.setattr("reqtool.physics.jit_cache.kernels_cached", lambda module: cached)
    notes: list[str] = []
    result = verify_project([project / "requirements"], plots=False,
                            progress=artifacts.Progress(notes.append))
    return result, notes


@pytest.mark.parametrize("cached", [False, True])
def test_verify_compiles_the_campaign_alongside_only_when_it_is_not_cached(
        project: Path, monkeypatch: pytest.MonkeyPatch, cached: bool) -> None:
    result, notes = _verify(project, monkeypatch, _Recorded, cached)
    assert result.analyses_run == 1 and result.campaigns_run == 1
    if cached:
        assert _Recorded.started == [] and _Recorded.waited == 0
        return
    [command] = _Recorded.started  # one second process, for the file with dispersions
    assert command[:3] == [sys.executable, "-P", "-c"] and "compile_kernels" in command[3]
    assert Path(command[4]) == (project / "analyses" / "vls1.yaml")
    assert Path(command[5]) / "reqtool" == Path(artifacts.__file__).resolve().parent.parent
    assert _Recorded.waited == 1  # and the campaign waited for it
    said = notes.index("  compiling the campaign's kernels alongside, in a second process")
    assert said < next(i for i, n in enumerate(notes) if n.startswith("campaign of"))


def test_a_compile_process_that_hangs_is_stopped_and_the_campaign_runs(
        project: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(_Hung, "timeouts", [])
    monkeypatch.setattr(_Hung, "killed", 0)
    result, notes = _verify(project, monkeypatch, _Hung, False)
    assert result.campaigns_run == 1 and len(_Recorded.started) == 1
    assert _Hung.timeouts[0] == artifacts.COMPANION_WAIT_S and _Hung.killed == 1
    assert (f"  the second compile process did not finish in {artifacts.COMPANION_WAIT_S} s"
            " and was stopped; compiling here") in notes


def test_the_compile_process_imports_the_reqtool_this_process_runs(tmp_path: Path) -> None:
    """From a folder holding another ``reqtool`` (a checkout beside an installed one),
    the compile process still imports this one: numba's cache is keyed by the source's
    path, so code compiled from the other would be compiled for nobody."""
    shadow = tmp_path / "reqtool"
    shadow.mkdir()
    (shadow / "__init__.py").write_text("raise SystemExit('the shadow reqtool')\n")
    missing = tmp_path / "no-such.yaml"  # compile_kernels fails at once, naming its file
    done = subprocess.run([sys.executable, "-P", "-c", artifacts._COMPILE_CAMPAIGN,
                           str(missing), str(artifacts._REQTOOL_PARENT)], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300)
    assert "shadow" not in done.stderr
    assert done.returncode != 0 and "no-such.yaml" in done.stderr
    ours = str(Path(artifacts.__file__).resolve().parents[1] / "campaign" / "runner.py")
    assert ours in done.stderr  # the traceback runs through this reqtool's compile_kernels


_SIGNATURES = """
import json, sys
from reqtool.physics import closed_loop_batch, flight_loads, superposition
if sys.argv[1] == "analysis":
    from reqtool.analyze import run_analysis
    run_analysis(sys.argv[2])
else:
    from reqtool.campaign import compile_ahead
    from reqtool.campaign.runner import campaign_plan
    compile_ahead.analysis_kernels(campaign_plan(sys.argv[2]).model)
kernels = {"ring_matrices_of": closed_loop_batch.ring_matrices_of,
           "superpose": superposition.superpose, "pair_loads": flight_loads.pair_loads,
           "trace_loads": flight_loads.trace_loads}
print(json.dumps({name: sorted(map(str, k.signatures)) for name, k in kernels.items()}))
"""


def test_the_second_process_compiles_what_the_analysis_calls_as_it_calls_it() -> None:
    """numba caches a kernel per signature: what the second process compiles for the
    bundled file (its campaign plan, which sweeps the window's closed-loop matrices, and
    ``compile_ahead.analysis_kernels``) is what a real analysis of it calls (each kernel
    called, with the same argument types), so the analysis loads it instead of compiling it
    again."""
    import json

    found = {}
    for which in ("analysis", "ahead"):
        done = subprocess.run([sys.executable, "-c", _SIGNATURES, which,
                               str(ROOT / "analyses" / "vls1.yaml")], capture_output=True,
                              text=True, check=True, cwd=ROOT, timeout=600)
        found[which] = json.loads(done.stdout.strip().splitlines()[-1])
    for name, signatures in found["analysis"].items():
        assert signatures, f"the analysis no longer calls {name}: update compile_ahead"
        assert set(signatures) <= set(found["ahead"][name]), (name, found)


class _Index:
    """A stand-in for numba's cache index of one kernel: empty until ``after`` reads."""

    def __init__(self, after: int) -> None:
        self.reads, self.after = 0, after

    def _load_index(self) -> dict[str, str]:
        self.reads += 1
        return {"signature": "entry"} if self.reads > self.after else {}


def _dispatcher(index: _Index) -> Any:
    from types import SimpleNamespace

    return SimpleNamespace(_cache=SimpleNamespace(_cache_file=index))


def test_waiting_for_the_flight_kernel_ends_when_it_is_cached_or_at_the_bound() -> None:
    import time

    from reqtool.physics import loop_integrator
    from reqtool.physics.jit_cache import dispatcher_cached, wait_until_cached

    # numba's own index of the flight kernel is read (compiled or not, in this cache)
    assert wait_until_cached(loop_integrator.fly, 0.0) == dispatcher_cached(
        loop_integrator.fly)
    index = _Index(after=3)
    assert wait_until_cached(_dispatcher(index), 30.0, poll_s=0.01) and index.reads == 4
    begin = time.monotonic()
    assert not wait_until_cached(_dispatcher(_Index(after=10**9)), 0.3, poll_s=0.01)
    assert 0.3 <= time.monotonic() - begin < 5.0
    broken: Any = object()  # numba's internals moved: "not cached", no exception
    assert not wait_until_cached(broken, 0.05, poll_s=0.01)
