"""`vibiso plot`: a figure of the modes, an FRF or the forces on the foundation."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, cast

from ..errors import VibisoError, install_hint
from ..model.labels import LOAD_NAMES
from .common import (
    KINDS,
    add_model_argument,
    frequencies,
    load_model,
    within_reach,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["register"]


_FIGURE_FORMATS = (".png", ".svg", ".pdf")
#: Options of `vibiso plot` that mean nothing for a --what.
_PLOT_UNUSED = {"modes": ("input", "freq", "log", "kind", "component"),
                "frf": ("mode", "component"), "transmitted": ("mode", "output", "kind")}


def _own_figure(axes: Axes) -> Figure:
    """The figure vibiso.plot made for ``axes`` (without ``ax=`` it draws in a new one)."""
    # matplotlib types Axes.figure as Figure | SubFigure; a new figure is never a SubFigure,
    # and no isinstance check here, so that a stand-in for the plot (a test's) still works
    return cast("Figure", axes.figure)


def _cmd_plot(args: argparse.Namespace) -> None:
    from .. import Plan, frf, solve_modes, transmitted_forces

    suffix = Path(args.figure).suffix.lower()
    if suffix not in _FIGURE_FORMATS:
        raise VibisoError(f'-o: cannot tell the figure format from "{args.figure}"; the file '
                          f"name must end in {', '.join(_FIGURE_FORMATS)}")
    unused = [f"--{name}" for name in _PLOT_UNUSED[args.what]
              if getattr(args, name) not in (None, False)]
    if unused:
        raise VibisoError(f"{', '.join(unused)}: not used with --what {args.what}")
    try:
        import matplotlib  # noqa: F401  (only to fail here, with the fix, when missing)
    except ImportError:
        raise VibisoError(f'vibiso plot needs matplotlib: {install_hint("plot")}') from None
    from .. import plot
    from ..analysis.response import model_frequencies

    system = load_model(args)
    plan = Plan(system)  # one plan for the command's analyses
    first = system.bodies[0].name
    forcing_hz = [f.frequency_hz for f in system.forcing]
    if args.what == "modes":
        modes = solve_modes(system, plan=plan)
        if args.mode is None:
            fig = plot.plot_mode_grid(modes, dofs=args.output)
        elif not 1 <= args.mode <= len(modes):
            raise VibisoError(f"--mode: the model has modes 1 to {len(modes)}, got {args.mode}")
        else:
            fig = _own_figure(plot.plot_modes(modes, mode=args.mode - 1, dofs=args.output))
    else:
        freq = (frequencies(args.freq, args.log) if args.freq
                else model_frequencies(system, plan=plan))
        within_reach(system, freq)
        inputs = args.input or [f"{first}.Fz"]
        if args.what == "frf":
            response = frf(system, freq, inputs=inputs, outputs=args.output or [f"{first}.z"],
                           kind=args.kind or "receptance", plan=plan)
            fig = _own_figure(plot.plot_frf(response, forcing_hz=forcing_hz))
        else:
            forces = transmitted_forces(system, freq, dict.fromkeys(inputs, 1.0), plan=plan)
            fig = _own_figure(plot.plot_transmitted(forces, component=args.component or "Fz",
                                                    forcing_hz=forcing_hz))
    try:
        fig.savefig(args.figure)
    except OSError as err:
        raise VibisoError(f"-o: cannot write {args.figure}: {err.strerror or err}") from None


def register(sub: argparse._SubParsersAction) -> None:
    """Add `vibiso plot`."""
    fig = sub.add_parser("plot", help="a figure (PNG, SVG or PDF) of the modes, an FRF or "
                         "the forces on the foundation")
    add_model_argument(fig)
    fig.add_argument("--what", required=True, choices=list(_PLOT_UNUSED),
                     help="mode-shape bars, FRF magnitudes (dB), or the summed force on the "
                     "foundation (dB re 1 N), with the model's forcing frequencies marked")
    fig.add_argument("--input", action="append", metavar="LOAD",
                     help="unit load <body>.Fx|Fy|Fz|Mx|My|Mz; repeatable; default "
                     "<first body>.Fz (transmitted: the loads act together)")
    fig.add_argument("--output", action="append", metavar="DOF",
                     help="frf: the DOF, default <first body>.z; modes: the DOFs to draw; "
                     "repeatable")
    fig.add_argument("--freq", metavar="START:STOP:N", help="frequency grid in Hz; default "
                     "200 log-spaced points a decade, whole decades from a decade below the "
                     "lowest mode to 3x the highest, widened to hold the forcing frequencies")
    fig.add_argument("--log", action="store_true", help="log-spaced --freq")
    fig.add_argument("--mode", type=int, metavar="K",
                     help="modes: draw mode K (from 1) alone; default a grid of the lowest")
    fig.add_argument("--kind", choices=list(KINDS), help="frf: default receptance")
    fig.add_argument("--component", choices=list(LOAD_NAMES),
                     help="transmitted: the summed component, default Fz")
    fig.add_argument("-o", "--figure", required=True, metavar="FIG",
                     help=f"the figure file: {', '.join(_FIGURE_FORMATS)}")
    fig.set_defaults(handler=_cmd_plot)

