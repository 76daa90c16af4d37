"""`vibiso modes`, `frf`, `transmitted`, `static` and `forcing`: the analyses as tables."""

from __future__ import annotations

import argparse

import numpy as np

from ..errors import VibisoError
from ..model.labels import DOF_NAMES, LOAD_NAMES
from .common import (
    KINDS,
    add_format_arguments,
    add_model_argument,
    add_sweep_arguments,
    defined,
    emit,
    frequencies,
    hz,
    load_case,
    load_model,
    numbers,
    sweep,
    within_reach,
)

__all__ = ["register"]


def _cmd_modes(args: argparse.Namespace) -> None:
    from .. import Plan, solve_modes

    system = load_model(args)
    plan = Plan(system)  # one plan for the command's analyses
    modes = solve_modes(system, plan=plan)
    if args.effective_mass:
        from .. import effective_mass

        about = None if args.about is None else numbers(args.about, "--about", 3, "0,0,0.5")
        mass = effective_mass(system, modes, about=about, plan=plan)
        if emit(mass, args, indent=1):
            return
        print(f"effective mass, % of the total, about [{', '.join(f'{v:g}' for v in mass.about)}]")
        print(f"{'mode':>4}  {'f (Hz)':>9}  " + "  ".join(f"{d:>6}" for d in DOF_NAMES))
        for k in range(len(modes)):
            cells = "  ".join(f"{100 * v:>6.1f}" for v in mass.mass_fractions[:, k])
            print(f"{k + 1:>4}  {modes.frequencies_hz[k]:>9.2f}  {cells}")
        return
    if emit(modes, args, indent=1):
        return
    dominant = [", ".join(f"{label} {100 * share:.0f}%" for label, share
                          in modes.dominant_dofs(k)[:3]) for k in range(len(modes))]
    heading = "dominant DOFs (kinetic energy)"
    # as wide as the longest entry, so that every description starts in one column
    width = max(len(heading), *map(len, dominant))
    print(f"{'mode':>4}  {'f (Hz)':>9}  {heading:<{width}}  description")
    for k in range(len(modes)):
        print(f"{k + 1:>4}  {modes.frequencies_hz[k]:>9.2f}  {dominant[k]:<{width}}  "
              f"{modes.descriptions[k]}")


def _cmd_frf(args: argparse.Namespace) -> None:
    from .. import Plan, frf

    freq = frequencies(args.freq, args.log)
    system = load_model(args)
    within_reach(system, freq)
    plan = Plan(system)  # every chunk of the sweep shares its factorisations and modes
    result = sweep(lambda f: frf(system, f, inputs=args.input, outputs=args.output,
                                 kind=args.kind, plan=plan), freq, "frf")
    defined(result.values, freq, "frf")
    if emit(result, args):
        return
    pairs = [(o, i) for o in range(len(result.outputs)) for i in range(len(result.inputs))]
    names = [f"{result.outputs[o]}/{result.inputs[i]}" for o, i in pairs]
    print(f"{result.kind}; columns: |H| and phase (deg)")
    print(f"{'f (Hz)':>11}  " + "  ".join(f"{n:>30}" for n in names))
    for f, row in zip(freq, result.values):
        cells = [f"{abs(row[o, i]):>18.6e} {np.degrees(np.angle(row[o, i])):>+11.2f}"
                 for o, i in pairs]
        print(f"{hz(f)}  " + "  ".join(cells))


def _cmd_transmitted(args: argparse.Namespace) -> None:
    from .. import Plan, transmitted_forces

    freq = frequencies(args.freq, args.log)
    excitation = load_case(args.input)
    system = load_model(args)
    within_reach(system, freq)
    plan = Plan(system)  # every chunk of the sweep shares its factorisations and modes
    about = (0.0, 0.0, 0.0) if args.about is None else numbers(args.about, "--about", 3,
                                                                   "0,0,0.5")
    if args.summary:
        from .. import TransmittedSummary
        from ..analysis.response import transmitted_summary

        summary = transmitted_summary(system, freq, excitation, about=about, plan=plan)
        assert isinstance(summary, TransmittedSummary)  # one load case: one summary
        defined(summary.resultant, freq, "transmitted")
        if emit(summary, args):
            return
        print(f"force on the foundation per {_case_text(excitation)}; sum over "
              f"{len(summary.isolators)} grounded isolators of |component|, and the resultant "
              f"about [{', '.join(f'{v:g}' for v in summary.about)}]")
        print(f"{'f (Hz)':>11}  " + "  ".join(f"{'sum|' + c + '|':>12}" for c in LOAD_NAMES)
              + "  " + "  ".join(f"{'|R.' + c + '|':>12}" for c in LOAD_NAMES))
        for n, f in enumerate(freq):
            print(f"{hz(f)}  " + "  ".join(f"{v:>12.5e}" for v in summary.summed_magnitude[n])
                  + "  " + "  ".join(f"{abs(v):>12.5e}" for v in summary.resultant[n]))
        return
    if args.about is not None:
        raise VibisoError("--about goes with --summary (the resultant's reference point)")
    result = sweep(lambda f: transmitted_forces(system, f, excitation, plan=plan), freq,
                   "transmitted")
    defined(result.values, freq, "transmitted")
    if emit(result, args):
        return
    summed = {name: result.summed_magnitude(name) for name in result.components}
    print(f"force on the foundation per {_case_text(excitation)}; "
          f"sum over {len(result.isolators)} grounded isolators of |component|")
    print(f"{'f (Hz)':>11}  " + "  ".join(f"{'sum|' + c + '|':>12}" for c in result.components))
    for n, f in enumerate(freq):
        print(f"{hz(f)}  " + "  ".join(f"{summed[c][n]:>12.5e}" for c in result.components))


