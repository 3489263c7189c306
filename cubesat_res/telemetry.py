"""Telemetry files for ``cubesat-res monitor``: a CSV track or the MCAP of a ``simulate`` run -> SI arrays.

Input parsing, like :mod:`cubesat_res.config`: the file's units (km, °/s, degrees, ISO 8601 UTC) are
converted here and only here. Bad rows are not fatal: each one is recorded with its line number (CSV;
the header is line 1) or message number (MCAP ``/state``, counted from 1) and the reason, and the rest
is used. :class:`~cubesat_res.errors.ScenarioError` is raised only when nothing usable is left (or the
file cannot be read at all).

CSV columns (header required, any order, extra columns ignored):

- ``time`` (ISO 8601, UTC; a ``Z`` or ``+00:00`` suffix or none) **or** ``t_s`` [s];
- ``altitude_km`` [km]; ``omega_x_deg_s`` [°/s] — the longitudinal rate relative to the trajectory frame;
- optional ``omega_y_deg_s``, ``omega_z_deg_s`` [°/s], ``alpha_deg`` and ``phi_deg`` [deg] for the
  precession type (Barinova et al. 2021, eq. (6)).

A row is bad when a required value is missing or not a finite number, when its time is not later
than the previous good row's, or when its altitude lies outside the atmosphere model's range.
"""

from __future__ import annotations

import csv
import datetime as _dt
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cubesat_res.errors import ScenarioError
from cubesat_res.units import deg_to_rad

_OPTIONAL = ("omega_y_deg_s", "omega_z_deg_s", "alpha_deg", "phi_deg")


@dataclass(frozen=True)
class BadRow:
    """A rejected telemetry row: ``line`` (CSV line, header = 1; or MCAP message number) and why."""

    line: int
    reason: str


@dataclass(frozen=True)
class Telemetry:
    """A validated telemetry track, SI units, strictly increasing time.

    Attributes
    ----------
    path : str
    t_s : numpy.ndarray
        Time [s] since the first good sample (``epoch``) or as given in ``t_s``.
    epoch : datetime.datetime or None
        UTC time of t_s = 0 when the file gives ``time``; None for ``t_s`` files and MCAP.
    altitude_m : numpy.ndarray
        Altitude above the mean Earth radius [m].
    omega_rel_rad_s : numpy.ndarray, shape (n, 3)
        Body rates relative to the trajectory frame, body axes [rad/s]; y, z NaN where not given.
    alpha_rad, phi_rad : numpy.ndarray
        Angle of attack and proper-rotation angle [rad]; NaN where not given.
    precession : tuple of (str or None)
        Precession type recorded in the file (MCAP ``/state``), else None per sample.
    bad_rows : tuple of BadRow
    """

    path: str
    t_s: np.ndarray
    epoch: _dt.datetime | None
    altitude_m: np.ndarray
    omega_rel_rad_s: np.ndarray
    alpha_rad: np.ndarray
    phi_rad: np.ndarray
    precession: tuple
    bad_rows: tuple[BadRow, ...]

    def time_iso(self, t_s: float) -> str | None:
        """ISO 8601 UTC of a track time, when the file gave absolute times."""
        if self.epoch is None:
            return None
        return (self.epoch + _dt.timedelta(seconds=float(t_s))).isoformat().replace("+00:00", "Z")

    def head(self, n: int) -> "Telemetry":
        """The first ``n`` good samples (what an operator had at that time)."""
        return Telemetry(
            self.path,
            self.t_s[:n],
            self.epoch,
            self.altitude_m[:n],
            self.omega_rel_rad_s[:n],
            self.alpha_rad[:n],
            self.phi_rad[:n],
            self.precession[:n],
            self.bad_rows,
        )


def _parse_time(text: str) -> _dt.datetime:
    t = _dt.datetime.fromisoformat(text.strip().replace("Z", "+00:00"))
    if t.tzinfo is None:
        return t.replace(tzinfo=_dt.timezone.utc)
    if t.utcoffset() != _dt.timedelta(0):
        raise ValueError("not UTC")
    return t


