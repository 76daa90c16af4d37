"""`vibiso base` and `vibiso random`: the foundation moves, harmonically or at random
(vibiso.analysis.base_motion and random_vibration, docs/excitation.md)."""

from __future__ import annotations

import argparse

import numpy as np

from ..errors import VibisoError
from ..model.labels import DOF_NAMES, label_index, split_label
from .common import (
    add_format_arguments,
    add_load_arguments,
    add_model_argument,
    add_sweep_arguments,
    defined,
    emit,
    frequencies,
    load_model,
    numbers,
    point_loads,
    print_magnitudes,
    within_reach,
)

__all__ = ["register"]


def _motion(args: argparse.Namespace):
    """The --acceleration or --at base motion, or None for the unit accelerations."""
    from ..analysis.base_motion import BaseMotion

    about = np.zeros(3) if args.about is None else numbers(args.about, "--about", 3, "0,0,0")
    if args.acceleration is not None and args.at:
        raise VibisoError("give --acceleration (the whole foundation) or --at (per isolator), "
                          "not both")
    if args.acceleration is not None:
        return BaseMotion(acceleration=numbers(args.acceleration, "--acceleration", 6,
                                               "0,0,1,0,0,0"), about=about)
    if args.at:
        if args.about is not None:
            raise VibisoError("--about goes with --acceleration (the rigid foundation's "
                              "rotations), not --at")
        points = {}
        for text in args.at:
            name, sep, values = text.partition(":")
            if not sep or not name:
                raise VibisoError(f'--at: expected ISOLATOR:AX,AY,AZ[,RX,RY,RZ] (e.g. '
                                  f'L1:0,0,1), got "{text}"')
            points[name] = numbers(values, f"--at {name}", (3, 6), "0,0,1")
        return BaseMotion(points=points)
    return None


def _default_outputs(system) -> list[str]:
    """The translations of every body that is not an intermediate mass."""
    return [f"{b.name}.{d}" for b in system.bodies if b.intermediate_of is None
            for d in DOF_NAMES[:3]]


def _cmd_base(args: argparse.Namespace) -> None:
    from ..analysis.base_motion import acceleration_transmissibility, base_motion_response

    freq = frequencies(args.freq, args.log)
    if freq[0] <= 0:
        raise VibisoError("--freq: base motion needs frequencies > 0 Hz (the ground's "
                          "displacement is -a / w^2)")
    system = load_model(args)
    within_reach(system, freq)
    motion = _motion(args)
    if motion is None:
        about = (0.0, 0.0, 0.0) if args.about is None else numbers(args.about, "--about", 3,
                                                                       "0,0,0")
        result = acceleration_transmissibility(system, freq, about=about)
    else:
        result = base_motion_response(system, freq, motion)
    defined(result.values, freq, "base")
    if emit(result, args, outputs=args.output):
        return
    outputs = args.output or _default_outputs(system)
    if motion is None:
        # each DOF against the foundation's acceleration in the same direction
        columns = {f"{o}/ground.{split_label(o)[1]}":
                   result.motion(o, f"ground.{split_label(o)[1]}", kind="acceleration")
                   for o in outputs}
        title = "acceleration transmissibility: |body acceleration / foundation acceleration|"
    else:
        columns = {o: result.motion(o, kind="acceleration") for o in outputs}
        title = "absolute acceleration of the bodies, m/s^2 (rad/s^2)"
    print_magnitudes("f (Hz)", freq, columns, title)


