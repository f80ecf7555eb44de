"""The largest fixed step at which classical RK4 stays stable on a linear mode.

RK4 multiplies a mode e^{λt} per step by R(z) = 1 + z + z²/2 + z³/6 + z⁴/24, z = λh; the
step is stable while |R(z)| ≤ 1. ``largest_stable_step`` walks the ray z = λh outwards to
where |R| first exceeds 1 (bisection to a relative 1e-6), so a step is rejected before
anything is integrated rather than discovered as a blow-up afterwards.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

ComplexArray = npt.NDArray[np.complex128]


def _stability_function(z: Any) -> Any:
    """RK4's R(z) = 1 + z + z²/2 + z³/6 + z⁴/24, for a complex number or an array of them."""
    return 1 + z + z * z / 2 + z**3 / 6 + z**4 / 24


def _growth(z: complex) -> float:
    return abs(complex(_stability_function(z)))


def rk4_growth(z: ComplexArray) -> npt.NDArray[np.float64]:
    """|R(z)| elementwise: what one RK4 step multiplies a mode by (z = λh)."""
    return np.asarray(np.abs(_stability_function(z)), dtype=np.float64)


def largest_stable_step(eigenvalue: complex) -> float:
    """Largest h with |R(λh')| ≤ 1 for every h' ≤ h (inf for λ = 0, 0 for Re λ > 0 far out).

    Scans h·|λ| in steps of 0.01 up to 3 (RK4's region lies inside |z| < 2.9), then bisects
    the first interval that leaves the region."""
    size = abs(eigenvalue)
    if size == 0.0:
        return math.inf
    direction = eigenvalue / size
    previous = 0.0
    for k in range(1, 301):
        radius = 0.01 * k
        if _growth(direction * radius) > 1.0 + 1e-12:
            low, high = previous, radius
            while high - low > 1e-6 * high:
                middle = 0.5 * (low + high)
                if _growth(direction * middle) > 1.0 + 1e-12:
                    high = middle
                else:
                    low = middle
            return low / size
        previous = radius
    return previous / size
