"""`vibiso shock`: the transient response to a foundation shock, as peak and limit tables.

    vibiso shock FILE --pulse half-sine --peak-g 15 --duration-ms 11 --direction z [--json]
    vibiso shock FILE --record shock.csv --direction x
    vibiso shock FILE                     (the model's [[shock]] cases)
"""

from __future__ import annotations

import argparse

import numpy as np

from ..errors import VibisoError
from .common import add_model_argument, load_model, print_json

__all__ = ["register", "PULSE_CHOICES"]

#: The pulse shapes (vibiso.model.pulses.PULSE_SHAPES, named here so that the
#: parser is built without importing the analysis; a test checks that they agree).
PULSE_CHOICES = ("half-sine", "haversine", "sawtooth", "trapezoid", "double-half-sine")
_MS = 1e-3


def _direction(text: str) -> str | list[float]:
    """A name (x, -z, rx ...) or comma-separated 3 or 6 numbers."""
    if "," not in text:
        return text
    try:
        return [float(part) for part in text.split(",")]
    except ValueError:
        raise VibisoError(f'--direction: expected a name (x, y, z, -z, rx ...) or 3 or 6 '
                          f'comma-separated numbers, got "{text}"') from None


def _cases(args: argparse.Namespace, system):
    from ..io.shock_record import read_record
    from ..model.pulses import Pulse, Record
    from ..model.shock import ShockCase

    pulse_options = {"peak_g": args.peak_g, "duration_ms": args.duration_ms,
                     "rise_ms": args.rise_ms, "fall_ms": args.fall_ms,
                     "second_peak_g": args.second_peak_g,
                     "second_duration_ms": args.second_duration_ms}
    given = [f"--{key.replace('_', '-')}" for key, value in pulse_options.items()
             if value is not None]
    if args.pulse is None and args.record is None:
        if given:
            raise VibisoError(f"{', '.join(given)} go with --pulse")
        if not system.shock:
            raise VibisoError("the model has no [[shock]] cases; give --pulse SHAPE --peak-g G "
                              "--duration-ms T, or --record FILE.csv")
        return system.shock
    if args.record is not None:
        if given:
            raise VibisoError(f"{', '.join(given)} describe a pulse; --record reads its "
                              "acceleration from the file")
        excitation: Pulse | Record = read_record(args.record)
        name = args.record
    else:
        for option in ("peak_g", "duration_ms"):
            if pulse_options[option] is None:
                raise VibisoError(f"--pulse needs --{option.replace('_', '-')}")
        seconds = {key.replace("_ms", "_s"): value * _MS for key, value in pulse_options.items()
                   if value is not None and key.endswith("_ms")}
        grams = {key: value for key, value in pulse_options.items()
                 if value is not None and key.endswith("_g")}
        excitation = Pulse(args.pulse, **grams, **seconds)
        name = f"{args.pulse} {args.peak_g:g} g {args.duration_ms:g} ms"
    about = [0.0, 0.0, 0.0] if args.about is None else _direction(args.about)
    return (ShockCase(name, excitation, _direction(args.direction), about=about,
                      end_s=None if args.end_ms is None else args.end_ms * _MS,
                      time_step_s=None if args.step_ms is None else args.step_ms * _MS),)


def _summary(result) -> dict:
    from ..model.units import GRAVITY

    return {
        "name": result.name, "method": result.method, "damping": result.damping,
        "direction": result.direction.tolist(), "steps": len(result.times_s) - 1,
        "time_step_s": float(result.times_s[1] - result.times_s[0]),
        "end_s": float(result.times_s[-1]), "gravity": GRAVITY,
        "peaks": [{"quantity": p.quantity, "label": p.label, "value": p.value,
                   "time_s": p.time_s} for p in result.peaks],
        "exceedances": [{"kind": x.kind, "name": x.name, "component": x.component,
                         "peak": x.peak, "limit": x.limit, "ratio": x.ratio,
                         "time_s": x.time_s} for x in result.exceedances],
    }


