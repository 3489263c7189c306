"""The full model's resonance map over altitude × spin (``cubesat-res atlas``, ``check --method atlas``).

Eq. (29) of Barinova et al. 2021 gives one line ω_x,kr(H) per resonant ratio; the full model gives
bands of spin with a width and a strength. A scenario (satellite, environment, inclination and an
initial-state template) becomes an :class:`AtlasPlan` (:func:`plan_atlas`): a grid of cells
(H, ω_x). Each cell replaces ``orbit.altitude_km`` and ``initial_state.rates_deg_s.x``, runs at
fixed altitude (``orbital_decay: false``) through the same validation,
:func:`~cubesat_res.analysis.simulate.build_setup`, compiled integrator and resonance detector as
``simulate`` (:func:`evaluate_cell`, run on the ensemble engine of ``montecarlo``) and is reduced
to a :class:`CellOutcome`. :func:`find_bands` turns the resonant cells into contiguous spin bands
per altitude with the ratio they lock to and that ratio's eq. (29) rate, side by side.
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from collections import Counter
from dataclasses import dataclass
from typing import Any, Iterable, Optional, Sequence

import numpy as np

from cubesat_res.analysis.results import compact_repr
from cubesat_res.errors import CubesatResError, ParameterError, ScenarioError, param
from cubesat_res.units import deg_to_rad

#: Defaults when neither the flags, the ``atlas`` section nor ``requirements`` give the grid: (lo, hi, step).
DEFAULT_ALTITUDE_KM = (200.0, 400.0, 10.0)
DEFAULT_SPIN_DEG_S = (0.1, 3.0, 0.01)
#: Steps used with a ``requirements`` range [km], [deg/s].
REQUIREMENTS_ALTITUDE_STEP_KM = 10.0
REQUIREMENTS_SPIN_STEP_DEG_S = 0.01

_ALT_PATH = "orbit.altitude_km"
_SPIN_PATH = "initial_state.rates_deg_s.x"


@dataclass(frozen=True)
class AtlasContext:
    """What every cell shares (sent to each worker once)."""

    base: dict  # the scenario as a mapping (file units), orbital_decay false, without atlas/monte_carlo/dispersions
    duration_s: float
    growth_rad: float


@dataclass(frozen=True)
class CellTask:
    """Cell ``index`` = i_alt · n_spin + i_spin at (altitude [km], spin [deg/s]) — file units, as written."""

    index: int
    altitude_km: float
    spin_deg_s: float


@dataclass(frozen=True)
class CellOutcome:
    """The reduced result of one cell (SI units, radians).

    ``alpha_growth_rad`` is α max minus the α max of the first attack-angle period;
    ``lambda_over_omega`` the measured λ/ω over the whole run (slope of the unwrapped φ over the
    attack-angle frequency); ``locked_ratio``/``locked_precession`` the resonance the detector
    flags that explains the cell ("" if none): of the flagged events, an excitable one (a ratio whose
    causes the design has — only those can drive a resonance) before a non-excitable one, and of
    those the one with the largest α growth; ``precession`` the type at t = 0 (P eq. (6));
    ``late_growth_rad`` the robust growth of :func:`late_growth` (late windows' α amplitude against the
    early ones'); ``resonant`` the rule of :func:`is_resonant`.
    """

    index: int
    altitude_m: float
    spin_rad_s: float
    valid: bool = True
    reason: str = ""
    alpha_max_rad: float = math.nan
    alpha_growth_rad: float = math.nan
    lambda_over_omega: float = math.nan
    locked_ratio: str = ""
    locked_precession: str = ""
    precession: str = ""
    resonant: bool = False
    wall_s: float = 0.0
    late_growth_rad: float = math.nan
    locked_excitable: bool = False


@dataclass(frozen=True)
class AtlasPlan:
    """A validated atlas: base scenario, grid, per-cell settings."""

    name: str
    context: AtlasContext
    altitudes_km: tuple[float, ...]
    spins_deg_s: tuple[float, ...]
    duration_s: float
    growth_rad: float
    spin_band_deg_s: Optional[tuple[float, float]]  # requirements' band, for the chart
    fingerprint: str  # identifies everything a cell depends on and the grid
    unstable: Optional[str] = None  # why the design is statically unstable (None: it is stable)

    @property
    def n_cells(self) -> int:
        return len(self.altitudes_km) * len(self.spins_deg_s)

    @property
    def altitudes_m(self) -> np.ndarray:
        return np.array(self.altitudes_km) * 1e3

    @property
    def spins_rad_s(self) -> np.ndarray:
        return deg_to_rad(np.array(self.spins_deg_s))

    def task(self, index: int) -> CellTask:
        i, j = divmod(index, len(self.spins_deg_s))
        return CellTask(index, self.altitudes_km[i], self.spins_deg_s[j])

    def tasks(self, skip: Iterable[int] = ()) -> list[CellTask]:
        """Every cell's task except those in ``skip``, altitude-major."""
        skip = set(skip)
        return [self.task(k) for k in range(self.n_cells) if k not in skip]


def grid_axis(lo: float, hi: float, step: float) -> tuple[float, ...]:
    """lo, lo + step, … up to hi (hi included when the step does not reach it), rounded to 1e-9."""
    n = int(math.floor((hi - lo) / step + 1e-9)) + 1
    vals = [round(lo + step * k, 9) for k in range(n)]
    if vals[-1] < hi - 1e-9:
        vals.append(round(hi, 9))
    return tuple(float(v) for v in vals)


def default_grid(scenario) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """(altitude [km], spin [deg/s]) as (lo, hi, step): the ``atlas`` section, else ``requirements``, else defaults."""
    at, req = scenario.atlas, scenario.requirements
    if at is not None and at.altitude_km is not None:
        alt = tuple(at.altitude_km)
    elif req is not None:
        alt = (*req.altitude_km, REQUIREMENTS_ALTITUDE_STEP_KM)
    else:
        alt = DEFAULT_ALTITUDE_KM
    if at is not None and at.spin_deg_s is not None:
        spin = tuple(at.spin_deg_s)
    elif req is not None:
        spin = (*req.spin_deg_s, REQUIREMENTS_SPIN_STEP_DEG_S)
    else:
        spin = DEFAULT_SPIN_DEG_S
    return alt, spin


def plan_atlas(
    scenario,
    source: str = "<scenario>",
    *,
    altitude_km: Optional[tuple] = None,
    spin_deg_s: Optional[tuple] = None,
    duration_s: Optional[float] = None,
    growth_deg: Optional[float] = None,
) -> AtlasPlan:
    """Check a scenario for ``atlas`` and build its plan; arguments override the file.

    ``altitude_km`` and ``spin_deg_s`` are (lo, hi, step) in file units. The four corner cells are
    validated here, so a grid outside the atmosphere model's range fails before any cell runs.

    Raises
    ------
    ScenarioError
        ``<source>: <field>: <what is allowed>``.
    """
    from cubesat_res.analysis.simulate import build_setup
    from cubesat_res.config import Atlas, validate_scenario
    from cubesat_res.ensemble.sampling import apply_overrides, scenario_mapping

    if scenario.orbit is None or scenario.initial_state is None:
        missing = "orbit" if scenario.orbit is None else "initial_state"
        raise ScenarioError(f"{missing}: atlas needs the section (the cells' template)", source=str(source))
    at = scenario.atlas or Atlas()
    alt_d, spin_d = default_grid(scenario)
    alt = tuple(altitude_km) if altitude_km is not None else alt_d
    spin = tuple(spin_deg_s) if spin_deg_s is not None else spin_d
    for name, (lo, hi, step) in (("altitude_km", alt), ("spin_deg_s", spin)):
        if not (lo <= hi and step > 0 and lo >= 0):
            raise ParameterError(
                f"{param(name)}: need 0 <= LO <= HI and STEP > 0, got {lo:g}:{hi:g}:{step:g}", source=str(source)
            )
        if (hi - lo) / step > 100_000:
            raise ParameterError(f"{param(name)}: STEP {step:g} gives more than 100001 points", source=str(source))
    dur = float(duration_s if duration_s is not None else at.duration_s)
    if not (dur > 0 and math.isfinite(dur)):
        raise ParameterError(f"{param('duration_s')}: must be > 0 s, got {dur:g}", source=str(source))
    growth = float(growth_deg if growth_deg is not None else at.growth_deg)
    if not (growth > 0 and math.isfinite(growth)):
        raise ParameterError(f"{param('growth_deg')}: must be > 0, got {growth:g}", source=str(source))
    base = scenario_mapping(scenario)
    for key in ("atlas", "monte_carlo", "dispersions"):
        base.pop(key, None)
    base.setdefault("environment", {})["orbital_decay"] = False
    alts, spins = grid_axis(*alt), grid_axis(*spin)
    for h in (alts[0], alts[-1]):
        for w in (spins[0], spins[-1]):
            try:
                build_setup(
                    validate_scenario(apply_overrides(base, {_ALT_PATH: h, _SPIN_PATH: w}), source), duration_s=dur
                )
            except ScenarioError as exc:
                text = exc.render(source="") if exc.source == source else str(exc)
                raise ParameterError(
                    f"{param('altitude_km')}/{param('spin_deg_s')}: the cell ({h:g} km, {w:g} deg/s) is invalid "
                    f"({text})",
                    source=str(source),
                ) from None
    ctx = AtlasContext(base=base, duration_s=dur, growth_rad=deg_to_rad(growth))
    ident = dict(base=base, altitudes_km=alts, spins_deg_s=spins, duration_s=dur, growth_deg=growth)
    fingerprint = hashlib.sha256(json.dumps(ident, sort_keys=True).encode("utf-8")).hexdigest()
    from cubesat_res.models.resonance import static_instability

    req = scenario.requirements
    return AtlasPlan(
        name=scenario.name,
        context=ctx,
        altitudes_km=alts,
        spins_deg_s=spins,
        duration_s=dur,
        growth_rad=deg_to_rad(growth),
        spin_band_deg_s=tuple(req.spin_deg_s) if req is not None else None,
        fingerprint=fingerprint,
        unstable=static_instability(scenario.satellite.derived()),
    )


def cell_scenario(context: AtlasContext, task: CellTask, source: str = "cell"):
    """The validated scenario of one cell (the template with the cell's altitude and spin, no decay)."""
    from cubesat_res.config import validate_scenario
    from cubesat_res.ensemble.sampling import overridden

    return validate_scenario(
        overridden(context.base, {_ALT_PATH: task.altitude_km, _SPIN_PATH: task.spin_deg_s}), source
    )


def evaluate_cell(context: AtlasContext, task: CellTask) -> CellOutcome:
    """Run one cell through ``simulate``'s validation, setup, integrator and detector; reduce it.

    A cell that does not validate or whose integration fails gives an invalid outcome with the
    reason; it never raises for a bad cell.
    """
    from cubesat_res.analysis.simulate import build_setup, run_setup

    wall0 = time.perf_counter()
    try:
        result = run_setup(build_setup(cell_scenario(context, task), duration_s=context.duration_s))
    except CubesatResError as exc:
        return CellOutcome(
            index=task.index,
            altitude_m=task.altitude_km * 1e3,
            spin_rad_s=deg_to_rad(task.spin_deg_s),
            valid=False,
            reason=str(exc),
            wall_s=time.perf_counter() - wall0,
        )
    return reduce_cell(result, task, context.growth_rad, time.perf_counter() - wall0)


#: Share of the run's windows that make the early baseline and the late amplitude of :func:`late_growth`.
LATE_SHARE = 0.25
#: The late growth must also exceed this many times the window-to-window scatter of the early α amplitudes.
NOISE_FACTOR = 3.0


def late_growth(windows) -> tuple[float, float]:
    """Robust α growth of a run [rad] and its noise [rad].

    The median α max of the last quarter of the detector's windows minus the median α max of the first
    quarter (at least one window each): the amplitude the cell settles to against the one it started with,
    not against the single first attack-angle period (which is low or high by the phase of the start).
    The noise is the median absolute deviation of the early windows' α max. NaN, NaN with fewer than two windows.
    """
    a = np.array([w.alpha_max_rad for w in windows], dtype=float)
    a = a[np.isfinite(a)]
    if a.size < 2:
        return math.nan, math.nan
    n = max(1, int(round(LATE_SHARE * a.size)))
    early, late = a[:n], a[-n:]
    return float(np.median(late) - np.median(early)), float(np.median(np.abs(early - np.median(early))))


def is_resonant(
    growth_rad: float, locked_excitable: bool, late_rad: float, noise_rad: float, threshold_rad: float
) -> bool:
    """A cell is resonant when it has a physical signature (docs/model.md, atlas):

    - it is locked to an excitable ratio (a detector event whose ratio the design can drive) and α max
      grows more than the threshold above the first period's; or
    - its robust growth (:func:`late_growth`) exceeds the threshold and ``NOISE_FACTOR`` times its noise.

    Growth alone against the first period (no lock, no late growth) is not a resonance.
    """
    if locked_excitable and growth_rad > threshold_rad:
        return True
    return bool(np.isfinite(late_rad) and late_rad > threshold_rad and late_rad > NOISE_FACTOR * noise_rad)


def reduce_cell(result, task: CellTask, growth_rad: float, wall_s: float) -> CellOutcome:
    """The :class:`CellOutcome` of a :class:`~cubesat_res.analysis.simulate.SimulationResult`."""
    from cubesat_res.detection.windows import attack_angle_frequency, first_period_alpha_max, proper_rotation_rate

    det = result.detection
    amax = result.alpha_max_rad
    growth = amax - first_period_alpha_max(result.t_s, result.alpha_rad, det.windows, det.window_s)
    om = attack_angle_frequency(result.t_s, result.alpha_rad)
    lam = proper_rotation_rate(result.t_s, result.phi_rad) if result.t_s.size >= 2 else math.nan
    first = max(det.events, key=lambda e: (e.excitable is True, e.growth_rad)) if det.events else None
    locked = first is not None and first.excitable is True
    late, noise = late_growth(det.windows)
    return CellOutcome(
        index=task.index,
        altitude_m=task.altitude_km * 1e3,
        spin_rad_s=deg_to_rad(task.spin_deg_s),
        alpha_max_rad=amax,
        alpha_growth_rad=float(growth),
        lambda_over_omega=lam / om if om > 0 else math.nan,
        locked_ratio=first.label if first else "",
        locked_precession=first.precession if first else "",
        precession=result.precession_start,
        resonant=is_resonant(float(growth), locked, late, noise, growth_rad),
        wall_s=wall_s,
        late_growth_rad=late,
        locked_excitable=locked,
    )


def run_atlas(
    plan: AtlasPlan,
    *,
    workers: Optional[int] = None,
    scheduler: Optional[str] = None,
    batch_size: Optional[int] = None,
    done: Iterable[int] = (),
    on_batch=None,
) -> list[CellOutcome]:
    """Run the cells of ``plan`` not in ``done`` on the ensemble engine (same contract as
    :func:`~cubesat_res.analysis.montecarlo.run_montecarlo`); returns the new outcomes by index."""
    from cubesat_res.ensemble.engine import run_ensemble

    out: list[CellOutcome] = []
    for batch in run_ensemble(
        plan.tasks(skip=done), evaluate_cell, plan.context, workers=workers, scheduler=scheduler, batch_size=batch_size
    ):
        out.extend(batch.outcomes)
        if on_batch is not None:
            on_batch(batch.outcomes)
    return sorted(out, key=lambda o: o.index)


# --------------------------------------------------------------------------------------------
# bands
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Band:
    """A contiguous run of resonant cells at one altitude (SI units, radians).

    ``ratio``/``precession``: the locked ratio most cells of the band report ("" if the detector
    flagged none); ``eq29_rate_rad_s``: that ratio's critical rate at this altitude (Barinova et
    al. 2021, eq. (29)), NaN without a ratio or a real solution.
    """

    altitude_m: float
    spin_lo_rad_s: float
    spin_hi_rad_s: float
    cells: int
    peak_growth_rad: float
    peak_spin_rad_s: float
    ratio: str
    precession: str
    eq29_rate_rad_s: float

    @property
    def width_rad_s(self) -> float:
        return self.spin_hi_rad_s - self.spin_lo_rad_s


def eq29_rate_rad_s(label: str, precession: str, altitude_m: float, sat, density_fn) -> float:
    """Eq. (29) rate of the ratio ``label`` at ``altitude_m`` [rad/s] (NaN if unknown or no real solution)."""
    from cubesat_res.models import resonance as res

    ratio = next((r for r in res.ratios_for(precession) if r.label == label), None) if label else None
    if ratio is None:
        return math.nan
    rho = float(np.asarray(density_fn(np.array([altitude_m])), dtype=float).ravel()[0])
    om_a = res.omega_a_rad_s(altitude_m, rho, sat)
    return float(res.critical_rate_rad_s(ratio.value, precession, om_a, res.relative_axial_inertia(sat)))


def find_bands(plan: AtlasPlan, outcomes: Sequence[CellOutcome], sat, density_fn) -> list[Band]:
    """Every contiguous resonant spin interval per altitude (a missing or invalid cell ends a run).

    Parameters
    ----------
    plan : AtlasPlan
    outcomes : sequence of CellOutcome
        Any subset of the plan's cells (a partial map gives the bands of what was run).
    sat : SatelliteParams
        For eq. (29).
    density_fn : callable
        ρ(H) [kg/m^3] for H [m].
    """
    n_spin = len(plan.spins_deg_s)
    by_index = {o.index: o for o in outcomes}
    bands = []
    for i, h_km in enumerate(plan.altitudes_km):
        run: list[CellOutcome] = []
        for j in range(n_spin + 1):
            o = by_index.get(i * n_spin + j) if j < n_spin else None
            if o is not None and o.valid and o.resonant:
                run.append(o)
                continue
            if run:
                bands.append(_band(run, h_km * 1e3, sat, density_fn))
                run = []
    return bands


def _band(run: list[CellOutcome], altitude_m: float, sat, density_fn) -> Band:
    peak = max(run, key=lambda o: o.alpha_growth_rad)
    votes = Counter((o.locked_ratio, o.locked_precession) for o in run if o.locked_ratio)
    if votes:
        best = max(votes.values())
        tied = [k for k, v in votes.items() if v == best]
        label, prec = (
            (peak.locked_ratio, peak.locked_precession)
            if (peak.locked_ratio, peak.locked_precession) in tied
            else tied[0]
        )
    else:
        label, prec = "", ""
    return Band(
        altitude_m=altitude_m,
        spin_lo_rad_s=run[0].spin_rad_s,
        spin_hi_rad_s=run[-1].spin_rad_s,
        cells=len(run),
        peak_growth_rad=peak.alpha_growth_rad,
        peak_spin_rad_s=peak.spin_rad_s,
        ratio=label,
        precession=prec,
        eq29_rate_rad_s=eq29_rate_rad_s(label, prec, altitude_m, sat, density_fn) if label else math.nan,
    )


#: The narrowest clear window reported [cells].
MIN_CLEAR_CELLS = 2


def clear_windows(
    plan: AtlasPlan, outcomes: Sequence[CellOutcome], bands: Sequence[Band] = ()
) -> list[tuple[float, float]]:
    """Spin windows [lo, hi] [rad/s] clear of every band over the whole altitude range.

    A window is at least :data:`MIN_CLEAR_CELLS` adjacent clear spins. A spin is clear when its cell is run,
    valid and non-resonant at every altitude of the grid and
    no band sweeps across it between two adjacent grid altitudes: bands locked to the same ratio
    at adjacent altitudes are taken to move continuously from one to the other, so the spins
    between them are blocked too (a coarse altitude grid must not leave gaps between the steps
    of one band).
    """
    n_spin = len(plan.spins_deg_s)
    spins = plan.spins_rad_s
    by_index = {o.index: o for o in outcomes}
    ok = np.array(
        [
            all(
                (c := by_index.get(i * n_spin + j)) is not None and c.valid and not c.resonant
                for i in range(len(plan.altitudes_km))
            )
            for j in range(n_spin)
        ],
        dtype=bool,
    )
    alts = plan.altitudes_m
    for b1 in bands:
        i = int(np.argmin(np.abs(alts - b1.altitude_m)))
        if i + 1 >= alts.size:
            continue
        for b2 in bands:
            if b2.altitude_m == alts[i + 1] and b2.ratio and (b2.ratio, b2.precession) == (b1.ratio, b1.precession):
                lo = min(b1.spin_lo_rad_s, b2.spin_lo_rad_s)
                hi = max(b1.spin_hi_rad_s, b2.spin_hi_rad_s)
                ok &= ~((spins >= lo - 1e-12) & (spins <= hi + 1e-12))
    out, start = [], None
    for j, good in enumerate(list(ok) + [False]):
        if good and start is None:
            start = j
        elif not good and start is not None:
            if j - start >= MIN_CLEAR_CELLS:  # one clear cell between resonant ones is no window to aim at
                out.append((float(spins[start]), float(spins[j - 1])))
            start = None
    return out


@compact_repr
@dataclass(frozen=True)
class AtlasResult:
    """The map: the plan, the cells run, the bands, whether it is complete."""

    plan: AtlasPlan
    outcomes: tuple[CellOutcome, ...]
    bands: tuple[Band, ...]
    clear_windows_rad_s: tuple[tuple[float, float], ...]
    partial: bool
    wall_s: float
    excitable_curves: tuple  # ((label, precession, rate_rad_s over plan.altitudes), ...) of the start precession types
    extra: dict

    _repr_properties = ("resonant_cells",)

    @property
    def resonant_cells(self) -> int:
        return sum(o.valid and o.resonant for o in self.outcomes)

    def to_xarray(self) -> Any:
        """The map as an ``xarray.Dataset`` over (altitude, spin): α max, growth, λ/ω, the locked ratio, the
        verdict per cell (:func:`cubesat_res.analysis.labelled.atlas_dataset`; needs the ``notebook`` extra)."""
        from cubesat_res.analysis.labelled import atlas_dataset

        return atlas_dataset(self)

    def grid(self, attr: str) -> np.ndarray:
        """A (n_alt, n_spin) array of an outcome attribute (NaN where a cell was not run or is invalid)."""
        n_spin = len(self.plan.spins_deg_s)
        z = np.full((len(self.plan.altitudes_km), n_spin), np.nan)
        for o in self.outcomes:
            if o.valid:
                z[divmod(o.index, n_spin)] = float(getattr(o, attr))
        return z


def assemble(
    plan: AtlasPlan,
    outcomes: Sequence[CellOutcome],
    scenario,
    *,
    partial: bool,
    wall_s: float,
    extra: Optional[dict] = None,
) -> AtlasResult:
    """Bands, clear windows and the eq. (29) curves of the excitable ratios of the start precession types.

    A partial map has no clear windows (a spin not run at every altitude is undetermined)."""
    from cubesat_res.analysis.critical import critical_curves

    atm = scenario.environment.atmosphere
    sat = scenario.satellite.derived()
    density_fn = atm.density_function()
    outcomes = tuple(sorted(outcomes, key=lambda o: o.index))
    precs = sorted({o.precession for o in outcomes if o.valid and o.precession}) or ["direct", "reverse"]
    crit = critical_curves(sat, density_fn, plan.altitudes_m, atm.describe())
    curves = tuple(
        (c.ratio.label, c.precession, c.rate_rad_s)
        for c in crit.curves
        if c.excitable and c.precession in precs and c.has_solution
    )
    bands = tuple(find_bands(plan, outcomes, sat, density_fn))
    return AtlasResult(
        plan=plan,
        outcomes=outcomes,
        bands=bands,
        clear_windows_rad_s=() if plan.unstable or partial else tuple(clear_windows(plan, outcomes, bands)),
        partial=partial,
        wall_s=wall_s,
        excitable_curves=curves,
        extra=dict(extra or {}),
    )
