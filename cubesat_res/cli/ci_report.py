"""The CI outputs of ``check`` shared by its methods: ``--junit-xml PATH`` and ``--format github``."""

from __future__ import annotations

from pathlib import Path
from typing import Optional


def ci_outputs(design: Path, fmt: str, junit: Optional[Path], suite: str, cases, report: str, *,
               time_s: float = 0.0, properties=()) -> str:
    """Write the JUnit XML of ``cases`` to ``junit`` (atomically) when given; return ``report`` with the
    GitHub annotations before it for ``fmt == "github"``."""
    from cubesat_res.config.lines import field_lines
    from cubesat_res.outputs.reports.check_ci import github_annotations, junit_xml

    lines = field_lines(design, *{c.requirement for c in cases})
    if junit is not None:
        from cubesat_res.outputs.files import write_text_atomic

        write_text_atomic(junit, junit_xml(suite, cases, file=str(design), lines=lines, time_s=time_s,
                                           properties=[("design", str(design)), *properties]))
    if fmt == "github":
        return github_annotations(cases, file=str(design), lines=lines) + "\n" + report
    return report