def _case_text(excitation: dict[str, float]) -> str:
    """A load case for a table's title: ``unit machine.Fz`` or ``250 machine.Fz + ...``."""
    if all(amp == 1.0 for amp in excitation.values()):
        return "unit " + " + ".join(excitation)
    return " + ".join(f"{amp:g} {label}" for label, amp in excitation.items())


def _cmd_static(args: argparse.Namespace) -> None:
    from .. import solve_static

    results = solve_static(load_model(args))
    if emit(results, args, indent=1):
        return
    for r in results:
        # the report's cleaning: round-off of a zero (a symmetric model's lateral force) is 0
        applied = r.clean(r.applied[:3])
        print(f"load case: {r.case}; total applied force "
              f"[{', '.join(f'{v:.5g}' for v in applied)}] N")
        print(f"  {'isolator':<12} {'axial (N)':>11} {'Fq (N)':>10} {'Fr (N)':>10} "
              f"{'defl. (mm)':>10}  flags")
        for iso in r.isolators:
            axial, forces = r.clean(iso.axial_load), r.clean(iso.forces)
            print(f"  {iso.name:<12} {axial:>11.5g} {forces[1]:>10.4g} "
                  f"{forces[2]:>10.4g} {iso.translation * 1e3:>10.4g}  {'; '.join(iso.flags)}")
        print(f"  {len(r.flagged)} of {len(r.isolators)} isolators flagged\n")


def _cmd_forcing(args: argparse.Namespace) -> None:
    from .. import check_forcing

    checks = check_forcing(load_model(args))
    if emit(checks, args, indent=1):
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


def register(sub: argparse._SubParsersAction) -> None:
    """Add this module's subcommands."""
    modes = sub.add_parser("modes", help="natural frequencies and what moves in each mode")
    add_model_argument(modes)
    modes.add_argument("--effective-mass", action="store_true",
                       help="the effective modal masses for base motion along and about x, y, z")
    modes.add_argument("--about", metavar="X,Y,Z",
                       help="--effective-mass: the reference point of the rotations (default "
                       "the centre of mass)")
    add_format_arguments(modes)
    modes.set_defaults(handler=_cmd_modes)

    def sweep(name: str, help: str) -> argparse.ArgumentParser:
        cmd = sub.add_parser(name, help=help)
        add_model_argument(cmd)
        cmd.add_argument("--input", action="append", required=True, metavar="LOAD",
                         help="unit load <body>.Fx|Fy|Fz|Mx|My|Mz at the body's CoG; repeatable "
                         "(transmitted: LOAD=AMPLITUDE, summed into one load case)")
        add_sweep_arguments(cmd)
        add_format_arguments(cmd)
        return cmd

    frf = sweep("frf", "frequency response between loads and DOFs")
    frf.add_argument("--output", action="append", required=True, metavar="DOF",
                     help="DOF label, e.g. machine.z; repeatable")
    frf.add_argument("--kind", choices=list(KINDS), default="receptance")
    frf.set_defaults(handler=_cmd_frf)

    transmitted = sweep("transmitted", "forces on the foundation from the grounded isolators")
    transmitted.set_defaults(handler=_cmd_transmitted)
    transmitted.add_argument("--summary", action="store_true",
                             help="only the summed magnitudes and the resultant force and moment "
                             "(memory does not grow with the number of isolators)")
    transmitted.add_argument("--about", metavar="X,Y,Z",
                             help="--summary: the reference point of the resultant moment "
                             "(default the origin)")

    static = sub.add_parser("static", help="static loads and deflections under gravity and "
                            "the load cases, with the isolators that fail their ratings")
    add_model_argument(static)
    add_format_arguments(static)
    static.set_defaults(handler=_cmd_static)

    forcing = sub.add_parser("forcing", help="the forcing frequencies against the modes")
    add_model_argument(forcing)
    add_format_arguments(forcing)
    forcing.set_defaults(handler=_cmd_forcing)

