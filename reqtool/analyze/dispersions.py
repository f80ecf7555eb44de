"""Dispersions as numbers: checked spreads in SI, the correlation factor, the wind profiles.

``check_dispersions`` turns every defect of the ``dispersions:`` section into one positioned
``SourceError`` (called when an analysis file is loaded); ``dispersion_plan`` gives the
``Parameter`` list and correlation factor the campaign samples, and ``profile_candidates``
the wind profiles it draws from. The counter-based sampling itself is the campaign stage's
(``reqtool/campaign/sampling.py``).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from reqtool.analyze.dispersion_spec import Dispersion, name_path
from reqtool.analyze.spec import AnalysisSpec, GainRow, VehicleRow, dotted
from reqtool.analyze.wind_spec import WindProfileSpec
from reqtool.load.diagnostics import SourceError
from reqtool.load.quantities import (
    ACCELERATION,
    ACCELERATION_PER_ANGLE,
    ANGLE,
    ANGLE_PER_LENGTH,
    ANGULAR_RATE,
    ATTITUDE_GAIN,
    DURATION,
    FREQUENCY,
    GAIN,
    PER_SECOND,
    PER_SECOND_SQUARED,
    SPEED,
    QuantityError,
    QuantityKind,
    parse_quantity,
)
from reqtool.load.quantity_field import QuantityField
from reqtool.load.yaml_reader import LoadedYaml
from reqtool.physics import pitch_loop as pl

FloatArray = npt.NDArray[np.float64]

# What each dispersible input is: its unit kinds (None: dimensionless) and, for table
# inputs, the kernel grid column it scales.
KINDS: dict[str, tuple[tuple[QuantityKind, ...] | None, int | None]] = {
    "vehicle.u": ((SPEED,), pl.U),
    "vehicle.Z_alpha": ((ACCELERATION_PER_ANGLE, ACCELERATION), pl.Z_ALPHA),
    "vehicle.Z_beta": ((ACCELERATION_PER_ANGLE, ACCELERATION), pl.Z_BETA),
    "vehicle.mu_alpha": ((PER_SECOND_SQUARED,), pl.MU_ALPHA),
    "vehicle.mu_beta": ((PER_SECOND_SQUARED,), pl.MU_BETA),
    "vehicle.mu_q": ((PER_SECOND,), pl.MU_Q),
    "controller.K_p": ((ATTITUDE_GAIN,), pl.K_P),
    "controller.K_i": ((PER_SECOND,), pl.K_I),
    "controller.K_d": ((DURATION,), pl.K_D),
    "actuator.beta_max": ((ANGLE,), None),
    "actuator.bandwidth": ((FREQUENCY,), None),
    "actuator.damping": (None, None),
    "actuator.delay": ((DURATION,), None),
    "actuator.rate_limit": ((ANGULAR_RATE,), None),
    "wind.factor": (None, None),
    "bending[].frequency": ((FREQUENCY,), None),
    "bending[].damping": (None, None),
    "bending[].nozzle_gain": ((ACCELERATION_PER_ANGLE,), None),
    "bending[].attitude_slope": ((ANGLE_PER_LENGTH,), None),
    "bending[].rate_slope": ((ANGLE_PER_LENGTH,), None),
    "controller.filters[].lowpass.frequency": ((FREQUENCY,), None),
    "controller.filters[].lowpass.damping": (None, None),
    "controller.filters[].notch.frequency": ((FREQUENCY,), None),
    "controller.filters[].notch.width": ((FREQUENCY,), None),
    "controller.filters[].notch.depth": ((GAIN,), None),
}

# The physical range of each bounded input (canonical unit): (low, low included, high,
# high included). A draw outside it is redrawn (the truncated distribution), counted and
# stated; a notch's width must also stay below that run's notch frequency. A table input
# (vehicle coefficient, gain) with a relative spread is flown as the file's table times a
# factor 1 + δ, which must stay > 0 (``FACTOR_BOUNDS``): a factor at or below zero would
# flip or remove the coefficient (an aerodynamically stable vehicle, a gain of the other
# sign), which no ±x % uncertainty means. With an absolute spread the table is flown plus
# δ: every row flown or judged must stay in the range the file's own schema gives that
# column (``table_domain``: u and μ_β > 0; Z_α, μ_q and the gains ≥ 0; Z_β and μ_α signed), a
# bound on δ from the column's least value over every row a run's loop is flown or judged
# at (the flights' grid and step 7's frozen rows: ``table_offset_bounds``).
BOUNDS: dict[str, tuple[float, bool, float, bool]] = {
    "actuator.beta_max": (0.0, False, math.inf, False),
    "actuator.bandwidth": (0.0, False, math.inf, False),
    "actuator.damping": (0.0, True, math.inf, False),
    "actuator.delay": (0.0, True, math.inf, False),
    "actuator.rate_limit": (0.0, False, math.inf, False),
    "wind.factor": (0.0, True, math.inf, False),
    "bending[].frequency": (0.0, False, math.inf, False),
    "bending[].damping": (0.0, False, 1.0, False),
    "controller.filters[].lowpass.frequency": (0.0, False, math.inf, False),
    "controller.filters[].lowpass.damping": (0.0, False, math.inf, False),
    "controller.filters[].notch.frequency": (0.0, False, math.inf, False),
    "controller.filters[].notch.width": (0.0, False, math.inf, False),
    "controller.filters[].notch.depth": (0.0, False, math.inf, False),
}
FACTOR_BOUNDS = (0.0, False, math.inf, False)  # a relative table input's factor 1 + δ
MAX_TRUNCATED_SHARE = 0.5  # a spread putting more draws than this outside is refused


def table_domain(name: str) -> tuple[float, bool] | None:
    """The lower end of a table input's physical range (``vehicle.*``, ``controller.K_*``)
    as the analysis file's schema states it for every row (``spec.VehicleRow``,
    ``spec.GainRow``: a ``QuantityField`` that is positive or nonnegative): (0, whether 0
    is included), or None for a signed column (Z_β, μ_α)."""
    section, field = name.split(".", 1)
    row = VehicleRow if section == "vehicle" else GainRow
    for item in row.model_fields[field].metadata:
        if isinstance(item, QuantityField) and item.minimum in ("positive", "nonnegative"):
            return 0.0, item.minimum == "nonnegative"
    return None


def table_offset_bounds(name: str, flown: FloatArray) -> tuple[float, bool, float, bool]:
    """The range of an absolute offset δ of a table input whose flown values (its grid
    column, canonical unit) are ``flown``: every row plus δ stays in ``table_domain``
    (δ > -min, or ≥ for a nonnegative column); unbounded for a signed column."""
    domain = table_domain(name)
    if domain is None or flown.size == 0:
        return -math.inf, True, math.inf, True
    low, included = domain
    return low - float(np.min(flown)), included, math.inf, False


def generic_name(name: str) -> str:
    """``bending[1].frequency`` -> ``bending[].frequency`` (the key of KINDS and BOUNDS)."""
    return re.sub(r"\[\d+\]", "[]", name)


@dataclass(frozen=True, slots=True)
class Parameter:
    """One dispersed input. ``spread`` is σ (normal) or h (uniform): a fraction when
    ``relative``, else in the input's canonical unit (deg, Hz, s, SI/rad for tables)."""

    name: str
    distribution: str  # "normal" or "uniform"
    relative: bool
    spread: float
    column: int | None  # kernel grid column for a table input
    nominal: float  # scalar inputs: the file's value (canonical unit); tables: nan
    unit: str = ""  # of the absolute spread and of the sampled values ("" dimensionless)
    bounds: tuple[float, bool, float, bool] = (-math.inf, True, math.inf, True)

    def inside(self, values: FloatArray) -> npt.NDArray[np.bool_]:
        """Whether each sampled value lies in the input's physical range."""
        low, low_in, high, high_in = self.bounds
        above = values >= low if low_in else values > low
        below = values <= high if high_in else values < high
        return np.asarray(above & below & np.isfinite(values), dtype=np.bool_)

    def range_text(self) -> str:
        """``> 0 Hz``, ``in (0, 1)``: the physical range as the output states it."""
        low, low_in, high, high_in = self.bounds
        unit = f" {self.unit}" if self.unit else ""
        if self.name.endswith(".notch.width"):
            return f"in (0, the notch's frequency){unit}"
        if self.column is not None and self.relative:
            return "factor 1 + δ > 0"
        if self.column is not None:  # an absolute offset of the table (table_offset_bounds)
            sign = "≥" if low_in else ">"
            return f"+ δ {sign} 0{unit} at every row flown or judged (δ {sign} {low:.6g}{unit})"
        if math.isinf(high):
            return f"{'≥' if low_in else '>'} {low:g}{unit}"
        return (f"in {'[' if low_in else '('}{low:g}, {high:g}{']' if high_in else ')'}"
                f"{unit}")

    def describe(self) -> str:
        what = "σ" if self.distribution == "normal" else "±"
        amount = (f"{100 * self.spread:g} %" if self.relative
                  else f"{self.spread:g}{' ' + self.unit if self.unit else ''}")
        return f"{self.name}: {self.distribution} {what} {amount}"


