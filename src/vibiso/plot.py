"""Static figures (matplotlib) of the engine's results: mode shapes, FRFs, transmitted forces.

Every function takes a result and draws the numbers it carries, untouched but
for the conversion to dB (``20 log10``); nothing is recomputed.  Each takes
``ax=None`` (or ``fig=None``), draws on a new :class:`matplotlib.figure.Figure`
when none is given (no GUI backend or pyplot needed), and returns what it drew
on.  matplotlib is imported only when a function is called: ``pip install
"vibiso[plot]"``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from .errors import AnalysisError, install_hint
from .model.labels import label_index, split_label

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .analysis.response import FrequencyResponse, TransmittedForces
    from .engine.modes import Modes

__all__ = ["plot_modes", "plot_mode_grid", "plot_frf", "plot_transmitted",
           "MAX_ALL_DOFS", "MAX_GROUPED_MODES", "MAX_GRID_MODES"]

#: Above this many DOFs the mode plots leave out intermediate-mass DOFs by default.
MAX_ALL_DOFS = 24
#: :func:`plot_modes` without ``mode`` draws this many of the lowest modes.
MAX_GROUPED_MODES = 6
#: :func:`plot_mode_grid` without ``modes_to_show`` draws this many of the lowest modes.
MAX_GRID_MODES = 12


def _figure() -> Figure:
    try:
        from matplotlib.figure import Figure
    except ImportError as err:
        raise ImportError(f"vibiso's figures need matplotlib: {install_hint('plot')}") from err
    return Figure(layout="constrained")


def _axes(ax: Axes | None) -> Axes:
    return _figure().add_subplot() if ax is None else ax


def _db(values: NDArray[np.float64]) -> NDArray[np.float64]:
    # An exact zero (a response symmetry forbids) is -inf, which matplotlib leaves out.
    with np.errstate(divide="ignore"):
        return 20 * np.log10(values)


def _dof_rows(modes: Modes, dofs: Sequence[str] | None) -> tuple[list[int], list[str]]:
    """Rows of ``modes.shapes`` to draw, and their tick labels."""
    labels = list(modes.dof_labels)
    if dofs is None:
        rows = list(range(len(labels)))
        if len(labels) > MAX_ALL_DOFS:
            skipped = set(modes.intermediate_bodies)
            kept = [n for n in rows if split_label(labels[n])[0] not in skipped]
            rows = kept or rows
    else:
        dofs = [dofs] if isinstance(dofs, str) else list(dofs)
        if not dofs:
            raise AnalysisError("give at least one DOF to draw")
        rows = []
        for label in dofs:
            rows.append(label_index(labels, label, "DOF",
                                    allowed="a DOF is <body>.x|y|z|rx|ry|rz"))
    bodies = {split_label(labels[n])[0] for n in rows}
    # One body: its name goes in the axis label and the ticks say x ... rz.
    ticks = [split_label(labels[n])[1] if len(bodies) == 1 else labels[n] for n in rows]
    return rows, ticks


def _mode_indices(modes: Modes, mode: int | Sequence[int] | None,
                  default: int) -> list[int]:
    if mode is None:
        return list(range(min(default, len(modes))))
    chosen = [mode] if isinstance(mode, (int, np.integer)) else list(mode)
    if not chosen:
        raise AnalysisError("give at least one mode to draw")
    for k in chosen:
        if not isinstance(k, (int, np.integer)) or not 0 <= k < len(modes):
            raise AnalysisError(f"mode {k!r} does not exist: modes are numbered 0 to "
                                f"{len(modes) - 1} (ascending frequency)")
    return [int(k) for k in chosen]


def _mode_title(modes: Modes, k: int) -> str:
    # Numbered from 1, as in `vibiso modes` and the report.
    return f"mode {k + 1}: {modes.frequencies_hz[k]:.2f} Hz"


def _dress_mode_axes(ax: Axes, rows: list[int], ticks: list[str], modes: Modes) -> None:
    ax.axhline(0.0, color="0.3", linewidth=0.6)
    ax.set_xticks(np.arange(len(rows)), ticks, rotation=0 if len(rows) <= 6 else 90,
                  fontsize="small")
    bodies = {split_label(modes.dof_labels[n])[0] for n in rows}
    ax.set_xlabel(f"{bodies.pop()} DOF" if len(bodies) == 1 else "DOF")


def plot_modes(modes: Modes, ax: Axes | None = None, mode: int | Sequence[int] | None = None,
               dofs: Sequence[str] | None = None) -> Axes:
    """Mode-shape components as bars per DOF, in the style of the paper's Figures 7 and 8.

    The bar heights are the columns of ``modes.shapes`` (mass-normalised, so
    translations and rotations share one axis without rescaling).

    Parameters
    ----------
    modes : Modes
    ax : matplotlib.axes.Axes, optional
        Where to draw; default a new figure.
    mode : int or sequence of int, optional
        Index of the mode (0-based, ascending frequency).  One mode gives one
        bar per DOF; several give grouped bars with a legend.  Default: the
        lowest :data:`MAX_GROUPED_MODES` (6) modes, grouped.
    dofs : sequence of str, optional
        DOF labels to draw, in this order.  Default: every DOF, except that
        with more than :data:`MAX_ALL_DOFS` (24) DOFs the intermediate masses
        of two-stage isolators (:attr:`Modes.intermediate_bodies`) are left
        out, so the machine's and raft's motion can be read.

    Returns
    -------
    matplotlib.axes.Axes
        One bar container per mode, in ``ax.containers``.
    """
    rows, ticks = _dof_rows(modes, dofs)
    chosen = _mode_indices(modes, mode, MAX_GROUPED_MODES)
    ax = _axes(ax)
    x = np.arange(len(rows))
    width = 0.8 / len(chosen)
    for n, k in enumerate(chosen):
        ax.bar(x + (n - (len(chosen) - 1) / 2) * width, modes.shapes[rows, k], width,
               label=_mode_title(modes, k))
    _dress_mode_axes(ax, rows, ticks, modes)
    ax.set_ylabel("mode-shape component (mass-normalised)")
    if len(chosen) == 1:
        ax.set_title(f"{_mode_title(modes, chosen[0])}\n{modes.descriptions[chosen[0]]}",
                     fontsize="medium")
    else:
        ax.legend(fontsize="small")
    return ax


def plot_mode_grid(modes: Modes, modes_to_show: Sequence[int] | None = None,
                   fig: Figure | None = None, dofs: Sequence[str] | None = None) -> Figure:
    """Small multiples of mode shapes: one subplot per mode, bars per DOF.

    The paper's Figures 7 and 8 laid out as a grid, three columns wide, with
    a shared vertical axis so a mode in which a body barely moves shows small
    bars rather than rescaled ones.  Each subplot is titled ``"mode k: f Hz"``
    (``k`` counted from 1, as in ``vibiso modes``).

    Parameters
    ----------
    modes : Modes
    modes_to_show : sequence of int, optional
        Mode indices (0-based).  Default: the lowest :data:`MAX_GRID_MODES`
        (12), or all when there are fewer.
    fig : matplotlib.figure.Figure, optional
        An empty figure to draw in; default a new one sized to the grid.
    dofs : sequence of str, optional
        DOF labels to draw, in this order.  Default: every DOF, except that
        with more than :data:`MAX_ALL_DOFS` (24) DOFs the intermediate masses
        of two-stage isolators (:attr:`Modes.intermediate_bodies`) are left
        out, as in :func:`plot_modes`: the paper's two-stage example then shows
        the machine's six DOFs in every subplot.

    Returns
    -------
    matplotlib.figure.Figure
        Its ``axes`` are the subplots in the order of ``modes_to_show``.
    """
    chosen = _mode_indices(modes, modes_to_show, MAX_GRID_MODES)
    rows, ticks = _dof_rows(modes, dofs)
    ncols = min(3, len(chosen))
    nrows = -(-len(chosen) // ncols)
    if fig is None:
        fig = _figure()
        fig.set_size_inches(3.2 * ncols, (2.2 if len(rows) <= 6 else 2.8) * nrows + 0.4)
    grid = fig.subplots(nrows, ncols, sharey=True, squeeze=False)
    for ax in grid.flat[len(chosen):]:
        ax.remove()
    for ax, k in zip(grid.flat, chosen):
        ax.bar(np.arange(len(rows)), modes.shapes[rows, k], 0.7)
        _dress_mode_axes(ax, rows, ticks, modes)
        ax.set_title(_mode_title(modes, k), fontsize="medium")
    for ax in grid[:, 0]:
        ax.set_ylabel("component")
    return fig


def _mark_forcing(ax: Axes, forcing_hz: Sequence[float]) -> None:
    for n, f in enumerate(forcing_hz):
        ax.axvline(float(f), color="0.35", linestyle="--", linewidth=0.9,
                   label="forcing frequencies" if n == 0 else None)


def plot_frf(result: FrequencyResponse, ax: Axes | None = None,
             forcing_hz: Sequence[float] = ()) -> Axes:
    """FRF magnitudes in dB, ``20 log10 |H|``, against frequency on a log axis.

    Parameters
    ----------
    result : FrequencyResponse
    ax : matplotlib.axes.Axes, optional
        Where to draw; default a new figure.
    forcing_hz : sequence of float
        Forcing frequencies (Hz), each marked with a vertical dashed line.

    Returns
    -------
    matplotlib.axes.Axes
        One line per output/input pair, outputs outer, labelled
        ``"<output> / <input>"``; the forcing marks follow them.
    """
    ax = _axes(ax)
    for o, output in enumerate(result.outputs):
        for i, input in enumerate(result.inputs):
            ax.plot(result.frequencies_hz, _db(np.abs(result.values[:, o, i])),
                    label=f"{output} / {input}")
    _mark_forcing(ax, forcing_hz)
    ax.set_xscale("log")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(f"{result.kind} (dB re 1 SI unit)")
    ax.grid(True, which="both", linewidth=0.4, alpha=0.5)
    ax.legend(fontsize="small")
    return ax


def _excitation_text(excitation: dict[str, complex]) -> str:
    def amplitude(value: complex) -> str:
        if value == 1:
            return ""
        if value.imag == 0:
            return f"{value.real:g} "
        return f"({value.real:g}{value.imag:+g}j) "
    return " + ".join(f"{amplitude(complex(v))}{label}" for label, v in excitation.items())


def plot_transmitted(result: TransmittedForces, ax: Axes | None = None, component: str = "Fz",
                     forcing_hz: Sequence[float] = ()) -> Axes:
    """Summed force on the foundation in dB against log frequency (the paper's Figures 9, 10).

    Draws ``20 log10(result.summed_magnitude(component))``: the sum over the
    grounded isolators of the component's magnitude, in dB re 1 N (re 1 N m
    for a moment), per unit of the excitation.

    Parameters
    ----------
    result : TransmittedForces
    ax : matplotlib.axes.Axes, optional
        Where to draw; default a new figure.
    component : {"Fx", "Fy", "Fz", "Mx", "My", "Mz"}
    forcing_hz : sequence of float
        Forcing frequencies (Hz), each marked with a vertical dashed line.

    Returns
    -------
    matplotlib.axes.Axes
        The curve is ``ax.lines[0]``; the forcing marks follow it.
    """
    summed = result.summed_magnitude(component)
    ax = _axes(ax)
    ax.plot(result.frequencies_hz, _db(summed),
            label=f"sum |{component}| over {len(result.isolators)} isolators, "
                  f"per unit {_excitation_text(result.excitation)}")
    _mark_forcing(ax, forcing_hz)
    ax.set_xscale("log")
    ax.set_xlabel("frequency (Hz)")
    unit = "N" if component.startswith("F") else "N m"
    ax.set_ylabel(f"sum |{component}| (dB re 1 {unit})")
    ax.grid(True, which="both", linewidth=0.4, alpha=0.5)
    ax.legend(fontsize="small")
    return ax
