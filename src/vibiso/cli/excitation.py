"""`vibiso response`, `unbalance` and `orders`: real machine excitation, against
frequency or shaft speed (vibiso.analysis.excitation, docs/excitation.md).

Each prints, by default, the sum over the grounded isolators of the
magnitude of the force on the foundation; ``--output LABEL`` shows any of the
response's outputs instead (DOFs, ``<isolator>.deflection.p`` ...,
``<isolator>.force.p`` ..., ``<isolator>.Fx`` ...), and ``--json`` or
``--csv`` writes the whole response (or those outputs) in the schema of
docs/cli.md.
"""

from __future__ import annotations

import argparse

import numpy as np

from ..errors import ModelError, VibisoError
from .common import (
    add_format_arguments,
    add_load_arguments,
    add_model_argument,
    add_speed_arguments,
    add_sweep_arguments,
    defined,
    emit,
    frequencies,
    load_model,
    numbers,
    point_loads,
    print_magnitudes,
    speeds,
    within_reach,
)

__all__ = ["register", "print_response"]

#: The force components the default table sums over the grounded isolators.
SUMMED = ("Fx", "Fy", "Fz")


def print_response(result, outputs: list[str] | None, grid_name: str, grid: np.ndarray,
                   title: str) -> None:
    """The text table of a response: ``outputs`` (magnitudes), by default the sum over
    the grounded isolators of |Fx|, |Fy|, |Fz| on the foundation."""
    from ..model.labels import label_index

    if outputs:
        columns = {label: result.values[:, label_index(result.outputs, label, "output"), 0]
                   for label in outputs}
        print_magnitudes(grid_name, grid, columns, title + "; |output| in m, rad, N, N m")
        return
    if not result.grounded:
        raise VibisoError("the model has no isolator to the ground: name what to show with "
                          "--output")
    forces = result.transmitted_forces()
    columns = {f"sum|{c}|": forces.summed_magnitude(c) for c in SUMMED}
    print_magnitudes(grid_name, grid, columns, f"{title}; sum over {len(forces.isolators)} "
                     "grounded isolators of |force on the foundation|, N")


def _cmd_response(args: argparse.Namespace) -> None:
    from ..analysis.excitation import load_response

    freq = frequencies(args.freq, args.log)
    system = load_model(args)
    within_reach(system, freq)
    loads = point_loads(system, args)
    result = load_response(system, freq, {"load case": loads})
    defined(result.values, freq, "response")
    if emit(result, args, outputs=args.output):
        return
    print_response(result, args.output, "f (Hz)", freq, "response to the load case")


def _unbalance(text: str):
    from ..analysis.excitation import Unbalance

    form, example = "BODY:X,Y,Z:AX,AY,AZ:ME[:PHASE_DEG]", "genset:0.6,0,0.9:1,0,0:0.01"
    parts = text.split(":")
    if len(parts) not in (4, 5) or not parts[0]:
        raise VibisoError(f'--unbalance: expected {form} (e.g. {example}), got "{text}"')
    point = numbers(parts[1], "--unbalance (the point)", 3, "0.6,0,0.9")
    axis = numbers(parts[2], "--unbalance (the spin axis)", 3, "1,0,0")
    me = numbers(parts[3], "--unbalance (m e, kg m)", 1, "0.01")[0]
    phase = numbers(parts[4], "--unbalance (the phase, deg)", 1, "90")[0] if len(parts) == 5 \
        else 0.0
    try:
        return Unbalance(parts[0], point, axis, me, phase)
    except ModelError as err:
        raise VibisoError(f'--unbalance "{text}": {err}') from None


def _cmd_unbalance(args: argparse.Namespace) -> None:
    from ..analysis.excitation import unbalance_response

    rpm = speeds(args.speed, args.log)
    system = load_model(args)
    within_reach(system, rpm / 60, "--speed")
    result = unbalance_response(system, rpm, [_unbalance(text) for text in args.unbalance])
    defined(result.values, rpm, "unbalance")
    if emit(result, args, outputs=args.output):
        return
    print_response(result, args.output, "speed (rpm)", rpm, "rotating unbalance")


