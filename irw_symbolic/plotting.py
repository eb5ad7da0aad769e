"""Figures in the paper's layout (matplotlib, ``plots`` extra).

Run-time module. :func:`time_history_figure` draws the four panels of Figs. 8–19 — (a) lateral
displacement, (b) yaw angle, (c) differential wheel rotational speed, (d) the y–ψ phase diagram —
for one or more runs overlaid; :func:`phase_3d_figure` draws the y–ψ–Δω phase diagram of
Figs. 20–21 with the steady-state line of Eq. (47). Figures are written atomically.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .files import write_atomically

COLOURS = (
    "tab:blue",
    "tab:red",
    "tab:green",
    "tab:orange",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:gray",
)


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: str | Path) -> Path:
    def write(tmp: Path) -> None:
        fig.savefig(tmp, format="png", dpi=120)

    try:
        return write_atomically(path, write)
    finally:
        _pyplot().close(fig)


def time_history_figure(
    runs: Sequence,
    labels: Sequence[str],
    title: str,
    path: str | Path,
    flange_clearance: float | None = None,
) -> Path:
    """Four panels (y, ψ, Δω against t; y–ψ phase) for ``runs`` overlaid, written to ``path``."""
    plt = _pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    (ax_y, ax_psi), (ax_dw, ax_phase) = axes
    for k, (run, label) in enumerate(zip(runs, labels, strict=True)):
        colour = COLOURS[k % len(COLOURS)]
        style = {"color": colour, "lw": 1.2, "label": label}
        ax_y.plot(run.t, run["y"] * 1e3, **style)
        ax_psi.plot(run.t, run["psi"] * 1e3, **style)
        ax_dw.plot(run.t, run.delta_omega, **style)
        ax_phase.plot(run["y"] * 1e3, run["psi"] * 1e3, **style)
        if run.status != "completed":
            ax_y.plot(run.t[-1], run["y"][-1] * 1e3, "x", color=colour, ms=8)
            ax_phase.plot(run["y"][-1] * 1e3, run["psi"][-1] * 1e3, "x", color=colour, ms=8)
    if flange_clearance is not None:
        for sign in (-1, 1):
            ax_y.axhline(sign * flange_clearance * 1e3, color="k", ls=":", lw=0.8)
    ax_y.set(xlabel="t (s)", ylabel="y (mm)", title="(a) lateral displacement")
    ax_psi.set(xlabel="t (s)", ylabel="ψ (mrad)", title="(b) yaw angle")
    ax_dw.set(xlabel="t (s)", ylabel="Δω (rad/s)", title="(c) differential wheel rotational speed")
    ax_phase.set(xlabel="y (mm)", ylabel="ψ (mrad)", title="(d) y–ψ phase diagram")
    for ax in axes.flat:
        ax.grid(True, lw=0.3)
    ax_y.legend(fontsize=8, loc="best")
    fig.suptitle(title)
    fig.tight_layout()
    return _save(fig, path)


def phase_3d_figure(
    runs: Sequence,
    labels: Sequence[str],
    title: str,
    path: str | Path,
    slope: float | None = None,
    fitted_slope: float | None = None,
) -> Path:
    """The y–ψ–Δω phase diagram of Figs. 20–21, with the line Δω = slope·y in the plane ψ = 0."""
    plt = _pyplot()
    fig = plt.figure(figsize=(9, 7))
    ax = fig.add_subplot(projection="3d")
    for k, (run, label) in enumerate(zip(runs, labels, strict=True)):
        colour = COLOURS[k % len(COLOURS)]
        ax.plot(
            run["y"] * 1e3, run["psi"] * 1e3, run.delta_omega, color=colour, lw=1.0, label=label
        )
        ax.scatter(
            [run["y"][-1] * 1e3], [run["psi"][-1] * 1e3], [run.delta_omega[-1]], color=colour, s=15
        )
    if slope is not None:
        y_all = np.concatenate([r["y"] for r in runs])
        line_y = np.linspace(y_all.min(), y_all.max(), 50)
        text = f"Eq. (47): Δω = {slope:.3g}·y"
        if fitted_slope is not None:
            text += f"  (fit: {fitted_slope:.4g}·y)"
        ax.plot(line_y * 1e3, 0 * line_y, slope * line_y, "k--", lw=1.5, label=text)
    ax.set(xlabel="y (mm)", ylabel="ψ (mrad)", zlabel="Δω (rad/s)")
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(title)
    fig.tight_layout()
    return _save(fig, path)