def _fail(loaded: LoadedYaml, path: tuple[str | int, ...], message: str) -> SourceError:
    where = dotted(("dispersions", *path))
    return SourceError(loaded.file, f"{where}: {message}",
                       loaded.position(("dispersions", *path))
                       or loaded.position(("dispersions",)))


def _nominal(spec: AnalysisSpec, name: str) -> float:
    path = name_path(name)
    if path[0] == "bending":
        assert isinstance(path[1], int)
        mode = (spec.bending or [])[path[1]]
        value = getattr(mode, str(path[2]))
        return float(value if isinstance(value, float) else value.value)
    if path[:2] == ("controller", "filters"):
        assert isinstance(path[2], int)
        item = getattr((spec.controller.filters or [])[path[2]], str(path[3]))
        value = getattr(item, str(path[4]))
        return float(value if isinstance(value, float) else value.value)
    act = spec.actuator
    values = {"actuator.beta_max": act.beta_max.value,
              "actuator.bandwidth": act.bandwidth.value if act.bandwidth else math.nan,
              "actuator.damping": act.damping if act.damping is not None else math.nan,
              "actuator.delay": act.delay.value if act.delay else 0.0,
              "actuator.rate_limit": act.rate_limit.value if act.rate_limit else math.nan,
              "wind.factor": spec.wind.factor}
    return values.get(name, math.nan)


