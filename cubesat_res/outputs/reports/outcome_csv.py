"""An append-only CSV of ensemble outcomes (``samples.csv`` of ``montecarlo``, ``atlas.csv`` of ``atlas``).

Batches are appended as they finish (one write, flushed to disk), so a killed run keeps every finished
row; ``--resume`` cuts a row torn by the kill (:meth:`OutcomeCsv.trim`), reads the complete rows back
(:meth:`OutcomeCsv.rows`) and appends the rest; a complete run is rewritten in task order
(:meth:`OutcomeCsv.rewrite`, atomic). Subclasses give the header and the row of an outcome.
:func:`plain_blocks` reads a table of unquoted cells block by block, each split into its cells at once (``csv``
parses cell by cell), so that a reader can take whole columns (10⁶ rows of ``samples.csv`` in ≈ 11 s).
"""

from __future__ import annotations

import csv
import io
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Iterator, Sequence

import numpy as np

from cubesat_res.outputs.files import replace_into, temporary_sibling, trim_torn_line, write_text_atomic

#: Rows formatted per write of :meth:`OutcomeCsv.rewrite`.
_ROWS_PER_WRITE = 10_000


def csv_number(x: float) -> str:
    """A float as its shortest exact text (``repr``), empty for NaN/inf."""
    return repr(float(x)) if math.isfinite(x) else ""


def csv_float(s: str) -> float:
    """The inverse of :func:`csv_number` (empty -> NaN)."""
    return float(s) if s != "" else math.nan


class OutcomeCsv:
    """Append-only outcome table with a fixed header; ``row(outcome)`` gives its cells (subclasses)."""

    foreign_header_message = "the columns do not match"

    def __init__(self, path: str | Path, header: Sequence[str]):
        self.path = Path(path)
        self.header = list(header)
        #: set by a subclass's ``read``: the rows it read were each task once, in task order (a rewrite would
        #: change nothing); False until a read says so
        self.in_task_order = False

    def _note_order(self, indices_in_file_order: list[int], kept: int) -> None:
        """Record whether the rows read (their task indices in file order; ``kept`` of them used) need a rewrite."""
        self.in_task_order = kept == len(indices_in_file_order) and all(
            a < b for a, b in zip(indices_in_file_order, indices_in_file_order[1:])
        )

    def row(self, outcome) -> list[str]:  # pragma: no cover - abstract
        raise NotImplementedError

    def _lines(self, outcomes: Iterable) -> str:
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerows(self.row(o) for o in outcomes)
        return buf.getvalue()

    def start(self) -> None:
        """A new file with the header (replaces an old one)."""
        write_text_atomic(self.path, ",".join(self.header) + "\n")

    def trim(self) -> None:
        """Cut a torn last line (a write cut short by a kill), so that appended rows start on a line of their own."""
        trim_torn_line(self.path)

    def append(self, outcomes) -> None:
        """Append finished outcomes in one write, flushed to disk."""
        with open(self.path, "a", encoding="utf-8", newline="") as fh:
            fh.write(self._lines(outcomes))
            fh.flush()
            os.fsync(fh.fileno())

    def rows(self) -> Iterator[list[str]]:
        """The complete rows (a torn last line is dropped: those tasks are run again), read line by line (a
        table of 10⁷ rows is never one string in memory). Raises ValueError, when iterated, if the header is
        not this table's."""
        with open(self.path, encoding="utf-8", newline="") as fh:
            reader = csv.reader(_complete_lines(fh))
            if next(reader, None) != self.header:
                raise ValueError(f"{self.path}: {self.foreign_header_message}")
            width = len(self.header)
            yield from (r for r in reader if len(r) == width)

    def rewrite(self, outcomes) -> None:
        """Replace the file by ``outcomes`` in task order (atomic: a temporary file beside it, renamed; written
        in blocks of rows, so the table is never one string in memory; outcomes that say they are in index
        order, such as the columns a table is read into, are not sorted: no list of every outcome is made)."""
        ordered = outcomes if getattr(outcomes, "in_index_order", False) else sorted(outcomes, key=lambda o: o.index)
        tmp = temporary_sibling(self.path)
        try:
            with open(tmp, "w", encoding="utf-8", newline="") as fh:
                fh.write(",".join(self.header) + "\n")
                for k in range(0, len(ordered), _ROWS_PER_WRITE):
                    fh.write(self._lines(ordered[k : k + _ROWS_PER_WRITE]))
            replace_into(tmp, self.path)
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise


