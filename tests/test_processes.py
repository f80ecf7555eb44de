"""``tests.processes.run_tool``: a tool that hangs fails its test in bounded time, and the
tools it started go with it (``subprocess.run``'s timeout waits for them)."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from tests.processes import run_tool


def test_output_and_status_as_subprocess_run() -> None:
    done = run_tool(["sh", "-c", "echo out; echo err >&2; exit 3"], timeout=30)
    assert (done.returncode, done.stdout, done.stderr) == (3, "out\n", "err\n")


def test_check_raises_on_failure() -> None:
    with pytest.raises(Exception, match="non-zero exit status 3"):
        run_tool(["sh", "-c", "exit 3"], timeout=30, check=True)


def test_a_hung_tool_and_its_children_are_killed_and_the_test_fails(tmp_path: Path) -> None:
    """The child starts a grandchild that holds the output open and records its pid:
    ``subprocess.run(capture_output=True, timeout=1)`` would wait for it (60 s)."""
    pid_file = tmp_path / "grandchild"
    begin = time.monotonic()
    with pytest.raises(pytest.fail.Exception, match="did not finish within 1 s"):
        run_tool(["sh", "-c", f"sleep 60 & echo $! > {pid_file}; echo started; wait"],
                 timeout=1)
    assert time.monotonic() - begin < 20
    grandchild = int(pid_file.read_text())
    for _ in range(100):  # killed: gone, or a zombie until its parent (init) reaps it
        try:
            state = Path(f"/proc/{grandchild}/stat").read_text().split(")")[-1].split()[0]
        except FileNotFoundError:
            break
        if state == "Z":
            break
        time.sleep(0.05)
    else:
        os.kill(grandchild, 9)
        pytest.fail("the tool's child outlived the timeout")