def _print(result, system) -> None:
    from ..model.units import GRAVITY

    print(f"shock case {result.name}: direction {np.round(result.direction, 4).tolist()}, "
          f"{len(result.times_s) - 1} steps of {1e3 * (result.times_s[1] - result.times_s[0]):.4g}"
          f" ms to {1e3 * result.times_s[-1]:.4g} ms")
    print(f"  method: {result.method}; damping: {result.damping}")
    print(f"  {'body':<16} {'peak |acc| (g)':>14} {'at (ms)':>9}  {'peak rel. disp. (mm)':>20} "
          f"{'at (ms)':>9}   (x, y, z: the largest)")
    for body in system.bodies:
        acc = max((result.peak("absolute acceleration", f"{body.name}.{a}") for a in "xyz"),
                  key=lambda p: abs(p.value))
        disp = max((result.peak("relative displacement", f"{body.name}.{a}") for a in "xyz"),
                   key=lambda p: abs(p.value))
        print(f"  {body.name:<16} {acc.value / GRAVITY:>+14.3f} {1e3 * acc.time_s:>9.3f}  "
              f"{1e3 * disp.value:>+20.3f} {1e3 * disp.time_s:>9.3f}   "
              f"({acc.label.rsplit('.', 1)[1]}, {disp.label.rsplit('.', 1)[1]})")
    print(f"  {'isolator':<16} {'peak |d_pqr| (mm)':>17} {'at (ms)':>9}  {'peak |F_p| (kN)':>15}")
    for n, name in enumerate(result.isolators):
        magnitude = np.linalg.norm(result.deflections[:, n, :3], axis=1)
        k = int(np.argmax(magnitude))
        force = result.peak("isolator force", f"{name}.p")
        print(f"  {name:<16} {1e3 * magnitude[k]:>17.3f} {1e3 * result.times_s[k]:>9.3f}  "
              f"{abs(force.value) / 1e3:>15.3f}")
    if result.points:
        print(f"  {'point':<16} {'peak |u_xyz| (mm)':>17} {'at (ms)':>9}")
        for name in result.points:
            peak = result.peak("point displacement", f"{name}.|xyz|")
            print(f"  {name:<16} {1e3 * peak.value:>17.3f} {1e3 * peak.time_s:>9.3f}")
    if not result.shock_limits:
        print("  limits: none given (max_shock_deflection on isolators, sway_space on points)")
    elif not result.exceedances:
        print(f"  limits: all {len(result.shock_limits)} within their clearance")
    for x in result.exceedances:
        what = "max_shock_deflection" if x.kind == "isolator" else "sway_space"
        print(f"  EXCEEDED: {x.kind} {x.name} {x.component}: {1e3 * x.peak:.3f} mm at "
              f"{1e3 * x.time_s:.3f} ms > {what} {1e3 * x.limit:.3f} mm ({x.ratio:.2f} x)")


def _cmd_shock(args: argparse.Namespace) -> None:
    system = load_model(args)
    from .. import run_shock_cases

    results = run_shock_cases(system, cases=_cases(args, system), method=args.method)
    if args.json:
        print_json({"cases": [_summary(r) for r in results]}, indent=1)
        return
    for n, result in enumerate(results):
        if n:
            print()
        _print(result, system)


def register(sub: argparse._SubParsersAction) -> None:
    """Add `vibiso shock`."""
    cmd = sub.add_parser("shock", help="transient response to a shock of the foundation: "
                         "peaks, and the clearances exceeded")
    add_model_argument(cmd)
    source = cmd.add_mutually_exclusive_group()
    source.add_argument("--pulse", choices=list(PULSE_CHOICES), help="a classical pulse")
    source.add_argument("--record", metavar="CSV", help="a measured record: time_s or time_ms, "
                        "and acceleration_g or acceleration_m_s2 columns")
    cmd.add_argument("--peak-g", type=float, help="the pulse's peak, g")
    cmd.add_argument("--duration-ms", type=float, help="the pulse's duration, ms")
    cmd.add_argument("--rise-ms", type=float, help="a trapezoid's rise, ms")
    cmd.add_argument("--fall-ms", type=float, help="a trapezoid's or sawtooth's fall, ms")
    cmd.add_argument("--second-peak-g", type=float, help="a double half-sine's second peak, g")
    cmd.add_argument("--second-duration-ms", type=float,
                     help="a double half-sine's second duration, ms")
    cmd.add_argument("--direction", default="z",
                     help="x, y, z (-z ...), or 3 or 6 comma-separated numbers; default z")
    cmd.add_argument("--about", metavar="X,Y,Z", help="the point a 6-DOF motion turns about, m")
    cmd.add_argument("--end-ms", type=float, help="when the run ends, ms (default: the pulse "
                     "plus 3 periods of the lowest mode)")
    cmd.add_argument("--step-ms", type=float, help="the time step, ms (default from the "
                     "highest mode and the pulse)")
    cmd.add_argument("--method", choices=["auto", "modal", "direct"], default="auto")
    cmd.add_argument("--json", action="store_true", help="print JSON instead of tables")
    cmd.set_defaults(handler=_cmd_shock)
