"""What the subcommands share: the frequency grid, JSON output, progress bars and checks."""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from typing import TYPE_CHECKING

import numpy as np

from ..errors import AnalysisError, ModelError, VibisoError
from ..model.coerce import LARGEST
from ..model.labels import split_label

if TYPE_CHECKING:
    from ..model.system import System

__all__ = ["KINDS", "MAX_POINTS", "add_model_argument", "defined", "finite", "frequencies", "hz",
           "load_model", "parameter_values", "print_json", "progress", "sweep", "within_reach",
           "add_format_arguments", "emit", "add_sweep_arguments", "add_speed_arguments",
           "speeds", "numbers", "load_case", "add_load_arguments", "point_loads",
           "print_magnitudes"]


#: The kinds of FRF (vibiso.analysis.response.KINDS), named here so that the parser is
#: built without importing the solvers; a test checks that the two agree.
KINDS = ("receptance", "mobility", "accelerance")
#: The most frequencies a --freq grid may have.
MAX_POINTS = 1_000_000


def frequencies(text: str, log: bool, option: str = "--freq", unit: str = "Hz") -> np.ndarray:
    """``START:STOP:N`` as a frequency grid (log-spaced with ``--log``)."""
    allowed = (f"START and STOP in {unit}, finite, with 0 <= START <= STOP <= {LARGEST:g}, "
               f"and N a whole number from 1 to {MAX_POINTS:,}")
    parts = text.split(":")
    try:
        if len(parts) != 3:
            raise ValueError
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise VibisoError(f'{option}: expected START:STOP:N (e.g. 1:200:400), got "{text}"; '
                          f"{allowed}") from None
    # The ends are checked by the analyses' one check of a grid; the option adds the order,
    # the bound and the count.  (Imported here: it imports the engine.)
    from ..analysis.response import frequency_grid

    try:
        frequency_grid([start, stop], option)
    except AnalysisError:
        raise VibisoError(f'{option}: got "{text}"; {allowed}') from None
    if not (start <= stop <= LARGEST and 1 <= count <= MAX_POINTS):
        raise VibisoError(f'{option}: got "{text}"; {allowed}')
    if log:
        if start <= 0:
            raise VibisoError(f"{option} with --log: START must be > 0 {unit}")
        return np.geomspace(start, stop, count)
    return np.linspace(start, stop, count)


def hz(f: float) -> str:
    """A frequency for the text tables: fixed point, or exponent when it would not fit."""
    return f"{f:>11.4f}" if f < 1e6 else f"{f:>11.5g}"


def within_reach(system, freq: np.ndarray, option: str = "--freq") -> None:
    """Refuse a grid whose inertia forces (2 pi f)^2 m would overflow the solve: the
    model's own check of a forcing frequency, in the option's terms."""
    from ..model.system import check_inertia_force, largest_inertia

    top = float(freq.max())
    try:
        check_inertia_force(system, top)
    except ModelError:
        raise VibisoError(f"{option}: at {top:g} Hz the inertia force (2 pi f)^2 x the largest "
                          f"mass or inertia ({largest_inertia(system):g}) exceeds {LARGEST:g}, "
                          "beyond what vibiso computes with; give a lower STOP") from None


def finite(value):
    """``value`` with every nan or inf float as None (JSON null), as
    :func:`vibiso.io.results.finite` (imported on use: it imports the engine)."""
    from ..io.results import finite as strict

    return strict(value)


def print_json(value, indent: int | None = None) -> None:
    """Strict JSON on standard output: an undefined number is null, never NaN or Infinity."""
    json.dump(finite(value), sys.stdout, indent=indent, allow_nan=False)
    print()


def add_format_arguments(cmd: argparse.ArgumentParser) -> None:
    """``--json`` and ``--csv``, one of them: the result in its schema (docs/cli.md)."""
    fmt = cmd.add_mutually_exclusive_group()
    fmt.add_argument("--json", action="store_true", help="print JSON (schema in docs/cli.md)")
    fmt.add_argument("--csv", action="store_true", help="print CSV (schema in docs/cli.md)")


def emit(result, args: argparse.Namespace, indent: int | None = None,
         outputs: list[str] | None = None) -> bool:
    """Write ``result`` as JSON or CSV if ``--json`` or ``--csv`` was given (the one writer
    of :mod:`vibiso.io.results`), only ``outputs`` if given; False when neither was, and a
    table is to be printed."""
    if not (getattr(args, "json", False) or getattr(args, "csv", False)):
        return False  # a table: the writers are not imported
    from ..io.results import write_csv, write_json

    if args.json:
        write_json(result, sys.stdout, indent=indent, outputs=outputs)
    else:
        write_csv(result, sys.stdout, outputs=outputs)
    return True


