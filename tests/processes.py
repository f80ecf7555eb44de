"""Other people's tools (npm, node, LibreOffice, CMake, StrictDoc) run by the tests, bounded.

``subprocess.run(..., capture_output=True, timeout=T)`` can wait forever: on the timeout it
kills the child, then waits for the end of its output pipes, which a grandchild it started
(npm's node, LibreOffice's ``soffice.bin``) still holds open. ``run_tool`` starts the tool in
a session of its own with its output in files, and on the timeout kills the whole session:
a tool that hangs fails its test after ``timeout`` seconds, saying so, and never the suite.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import tempfile
from collections.abc import Sequence
from pathlib import Path

import pytest


def run_tool(args: Sequence[str | Path], *, timeout: float, cwd: Path | str | None = None,
             env: dict[str, str] | None = None, check: bool = False
             ) -> subprocess.CompletedProcess[str]:
    """``subprocess.run(args, capture_output=True, text=True, timeout=...)``, except that on
    the timeout the tool and everything it started are killed and the test fails, naming the
    tool and showing the end of what it printed."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        process = subprocess.Popen([str(a) for a in args], cwd=cwd, env=env,
                                   stdin=subprocess.DEVNULL, stdout=out, stderr=err,
                                   start_new_session=True)
        try:
            status = process.wait(timeout=timeout)
            timed_out = False
        except subprocess.TimeoutExpired:
            timed_out = True
        # the tool's session: whatever it left running (none when it ended well)
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(process.pid, signal.SIGKILL)
        if timed_out:
            status = process.wait()
        out.seek(0)
        err.seek(0)
        stdout = out.read().decode("utf-8", errors="replace")
        stderr = err.read().decode("utf-8", errors="replace")
    if timed_out:
        pytest.fail(f"`{' '.join(str(a) for a in args)}` did not finish within {timeout:g} s "
                    f"and was killed; it printed: {(stdout + stderr)[-2000:]}")
    done = subprocess.CompletedProcess([str(a) for a in args], status, stdout, stderr)
    if check:
        done.check_returncode()
    return done


__all__ = ["run_tool"]