def _number(row: dict, key: str) -> float:
    text = (row.get(key) or "").strip()
    if not text:
        raise ValueError(f"{key}: missing")
    try:
        v = float(text)
    except ValueError:
        raise ValueError(f"{key}: not a number ({text!r})") from None
    if not math.isfinite(v):
        raise ValueError(f"{key}: not finite ({text!r})")
    return v


def _optional(row: dict, key: str) -> float:
    text = (row.get(key) or "").strip()
    return _number(row, key) if text else math.nan


class _Collector:
    """Accumulates good samples in file units and records bad ones."""

    def __init__(self, path: Path, altitude_range_m: tuple[float, float]):
        self.path = path
        self.lo_m, self.hi_m = altitude_range_m
        self.rows: list[tuple] = []
        self.bad: list[BadRow] = []

    def add(
        self,
        line: int,
        t_s: float,
        altitude_km: float,
        omega_deg_s: tuple,
        alpha_deg: float,
        phi_deg: float,
        precession,
    ) -> None:
        if self.rows and t_s <= self.rows[-1][0]:
            self.bad.append(BadRow(line, f"time does not increase ({t_s:g} s after {self.rows[-1][0]:g} s)"))
            return
        if not self.lo_m <= altitude_km * 1e3 <= self.hi_m:
            self.bad.append(
                BadRow(
                    line,
                    f"altitude_km {altitude_km:g} outside the atmosphere model's range "
                    f"{self.lo_m / 1e3:g}..{self.hi_m / 1e3:g} km",
                )
            )
            return
        self.rows.append((t_s, altitude_km, *omega_deg_s, alpha_deg, phi_deg, precession))

    def result(self, epoch) -> Telemetry:
        if not self.rows:
            first = f" (line {self.bad[0].line}: {self.bad[0].reason})" if self.bad else ""
            raise ScenarioError(f"{self.path}: no usable telemetry rows{first}")
        a = np.array([r[:7] for r in self.rows], dtype=float)
        return Telemetry(
            str(self.path),
            a[:, 0],
            epoch,
            a[:, 1] * 1e3,
            deg_to_rad(a[:, 2:5]),
            deg_to_rad(a[:, 5]),
            deg_to_rad(a[:, 6]),
            tuple(r[7] for r in self.rows),
            tuple(self.bad),
        )


