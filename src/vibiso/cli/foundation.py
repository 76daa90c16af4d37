"""`vibiso foundation` and `vibiso insertion-loss`: the machine on the model file's
flexible ``[foundation]``, or the mounting against a rigid one (docs/foundation.md)."""

from __future__ import annotations

import argparse

from ..errors import ModelError, VibisoError
from .common import (
    add_format_arguments,
    add_model_argument,
    add_sweep_arguments,
    emit,
    frequencies,
    load_case,
    load_model,
    numbers,
    print_magnitudes,
    within_reach,
)

__all__ = ["register"]

#: What `vibiso insertion-loss` compares, on a flexible and on a rigid foundation.
FLEXIBLE_MEASURES = ("power", "velocity", "force")
RIGID_MEASURES = ("force", "moment", "Fx", "Fy", "Fz", "Mx", "My", "Mz")


def _foundation(args: argparse.Namespace, system):
    foundation = system.foundation  # the model file's [foundation], built by vibiso.load
    if foundation is None:
        from ..io import load_foundation

        load_foundation(args.file, system)  # a UFF foundation without pyuff: names the extra
        raise VibisoError(f"{args.file}: the model file has no [foundation] table (see "
                          "docs/model-file.md); on a rigid foundation use vibiso transmitted, "
                          "or vibiso insertion-loss --rigid")
    from ..analysis.foundation.interface import attachments

    try:  # the points against the grounded isolators, the mistake named in the file
        attachments(system, foundation)
    except ModelError as err:
        raise ModelError(err.message, file=args.file, key=err.key) from None
    return foundation


def _inputs(args: argparse.Namespace) -> dict[str, float]:
    return load_case(args.input)


def _cmd_foundation(args: argparse.Namespace) -> None:
    from ..analysis.foundation import foundation_response

    freq = frequencies(args.freq, args.log)
    system = load_model(args)
    within_reach(system, freq)
    foundation = _foundation(args, system)
    result = foundation_response(system, foundation, freq, _inputs(args))
    if emit(result, args, outputs=args.output):
        return
    if args.output:
        from ..model.labels import label_index

        chosen = {o: result.values[:, label_index(result.outputs, o, "output"), 0]
                  for o in args.output}
        print_magnitudes("f (Hz)", freq, chosen, "on the flexible foundation; |output| in "
                         "N, N m, m, rad")
        return
    columns = {"input power (W)": result.input_power,
               "power in (W)": result.total_power}
    columns.update({f"sum|{c}| (N)": abs(result.component(c)).sum(axis=1)
                    for c in ("Fx", "Fy", "Fz")})
    print_magnitudes("f (Hz)", freq, columns,
                     f"on the flexible foundation ({len(result.points)} points): power from the "
                     "load and into the foundation, and the summed force on it")


def _cmd_insertion(args: argparse.Namespace) -> None:
    from ..analysis.foundation import insertion_loss, rigid_insertion_loss

    freq = frequencies(args.freq, args.log)
    system = load_model(args)
    within_reach(system, freq)
    inputs = _inputs(args)
    if args.rigid:
        if args.body is not None:
            raise VibisoError("--body goes with the flexible foundation (the body bolted to "
                              "it), not --rigid")
        measure = args.measure or "force"
        if measure not in RIGID_MEASURES:
            raise VibisoError(f'--measure {measure}: on a rigid foundation compare one of '
                              f"{', '.join(RIGID_MEASURES)}")
        about = (0.0, 0.0, 0.0) if args.about is None else numbers(args.about, "--about", 3,
                                                                       "0,0,0")
        result = rigid_insertion_loss(system, freq, inputs, measure=measure, about=about)
        where = "a rigid foundation"
    else:
        if args.about is not None:
            raise VibisoError("--about goes with --rigid (the resultant moment's point)")
        measure = args.measure or "power"
        if measure not in FLEXIBLE_MEASURES:
            raise VibisoError(f'--measure {measure}: on the flexible foundation compare one of '
                              f"{', '.join(FLEXIBLE_MEASURES)} (with --rigid: "
                              f"{', '.join(RIGID_MEASURES)})")
        foundation = _foundation(args, system)
        result = insertion_loss(system, foundation, freq, inputs, measure=measure,
                                body=args.body)
        where = "the model file's flexible foundation, against the machine bolted to it"
    if emit(result, args):
        return
    width = 12
    print(f"insertion loss of the mounting ({result.measure}) on {where}, dB")
    print(f"{'f (Hz)':>11}  {'IL (dB)':>{width}}")
    for f, value in zip(freq, result.values_db):
        print(f"{f:>11.4f}  {value:>{width}.2f}")


def register(sub: argparse._SubParsersAction) -> None:
    """Add `vibiso foundation` and `vibiso insertion-loss`."""
    def command(name: str, help: str) -> argparse.ArgumentParser:
        cmd = sub.add_parser(name, help=help)
        add_model_argument(cmd)
        cmd.add_argument("--input", action="append", required=True, metavar="LOAD[=AMPLITUDE]",
                         help="a load <body>.Fx|Fy|Fz|Mx|My|Mz at the body's CoG (default 1); "
                         "repeatable, summed into one load case")
        add_sweep_arguments(cmd)
        add_format_arguments(cmd)
        return cmd

    foundation = command("foundation", "the machine on the model file's flexible [foundation]: "
                         "forces, motion and power at its points")
    foundation.add_argument("--output", action="append", metavar="LABEL",
                            help="show (or write) only this output: <point>.Fx ... (force on "
                            "the foundation), <point>.x ... (its motion), or a DOF; repeatable")
    foundation.set_defaults(handler=_cmd_foundation)

    insertion = command("insertion-loss", "insertion loss of the mounting: on the model "
                        "file's [foundation] against the machine bolted to it, or on a rigid "
                        "foundation (--rigid)")
    insertion.add_argument("--rigid", action="store_true",
                           help="on a rigid foundation: the resultant force or moment against "
                           "the applied load's")
    insertion.add_argument("--measure", metavar="MEASURE",
                           help=f"flexible: {', '.join(FLEXIBLE_MEASURES)} (default power); "
                           f"--rigid: {', '.join(RIGID_MEASURES)} (default force)")
    insertion.add_argument("--body", metavar="BODY",
                           help="the body bolted to the foundation (default the loaded one)")
    insertion.add_argument("--about", metavar="X,Y,Z",
                           help="--rigid: the point of the resultant moment (default the origin)")
    insertion.set_defaults(handler=_cmd_insertion)
