"""Wind profiles: v_z,wind in the pitch plane vs altitude (or flight time), unit factor.

Three sources: an inline table, a CSV file, or the built-in synthetic design shape of
launch-vehicle wind design (build-up from the ground to H_l, plateau, 1 - cos decay to zero
at H_f), each optionally with a discrete 1 - cos gust added. The multiplying factor of
Section 4.4 is applied by the simulator, not here. Wind enters Eq. 14-15 through α = (w - v_wind)/u.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from reqtool.analyze.wind_spec import Gust, SyntheticWind, WindCsv, WindProfileSpec
from reqtool.load.diagnostics import Position, SourceError
from reqtool.load.quantities import (
    DURATION,
    LENGTH,
    SPEED,
    QuantityError,
    QuantityKind,
    parse_quantity,
)

FloatArray = npt.NDArray[np.float64]
Locate = Callable[[str], Position | None]  # a csv: field's name -> its place in the file

BUILD_UP_EXPONENT = 0.9


@dataclass(frozen=True, slots=True)
class DiscreteGust:
    """v = (V_g/2)[1 - cos(π Δh/d)] on each ramp of length d, V_g on the plateau."""

    amplitude: float  # m/s, signed
    start: float  # m
    ramp: float  # m
    plateau: float  # m

    def speed(self, altitude: FloatArray) -> FloatArray:
        rise = np.clip((altitude - self.start) / self.ramp, 0.0, 1.0)
        fall = np.clip((altitude - self.start - self.ramp - self.plateau) / self.ramp, 0.0, 1.0)
        shape = 0.5 * (1.0 - np.cos(np.pi * rise)) - 0.5 * (1.0 - np.cos(np.pi * fall))
        return self.amplitude * shape


@dataclass(frozen=True, slots=True)
class WindProfile:
    """A wind profile at unit factor: tabulated (linear interpolation; outside the table the
    end values are held, and the analysis says so) or synthetic, plus an optional gust.
    ``axis`` says what the table's abscissa is."""

    axis: str  # "altitude" (m) or "time" (s)
    points: FloatArray | None = None  # abscissa of a tabulated profile
    speeds: FloatArray | None = None  # m/s
    synthetic: tuple[float, float, float, float] | None = None  # A, H_l, top, H_f (SI)
    gust: DiscreteGust | None = None

    def speed(self, altitude: FloatArray, time: FloatArray) -> FloatArray:
        """Wind speed (m/s) at the given altitudes (m) and times (s), factor 1."""
        if self.synthetic is not None:
            value = synthetic_speed(altitude, *self.synthetic)
        else:
            assert self.points is not None and self.speeds is not None
            abscissa = altitude if self.axis == "altitude" else time
            value = np.interp(abscissa, self.points, self.speeds)  # ends held outside
            if self.points.size == 1:
                value = np.full_like(abscissa, self.speeds[0])
        if self.gust is not None:
            value = value + self.gust.speed(altitude)
        return np.asarray(value, dtype=np.float64)


def synthetic_speed(altitude: FloatArray, peak: float, build_up: float, decay_start: float,
                    decay_end: float) -> FloatArray:
    """The design shape: A/(1-c)·[(h/H_l)^c - c·h/H_l] below H_l (c = 0.9, so 10·A·[...]),
    A up to the decay, (A/2)[1 - cos(π (h - H_f)/(H_f - top))] in the decay, zero above H_f
    and below ground."""
    h = np.asarray(altitude, dtype=np.float64)
    c = BUILD_UP_EXPONENT
    ratio = np.clip(h / build_up, 0.0, 1.0)
    value = peak / (1.0 - c) * (ratio**c - c * ratio)
    value = np.where(h >= build_up, peak, value)
    decay = 0.5 * peak * (1.0 - np.cos(np.pi * (h - decay_end) / (decay_end - decay_start)))
    value = np.where(h > decay_start, decay, value)
    value = np.where((h >= decay_end) | (h <= 0.0), 0.0, value)
    return np.asarray(value, dtype=np.float64)