def _complete_lines(lines: Iterable[str]) -> Iterator[str]:
    """``lines`` without a last one that does not end in a newline (a row torn by a kill)."""
    held = None
    for line in lines:
        if held is not None:
            yield held
        held = line
    if held is not None and held.endswith("\n"):
        yield held


class NotPlain(Exception):
    """A table :func:`plain_blocks` does not read (a quoted cell, a row of another width, a foreign header,
    bytes that are not numbers where numbers are expected): the caller reads it with :meth:`OutcomeCsv.rows`,
    which says what is wrong, if anything."""


#: Bytes of the table read per block by :func:`plain_blocks` (the index arrays of a block are ≈ 10× that).
PLAIN_BLOCK_BYTES = 4 << 20

_COMMA, _NEWLINE = 44, 10


#: A space inside a cell while a block is split into cells (a control character no table holds).
_INNER_SPACE = "\x01"
_TRANSLATE = bytes.maketrans(b", \n", b" \x01 ")


@dataclass(frozen=True)
class PlainBlock:
    """Complete rows of a table whose cells hold no quote (so no comma or newline): ``cells``, every cell of
    the block, row after row (``width`` a row), as ``str`` (a space inside a cell as ``\\x01``), made by one
    split of the block's text."""

    rows: int
    width: int
    cells: list

    def column(self, k: int) -> list:
        """The cells of column ``k`` as stored (a slice of :attr:`cells`)."""
        return self.cells[k :: self.width]

    def numbers(self, k: int, *, empty_nan: bool = True, kind: type = float) -> np.ndarray:
        """Column ``k`` parsed by ``kind`` (``float``: correctly rounded, so a cell written by
        :func:`csv_number` reads back bit for bit; ``int``); an empty cell is NaN (``empty_nan``, else
        :class:`NotPlain`, as ``float`` and ``int`` refuse it)."""
        col = self.column(k)
        if empty_nan and "" in col:
            col = [c or "nan" for c in col]
        try:
            return np.array(list(map(kind, col)), dtype=np.int64 if kind is int else float)
        except ValueError as exc:
            raise NotPlain(str(exc)) from None

    def is_text(self, k: int, text: str) -> np.ndarray:
        """Whether each cell of column ``k`` is exactly ``text`` (bool, one per row)."""
        want = text.replace(" ", _INNER_SPACE)
        return np.fromiter((c == want for c in self.column(k)), dtype=bool, count=self.rows)

    def texts(self, k: int, memo: dict) -> list[str]:
        """The cells of column ``k`` as strings (equal ones one object, through ``memo``)."""
        out = []
        for c in self.column(k):
            got = memo.get(c)
            if got is None:
                got = memo[c] = c.replace(_INNER_SPACE, " ")
            out.append(got)
        return out


def plain_blocks(path: str | Path, header: Sequence[str], block_bytes: int = PLAIN_BLOCK_BYTES) -> Iterator[PlainBlock]:
    """The complete rows of the table at ``path`` in blocks, for a table of unquoted cells (what the ensemble
    writers write for numbers, flags and labels): a torn last line is dropped, as :meth:`OutcomeCsv.rows` does.

    Raises
    ------
    NotPlain
        When iterated, at the first block that is not such a table, or a header that is not ``header``.
    """
    width = len(header)
    with open(path, "rb") as fh:
        first = fh.readline()
        if not first.endswith(b"\n") or first[:-1].split(b",") != [h.encode("utf-8") for h in header]:
            raise NotPlain("the header")
        rest = b""
        while True:
            chunk = fh.read(block_bytes)
            if not chunk:
                return  # ``rest``: a torn last line, dropped
            data = rest + chunk
            cut = data.rfind(b"\n") + 1
            data, rest = data[:cut], data[cut:]
            if data:
                yield _plain_block(data, width)


def _plain_block(data: bytes, width: int) -> PlainBlock:
    if any(c in data for c in (b'"', b"\r", _INNER_SPACE.encode())):
        raise NotPlain("a quoted cell or a control character")
    buf = np.frombuffer(data, dtype=np.uint8)
    rows = data.count(b"\n")
    seps = np.flatnonzero((buf == _COMMA) | (buf == _NEWLINE))
    if seps.size != rows * width or not np.all(buf[seps[width - 1 :: width]] == _NEWLINE):
        raise NotPlain("a row of another width")
    try:  # one split: an empty cell is "" (two separators side by side); the last newline dropped
        cells = data[:-1].translate(_TRANSLATE).decode("utf-8").split(" ")
    except UnicodeDecodeError as exc:
        raise NotPlain(str(exc)) from None
    if len(cells) != rows * width:
        raise NotPlain("a cell that did not split as one")
    return PlainBlock(rows=rows, width=width, cells=cells)