def _order(text: str):
    from ..analysis.excitation import EngineOrder

    form = "ORDER:BODY:FX,FY,FZ[:MX,MY,MZ[:X,Y,Z]]"
    example = "2:genset:0,0,1200:800,0,0"
    parts = text.split(":")
    if len(parts) not in (3, 4, 5) or not parts[1]:
        raise VibisoError(f'--order: expected {form} (e.g. {example}), got "{text}"')
    order = numbers(parts[0], "--order (the order)", 1, "2")[0]
    force = numbers(parts[2], "--order (the force, N)", 3, "0,0,1200")
    moment = numbers(parts[3], "--order (the moment, N m)", 3, "800,0,0") if len(parts) > 3 \
        else np.zeros(3)
    point = numbers(parts[4], "--order (the point, m)", 3, "0,0,0.9") if len(parts) > 4 \
        else None
    try:
        return EngineOrder(order, parts[1], force=force, moment=moment, point=point)
    except ModelError as err:
        raise VibisoError(f'--order "{text}": {err}') from None


def _cmd_orders(args: argparse.Namespace) -> None:
    from ..analysis.excitation import order_response

    rpm = speeds(args.speed, args.log)
    orders = [_order(text) for text in args.order]
    system = load_model(args)
    within_reach(system, rpm * max(o.order for o in orders) / 60, "--speed")
    result = order_response(system, rpm, orders)
    defined(result.values, rpm, "orders")
    if emit(result, args, outputs=args.output):
        return
    title = (f"engine orders {', '.join(result.inputs)}: RMS over the orders (orders of "
             "different numbers add in power)")
    if args.output:
        columns = {label: result.rms_motion(label) for label in args.output}
        print_magnitudes("speed (rpm)", rpm, columns, title + "; displacement, m or rad")
        return
    if not result.grounded:
        raise VibisoError("the model has no isolator to the ground: name the DOFs to show "
                          "with --output")
    rms = result.rms_transmitted()
    columns = {f"sum rms {c}": rms[:, :, n].sum(axis=1) for n, c in enumerate(SUMMED)}
    print_magnitudes("speed (rpm)", rpm, columns, title + "; sum over the grounded isolators "
                     "of the RMS force on the foundation, N")


def _outputs(cmd: argparse.ArgumentParser, what: str) -> None:
    cmd.add_argument("--output", action="append", metavar="LABEL",
                     help=f"show (or write) only this output: {what}; repeatable")


def register(sub: argparse._SubParsersAction) -> None:
    """Add `vibiso response`, `unbalance` and `orders`."""
    response = sub.add_parser("response", help="response of every DOF and isolator to a load "
                              "case of point loads, and the forces on the foundation")
    add_model_argument(response)
    add_load_arguments(response)
    add_sweep_arguments(response)
    _outputs(response, "a DOF (machine.z), <isolator>.deflection.p ..., <isolator>.force.p "
             "..., or <isolator>.Fx ... on the foundation")
    add_format_arguments(response)
    response.set_defaults(handler=_cmd_response)

    unbalance = sub.add_parser("unbalance", help="response to rotating unbalance against shaft "
                               "speed")
    add_model_argument(unbalance)
    unbalance.add_argument("--unbalance", action="append", required=True,
                           metavar="BODY:X,Y,Z:AX,AY,AZ:ME[:PHASE_DEG]",
                           help="m e (kg m) on a shaft through the point X,Y,Z along the axis "
                           "AX,AY,AZ; repeatable (they turn together)")
    add_speed_arguments(unbalance)
    _outputs(unbalance, "as for vibiso response")
    add_format_arguments(unbalance)
    unbalance.set_defaults(handler=_cmd_unbalance)

    orders = sub.add_parser("orders", help="response to engine orders against shaft speed")
    add_model_argument(orders)
    orders.add_argument("--order", action="append", required=True,
                        metavar="ORDER:BODY:FX,FY,FZ[:MX,MY,MZ[:X,Y,Z]]",
                        help="an engine order: peak force (N) and moment (N m), global axes, at "
                        "the point (default the CoG), at ORDER x rpm / 60 Hz; repeatable")
    add_speed_arguments(orders)
    _outputs(orders, "the table shows a DOF's RMS displacement; JSON and CSV any output of "
             "vibiso response")
    add_format_arguments(orders)
    orders.set_defaults(handler=_cmd_orders)
