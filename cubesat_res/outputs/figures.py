"""Shared figure plumbing: a lazily imported pyplot on the Agg backend, and atomic PNG saving."""

from __future__ import annotations

from pathlib import Path


def pyplot():
    """matplotlib.pyplot on the non-interactive Agg backend (imported on first use, keeps --help fast)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, path: str | Path, dpi: int = 120) -> Path:
    """Save ``fig`` as PNG under a temporary name in the target folder, rename when complete, close it."""
    from cubesat_res.outputs.files import temporary_sibling

    import os

    plt = pyplot()
    path = Path(path)
    tmp = temporary_sibling(path)
    try:
        fig.savefig(tmp, dpi=dpi, format="png")
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        if tmp.exists():
            tmp.unlink()
    return path