def add_sweep_arguments(cmd: argparse.ArgumentParser, *, required: bool = True) -> None:
    """``--freq START:STOP:N`` and ``--log``, as every frequency sweep takes them."""
    cmd.add_argument("--freq", required=required, metavar="START:STOP:N",
                     help="frequency grid in Hz, e.g. 1:200:400")
    cmd.add_argument("--log", action="store_true", help="log-spaced frequencies")


def add_speed_arguments(cmd: argparse.ArgumentParser) -> None:
    """``--speed START:STOP:N`` (rpm) and ``--log``, for responses against shaft speed."""
    cmd.add_argument("--speed", required=True, metavar="START:STOP:N",
                     help="shaft speeds in rpm (> 0), e.g. 300:1800:301")
    cmd.add_argument("--log", action="store_true", help="log-spaced speeds")


def speeds(text: str, log: bool) -> np.ndarray:
    """``START:STOP:N`` as a grid of shaft speeds in rpm, all > 0."""
    from ..analysis.response import frequency_grid

    grid = frequencies(text, log, "--speed", "rpm")
    try:
        return frequency_grid(grid, "--speed", positive=True)
    except AnalysisError:
        raise VibisoError(f'--speed: got "{text}"; the shaft speeds must be > 0 rpm') from None


def numbers(text: str, option: str, count: int | tuple[int, ...], example: str) -> np.ndarray:
    """A comma-separated list of ``count`` finite numbers given to ``option``."""
    counts = (count,) if isinstance(count, int) else count
    try:
        values = np.array([float(part) for part in text.split(",")])
    except ValueError:
        values = None
    if values is None or values.size not in counts or not np.all(np.isfinite(values)):
        wanted = ("a finite number" if counts == (1,) else
                  " or ".join(str(c) for c in counts) + " finite numbers separated by commas")
        raise VibisoError(f'{option}: expected {wanted} (e.g. {example}), got "{text}"')
    return values


def load_case(labels: list[str] | None, option: str = "--input") -> dict[str, float]:
    """``LABEL`` or ``LABEL=AMPLITUDE`` items as a load case: label to amplitude (default 1)."""
    case: dict[str, float] = {}
    for item in labels or ():
        label, sep, amplitude = item.partition("=")
        value = 1.0
        if sep:
            try:
                value = float(amplitude)
            except ValueError:
                value = float("nan")
            if not np.isfinite(value):
                raise VibisoError(f'{option}: expected LOAD or LOAD=AMPLITUDE (e.g. '
                                  f'machine.Fz=250), got "{item}"')
        case[label.strip()] = case.get(label.strip(), 0.0) + value
    return case


def progress(total: int, what: str):
    """A progress bar that appears after a second, and only on a terminal."""
    from tqdm import tqdm
    return tqdm(total=total, desc=what, delay=1.0, disable=None, file=sys.stderr, leave=False)


#: Frequencies per chunk when a sweep reports progress.
SWEEP_CHUNK = 500


def sweep(compute, freq: np.ndarray, what: str):
    """Run ``compute(frequencies)`` in chunks with a progress bar; join the results."""
    parts = []
    with progress(len(freq), what) as bar:
        for start in range(0, len(freq), SWEEP_CHUNK):
            chunk = freq[start:start + SWEEP_CHUNK]
            parts.append(compute(chunk))
            bar.update(len(chunk))
    if len(parts) == 1:
        return parts[0]
    return dataclasses.replace(parts[0], frequencies_hz=freq,
                               values=np.concatenate([p.values for p in parts]))


def defined(values: np.ndarray, freq: np.ndarray, what: str) -> None:
    """Refuse to print a sweep with nan in it; say where, and the likely cause."""
    bad = np.isnan(values).reshape(len(freq), -1).any(axis=1)
    if bad.any():
        where = ", ".join(f"{f:.10g}" for f in freq[bad][:5]) + (", ..." if bad.sum() > 5 else "")
        raise VibisoError(f"{what}: the response is undefined (nan) at {where} Hz, as for an "
                          "undamped model driven exactly at a natural frequency; give the "
                          "isolators a loss_factor or damping, or leave that frequency out of "
                          "--freq")



