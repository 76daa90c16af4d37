"""The ``vibiso`` command: one small handler per subcommand.

    vibiso modes FILE [--json]
    vibiso frf FILE --input machine.Fz --output machine.z --freq 1:100:500 [--log]
               [--kind receptance|mobility|accelerance] [--json | --csv]
    vibiso transmitted FILE --input machine.Fz --freq 1:100:500 [--log] [--json | --csv]
    vibiso static FILE [--json]
    vibiso forcing FILE [--json]
    vibiso plot FILE --what modes|frf|transmitted [--input LOAD ...] [--output DOF ...]
               [--freq START:STOP:N] [--log] [--mode K] -o fig.png|svg|pdf
    vibiso report FILE -o report.html
    vibiso export FILE --format nastran -o model.bdf [--sol 103|111] [--nmodes N]
               [--input LOAD ...] [--freq START:STOP:N] [--log]

A computation that runs longer than a second shows a progress bar on a
terminal (standard error) and none when standard error is not a terminal.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import os
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .errors import VibisoError, VibisoWarning
from .io import load
from .model.coerce import LARGEST
from .model.labels import LOAD_NAMES
from .model.units import angular

__all__ = ["main"]


#: The kinds of FRF (vibiso.analysis.response.KINDS), named here so that the parser is
#: built without importing the solvers; a test checks that the two agree.
KINDS = ("receptance", "mobility", "accelerance")
#: The most frequencies a --freq grid may have.
MAX_POINTS = 1_000_000


def _frequencies(text: str, log: bool) -> np.ndarray:
    """``START:STOP:N`` as a frequency grid (log-spaced with ``--log``)."""
    allowed = (f"START and STOP in Hz, finite, with 0 <= START <= STOP <= {LARGEST:g}, "
               f"and N a whole number from 1 to {MAX_POINTS:,}")
    parts = text.split(":")
    try:
        if len(parts) != 3:
            raise ValueError
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise VibisoError(f'--freq: expected START:STOP:N (e.g. 1:200:400), got "{text}"; '
                          f"{allowed}") from None
    if not (0 <= start <= stop <= LARGEST and 1 <= count <= MAX_POINTS):
        raise VibisoError(f'--freq: got "{text}"; {allowed}')
    if log:
        if start <= 0:
            raise VibisoError("--freq with --log: START must be > 0 Hz")
        return np.geomspace(start, stop, count)
    return np.linspace(start, stop, count)


def _hz(f: float) -> str:
    """A frequency for the text tables: fixed point, or exponent when it would not fit."""
    return f"{f:>11.4f}" if f < 1e6 else f"{f:>11.5g}"


def _within_reach(system, freq: np.ndarray) -> None:
    """Refuse a grid whose inertia forces (2 pi f)^2 m would overflow the solve."""
    largest = max(max(body.mass, float(np.abs(body.inertia).max())) for body in system.bodies)
    top = float(freq.max())
    if angular(top) ** 2 * largest > LARGEST:
        raise VibisoError(f"--freq: at {top:g} Hz the inertia force (2 pi f)^2 x the largest "
                          f"mass or inertia ({largest:g}) exceeds {LARGEST:g}, beyond what "
                          "vibiso computes with; give a lower STOP")


def _finite(value):
    """``value`` with every nan or inf float as None (JSON null), lists and dicts walked."""
    if isinstance(value, dict):
        return {key: _finite(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(item) for item in value]
    if isinstance(value, (float, np.floating)):
        return float(value) if np.isfinite(value) else None
    return value


def _print_json(value, indent: int | None = None) -> None:
    """Strict JSON on standard output: an undefined number is null, never NaN or Infinity."""
    json.dump(_finite(value), sys.stdout, indent=indent, allow_nan=False)
    print()


def _cmd_modes(args: argparse.Namespace) -> None:
    modes = load(args.file).modes()
    if args.json:
        _print_json({
            "frequencies_hz": modes.frequencies_hz.tolist(),
            "dof_labels": list(modes.dof_labels),
            "descriptions": list(modes.descriptions),
            "dominant_dofs": [[[label, share] for label, share in modes.dominant_dofs(k)]
                              for k in range(len(modes))],
            "kinetic_energy": modes.kinetic_energy.tolist(),
            "shapes": modes.shapes.tolist(),
        }, indent=1)
        return
    print(f"{'mode':>4}  {'f (Hz)':>9}  {'dominant DOFs (kinetic energy)':<44}  description")
    for k in range(len(modes)):
        dominant = ", ".join(f"{label} {100 * share:.0f}%"
                             for label, share in modes.dominant_dofs(k)[:3])
        print(f"{k + 1:>4}  {modes.frequencies_hz[k]:>9.2f}  {dominant:<44}  "
              f"{modes.descriptions[k]}")


def _cmd_frf(args: argparse.Namespace) -> None:
    freq = _frequencies(args.freq, args.log)
    system = load(args.file)
    _within_reach(system, freq)
    result = _sweep(lambda f: system.frf(f, inputs=args.input, outputs=args.output,
                                         kind=args.kind), freq, "frf")
    _defined(result.values, freq, "frf")
    pairs = [(o, i) for o in range(len(result.outputs)) for i in range(len(result.inputs))]
    names = [f"{result.outputs[o]}/{result.inputs[i]}" for o, i in pairs]
    if args.json:
        _print_json({"kind": result.kind, "frequencies_hz": freq.tolist(),
                   "outputs": list(result.outputs), "inputs": list(result.inputs),
                   "real": result.values.real.tolist(), "imag": result.values.imag.tolist()})
    elif args.csv:
        writer = csv.writer(sys.stdout, lineterminator="\n")
        writer.writerow(["frequency_hz", *[f"{n}.{part}" for n in names for part in ("re", "im")]])
        for f, row in zip(freq, result.values):
            writer.writerow([repr(float(f)), *[repr(float(v)) for o, i in pairs
                                        for v in (row[o, i].real, row[o, i].imag)]])
    else:
        print(f"{result.kind}; columns: |H| and phase (deg)")
        print(f"{'f (Hz)':>11}  " + "  ".join(f"{n:>30}" for n in names))
        for f, row in zip(freq, result.values):
            cells = [f"{abs(row[o, i]):>18.6e} {np.degrees(np.angle(row[o, i])):>+11.2f}"
                     for o, i in pairs]
            print(f"{_hz(f)}  " + "  ".join(cells))


def _cmd_transmitted(args: argparse.Namespace) -> None:
    freq = _frequencies(args.freq, args.log)
    excitation = dict.fromkeys(args.input, 1.0)
    system = load(args.file)
    _within_reach(system, freq)
    result = _sweep(lambda f: system.transmitted_forces(f, excitation), freq, "transmitted")
    _defined(result.values, freq, "transmitted")
    summed = {name: result.summed_magnitude(name) for name in result.components}
    if args.json:
        _print_json({"frequencies_hz": freq.tolist(), "input": args.input,
                   "isolators": list(result.isolators), "components": list(result.components),
                   "real": result.values.real.tolist(), "imag": result.values.imag.tolist(),
                   "summed_magnitude": {k: v.tolist() for k, v in summed.items()}})
    elif args.csv:
        writer = csv.writer(sys.stdout, lineterminator="\n")
        columns = [f"{iso}.{c}.{part}" for iso in result.isolators for c in result.components
                   for part in ("re", "im")]
        writer.writerow(["frequency_hz", *[f"sum|{c}|" for c in result.components], *columns])
        for n, f in enumerate(freq):
            values = result.values[n]
            sums = [repr(float(summed[c][n])) for c in result.components]
            writer.writerow([repr(float(f)), *sums,
                             *[repr(float(v)) for row in values for z in row
                               for v in (z.real, z.imag)]])
    else:
        print(f"force on the foundation per unit {' + '.join(args.input)}; "
              f"sum over {len(result.isolators)} grounded isolators of |component|")
        print(f"{'f (Hz)':>11}  " + "  ".join(f"{'sum|' + c + '|':>12}" for c in result.components))
        for n, f in enumerate(freq):
            print(f"{_hz(f)}  " + "  ".join(f"{summed[c][n]:>12.5e}" for c in result.components))


def _cmd_static(args: argparse.Namespace) -> None:
    from .analysis.static import LOCAL_COMPONENTS

    results = load(args.file).static()
    if args.json:
        _print_json({"cases": [{
            "name": r.case,
            "displacements": dict(zip(r.dof_labels, r.displacements.tolist())),
            "applied": r.applied.tolist(),
            "ground_reaction": r.ground_reaction.tolist(),
            "isolators": [{"name": iso.name, "axial_load": iso.axial_load,
                           "forces": dict(zip(LOCAL_COMPONENTS, iso.forces.tolist())),
                           "deflection": iso.deflection.tolist(), "flags": list(iso.flags)}
                          for iso in r.isolators]} for r in results]}, indent=1)
        return
    for r in results:
        print(f"load case: {r.case}; total applied force "
              f"[{', '.join(f'{v:.5g}' for v in r.applied[:3])}] N")
        print(f"  {'isolator':<12} {'axial (N)':>11} {'Fq (N)':>10} {'Fr (N)':>10} "
              f"{'defl. (mm)':>10}  flags")
        for iso in r.isolators:
            print(f"  {iso.name:<12} {iso.axial_load:>11.5g} {iso.forces[1]:>10.4g} "
                  f"{iso.forces[2]:>10.4g} {iso.translation * 1e3:>10.4g}  {'; '.join(iso.flags)}")
        print(f"  {len(r.flagged)} of {len(r.isolators)} isolators flagged\n")


def _cmd_forcing(args: argparse.Namespace) -> None:
    checks = load(args.file).check_forcing()
    if args.json:
        _print_json({"forcing": [{
            "name": c.forcing.name, "frequency_hz": c.forcing.frequency_hz,
            "nearest": [{"mode": k + 1, "frequency_hz": f, "ratio": r} for k, f, r in c.nearest],
            "warnings": c.warnings, "transmissibility": c.transmissibility,
            "isolation_db": c.isolation_db, "transmitted": c.transmitted,
            "summed_vertical_force": c.summed_vertical_force} for c in checks]}, indent=1)
        return
    if not checks:
        print("the model file has no [[forcing]] entries")
    for c in checks:
        near = ", ".join(f"mode {k + 1} at {f:.4g} Hz (ratio {r:.3f})" for k, f, r in c.nearest)
        isolation = (f"isolation {c.isolation_db:.1f} dB" if np.isfinite(c.isolation_db)
                     else "isolation undefined (the load's resultant is zero)")
        print(f"{c.forcing.name}: {c.forcing.frequency_hz:.4g} Hz; nearest {near}; {isolation}")
        for warning in c.warnings:
            print(f"  warning: {warning}")


_FIGURE_FORMATS = (".png", ".svg", ".pdf")
#: Options of `vibiso plot` that mean nothing for a --what.
_PLOT_UNUSED = {"modes": ("input", "freq", "log", "kind", "component"),
                "frf": ("mode", "component"), "transmitted": ("mode", "output", "kind")}


def _cmd_plot(args: argparse.Namespace) -> None:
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
        raise VibisoError('vibiso plot needs matplotlib: pip install "vibiso[plot]"') from None
    from . import plot
    from .analysis.response import default_frequencies

    system = load(args.file)
    first = system.bodies[0].name
    forcing_hz = [f.frequency_hz for f in system.forcing]
    if args.what == "modes":
        modes = system.modes()
        if args.mode is None:
            fig = plot.plot_mode_grid(modes, dofs=args.output)
        elif not 1 <= args.mode <= len(modes):
            raise VibisoError(f"--mode: the model has modes 1 to {len(modes)}, got {args.mode}")
        else:
            fig = plot.plot_modes(modes, mode=args.mode - 1, dofs=args.output).figure
    else:
        freq = (_frequencies(args.freq, args.log) if args.freq
                else default_frequencies(system.modes().frequencies_hz, forcing_hz))
        _within_reach(system, freq)
        inputs = args.input or [f"{first}.Fz"]
        if args.what == "frf":
            result = system.frf(freq, inputs=inputs, outputs=args.output or [f"{first}.z"],
                                kind=args.kind or "receptance")
            fig = plot.plot_frf(result, forcing_hz=forcing_hz).figure
        else:
            result = system.transmitted_forces(freq, dict.fromkeys(inputs, 1.0))
            fig = plot.plot_transmitted(result, component=args.component or "Fz",
                                        forcing_hz=forcing_hz).figure
    try:
        fig.savefig(args.figure)
    except OSError as err:
        raise VibisoError(f"-o: cannot write {args.figure}: {err.strerror or err}") from None


def _progress(total: int, what: str):
    """A progress bar that appears after a second, and only on a terminal."""
    from tqdm import tqdm
    return tqdm(total=total, desc=what, delay=1.0, disable=None, file=sys.stderr, leave=False)


#: Frequencies per chunk when a sweep reports progress.
_SWEEP_CHUNK = 500


def _sweep(compute, freq: np.ndarray, what: str):
    """Run ``compute(frequencies)`` in chunks with a progress bar; join the results."""
    parts = []
    with _progress(len(freq), what) as bar:
        for start in range(0, len(freq), _SWEEP_CHUNK):
            chunk = freq[start:start + _SWEEP_CHUNK]
            parts.append(compute(chunk))
            bar.update(len(chunk))
    if len(parts) == 1:
        return parts[0]
    return dataclasses.replace(parts[0], frequencies_hz=freq,
                               values=np.concatenate([p.values for p in parts]))


def _defined(values: np.ndarray, freq: np.ndarray, what: str) -> None:
    """Refuse to print a sweep with nan in it; say where, and the likely cause."""
    bad = np.isnan(values).reshape(len(freq), -1).any(axis=1)
    if bad.any():
        where = ", ".join(f"{f:.10g}" for f in freq[bad][:5]) + (", ..." if bad.sum() > 5 else "")
        raise VibisoError(f"{what}: the response is undefined (nan) at {where} Hz, as for an "
                          "undamped model driven exactly at a natural frequency; give the "
                          "isolators a loss_factor or damping, or leave that frequency out of "
                          "--freq")


def _cmd_report(args: argparse.Namespace) -> None:
    try:
        import jinja2  # noqa: F401  (only to fail here, with the fix, when missing)
        import plotly  # noqa: F401  (likewise)

        from .report import STEPS, write_report
    except ImportError:
        raise VibisoError('vibiso report needs the "report" extra: '
                          'pip install "vibiso[report]"') from None
    if Path(args.output).suffix.lower() not in (".html", ".htm"):
        raise VibisoError(f'-o: the report is an HTML file; name it *.html, got "{args.output}"')
    system = load(args.file)
    with _progress(len(STEPS), "report") as bar:
        try:
            write_report(system, args.output, source=args.file,
                         on_step=lambda step: bar.update(1))
        except VibisoError as err:
            raise VibisoError(f"-o: {err}") from None


def _cmd_export(args: argparse.Namespace) -> None:
    from .io.nastran import write_bdf

    if args.sol != 111 and (args.input or args.freq):
        raise VibisoError("--input and --freq go with --sol 111 (frequency response)")
    system = load(args.file)
    freq = _frequencies(args.freq, args.log) if args.freq else None
    try:
        write_bdf(system, args.output, sol=args.sol, frequencies_hz=freq, nmodes=args.nmodes,
                  inputs=args.input)
    except OSError as err:
        raise VibisoError(f"-o: cannot write {args.output}: {err.strerror or err}") from None


class _Version(argparse.Action):
    """``--version``: the version is looked up (in the installed metadata) only when asked."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS,
                 help=None):
        super().__init__(option_strings=option_strings, dest=dest, default=default, nargs=0,
                         help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        from . import __version__

        print(f"vibiso {__version__}")
        parser.exit()


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="vibiso", description="Machinery vibration isolation by the generalised matrix "
        "method: modes, FRFs and forces transmitted to the foundation.")
    parser.add_argument("--version", action=_Version, help="show program's version number and exit")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    modes = sub.add_parser("modes", help="natural frequencies and what moves in each mode")
    modes.add_argument("file", help="TOML model file")
    modes.add_argument("--json", action="store_true", help="print JSON instead of a table")
    modes.set_defaults(handler=_cmd_modes)

    def sweep(name: str, help: str) -> argparse.ArgumentParser:
        cmd = sub.add_parser(name, help=help)
        cmd.add_argument("file", help="TOML model file")
        cmd.add_argument("--input", action="append", required=True, metavar="LOAD",
                         help="unit load <body>.Fx|Fy|Fz|Mx|My|Mz at the body's CoG; repeatable")
        cmd.add_argument("--freq", required=True, metavar="START:STOP:N",
                         help="frequency grid in Hz, e.g. 1:200:400")
        cmd.add_argument("--log", action="store_true", help="log-spaced frequencies")
        fmt = cmd.add_mutually_exclusive_group()
        fmt.add_argument("--json", action="store_true", help="print JSON")
        fmt.add_argument("--csv", action="store_true", help="print CSV")
        return cmd

    frf = sweep("frf", "frequency response between loads and DOFs")
    frf.add_argument("--output", action="append", required=True, metavar="DOF",
                     help="DOF label, e.g. machine.z; repeatable")
    frf.add_argument("--kind", choices=list(KINDS), default="receptance")
    frf.set_defaults(handler=_cmd_frf)

    transmitted = sweep("transmitted", "forces on the foundation from the grounded isolators")
    transmitted.set_defaults(handler=_cmd_transmitted)

    static = sub.add_parser("static", help="static loads and deflections under gravity and "
                            "the load cases, with the isolators that fail their ratings")
    static.add_argument("file", help="TOML model file")
    static.add_argument("--json", action="store_true", help="print JSON instead of tables")
    static.set_defaults(handler=_cmd_static)

    forcing = sub.add_parser("forcing", help="the forcing frequencies against the modes")
    forcing.add_argument("file", help="TOML model file")
    forcing.add_argument("--json", action="store_true", help="print JSON instead of text")
    forcing.set_defaults(handler=_cmd_forcing)

    fig = sub.add_parser("plot", help="a figure (PNG, SVG or PDF) of the modes, an FRF or "
                         "the forces on the foundation")
    fig.add_argument("file", help="TOML model file")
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

    report = sub.add_parser("report", help="the design report: one self-contained HTML file")
    report.add_argument("file", help="TOML model file")
    report.add_argument("-o", "--output", required=True, metavar="HTML",
                        help="the report file to write, e.g. report.html")
    report.set_defaults(handler=_cmd_report)
    export = sub.add_parser("export", help="the model for another program: a Nastran deck "
                            "(SOL 103 modes or SOL 111 frequency response)")
    export.add_argument("file", help="TOML model file")
    export.add_argument("--format", required=True, choices=["nastran"],
                        help="nastran: a large-field bulk-data deck (docs/nastran.md)")
    export.add_argument("-o", "--output", required=True, metavar="BDF",
                        help="the deck to write, e.g. model.bdf")
    export.add_argument("--sol", type=int, choices=[103, 111], default=103,
                        help="103: normal modes (default); 111: modal frequency response")
    export.add_argument("--nmodes", type=int, metavar="N",
                        help="the number of modes to extract; default all (6 per body)")
    export.add_argument("--input", action="append", metavar="LOAD",
                        help="--sol 111: unit load <body>.Fx|Fy|Fz|Mx|My|Mz at the body's CoG, "
                        "one subcase each; repeatable; default <first body>.Fz")
    export.add_argument("--freq", metavar="START:STOP:N",
                        help="--sol 111: frequency grid in Hz (> 0); default 50 log-spaced points "
                        "a decade, whole decades from a decade below the lowest mode to 3x the "
                        "highest, widened to hold the forcing frequencies")
    export.add_argument("--log", action="store_true", help="log-spaced --freq")
    export.set_defaults(handler=_cmd_export)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``vibiso`` command; returns the exit status."""
    args = _parser().parse_args(argv)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", VibisoWarning)
        try:
            args.handler(args)
        except VibisoError as err:
            print(f"vibiso: error: {err}", file=sys.stderr)
            return 1
        except BrokenPipeError:  # the reader (e.g. `| head`) stopped reading: not an error
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return 0
        finally:
            for warning in caught:
                print(f"vibiso: warning: {warning.message}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
