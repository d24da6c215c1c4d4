"""Atomic figure output."""

from __future__ import annotations

import io
import os
from collections.abc import Iterable
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from arcbiped.config import write_atomic


def save_figure(
    fig: Figure, stem: str | os.PathLike[str], formats: Iterable[str] = ("png", "pdf")
) -> list[Path]:
    """Writes ``fig`` to ``<stem>.<fmt>`` for each format (temporary file + rename).

    :returns: the written paths.
    """
    FigureCanvasAgg(fig)  # attach an Agg canvas (no pyplot, no GUI)
    paths = []
    for fmt in formats:
        buffer = io.BytesIO()
        fig.savefig(buffer, format=fmt, dpi=150)
        path = Path(f"{os.fspath(stem)}.{fmt}")
        write_atomic(path, buffer.getvalue())
        paths.append(path)
    return paths
