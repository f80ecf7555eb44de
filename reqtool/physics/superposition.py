"""Any wind factor from two flights: the superposition of the linear pitch loop.

Without saturation and with no rate limit acting, the loop (Eqs. 14-15, Fig. 2, linear
actuator, delay) is affine in the wind factor, and so is its RK4 solution, so for any factor f

    β(t; f) = β_0(t) + f·(β_1(t) - β_0(t))     (and likewise θ - θ_ref and dβ/dt)

exactly, up to rounding, from the flights at factor 0 and 1 (``loop_integrator.fly`` with a
compact trace). The six steps and the campaign both read their critical factor and ω_SR from
``superpose``, so they mean the same thing:

* critical wind factor f*: the smallest f at which the nozzle angle flown without saturation
  reaches β_max somewhere, min over t of (±β_max - β_0)/(β_1 - β_0) on the side β moves to;
* ω_SR: max |dβ/dt| (backward differences over steps) of the nozzle angle at f*;
* at a given factor f_s: max |β| (the demand), max |dβ/dt|, max |θ - θ_ref|;
* max |θ - θ_ref| of the flight at factor 0 itself: above the loss-of-control limit, control
  is lost without wind (an unstable loop), and no wind factor means anything;
* whether a rate limit R would act anywhere for f in [0, F]: the actuator rate
  r_0(t) + f·(r_1(t) - r_0(t)) is affine in f, so its max over t of |·| is convex in f and
  its largest value on [0, F] is at an end, max(A(0), A(F)) (checked at step boundaries).
"""

from __future__ import annotations

import math

from numba import njit

from reqtool.physics.loop_integrator import TRACE_BETA, TRACE_ERROR, TRACE_RATE
from reqtool.physics.pitch_loop import FloatArray

# Columns of ``superpose``'s result.
(P_CRITICAL, P_CRITICAL_RATE, P_CRITICAL_ACTUATOR_RATE, P_DEMAND, P_RATE, P_ERROR,
 P_ACTUATOR_RATE, P_NO_WIND_ERROR) = range(8)
N_SUPERPOSED = 8


@njit(cache=True, error_model="numpy")
def superpose(trace: FloatArray, last: int, dt: float, beta_max: float, factor: float,
              out: FloatArray) -> None:
    """From ``trace`` ((≥ last + 1, 2, N_TRACE): the flights at factor 0 and 1, unsaturated,
    without rate limit) write into ``out`` (N_SUPERPOSED): the critical factor f* (``inf``
    if β never moves towards β_max, 0 if β_0 already reaches it), max |dβ/dt| at f* (NaN
    without f*), max |actuator rate| for f in [0, f*], and at ``factor`` the max |β|, max
    |dβ/dt|, max |θ - θ_ref| and max |actuator rate| for f in [0, factor], and max
    |θ - θ_ref| at factor 0 (no wind; non-finite values of a blown-up step skipped)."""
    critical = math.inf
    for k in range(last + 1):
        b0 = trace[k, 0, TRACE_BETA]
        bw = trace[k, 1, TRACE_BETA] - b0
        if abs(b0) >= beta_max:
            critical = 0.0
            break
        if bw > 0.0:
            f = (beta_max - b0) / bw
        elif bw < 0.0:
            f = (-beta_max - b0) / bw
        else:
            continue
        if f < critical:
            critical = f
    has_critical = math.isfinite(critical)
    demand = 0.0
    error_max = 0.0
    error_0 = 0.0
    rate_fs = 0.0
    rate_critical = 0.0 if has_critical else math.nan
    act_0 = 0.0
    act_fs = 0.0
    act_critical = 0.0
    for k in range(last + 1):
        b0 = trace[k, 0, TRACE_BETA]
        bw = trace[k, 1, TRACE_BETA] - b0
        beta = b0 + factor * bw
        demand = max(demand, abs(beta))
        e0 = trace[k, 0, TRACE_ERROR]
        if math.isfinite(e0) and abs(e0) > error_0:
            error_0 = abs(e0)
        error_max = max(error_max, abs(e0 + factor * (trace[k, 1, TRACE_ERROR] - e0)))
        r0 = trace[k, 0, TRACE_RATE]
        rw = trace[k, 1, TRACE_RATE] - r0
        act_0 = max(act_0, abs(r0))
        act_fs = max(act_fs, abs(r0 + factor * rw))
        if has_critical:
            act_critical = max(act_critical, abs(r0 + critical * rw))
        if k > 0:
            p0 = trace[k - 1, 0, TRACE_BETA]
            pw = trace[k - 1, 1, TRACE_BETA] - p0
            rate_fs = max(rate_fs, abs(beta - (p0 + factor * pw)) / dt)
            if has_critical:
                rate_critical = max(rate_critical,
                                    abs((b0 + critical * bw) - (p0 + critical * pw)) / dt)
    out[P_CRITICAL] = critical
    out[P_CRITICAL_RATE] = rate_critical
    out[P_CRITICAL_ACTUATOR_RATE] = max(act_0, act_critical) if has_critical else math.inf
    out[P_DEMAND] = demand
    out[P_RATE] = rate_fs
    out[P_ERROR] = error_max
    out[P_ACTUATOR_RATE] = max(act_0, act_fs)
    out[P_NO_WIND_ERROR] = error_0
