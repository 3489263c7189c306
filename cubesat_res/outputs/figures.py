"""Shared figure plumbing: a lazily imported pyplot on the Agg backend, and atomic saving as PNG, PDF or SVG."""

from __future__ import annotations

from pathlib import Path


def pyplot():
    """matplotlib.pyplot on the non-interactive Agg backend (imported on first use, keeps --help fast)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


#: File name endings of the figure formats, and matplotlib's format name for each.
FIGURE_FORMATS = {".png": "png", ".pdf": "pdf", ".svg": "svg"}


def figure_format(path: str | Path) -> str:
    """The format of a figure file from its name ending (``.png``, ``.pdf``, ``.svg``, any case).

    Raises
    ------
    ValueError
        Any other ending (no figure is written under a name that says another format).
    """
    suffix = Path(path).suffix.lower()
    if suffix not in FIGURE_FORMATS:
        raise ValueError(f"{path}: a figure is written as {', '.join(FIGURE_FORMATS)} "
                         f"(the name ends in {suffix or 'no extension'!r})")
    return FIGURE_FORMATS[suffix]


def save_figure(fig, path: str | Path, dpi: int = 120) -> Path:
    """Save ``fig`` under a temporary name in the target folder in the format its name says (PNG, PDF or SVG),
    rename when complete, close it."""
    from cubesat_res.outputs.files import replace_into, temporary_sibling

    plt = pyplot()
    path = Path(path)
    try:
        fmt = figure_format(path)
    except ValueError:
        plt.close(fig)
        raise
    tmp = temporary_sibling(path)
    try:
        fig.savefig(tmp, dpi=dpi, format=fmt)
        replace_into(tmp, path)
    finally:
        plt.close(fig)
        if tmp.exists():
            tmp.unlink()
    return path
