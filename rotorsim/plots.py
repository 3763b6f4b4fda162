"""matplotlib figures of results computed elsewhere (this module computes nothing).

Figures are made with the object-oriented API (``matplotlib.figure.Figure``),
never through ``pyplot``'s global state, and saved atomically.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from .campbell import CampbellDiagram

FORWARD_COLOUR = "tab:blue"
BACKWARD_COLOUR = "tab:red"


def campbell_figure(diagram: CampbellDiagram) -> Figure:
    """Campbell diagram: forward (blue) and backward (red) branches, the line Omega = omega,
    and the critical speeds marked and labelled."""
    fig = Figure(figsize=(8, 6), layout="constrained")
    ax = fig.add_subplot()
    top = diagram.max_speed
    for branches, colour, label in ((diagram.forward, FORWARD_COLOUR, "forward"),
                                    (diagram.backward, BACKWARD_COLOUR, "backward")):
        for b in branches:
            ax.plot(b.spin, b.whirl, color=colour, lw=1.5,
                    label=label if b.mode == 1 else None)
    ax.plot([0, top], [0, top], color="0.3", ls="--", lw=1, label=r"synchronous $\Omega=\omega$")
    for speeds, colour, marker, tag in ((diagram.critical.forward, FORWARD_COLOUR, "o", "F"),
                                        (diagram.critical.backward, BACKWARD_COLOUR, "s", "B")):
        for k, w in enumerate(speeds, 1):
            if w <= top:
                ax.plot([w], [w], marker=marker, color=colour, ms=6, mfc="white", mew=1.5)
                ax.annotate(f"{tag}{k} {w:.1f}", (w, w), textcoords="offset points",
                            xytext=(6, -12 if tag == "F" else 6), fontsize=8, color=colour)
    whirl_top = np.nanmax([np.nanmax(np.where(b.spin <= top, b.whirl, np.nan)) for b in diagram.branches])
    ax.set_xlim(0, top)
    ax.set_ylim(0, 1.08 * whirl_top)
    ax.set_xlabel(r"spin speed $\Omega$ (rad/s)")
    ax.set_ylabel(r"whirl speed $\omega$ (rad/s)")
    ax.set_title(f"Campbell diagram: {diagram.rotor} ({diagram.scheme})", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    return fig


def save_figure(fig: Figure, path: str | Path) -> Path:
    """Write ``fig`` to ``path`` atomically (a complete file or none)."""
    path = Path(path)
    fmt = path.suffix.lstrip(".") or "png"
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent or ".")
    try:
        with os.fdopen(fd, "wb") as fh:
            fig.savefig(fh, format=fmt, dpi=120)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
    return path