def _cmd_random(args: argparse.Namespace) -> None:
    from ..analysis.random_vibration import random_response

    if args.psd_file is not None:
        from ..io.psd_csv import read_psd_csv

        if args.freq is not None or args.psd is not None:
            raise VibisoError("--psd-file gives the grid and the PSD: leave out --freq and --psd")
        freq, psd = read_psd_csv(args.psd_file)
    else:
        if args.psd is None or args.freq is None:
            raise VibisoError("give the input PSD: --psd S (white, per Hz) with --freq, or "
                              "--psd-file FILE.csv (columns frequency_hz, psd)")
        freq = frequencies(args.freq, args.log)
        psd = numbers(args.psd, "--psd", 1, "0.01")[0]
        if psd < 0:
            raise VibisoError(f'--psd: a PSD is >= 0, got "{args.psd}"')
    system = load_model(args)
    within_reach(system, freq)
    motion = _motion(args)
    force = bool(args.input or args.force or args.moment)
    if (motion is None) == (not force):
        raise VibisoError("give one random input: a base acceleration (--acceleration or --at, "
                          "(m/s^2)^2/Hz) or a load case (--input, --force, --moment; N^2/Hz)")
    if motion is not None and freq[0] <= 0:
        raise VibisoError("random base motion needs frequencies > 0 Hz")
    excitation = motion if motion is not None else point_loads(system, args)
    result = random_response(system, freq, psd, excitation)
    defined(result.values, freq, "random")
    if emit(result, args, outputs=args.output):
        return
    unit = "(m/s^2)^2/Hz base acceleration" if motion is not None else "N^2/Hz load"
    grid = (f"{len(freq)} frequencies, {freq[0]:g} to {freq[-1]:g} Hz; input PSD "
            f"{'white' if np.ptp(result.input_psd) == 0 else 'tabulated'}, {unit}")
    if args.output:
        print(f"RMS over {grid}")
        rms = dict(zip(result.outputs, result.rms))

        for label in args.output:
            label_index(result.outputs, label, "output")
            print(f"  {label:<28} {rms[label]:>12.5e}")
        return
    print(f"RMS over {grid}")
    print(f"  {'DOF':<28} {'displacement':>12} {'acceleration':>12}")
    for label in _default_outputs(system):
        print(f"  {label:<28} {result.motion_rms(label):>12.5e} "
              f"{result.motion_rms(label, 'acceleration'):>12.5e}")
    print(f"  {'isolator':<28} " + " ".join(f"{'defl. ' + a:>12}" for a in "pqr"))
    for name in result.isolators:
        print(f"  {name:<28} " + " ".join(f"{v:>12.5e}" for v in result.deflection_rms(name)[:3]))
    if result.grounded:
        transmitted = result.transmitted_rms()
        print(f"  {'on the foundation':<28} " + " ".join(f"{c:>12}" for c in ("Fx", "Fy", "Fz")))
        for n, name in enumerate(result.grounded):
            print(f"  {name:<28} " + " ".join(f"{v:>12.5e}" for v in transmitted[n, :3]))


def _base_arguments(cmd: argparse.ArgumentParser) -> None:
    cmd.add_argument("--acceleration", metavar="AX,AY,AZ,RX,RY,RZ",
                     help="the rigid foundation's acceleration, m/s^2 and rad/s^2, about --about")
    cmd.add_argument("--at", action="append", metavar="ISOLATOR:AX,AY,AZ[,RX,RY,RZ]",
                     help="the ground's acceleration at a grounded isolator's point_b (the "
                     "others stand still); repeatable")
    cmd.add_argument("--about", metavar="X,Y,Z",
                     help="the point the foundation's rotations are about (default the origin)")


def register(sub: argparse._SubParsersAction) -> None:
    """Add `vibiso base` and `vibiso random`."""
    base = sub.add_parser("base", help="base motion: the acceleration transmissibility, or "
                          "the response to a given foundation acceleration")
    add_model_argument(base)
    add_sweep_arguments(base)
    _base_arguments(base)
    base.add_argument("--output", action="append", metavar="LABEL",
                      help="show (or write) only this output; the table takes DOFs (default "
                      "every body's x, y, z); repeatable")
    add_format_arguments(base)
    base.set_defaults(handler=_cmd_base)

    random = sub.add_parser("random", help="random vibration: RMS responses to a PSD of base "
                            "acceleration or of a load")
    add_model_argument(random)
    add_sweep_arguments(random, required=False)
    random.add_argument("--psd", metavar="S",
                        help="a white one-sided PSD per Hz on the --freq grid: (m/s^2)^2/Hz of "
                        "base acceleration, or N^2/Hz of the load")
    random.add_argument("--psd-file", metavar="FILE.csv",
                        help="a tabulated PSD, columns frequency_hz, psd: its rows are the grid")
    _base_arguments(random)
    add_load_arguments(random)
    random.add_argument("--output", action="append", metavar="LABEL",
                        help="show (or write) only this output's RMS (PSD); repeatable")
    add_format_arguments(random)
    random.set_defaults(handler=_cmd_random)