def _check_target(spec: AnalysisSpec, loaded: LoadedYaml, name: str) -> None:
    """A dispersed mode or filter exists in the file and is flown."""
    where = name_path(name)
    if where[0] == "bending":
        count = len(spec.bending or [])
        if not isinstance(where[1], int) or where[1] >= count:
            raise _fail(loaded, where[:2], f"the file has {count} bending mode"
                        f"{'' if count == 1 else 's'}: this item disperses none; drop it or "
                        "add the mode under 'bending:'")
    elif where[:2] == ("controller", "filters"):
        filters = spec.controller.filters or []
        if not isinstance(where[2], int) or where[2] >= len(filters):
            raise _fail(loaded, where[:3], f"the file has {len(filters)} command filter"
                        f"{'' if len(filters) == 1 else 's'}: this item disperses none; drop "
                        "it or add the filter under 'controller.filters:'")
        if getattr(filters[where[2]], str(where[3])) is None:
            raise _fail(loaded, where[:4], f"controller.filters[{where[2]}] is no "
                        f"{where[3]}; disperse the parameters of its own kind")


def check_flex_dispersions(spec: AnalysisSpec, loaded: LoadedYaml, margins: bool,
                           advice: str) -> None:
    """A dispersed mode or filter must reach something: the flights fly them
    (``simulation.flexible_body: true``) or step 7's margins per run are computed
    (``margins``; step 7 always has the modes and filters). Called when a campaign is
    planned (or a case re-run), which knows whether margins are computed; ``advice`` is how
    that caller gets them (``pass --margins``)."""
    if spec.simulation.flexible_body or margins or spec.dispersions is None:
        return
    for name, _ in spec.dispersions.items():
        if name.startswith(("bending[", "controller.filters[")):
            raise _fail(loaded, name_path(name), "the campaign flies the rigid loop "
                        "(simulation.flexible_body: false) and computes no step-7 margins: "
                        f"a dispersed mode or filter would change nothing; {advice} "
                        "(step 7 always has the modes and filters), set "
                        "simulation.flexible_body: true, or drop it")


