"""`vibiso decoupling`: principal axes, TRA, elastic centre and mode purity for each body."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

import numpy as np

from ..errors import VibisoError
from .common import add_model_argument, load_model, print_json

if TYPE_CHECKING:
    from .. import DecouplingCheck, Plan, PrincipalAxes, System, TorqueRollAxis

__all__ = ["register"]


def _numbers(text: str, count: int, option: str, example: str) -> list[float]:
    try:
        values = [float(part) for part in text.split(",")]
    except ValueError:
        values = []
    if len(values) != count or not all(np.isfinite(values)):
        raise VibisoError(f'{option}: expected {count} comma-separated numbers (e.g. {example}), '
                          f'got "{text}"')
    return values


def _frame(text: str) -> str | list[list[float]]:
    if text in ("global", "principal", "tra"):
        return text
    if "," not in text:  # a misspelt name: the library's message lists the frames
        return text
    values = _numbers(text, 9, "--frame", "1,0,0,0,1,0,0,0,1 for axes 1, 2, 3 in turn")
    return [values[0:3], values[3:6], values[6:9]]


def _torque(text: str | None) -> str | list[float] | None:
    if text is None or text in ("x", "y", "z"):
        return text
    return _numbers(text, 3, "--torque-axis", "1,0,0, or x")


def _vec(v) -> list[float]:
    return [float(x) for x in np.asarray(v).ravel()]


def _fmt(v) -> str:
    """A vector for the text output; -0 printed as 0."""
    return "[" + ", ".join(f"{x + 0.0:.4g}" for x in np.round(np.asarray(v, float), 12)) + "]"


def _body_report(system: System, name: str, frame: str | list[list[float]],
                 torque: str | list[float] | None, tolerance: float, plan: Plan
                 ) -> tuple[PrincipalAxes, TorqueRollAxis | None, DecouplingCheck]:
    from .. import check_decoupling, principal_axes, torque_roll_axis

    principal = principal_axes(system, name, plan=plan)
    tra = None if torque is None else torque_roll_axis(system, torque, name, plan=plan)
    check = check_decoupling(system, name, frame=frame, torque_axis=torque, tolerance=tolerance,
                             plan=plan)
    return principal, tra, check


def _cmd_decoupling(args: argparse.Namespace) -> None:
    from .. import Plan, frame_energy, solve_modes

    system = load_model(args)
    plan = Plan(system)  # one plan for the command's analyses
    frame, torque = _frame(args.frame), _torque(args.torque_axis)
    names = [args.body] if args.body else [b.name for b in system.bodies
                                           if not b.intermediate_of]
    reports = [(name, *_body_report(system, name, frame, torque, args.tolerance, plan))
               for name in names]
    modes = solve_modes(system, plan=plan)
    energy = frame_energy(system, modes, frame=frame, torque_axis=torque, plan=plan)
    if args.json:
        print_json({
            "frame": energy.frame,
            "bodies": [{
                "name": name,
                "cog": _vec(principal.point),
                "principal_moments": _vec(principal.moments),
                "principal_axes": principal.axes.T.tolist(),
                "torque_roll_axis": None if tra is None else {
                    "torque": _vec(tra.torque), "direction": _vec(tra.direction),
                    "angle_deg": tra.angle_deg},
                "frame_axes": check.axes.T.tolist(),
                "elastic_centre": {
                    "point": _vec(check.elastic_centre.point),
                    "exact": check.elastic_centre.exact,
                    "residual_m": float(np.abs(check.elastic_centre.residual).max()),
                    "force_lines": check.elastic_centre.force_lines.T.tolist(),
                    "translation_axes": check.elastic_centre.translation_axes.T.tolist(),
                    "elastic_axes": check.elastic_centre.elastic_axes.T.tolist(),
                    "torque_lines": check.elastic_centre.torque_lines.T.tolist()},
                "decoupled": check.decoupled,
                "decoupled_dofs": list(check.decoupled_dofs),
                "terms": [list(term) for term in check.terms],
                "reasons": list(check.reasons),
            } for name, principal, tra, check in reports],
            "frequencies_hz": modes.frequencies_hz.tolist(),
            "dof_labels": list(energy.dof_labels),
            "kinetic_energy": energy.kinetic_energy.tolist(),
        }, indent=1)
        return
    for name, principal, tra, check in reports:
        centre = check.elastic_centre
        print(f'body "{name}"  (CoG {_fmt(principal.point)} m)')
        print(f"  principal moments {_fmt(principal.moments)} kg m^2 about axes "
              + ", ".join(_fmt(a) for a in principal.axes.T))
        if tra is not None:
            print(f"  torque-roll axis for a torque along {_fmt(tra.torque)}: "
                  f"{_fmt(tra.direction)}, {tra.angle_deg:.3g} deg from the torque")
        kind = "exact" if centre.exact else \
            f"nearest point, none exact: residual {np.abs(centre.residual).max():.3g} m"
        print(f"  elastic centre {_fmt(centre.point)} m ({kind})")
        for d, line in zip(centre.translation_axes.T, centre.force_lines.T):
            print(f"    force along {_fmt(d)} translates purely through {_fmt(line)} m")
        print(f"  {check.frame} frame: "
              + ("decoupled" if check.decoupled else
                 f"decoupled DOFs {', '.join(check.decoupled_dofs) or 'none'}"))
        for reason in check.reasons:
            print(f"    {reason}")
        for kind_, i, j, value in check.terms[:6]:
            print(f"    {kind_} {i}<-{j}: {value:+.3g}")
    print(f"\nkinetic energy by DOF, {energy.frame} frame")
    print(f"{'mode':>4}  {'f (Hz)':>9}  dominant DOFs")
    for k in range(len(modes)):
        column = energy.kinetic_energy[:, k]
        order = np.argsort(-column)[:3]
        print(f"{k + 1:>4}  {modes.frequencies_hz[k]:>9.2f}  "
              + ", ".join(f"{energy.dof_labels[j]} {100 * column[j]:.1f}%" for j in order))


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``decoupling`` subcommand."""
    cmd = sub.add_parser("decoupling", help="principal axes, torque-roll axis, elastic centre "
                         "and whether the mounting decouples each body's modes")
    add_model_argument(cmd)
    cmd.add_argument("--frame", default="principal", metavar="global|principal|tra|AXES",
                     help="frame of the DOFs: the global axes, each body's principal axes "
                     "(default), its torque-roll-axis frame (needs --torque-axis), or three "
                     "axes as 9 comma-separated numbers")
    cmd.add_argument("--torque-axis", metavar="x|y|z|X,Y,Z",
                     help="direction of the torque (global), for the torque-roll axis")
    cmd.add_argument("--body", help="only this body (default every body that is not an "
                     "intermediate mass)")
    cmd.add_argument("--tolerance", type=float, default=1e-6,
                     help="largest relative coupling counted as zero (default 1e-6)")
    cmd.add_argument("--json", action="store_true", help="print JSON instead of text")
    cmd.set_defaults(handler=_cmd_decoupling)
