"""What ``reqtool verify``'s second process compiles while the first analyzes (issue 21).

After an install or an upgrade numba compiles every kernel on first use. ``verify`` analyzes
a file (the window's closed-loop matrices, its flight kernel ``loop_integrator.fly``, then the
superposition and the nozzle loads) and then runs its campaign (the screen's eigenvalues, the
superposition pairs, the saturated flights). Its second process
(``runner.compile_kernels(path, beside_analysis=True)``) plans the campaign, which compiles
the window's closed-loop matrices as the analysis does, side by side with it; then it takes,
in this order:

1. ``analysis_kernels``: the kernels the analysis needs after its flight kernel, called as
   the analysis calls them (the same argument types: numba caches per signature), on inputs
   that need no flight; by the time the analysis reaches them they are in numba's cache;
2. the campaign's stability screen;
3. then it waits (at most ``FLIGHT_KERNEL_WAIT_S``, and only while ``verify`` runs) until
   the analysis has put the flight kernel, which the superposition pairs call, into the
   cache, instead of compiling it a second time beside the first process;
4. the pairs and the saturated flights.

A test holds step 1 to the analysis: the signatures it compiles are those a real analysis
of the file compiles.
"""

from __future__ import annotations

import numpy as np

from reqtool.analyze.flight import FlightModel
from reqtool.physics import flight_loads as fl
from reqtool.physics import loop_integrator as li
from reqtool.physics import pitch_loop as pl
from reqtool.physics import superposition as sp
from reqtool.physics.jit_cache import wait_until_cached

# At most this long the second process waits for the first to compile the flight kernel
# (10-25 s after an install); then it compiles it itself.
FLIGHT_KERNEL_WAIT_S = 180.0


def analysis_kernels(model: FlightModel) -> None:
    """Compile (or load) the kernels an analysis of ``model`` calls after its flight kernel,
    by calling them as it does: the superposition of the pair (``six_steps.superposed``) and
    the nozzle loads (``analyze.flight_loads``), on a zero trace of two steps (nothing is
    flown)."""
    trace = np.zeros((2, 2, li.N_TRACE))
    sp.superpose(trace, 1, model.dt, model.beta_max, 1.0, np.empty(sp.N_SUPERPOSED))
    if model.load.size == 0:
        return
    ideal = model.actuator == pl.ACTUATOR_IDEAL
    out = np.empty(fl.N_LOADS)
    fl.pair_loads(trace, 1, model.dt, 1.0, ideal, model.load, np.empty(fl.PAIR_SCRATCH * 2),
                  out)
    fl.trace_loads(np.zeros(2), np.zeros(2), 1, model.dt, ideal, model.load,
                   np.empty(fl.TRACE_SCRATCH * 2), out)


def wait_for_flight_kernel() -> bool:
    """Until the flight kernel is in numba's cache (at most ``FLIGHT_KERNEL_WAIT_S``, and
    while the parent process, which compiles it, runs)."""
    return wait_until_cached(li.fly, FLIGHT_KERNEL_WAIT_S)


__all__ = ["FLIGHT_KERNEL_WAIT_S", "analysis_kernels", "wait_for_flight_kernel"]