def _parameter(spec: AnalysisSpec, loaded: LoadedYaml, name: str, item: Dispersion,
               grid: FloatArray) -> Parameter:
    _check_target(spec, loaded, name)
    key = "std" if item.distribution == "normal" else "half_width"
    path = (*name_path(name), key)
    label = "standard deviation" if key == "std" else "half width"
    kinds, column = KINDS[generic_name(name)]
    raw = item.spread
    if isinstance(raw, str) and (raw.endswith("%") or raw.endswith("percent")):
        try:
            number = float(raw.rstrip("%").removesuffix("percent").strip())
        except ValueError:
            raise _fail(loaded, path, f"'{raw}' is not a number followed by '%'") from None
        relative, value = True, number / 100.0
    elif isinstance(raw, str):
        if kinds is None:
            raise _fail(loaded, path, f"'{raw}': {name} is dimensionless; give a plain number "
                        "(absolute) or a percentage (relative)")
        try:
            value = parse_quantity(raw, kinds, minimum=None).value
        except QuantityError as exc:
            raise _fail(loaded, path, exc.message + "; or give a percentage (relative)"
                        ) from None
        relative = False
    else:
        if kinds is not None:
            raise _fail(loaded, path, f"{raw!r} has no unit; give it in {kinds[0].name} (e.g. "
                        f"'{raw} {kinds[0].canonical.replace('**', '^')}', absolute) or in % "
                        "(relative)")
        relative, value = False, float(raw)
    if not math.isfinite(value):
        raise _fail(loaded, path, f"the {label} must be finite")
    if value < 0:
        raise _fail(loaded, path, f"negative {label} ({raw}); give a spread >= 0")
    nominal = _nominal(spec, name)
    where = name_path(name)
    if name == "actuator.bandwidth" and spec.actuator.bandwidth is None:
        raise _fail(loaded, where, "the actuator has no bandwidth (an ideal "
                    "actuator); give actuator.bandwidth or drop this dispersion")
    if name == "actuator.rate_limit" and spec.actuator.rate_limit is None:
        raise _fail(loaded, where, "the actuator has no rate limit; give "
                    "actuator.rate_limit or drop this dispersion")
    if name == "actuator.damping" and spec.actuator.damping is None:
        raise _fail(loaded, where, "the actuator has no damping (only a "
                    "second_order actuator has); drop this dispersion")
    if relative and name == "actuator.delay" and nominal == 0.0:
        raise _fail(loaded, path, "actuator.delay is not given (zero): a relative spread of "
                    "zero is zero; give an absolute spread in s")
    bounds = BOUNDS.get(generic_name(name), (-math.inf, True, math.inf, True))
    if column is not None:
        bounds = FACTOR_BOUNDS if relative else table_offset_bounds(name, grid[:, column])
    if generic_name(name) == "controller.filters[].notch.width":
        frequency = _nominal(spec, name.removesuffix("width") + "frequency")
        bounds = (0.0, False, frequency, False)  # the nominal frequency, for the share
    parameter = Parameter(name, item.distribution, relative, value, column, nominal,
                          _unit(name, kinds, relative), bounds)
    # A table input's bound (a factor 1 + δ > 0, an offset above minus its least row) lies
    # below the spread's centre, so a symmetric spread puts at most half its draws outside:
    # those are redrawn and stated, never refused; only a scalar can pass the share.
    if math.isfinite(nominal):
        absolute = value * abs(nominal) if relative else value
        share = _share_outside(item.distribution, absolute, nominal, bounds)
        if share > MAX_TRUNCATED_SHARE:
            side = ("at or below zero" if bounds[0] == 0.0 and math.isinf(bounds[2])
                    else f"outside its physical range ({parameter.range_text()})")
            raise _fail(loaded, path, f"this spread puts {name} {side} in {100 * share:.3g} % "
                        f"of runs: most draws would be redrawn (at most "
                        f"{100 * MAX_TRUNCATED_SHARE:g} % may be), and the distribution flown "
                        "would not be the one written; use a smaller spread or a uniform "
                        "distribution inside the range")
    return parameter


# The unit a table input's absolute spread is held in (the kernel's SI/rad).
_TABLE_UNITS = {"vehicle.u": "m/s", "vehicle.Z_alpha": "m/s^2/rad",
                "vehicle.Z_beta": "m/s^2/rad", "vehicle.mu_alpha": "1/s^2",
                "vehicle.mu_beta": "1/s^2", "vehicle.mu_q": "1/s", "controller.K_p": "",
                "controller.K_i": "1/s", "controller.K_d": "s"}


