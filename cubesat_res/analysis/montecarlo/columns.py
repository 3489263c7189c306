"""The outcomes of a Monte Carlo run as columns (:class:`SampleColumns`): what ``--resume`` reads back from
``samples.csv`` and what :func:`~cubesat_res.analysis.montecarlo.summary.summarise` reduces.

A list of 10⁶ :class:`~cubesat_res.analysis.montecarlo.run.SampleOutcome` objects (a dict of dispersed
values and a dozen boxed floats each) holds ≈ 1.3 kB a sample; as numpy columns, ≈ 0.15 kB. The columns are
a read-only sequence of outcomes: ``cols[i]`` makes sample i's :class:`SampleOutcome` on access (equal to
the one that was written), a slice or :meth:`SampleColumns.take` gives columns again, so a caller that
iterates sees the outcomes it always saw, and one that needs a whole column takes it without a loop.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from typing import Any, Iterable, Iterator, overload

import numpy as np

from cubesat_res.analysis.montecarlo.run import SampleOutcome

#: ``violated_off`` as stored: −1 not run (None), 0 False, 1 True.
_OFF = {None: -1, False: 0, True: 1}


@dataclass(frozen=True, eq=False)
class SampleColumns(Sequence):
    """Outcomes as columns, one entry per sample in increasing sample index (``indices`` strictly increasing).

    ``values`` has one column per dispersed field of ``paths`` (file units, as sampled); the other columns are
    the fields of :class:`SampleOutcome` (SI units, radians); ``violated_off`` is −1 where the loop-off twin
    was not run; ``reason``, ``precession_start`` and ``resonances`` are lists (equal entries share one object).
    """

    paths: tuple[str, ...]
    indices: np.ndarray  # int64, strictly increasing
    values: np.ndarray  # (n, len(paths)) float
    valid: np.ndarray  # bool
    reason: list
    alpha_max_rad: np.ndarray
    t_exceed_s: np.ndarray
    violated: np.ndarray  # bool
    precession_start: list
    resonances: list  # tuples of (ratio label, precession)
    resonance_t_s: np.ndarray
    resonance_altitude_m: np.ndarray
    end_altitude_m: np.ndarray
    wall_s: np.ndarray
    violated_off: np.ndarray  # int8: -1 None, 0 False, 1 True
    alpha_max_off_rad: np.ndarray

    def __len__(self) -> int:
        return int(self.indices.size)

    @overload
    def __getitem__(self, key: int) -> SampleOutcome: ...

    @overload
    def __getitem__(self, key: slice) -> "SampleColumns": ...

    def __getitem__(self, key):
        if isinstance(key, slice):
            return self.take(np.arange(len(self))[key])
        k = int(key)
        if k < 0:
            k += len(self)
        if not 0 <= k < len(self):
            raise IndexError(f"outcome {key} out of range for {len(self)} samples")
        off = int(self.violated_off[k])
        return SampleOutcome(
            index=int(self.indices[k]),
            values=dict(zip(self.paths, self.values[k].tolist())),
            valid=bool(self.valid[k]),
            reason=self.reason[k],
            alpha_max_rad=float(self.alpha_max_rad[k]),
            t_exceed_s=float(self.t_exceed_s[k]),
            violated=bool(self.violated[k]),
            precession_start=self.precession_start[k],
            resonances=self.resonances[k],
            resonance_t_s=float(self.resonance_t_s[k]),
            resonance_altitude_m=float(self.resonance_altitude_m[k]),
            end_altitude_m=float(self.end_altitude_m[k]),
            wall_s=float(self.wall_s[k]),
            violated_off=None if off < 0 else bool(off),
            alpha_max_off_rad=float(self.alpha_max_off_rad[k]),
        )

    def __iter__(self) -> Iterator[SampleOutcome]:
        for k in range(len(self)):
            yield self[k]

    @property
    def in_index_order(self) -> bool:
        """Whether the entries are in strictly increasing sample index (so a writer needs not sort them): always,
        but for the columns :meth:`from_outcomes` makes with ``keep_order``."""
        return bool(np.all(self.indices[1:] > self.indices[:-1]))

    def take(self, where) -> "SampleColumns":
        """The entries at ``where`` (positions, increasing, or a boolean mask)."""
        pos = np.flatnonzero(where) if np.asarray(where).dtype == bool else np.asarray(where, dtype=np.int64)
        cut = {}
        for f in fields(self):
            col = getattr(self, f.name)
            if f.name == "paths":
                cut[f.name] = col
            elif isinstance(col, list):
                cut[f.name] = [col[i] for i in pos.tolist()]
            else:
                cut[f.name] = col[pos]
        return SampleColumns(**cut)

    def below(self, n: int) -> "SampleColumns":
        """The samples of index < ``n`` (the first ``n`` of a plan)."""
        return self.take(self.indices < int(n))

    def column(self, path: str) -> np.ndarray:
        """The values of dispersed field ``path`` (file units)."""
        return self.values[:, self.paths.index(path)]

    @classmethod
    def from_outcomes(
        cls, paths: Iterable[str], outcomes: Iterable[SampleOutcome], *, keep_order: bool = False
    ) -> "SampleColumns":
        """The columns of ``outcomes`` (any order; the last of a repeated index kept), sorted by sample index;
        with ``keep_order`` every outcome in the order given (for a reduction that does not sort them, such as
        the summary's). ``o.values[p]`` must hold every path (KeyError otherwise)."""
        paths = tuple(paths)
        if keep_order:
            obs = list(outcomes)
        else:
            latest = {o.index: o for o in outcomes}
            obs = [latest[i] for i in sorted(latest)]
        n = len(obs)

        def num(name: str) -> np.ndarray:
            return np.fromiter((getattr(o, name) for o in obs), dtype=float, count=n)

        return cls(
            paths=paths,
            indices=np.fromiter((o.index for o in obs), dtype=np.int64, count=n),
            values=np.array([[o.values[p] for p in paths] for o in obs], dtype=float).reshape(n, len(paths)),
            valid=np.fromiter((o.valid for o in obs), dtype=bool, count=n),
            reason=[o.reason for o in obs],
            alpha_max_rad=num("alpha_max_rad"),
            t_exceed_s=num("t_exceed_s"),
            violated=np.fromiter((o.violated for o in obs), dtype=bool, count=n),
            precession_start=[o.precession_start for o in obs],
            resonances=[tuple(o.resonances) for o in obs],
            resonance_t_s=num("resonance_t_s"),
            resonance_altitude_m=num("resonance_altitude_m"),
            end_altitude_m=num("end_altitude_m"),
            wall_s=num("wall_s"),
            violated_off=np.fromiter((_OFF[o.violated_off] for o in obs), dtype=np.int8, count=n),
            alpha_max_off_rad=num("alpha_max_off_rad"),
        )

    @classmethod
    def concatenate(cls, paths: tuple[str, ...], parts: Sequence[dict]) -> "SampleColumns":
        """Columns from blocks read in file order (each a dict of this class's fields but ``paths``, arrays and
        lists), rows of a repeated sample index reduced to the last one read, sorted by sample index."""
        names = [f.name for f in fields(cls) if f.name != "paths"]
        if not parts:
            empty: dict[str, Any] = {
                n: [] if n in ("reason", "precession_start", "resonances") else np.empty(0) for n in names
            }
            empty.update(
                indices=np.empty(0, dtype=np.int64),
                values=np.empty((0, len(paths))),
                valid=np.empty(0, dtype=bool),
                violated=np.empty(0, dtype=bool),
                violated_off=np.empty(0, dtype=np.int8),
            )
            return cls(paths=paths, **empty)
        idx = np.concatenate([p["indices"] for p in parts])
        order = np.argsort(idx, kind="stable")  # equal indices keep their file order: the last one read wins
        s = idx[order]
        last = np.ones(s.size, dtype=bool)
        last[:-1] = s[1:] != s[:-1]
        keep = order[last]
        as_read = keep.size == idx.size and bool(np.all(keep[1:] > keep[:-1]))  # each once, in order: no reindexing
        out: dict[str, Any] = {}
        for n in names:
            if isinstance(parts[0][n], list):
                joined = [x for p in parts for x in p[n]]
                out[n] = joined if as_read else [joined[i] for i in keep.tolist()]
            else:
                col = np.concatenate([p[n] for p in parts])
                out[n] = col if as_read else col[keep]
        return cls(paths=paths, **out)


def first_samples(outcomes: Sequence[SampleOutcome], n: int) -> Sequence[SampleOutcome]:
    """The outcomes of sample index < ``n`` (columns stay columns; a list becomes a list)."""
    if isinstance(outcomes, SampleColumns):
        return outcomes.below(n)
    return [o for o in outcomes if o.index < n]


def sample_indices(outcomes: Iterable[SampleOutcome]) -> np.ndarray:
    """The sample indices of ``outcomes`` (int64, in their order)."""
    if isinstance(outcomes, SampleColumns):
        return outcomes.indices
    return np.fromiter((o.index for o in outcomes), dtype=np.int64)
