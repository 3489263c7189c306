"""One run's outputs in an output folder are one set: never two runs mixed, never an ensemble lost.

Every command that writes into ``--out`` keeps the names of the files it has completed in the folder's run
index (:data:`INDEX`, a hidden JSON file: ``{"command": ..., "files": [...]}``). When a new run commits
its first file, the files the previous run listed are removed (a chart of a run with plots does not
stay beside the summary of a later ``--no-plots`` run); files the index does not list are never touched.

An ensemble run (``montecarlo``, ``atlas``; recognised by its ``manifest.json``), finished or partial, is
replaced only with ``overwrite``: :func:`check_out_folder` refuses otherwise, before any work, with one
line that names ``--resume`` and ``--overwrite``. A resumed run continues the previous set.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

from cubesat_res.errors import ScenarioError

#: The run index in an output folder.
INDEX = ".cubesat-res-run.json"

#: Commands whose runs are ensembles (resumable, replaced only with --overwrite), and their outcome table.
ENSEMBLES = {"montecarlo": ("samples.csv", "samples"), "atlas": ("atlas.csv", "cells")}


def _read_index(folder: Path) -> Optional[dict]:
    try:
        doc = json.loads((folder / INDEX).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return doc if isinstance(doc, dict) and isinstance(doc.get("files"), list) else None


def _ensemble_in(folder: Path) -> Optional[str]:
    """The ensemble command whose run ``folder`` holds, or None."""
    doc = _read_index(folder)
    if doc is not None and doc.get("command") in ENSEMBLES:
        return doc["command"]
    if (folder / "manifest.json").is_file():  # a run without an index (an older version)
        return "atlas" if (folder / "atlas.csv").exists() else "montecarlo"
    return None


def _finished_rows(folder: Path, table: str) -> int:
    try:
        with open(folder / table, "rb") as fh:
            return max(0, sum(1 for line in fh if line.endswith(b"\n")) - 1)
    except OSError:
        return 0


def _listed_in_summary(folder: Path) -> list[str]:
    """The files a run without an index (an older version) lists in its ``summary.json`` ``outputs``."""
    try:
        doc = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
        listed = doc.get("outputs") if isinstance(doc, dict) else None
    except (OSError, ValueError):
        return []
    if isinstance(listed, dict):  # simulate: {"mcap": name, "charts": [names]}
        listed = [listed.get("mcap"), *(listed.get("charts") or [])]
    if not isinstance(listed, list):
        return []
    return ["summary.json", *(Path(x).name for x in listed if isinstance(x, str) and x)]


def check_out_folder(folder, command: str, *, resume: bool = False, overwrite: bool = False) -> None:
    """Refuse (ScenarioError, exit 2) to start ``command`` in ``folder`` when that would replace an ensemble
    run without ``overwrite``; called before any work."""
    folder = Path(folder)
    if resume and overwrite:
        raise ScenarioError("--resume and --overwrite: give one (continue the run in --out, or replace it)")
    if resume or not folder.is_dir():
        return
    held = _ensemble_in(folder)
    if held is None:
        return
    table, unit = ENSEMBLES[held]
    what = f"a {held} run ({_finished_rows(folder, table)} finished {unit} in {table})"
    if command not in ENSEMBLES:
        raise ScenarioError(
            f"--out: {folder} holds {what}, which {command} would replace; give another --out "
            f"(only `{held} --overwrite` replaces it)"
        )
    if not overwrite:
        raise ScenarioError(f"--out: {folder} holds {what}; continue it with --resume or replace it with --overwrite")


class RunSet:
    """The files one run has completed in ``folder``; the first one committed removes the previous run's.

    Parameters
    ----------
    folder : path
    command : str
        Recorded in the index.
    resume : bool
        Continue the previous run's set (nothing is removed).
    """

    def __init__(self, folder, command: str, *, resume: bool = False):
        self.folder = Path(folder)
        self.command = command
        doc = _read_index(self.folder)
        self.previous = [str(n) for n in doc["files"]] if doc is not None else _listed_in_summary(self.folder)
        self.files: list[str] = list(self.previous) if resume else []
        self.started = resume

    def commit(self, path) -> Path:
        """Record ``path`` (a complete file in the folder); on the first call, remove the previous run's files."""
        path = Path(path)
        name = path.name
        if not self.started:
            self.started = True
            for old in self.previous:
                if old != name and old == Path(old).name and old != INDEX:  # plain names in this folder only
                    (self.folder / old).unlink(missing_ok=True)
        if name not in self.files:
            self.files.append(name)
        from cubesat_res.outputs.files import write_json_atomic

        write_json_atomic(self.folder / INDEX, dict(command=self.command, files=self.files))
        return path