def add_load_arguments(cmd: argparse.ArgumentParser) -> None:
    """The loads of one load case: CoG loads, forces at points and moments, repeatable."""
    cmd.add_argument("--input", action="append", metavar="LOAD[=AMPLITUDE]",
                     help="a load <body>.Fx|Fy|Fz|Mx|My|Mz at the body's CoG, N or N m "
                     "(default 1); repeatable")
    cmd.add_argument("--force", action="append", metavar="BODY:X,Y,Z:FX,FY,FZ",
                     help="a force (N, global axes) at a point (m) of a body; repeatable")
    cmd.add_argument("--moment", action="append", metavar="BODY:MX,MY,MZ",
                     help="a moment (N m, global axes) on a body; repeatable")


def _parts(text: str, option: str, count: int, form: str, example: str) -> list[str]:
    parts = text.split(":")
    if len(parts) != count or not parts[0]:
        raise VibisoError(f'{option}: expected {form} (e.g. {example}), got "{text}"')
    return parts


def point_loads(system: System, args: argparse.Namespace) -> list:
    """The ``--input``, ``--force`` and ``--moment`` loads as PointLoads (one load case)."""
    from ..analysis.excitation import PointLoad
    from ..analysis.response import load_vector

    loads = []
    for label, amplitude in load_case(args.input).items():
        vector = load_vector(system, label)  # an unknown body or load: its message
        body = split_label(label)[0]
        j = int(np.flatnonzero(vector)[0]) % 6
        loads.append(PointLoad(body, system.body(body).cog, np.eye(3)[j % 3],
                               kind="force" if j < 3 else "moment", amplitude=amplitude))
    for text in args.force or ():
        body, point, force = _parts(text, "--force", 3, "BODY:X,Y,Z:FX,FY,FZ",
                                    "genset:1.1,0,0.9:0,0,500")
        loads.append(_point_load(system, body, numbers(point, "--force (the point)", 3,
                                                       "1.1,0,0.9"),
                                 numbers(force, "--force (the force)", 3, "0,0,500"), "force"))
    for text in args.moment or ():
        body, moment = _parts(text, "--moment", 2, "BODY:MX,MY,MZ", "genset:800,0,0")
        if body in system.body_index:
            at = system.body(body).cog
        else:
            at = np.zeros(3)  # PointLoad.vector names the unknown body
        loads.append(_point_load(system, body, at,
                                 numbers(moment, "--moment", 3, "800,0,0"), "moment"))
    if not loads:
        raise VibisoError("give the load: --input LOAD[=AMPLITUDE], --force BODY:X,Y,Z:FX,FY,FZ "
                          "or --moment BODY:MX,MY,MZ (repeatable, summed into one load case)")
    return loads


def _point_load(system: System, body: str, point: np.ndarray, vector: np.ndarray, kind: str):
    from ..analysis.excitation import PointLoad

    size = float(np.linalg.norm(vector))
    if size == 0:
        raise VibisoError(f"--{kind} on {body}: the {kind} is zero")
    load = PointLoad(body, point, vector, kind=kind, amplitude=size)
    load.vector(system)  # an unknown body: its message now, before any solve
    return load


def print_magnitudes(grid_name: str, grid: np.ndarray, columns: dict[str, np.ndarray],
                     title: str) -> None:
    """A text table: the grid, then one column of magnitudes per name."""
    width = max(12, *(len(name) for name in columns))
    print(title)
    print(f"{grid_name:>11}  " + "  ".join(f"{name:>{width}}" for name in columns))
    for n, value in enumerate(grid):
        print(f"{hz(value)}  " + "  ".join(f"{abs(column[n]):>{width}.5e}"
                                             for column in columns.values()))


def add_model_argument(cmd: argparse.ArgumentParser) -> None:
    """The model file every subcommand reads (and the options that go with it)."""
    cmd.add_argument("file", help="TOML model file")
    cmd.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                     dest="set_parameters",
                     help="a value for one of the model file's [parameters] (repeatable)")


def parameter_values(settings: list[str]) -> dict[str, float]:
    """``--set NAME=VALUE`` options as a dict of numbers (the last of a repeated name wins)."""
    values = {}
    for text in settings:
        name, sep, value = text.partition("=")
        name = name.strip()
        if not sep or not name:
            raise VibisoError(f'--set: expected NAME=VALUE (e.g. --set beta=30), got "{text}"')
        try:
            number = float(value)
        except ValueError:
            raise VibisoError(f'--set {name}: expected a number, got "{value.strip()}"') from None
        if not np.isfinite(number):
            raise VibisoError(f'--set {name}: expected a finite number, got "{value.strip()}"')
        values[name] = number
    return values


def load_model(args: argparse.Namespace) -> System:
    """The model named on the command line, as every subcommand reads it (with --set)."""
    from ..io import load

    return load(args.file, parameters=parameter_values(getattr(args, "set_parameters", [])))