def build_wind(spec: WindProfileSpec, gust: Gust | None, base_dir: Path, yaml_file: str,
               where: str = "wind.profile", locate: Locate | None = None,
               ) -> tuple[WindProfile, bytes | None]:
    """The profile of an analysis file and the raw bytes of its CSV (for the fingerprint).
    ``where`` names the profile's field in messages (an alternative profile of a campaign:
    ``dispersions.wind.profiles[i]``); ``locate`` gives the place of a field of its
    ``csv:`` mapping in the analysis file (by name: 'file', 'axis_unit', 'speed_unit')."""
    discrete = None
    if gust is not None:
        discrete = DiscreteGust(gust.amplitude.value, gust.altitude.value, gust.ramp.value,
                                gust.plateau.value)
    if spec.synthetic is not None:
        s: SyntheticWind = spec.synthetic
        return WindProfile("altitude", synthetic=(
            s.peak.value, s.build_up_altitude.value, s.decay_start.value, s.decay_end.value),
            gust=discrete), None
    if spec.table is not None:
        axis = "altitude" if spec.table[0].h is not None else "time"
        points = np.array([(row.h if axis == "altitude" else row.t).value  # type: ignore[union-attr]
                           for row in spec.table])
        speeds = np.array([row.speed.value for row in spec.table])
        return WindProfile(axis, points, speeds, gust=discrete), None
    assert spec.csv is not None
    points, speeds, raw = read_wind_csv(spec.csv, base_dir, yaml_file, f"{where}.csv", locate)
    return WindProfile(spec.csv.axis, points, speeds, gust=discrete), raw


def _unit_factor(unit: str, kind: QuantityKind, field: str, yaml_file: str, where: str,
                 locate: Locate | None) -> float:
    try:
        return parse_quantity(f"1 {unit}", (kind,), minimum=None).value
    except QuantityError as exc:
        raise SourceError(yaml_file, f"{where}.{field}: {exc.message}",
                          locate(field) if locate else None) from None


def read_wind_csv(spec: WindCsv, base_dir: Path, yaml_file: str,
                  where: str = "wind.profile.csv", locate: Locate | None = None,
                  ) -> tuple[FloatArray, FloatArray, bytes]:
    """Read a two-column wind CSV (header row, then numbers); SourceError on any defect.
    ``where`` is the ``csv:`` mapping's name in messages, ``locate`` its fields' places."""
    path = (base_dir / spec.file)
    shown = str(Path(yaml_file).parent / spec.file) if yaml_file else str(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise SourceError(yaml_file, f"{where}.file: cannot read '{shown}': "
                          f"{exc.strerror or exc}", locate("file") if locate else None) from None
    axis_kind = LENGTH if spec.axis == "altitude" else DURATION
    axis_factor = _unit_factor(spec.axis_unit, axis_kind, "axis_unit", yaml_file, where, locate)
    speed_factor = _unit_factor(spec.speed_unit, SPEED, "speed_unit", yaml_file, where, locate)
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise SourceError(shown, "not UTF-8 text; save the wind file as UTF-8 CSV") from None
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        raise SourceError(shown, "empty wind file; it needs a header row and data rows")
    header = [name.strip() for name in rows[0]]
    columns = []
    for field, name in (("axis_column", spec.axis_column), ("speed_column", spec.speed_column)):
        if name not in header:
            raise SourceError(
                shown, f"no column '{name}' ({where}.{field} in {yaml_file}); the "
                f"header has: {', '.join(header) or 'nothing'}", Position(1, 1))
        columns.append(header.index(name))
    points: list[float] = []
    speeds: list[float] = []
    for line, row in enumerate(rows[1:], start=2):
        if not row or all(not cell.strip() for cell in row):
            continue
        values = []
        for column in columns:
            cell = row[column].strip() if column < len(row) else ""
            try:
                value = float(cell)
            except ValueError:
                value = math.nan
            if not math.isfinite(value):
                raise SourceError(shown, f"column '{header[column]}': {cell!r} is not a finite "
                                  "number", Position(line, 1))
            values.append(value)
        axis_value = values[0] * axis_factor
        if points and not axis_value > points[-1]:
            raise SourceError(shown, f"column '{header[columns[0]]}': rows must be sorted by "
                              "strictly increasing value (duplicate or out of order)",
                              Position(line, 1))
        if spec.axis == "altitude" and axis_value < 0:
            raise SourceError(shown, f"column '{header[columns[0]]}': negative altitude",
                              Position(line, 1))
        points.append(axis_value)
        speeds.append(values[1] * speed_factor)
    if not points:
        raise SourceError(shown, "no data rows under the header", Position(1, 1))
    return np.array(points), np.array(speeds), raw