def _unit(name: str, kinds: tuple[QuantityKind, ...] | None, relative: bool) -> str:
    """The unit of the sampled values (scalars) or of the table's absolute offset."""
    if name in _TABLE_UNITS:
        return "" if relative else _TABLE_UNITS[name]
    return kinds[0].canonical if kinds is not None else ""


def _share_outside(distribution: str, spread: float, nominal: float,
                   bounds: tuple[float, bool, float, bool]) -> float:
    """The fraction of first draws the spread (absolute, in the input's unit) puts outside
    the physical range (the share the truncation redraws)."""
    low, _, high, _ = bounds
    if spread <= 0:
        return 0.0 if low < nominal < high or (nominal == low and bounds[1]) else 1.0

    def below(x: float) -> float:  # P(value <= x)
        if math.isinf(x):
            return 0.0 if x < 0 else 1.0
        if distribution == "normal":
            return 0.5 * math.erfc((nominal - x) / (spread * math.sqrt(2.0)))
        return max(0.0, min(1.0, (x - (nominal - spread)) / (2.0 * spread)))

    return below(low) + 1.0 - below(high)


def dispersion_plan(spec: AnalysisSpec, loaded: LoadedYaml, grid: FloatArray,
                    ) -> tuple[list[Parameter], FloatArray]:
    """The dispersed inputs and the correlation factor L (identity without a matrix);
    ``grid`` holds every coefficient row a run's loop is flown or judged at
    (``stability.judged_rows``: the flights' grid and step 7's frozen rows), which bound an
    absolute offset of a table input (``table_offset_bounds``)."""
    dispersions = spec.dispersions
    if dispersions is None:
        raise SourceError(loaded.file, "no 'dispersions:' section: a campaign needs one, "
                          "e.g. 'dispersions: {vehicle: {mu_alpha: {std: 10 %}}}'",
                          loaded.position(()))
    parameters = [_parameter(spec, loaded, name, item, grid)
                  for name, item in dispersions.items()]
    if not parameters and not profile_candidates(spec, loaded):
        raise _fail(loaded, (), "nothing is dispersed; give at least one input, e.g. "
                    "'vehicle: {mu_alpha: {std: 10 %}}'")
    factor = np.eye(len(parameters))
    if dispersions.correlation is not None:
        factor = _correlation_factor(parameters, dispersions.correlation.names,
                                     dispersions.correlation.matrix, loaded)
    return parameters, factor


def _correlation_factor(parameters: list[Parameter], names: list[str],
                        matrix: list[list[float]], loaded: LoadedYaml) -> FloatArray:
    index = {p.name: i for i, p in enumerate(parameters)}
    for position, name in enumerate(names):
        if name == "wind.profile":
            raise _fail(loaded, ("correlation", "names", position), "the wind profile is "
                        "drawn independently of every other input; it cannot be correlated")
        if name not in index:
            known = ", ".join(index)
            raise _fail(loaded, ("correlation", "names", position),
                        f"'{name}' is not a dispersed input; dispersed: {known}")
        if names.index(name) != position:
            raise _fail(loaded, ("correlation", "names", position), f"'{name}' is listed twice")
    size = len(names)
    if len(matrix) != size or any(len(row) != size for row in matrix):
        raise _fail(loaded, ("correlation", "matrix"),
                    f"must be {size} × {size} (one row and column per name)")
    c = np.array(matrix, dtype=np.float64)
    for i in range(size):
        for j in range(size):
            where = ("correlation", "matrix", i, j)
            if not math.isfinite(c[i, j]) or abs(c[i, j]) > 1:
                raise _fail(loaded, where, f"{c[i, j]:g} is not a correlation in [-1, 1]")
            if i == j and c[i, j] != 1.0:
                raise _fail(loaded, where, "the diagonal must be 1")
            if c[i, j] != c[j, i]:
                raise _fail(loaded, where, f"not symmetric ({c[i, j]:g} vs [{j}][{i}] = "
                            f"{c[j, i]:g})")
    eigenvalues, vectors = np.linalg.eigh(c)
    if eigenvalues[0] < -1e-9:
        raise _fail(loaded, ("correlation", "matrix"), "not positive semi-definite (smallest "
                    f"eigenvalue {eigenvalues[0]:.3g}): these correlations cannot hold "
                    "together; weaken the largest ones")
    root = vectors * np.sqrt(np.clip(eigenvalues, 0.0, None))  # root @ root.T == c
    full = np.eye(len(parameters))
    chosen = [index[name] for name in names]
    full[np.ix_(chosen, chosen)] = root
    return np.asarray(full, dtype=np.float64)