def _read_csv(path: Path, altitude_range_m) -> Telemetry:
    try:
        fh = path.open(newline="", encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError(f"{path}: telemetry file not found") from None
    except OSError as exc:
        raise ScenarioError(f"{path}: {exc.strerror or exc}") from None
    with fh:
        reader = csv.DictReader(fh)
        try:
            header = [h.strip() for h in (reader.fieldnames or [])]
        except UnicodeDecodeError:
            raise ScenarioError(f"{path}: not a UTF-8 text file") from None
        reader.fieldnames = header
        time_key = "time" if "time" in header else ("t_s" if "t_s" in header else None)
        missing = [k for k in ("altitude_km", "omega_x_deg_s") if k not in header]
        if time_key is None or missing:
            need = ([] if time_key else ["time or t_s"]) + missing
            raise ScenarioError(
                f"{path}: header: needs the columns {', '.join(need)} (got {', '.join(header) or 'none'})"
            )
        col = _Collector(path, altitude_range_m)
        epoch = None
        try:
            for row in reader:
                line = reader.line_num
                try:
                    if time_key == "time":
                        text = (row.get("time") or "").strip()
                        try:
                            stamp = _parse_time(text)
                        except (ValueError, TypeError):
                            raise ValueError(f"time: not an ISO 8601 UTC time ({text!r})") from None
                        epoch = epoch or stamp
                        t = (stamp - epoch).total_seconds()
                    else:
                        t = _number(row, "t_s")
                    h_km = _number(row, "altitude_km")
                    w = (
                        _number(row, "omega_x_deg_s"),
                        _optional(row, "omega_y_deg_s"),
                        _optional(row, "omega_z_deg_s"),
                    )
                    alpha, phi = _optional(row, "alpha_deg"), _optional(row, "phi_deg")
                except ValueError as exc:
                    col.bad.append(BadRow(line, str(exc)))
                    continue
                col.add(line, t, h_km, w, alpha, phi, None)
        except UnicodeDecodeError:
            raise ScenarioError(f"{path}: not a UTF-8 text file") from None
        except csv.Error as exc:
            raise ScenarioError(f"{path}: line {reader.line_num}: {exc}") from None
    return col.result(epoch)


def _read_mcap(path: Path, altitude_range_m) -> Telemetry:
    """The ``/state`` topic of a ``simulate`` MCAP (JSON messages), read by topic and field names only."""
    from mcap.reader import make_reader

    col = _Collector(path, altitude_range_m)
    try:
        with path.open("rb") as fh:
            for n, (_, _, message) in enumerate(make_reader(fh).iter_messages(topics=["/state"]), start=1):
                try:
                    body = json.loads(message.data)
                    rel = body["omega_rel_deg_s"]
                    vals = [
                        float(body["t_s"]),
                        float(body["altitude_km"]),
                        float(rel["x"]),
                        float(rel["y"]),
                        float(rel["z"]),
                        float(body.get("alpha_deg", math.nan)),
                        float(body.get("phi_deg", math.nan)),
                    ]
                    if not all(math.isfinite(v) for v in vals[:3]):
                        raise ValueError("non-finite t_s, altitude_km or omega_rel_deg_s.x")
                except (ValueError, KeyError, TypeError) as exc:
                    col.bad.append(BadRow(n, f"/state message: {exc}"))
                    continue
                prec = body.get("precession")
                col.add(
                    n,
                    vals[0],
                    vals[1],
                    tuple(vals[2:5]),
                    vals[5],
                    vals[6],
                    prec if prec in ("direct", "reverse") else None,
                )
    except FileNotFoundError:
        raise ScenarioError(f"{path}: telemetry file not found") from None
    except ScenarioError:
        raise
    except Exception as exc:  # the mcap library raises its own types for a damaged file
        raise ScenarioError(f"{path}: not a readable MCAP file ({type(exc).__name__}: {exc})") from None
    if not col.rows and not col.bad:
        raise ScenarioError(f"{path}: no /state messages (an MCAP written by `cubesat-res simulate` is expected)")
    return col.result(None)


def mcap_scenario(path: str | Path):
    """The scenario attached to a ``simulate`` MCAP (written by :mod:`cubesat_res.outputs.mcap.provenance`), or ``None``.

    Raises
    ------
    cubesat_res.errors.ScenarioError
        The file cannot be read as MCAP, or its attachment does not validate.
    """
    import yaml
    from mcap.reader import make_reader

    from cubesat_res.config.loader import validate_scenario
    from cubesat_res.provenance import SCENARIO_MEDIA_TYPE, SCENARIO_SUFFIX

    path = Path(path)
    try:
        with path.open("rb") as fh:
            found = [
                a
                for a in make_reader(fh).iter_attachments()
                if a.media_type == SCENARIO_MEDIA_TYPE and a.name.endswith(SCENARIO_SUFFIX)
            ]
    except FileNotFoundError:
        raise ScenarioError(f"{path}: telemetry file not found") from None
    except Exception as exc:  # the mcap library raises its own types for a damaged file
        raise ScenarioError(f"{path}: not a readable MCAP file ({type(exc).__name__}: {exc})") from None
    if not found:
        return None
    try:
        data = yaml.safe_load(found[0].data.decode("utf-8"))
    except (UnicodeDecodeError, yaml.YAMLError) as exc:
        raise ScenarioError(f"{path}: attachment {found[0].name}: not YAML ({exc})") from None
    return validate_scenario(data, f"{path}:{found[0].name}")


def read_telemetry(path: str | Path, altitude_range_m: tuple[float, float]) -> Telemetry:
    """Read a telemetry CSV or a ``simulate`` MCAP (by suffix ``.mcap``).

    Parameters
    ----------
    path : str or Path
        The file.
    altitude_range_m : (float, float)
        Altitudes the atmosphere model covers [m]; samples outside are bad rows.

    Raises
    ------
    ScenarioError
        The file cannot be read, the CSV header lacks a required column, or no good row is left.
    """
    path = Path(path)
    if path.suffix.lower() == ".mcap":
        return _read_mcap(path, altitude_range_m)
    return _read_csv(path, altitude_range_m)