def check_dispersions(spec: AnalysisSpec, loaded: LoadedYaml, grid: FloatArray) -> None:
    """Validate the ``dispersions:`` section (called by ``load_analysis`` with every row a
    run's loop is flown or judged at, ``stability.judged_rows``). A CSV profile's file is
    read, and checked, when a campaign is planned (``campaign.runner.campaign_plan``)."""
    profile_candidates(spec, loaded)
    dispersion_plan(spec, loaded, grid)


@dataclass(frozen=True, slots=True)
class ProfileCandidate:
    """One wind profile a campaign run may fly: the file's ``wind.profile`` or an entry of
    ``dispersions.wind.profiles``; ``probability`` is its weight over the weights' sum."""

    name: str  # "wind.profile" or "dispersions.wind.profiles[i]"
    path: tuple[str | int, ...]  # where it is in the analysis file
    spec: WindProfileSpec
    probability: float

    def describe(self) -> str:
        profile = self.spec
        if profile.synthetic is not None:
            what = f"synthetic, peak {profile.synthetic.peak}"
        elif profile.table is not None:
            axis = "altitude" if profile.table[0].h is not None else "time"
            what = f"table of {len(profile.table)} rows over {axis}"
        else:
            assert profile.csv is not None
            what = f"csv {profile.csv.file}"
        return f"{self.name} ({what})"


def profile_candidates(spec: AnalysisSpec, loaded: LoadedYaml) -> list[ProfileCandidate]:
    """The wind profiles a campaign draws from, in index order, with their probabilities;
    [] when the file gives no ``dispersions.wind.profiles`` (every run flies wind.profile)."""
    dispersions = spec.dispersions
    if dispersions is None:
        return []
    wind = dispersions.wind
    if wind.profiles is None:
        if wind.weights is not None:
            raise _fail(loaded, ("wind", "weights"), "weights without profiles: list the "
                        "alternative wind profiles under 'profiles', or drop 'weights'")
        if not wind.include_nominal:
            raise _fail(loaded, ("wind", "include_nominal"), "false without profiles would "
                        "leave no wind profile to fly; list alternative profiles under "
                        "'profiles', or drop 'include_nominal'")
        return []
    found: list[tuple[str, tuple[str | int, ...], WindProfileSpec]] = []
    if wind.include_nominal:
        found.append(("wind.profile", ("wind", "profile"), spec.wind.profile))
    for index, profile in enumerate(wind.profiles):
        path: tuple[str | int, ...] = ("dispersions", "wind", "profiles", index)
        found.append((dotted(path), path, profile))
    weights = [1.0] * len(found) if wind.weights is None else list(wind.weights)
    if len(weights) != len(found):
        names = (["wind.profile (the file's)"] if wind.include_nominal else []) + [
            f"profiles[{i}]" for i in range(len(wind.profiles))]
        raise _fail(loaded, ("wind", "weights"), f"{len(weights)} weights for {len(found)} "
                    f"candidate profiles; give one weight per candidate, in order: "
                    f"{', '.join(names)}")
    for index, weight in enumerate(weights):
        if not math.isfinite(weight):
            raise _fail(loaded, ("wind", "weights", index), f"{weight!r} is not a finite "
                        "number")
        if weight < 0:
            raise _fail(loaded, ("wind", "weights", index), f"negative weight ({weight:g}); "
                        "weights are relative frequencies, >= 0")
    total = math.fsum(weights)
    if not total > 0:
        raise _fail(loaded, ("wind", "weights"), "the weights sum to 0: no profile could be "
                    "drawn; give at least one a positive weight")
    return [ProfileCandidate(name, path, profile, weight / total)
            for (name, path, profile), weight in zip(found, weights, strict=True)]
