"""Universal-file (UFF/UNV) export: FRFs and transmissibilities as type 58, modes as type 55.

Written through ``pyuff`` (the ``uff`` extra: ``pip install vibiso[uff]``),
which is imported only when a file is written.  The records, their fields,
the node and direction numbering and the precision of each are described in
``docs/uff.md``.  In short, for a :class:`~vibiso.model.system.System`:

- one type-164 record: SI units (m, N, s);
- one type-2411 record (nodes, double precision): a node at each body's CoG
  (body ``k``, counted from 1 in the order of ``system.bodies``, is node
  ``k``, the number of its CoG GRID in the Nastran deck of
  :mod:`vibiso.io.nastran`) and node ``len(system.bodies) + 1`` at the
  origin for the rigid foundation;
- one type-55 record per mode: the frequency, unit modal mass (the shapes are
  mass-normalised) and the six motions x, y, z, rx, ry, rz of every body;
- one type-58 record per (output, input) pair and kind, written as binary 58b
  in double precision with the frequencies stored (uneven abscissa), so that
  the frequencies and complex values read back to the last bit.

Directions are the UFF codes 1-6 for x, y, z, rx, ry, rz (``Fx`` ... ``Mz``
for a load), all in the global axes and always positive.

>>> import vibiso
>>> from vibiso.io.uff import write_uff
>>> system = vibiso.load("examples/paper_rafted.toml")                 # doctest: +SKIP
>>> write_uff(system, "rafted.uff", kinds=["accelerance", "transmissibility"],
...           inputs=["machine.Fz", "ground.z"])                       # doctest: +SKIP
"""

from __future__ import annotations

import tempfile
import warnings
from collections.abc import Sequence
from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..analysis.base_motion import BASE_INPUTS, acceleration_transmissibility
from ..analysis.response import KINDS as FRF_KINDS
from ..analysis.response import default_frequencies, frequency_grid, frf, load_vector
from ..engine.modes import solve_modes
from ..errors import AnalysisError, ModelError, VibisoError, did_you_mean, install_hint
from ..model.labels import DOF_NAMES, LOAD_NAMES, label_index, split_label
from ..version import version
from .foundation_uff import UFF_FORCE, UFF_FREQUENCY, UFF_NUMERATOR

if TYPE_CHECKING:
    from ..engine.modes import Modes
    from ..model.system import System

__all__ = ["KINDS", "DIRECTIONS", "GROUND_NODE", "uff_nodes", "write_uff"]

#: What the type-58 records can hold: the three FRFs over a unit load at a CoG, and
#: the acceleration transmissibility over a unit acceleration of the rigid foundation.
KINDS = (*FRF_KINDS, "transmissibility")
#: The UFF direction code of each DOF and load name (global axes, positive sense).
DIRECTIONS = {**{name: n + 1 for n, name in enumerate(DOF_NAMES)},
              **{name: n + 1 for n, name in enumerate(LOAD_NAMES)}}
#: The node name of the rigid foundation in :func:`uff_nodes`.
GROUND_NODE = "ground"

# UFF 58 function types (record 6, field 1) and specific data types (records 8-10).
_FRF, _TRANSMISSIBILITY = 4, 5
_SPECIFIC = {kind: code for code, kind in UFF_NUMERATOR.items()}
_ACCELERATION = _SPECIFIC["accelerance"]
_ORDINATE_UNITS = {"receptance": ("m", "rad"), "mobility": ("m/s", "rad/s"),
                   "accelerance": ("m/s^2", "rad/s^2"), "transmissibility": ("m/s^2", "rad/s^2")}
_UNITS_LINE = "SI units: m, kg, s, N, rad"
# The header of a type-58 record is 13 lines (the -1 line, the 58b line, records 1-11);
# its function type is the first 5 columns of record 6, the 8th line.
_RECORD6_LINE = 7


def uff_nodes(system: System) -> dict[str, int]:
    """The node number of each body's CoG, and of the rigid foundation, in the files.

    Body ``k`` (counted from 1 in the order of ``system.bodies``) is node
    ``k``; the foundation (the reference of the transmissibilities, at the
    origin) is node ``len(system.bodies) + 1``, under the name
    :data:`GROUND_NODE`.

    Parameters
    ----------
    system : System

    Returns
    -------
    dict of str to int
        Body name (and ``"ground"``) to node number, in node order.
    """
    nodes = {body.name: n + 1 for n, body in enumerate(system.bodies)}
    nodes[GROUND_NODE] = len(system.bodies) + 1
    return nodes


def _text(value: str, width: int) -> str:
    """A field of ``width`` printable ASCII characters (``"NONE"`` if empty); a longer
    text is cut, and an ID line then ends in ``...``."""
    # one space between words: a line with "    -1" would end the record for some readers
    text = " ".join("".join(c if " " <= c <= "~" else "?" for c in value).split()) or "NONE"
    if len(text) <= width:
        return text
    return text[:width - 3] + "..." if width == 80 else text[:width]


def _grid(frequencies_hz: ArrayLike, transmissibility: bool) -> NDArray[np.float64]:
    """The checked frequencies of the type-58 records."""
    freq = frequency_grid(frequencies_hz, "frequencies_hz")
    if len(freq) < 2 or np.any(np.diff(freq) <= 0):
        raise AnalysisError(f"frequencies_hz: a type-58 record needs at least 2 frequencies in "
                            f"increasing order, got {len(freq)}"
                            + ("" if len(freq) < 2 else " with a repeat or a step back"))
    if transmissibility and freq[0] <= 0:
        raise AnalysisError("frequencies_hz: a transmissibility needs frequencies > 0 Hz (a unit "
                            f"foundation acceleration at 0 Hz is an infinite displacement), got "
                            f"{freq[0]:g} Hz")
    return freq


def _check_kinds(kinds: Sequence[str]) -> tuple[str, ...]:
    kinds = (kinds,) if isinstance(kinds, str) else tuple(kinds)
    for kind in kinds:
        if kind not in KINDS:
            raise AnalysisError(f'unknown kind "{kind}"{did_you_mean(str(kind), KINDS)}; '
                                f"use one of {', '.join(KINDS)}")
    return tuple(dict.fromkeys(kinds))


def _inputs(system: System, inputs: Sequence[str] | None,
            kinds: tuple[str, ...]) -> tuple[list[str], list[str]]:
    """(load labels for the FRFs, ground labels for the transmissibilities)."""
    frfs = any(kind in FRF_KINDS for kind in kinds)
    transmissibility = "transmissibility" in kinds
    if inputs is None:
        return ([f"{system.bodies[0].name}.Fz"] if frfs else [],
                [f"{GROUND_NODE}.z"] if transmissibility else [])
    inputs = (inputs,) if isinstance(inputs, str) else tuple(inputs)
    loads, ground = [], []
    for label in dict.fromkeys(inputs):
        if not isinstance(label, str):
            raise AnalysisError(f"inputs: expected labels, got {label!r}")
        if split_label(label)[0] == GROUND_NODE:
            if label not in BASE_INPUTS:
                raise AnalysisError(f'unknown ground input "{label}"'
                                    f"{did_you_mean(label, BASE_INPUTS)}; use one of "
                                    f"{', '.join(BASE_INPUTS)}")
            if not transmissibility:
                raise AnalysisError(f'input "{label}" is a unit foundation acceleration, which '
                                    'goes with kind "transmissibility"')
            ground.append(label)
        else:
            if not frfs:
                raise AnalysisError(f'input "{label}": kind "transmissibility" takes the unit '
                                    f"foundation accelerations {', '.join(BASE_INPUTS)}; a "
                                    f"load goes with the kinds {', '.join(FRF_KINDS)}")
            loads.append(label)
    if frfs and not loads:
        raise AnalysisError(f"the kinds {', '.join(k for k in kinds if k in FRF_KINDS)} need a "
                            f'load among the inputs, e.g. "{system.bodies[0].name}.Fz"')
    if transmissibility and not ground:
        raise AnalysisError('kind "transmissibility" needs a foundation acceleration among the '
                            f"inputs: one of {', '.join(BASE_INPUTS)}")
    return loads, ground


def _outputs(system: System, outputs: Sequence[str] | None) -> list[str]:
    if outputs is None:
        return [f"{body.name}.{dof}" for body in system.bodies if body.intermediate_of is None
                for dof in DOF_NAMES]
    outputs = [outputs] if isinstance(outputs, str) else list(dict.fromkeys(outputs))
    if not outputs:
        raise AnalysisError("give at least one of outputs")
    return outputs


def _record58(system: System, nodes: dict[str, int], program: str, kind: str, output: str,
              input: str, freq: NDArray[np.float64], values: NDArray[np.complex128]) -> dict:
    if not np.all(np.isfinite(values)):
        bad = freq[~np.isfinite(values)]
        where = ", ".join(f"{f:.10g}" for f in bad[:5]) + (", ..." if len(bad) > 5 else "")
        raise AnalysisError(f"{kind} {output} / {input}: the response is undefined (nan) at "
                            f"{where} Hz, as for an undamped model driven exactly at a natural "
                            "frequency; give the isolators a loss_factor or damping, or leave "
                            "that frequency out")
    rsp_body, rsp_dof = split_label(output)
    ref_body, ref_name = split_label(input)
    rotation = DIRECTIONS[rsp_dof] > 3
    numerator = _ORDINATE_UNITS[kind][rotation]
    if kind == "transmissibility":
        denominator, code = ("rad/s^2" if DIRECTIONS[ref_name] > 3 else "m/s^2"), _ACCELERATION
    else:
        denominator, code = ("N m" if DIRECTIONS[ref_name] > 3 else "N"), UFF_FORCE
    return {
        "type": 58, "binary": 1,
        "id1": _text(f"{output} / {input}", 80),
        "id2": _text(f"{kind}, {numerator} per {denominator}", 80),
        "id3": "NONE",
        "id4": _text(f"{program}: {system.name}", 80),
        "id5": _UNITS_LINE,
        "func_type": _TRANSMISSIBILITY if kind == "transmissibility" else _FRF,
        "load_case_id": 0,
        "rsp_ent_name": _text(rsp_body, 10), "rsp_node": nodes[rsp_body],
        "rsp_dir": DIRECTIONS[rsp_dof],
        "ref_ent_name": _text(ref_body, 10), "ref_node": nodes[ref_body],
        "ref_dir": DIRECTIONS[ref_name],
        "abscissa_spacing": 0,
        "abscissa_spec_data_type": UFF_FREQUENCY,
        "abscissa_axis_lab": "frequency", "abscissa_axis_units_lab": "Hz",
        "ordinate_spec_data_type": _SPECIFIC.get(kind, _ACCELERATION),
        "ordinate_axis_lab": _text(f"{kind} {rsp_dof}", 20),
        "ordinate_axis_units_lab": numerator,
        "orddenom_spec_data_type": code,
        "orddenom_axis_lab": _text(f"{ref_body} {ref_name}", 20),
        "orddenom_axis_units_lab": denominator,
        "z_axis_spec_data_type": 0,
        "x": np.asarray(freq, dtype=float), "data": np.asarray(values, dtype=complex),
    }


def _records55(system: System, nodes: dict[str, int], modes: Modes,
               program: str) -> list[dict]:
    node_nums = np.array([nodes[name] for name in modes.body_names])
    records = []
    for k in range(len(modes)):
        motion = modes.shapes[:, k].reshape(len(modes.body_names), 6)
        records.append({
            "type": 55,
            "id1": _text(f"mode {k + 1}: {modes.frequencies_hz[k]:.6g} Hz", 80),
            "id2": _text(modes.descriptions[k], 80),
            "id3": "NONE",
            "id4": _text(f"{program}: {system.name}", 80),
            "id5": _text(f"{_UNITS_LINE}; mass-normalised, {modes.method}", 80),
            "model_type": 1, "analysis_type": 2, "data_ch": 3, "spec_data_type": 8,
            "load_case": 1, "mode_n": k + 1, "freq": float(modes.frequencies_hz[k]),
            "modal_m": 1.0, "modal_damp_vis": 0.0, "modal_damp_his": 0.0,
            "node_nums": node_nums,
            **{f"r{j + 1}": motion[:, j].copy() for j in range(6)},
        })
    return records


def _record2411(system: System, nodes: dict[str, int]) -> dict:
    points = np.array([*(body.cog for body in system.bodies), np.zeros(3)])
    return {"type": 2411, "node_nums": np.array(list(nodes.values())),
            "def_cs": np.zeros(len(nodes), dtype=int), "disp_cs": np.zeros(len(nodes), dtype=int),
            "color": np.zeros(len(nodes), dtype=int),
            "x": points[:, 0], "y": points[:, 1], "z": points[:, 2]}


_RECORD164 = {"type": 164, "units_code": 1, "units_description": "SI", "temp_mode": 1,
              "length": 1.0, "force": 1.0, "temp": 1.0, "temp_offset": 273.15}


def _pyuff_bytes(pyuff, record: dict, scratch: Path) -> bytes:
    """One record as pyuff writes it (to a file, which its binary 58b writer needs)."""
    transmissibility = record["type"] == 58 and record["func_type"] == _TRANSMISSIBILITY
    written = {**record, "func_type": _FRF} if transmissibility else dict(record)
    scratch.unlink(missing_ok=True)
    try:  # "add" to an empty file: in "overwrite" mode pyuff's 58b writer drops the header
        with warnings.catch_warnings():
            # pyuff 2.5's 58b writer leaves the file it reopens for the closing line to be
            # closed when it is dropped, on return; that line is checked below
            warnings.simplefilter("ignore", ResourceWarning)
            pyuff.UFF(str(scratch)).write_sets(written, mode="add")
    except Exception as err:  # pyuff raises bare Exceptions
        raise VibisoError(f"pyuff could not write a type-{record['type']} record "
                          f"({record.get('id1', '')}): {err}") from None
    data = scratch.read_bytes()
    if not (data.startswith(b"    -1\n") and data.endswith(b"    -1\n")):
        raise VibisoError(f"pyuff wrote an incomplete type-{record['type']} record")
    if transmissibility:
        data = _with_function_type(data, _TRANSMISSIBILITY)
    return data


def _with_function_type(data: bytes, func_type: int) -> bytes:
    """A type-58 record with its function type set: pyuff 2.5's writer refuses type 5
    (transmissibility), which its reader and the format accept, so the record is
    written as an FRF (4) and its record 6 field 1 (columns 1-5) is set here."""
    start = 0
    for _ in range(_RECORD6_LINE):
        start = data.index(b"\n", start) + 1
    field = data[start:start + 5]
    if field != b"%5i" % _FRF:
        raise VibisoError(f"pyuff wrote an unexpected type-58 record 6: {field!r}")
    return data[:start] + b"%5i" % func_type + data[start + 5:]


def write_uff(system: System, path: str | PathLike, frequencies_hz: ArrayLike | None = None,
              inputs: Sequence[str] | None = None, outputs: Sequence[str] | None = None, *,
              kinds: Sequence[str] = (), nmodes: int | None = None,
              method: str = "auto") -> None:
    """Write the modes, and FRFs or transmissibilities, of ``system`` as a universal file.

    The file holds a units record (164), the nodes (2411), one normal-mode
    record per mode (55) and, for each kind in ``kinds``, one binary
    double-precision function record (58b) per output and input.  Nodes and
    directions are those of :func:`uff_nodes` and :data:`DIRECTIONS`;
    ``docs/uff.md`` describes every field.

    Parameters
    ----------
    system : System
    path : str or path-like
        The file to write (``.uff`` or ``.unv``); replaced if it exists.
    frequencies_hz : (nfreq,) array_like, optional
        Hz, at least 2, increasing (> 0 for transmissibilities).  Default:
        whole decades from a decade below the lowest mode to three times the
        highest, 50 points a decade, widened to hold the forcing frequencies.
    inputs : sequence of str, optional
        Unit loads ``"<body>.Fx"`` ... ``"<body>.Mz"`` at a CoG, for the
        receptances, mobilities and accelerances (:func:`vibiso.frf`); unit
        foundation accelerations ``"ground.x"`` ... ``"ground.rz"`` (about
        the origin), for the transmissibilities
        (:func:`vibiso.acceleration_transmissibility`).  Default the first
        body's ``Fz`` and ``ground.z``, for the kinds asked for.
    outputs : sequence of str, optional
        DOF labels; default the six DOFs of every body that is not the
        intermediate mass of a two-stage isolator.
    kinds : sequence of {"receptance", "mobility", "accelerance", "transmissibility"}
        The functions to write; none (the default) writes the modes only.
    nmodes : int, optional
        Only the lowest ``nmodes`` modes (:func:`vibiso.solve_modes`'s ``n``).
    method : str
        The solver path of the responses (:mod:`vibiso.engine.solvers`).

    Raises
    ------
    ModelError
        ``pyuff`` is not installed, or the file cannot be written.
    AnalysisError
        A bad kind, input, output, frequency grid or ``nmodes``, an option
        that needs ``kinds`` given without it, or a response that is not
        finite (an undamped model at a natural frequency).
    """
    try:
        import pyuff
    except ImportError:
        raise ModelError(f"writing UFF files needs pyuff: {install_hint('uff')}",
                         file=str(path)) from None
    try:
        target = Path(path)
    except TypeError:
        raise ModelError(f"expected the file's name, got {type(path).__name__}",
                         key="path") from None
    kinds = _check_kinds(kinds)
    if not kinds and (frequencies_hz is not None or inputs is not None or outputs is not None):
        raise AnalysisError("frequencies_hz, inputs and outputs go with kinds (the type-58 "
                            f"records); give kinds, one or more of {', '.join(KINDS)}")
    program = f"vibiso {version()}"  # for the ID lines
    nodes = uff_nodes(system)
    # every option is checked before the eigen-solution, which may take a while
    loads, ground = _inputs(system, inputs, kinds) if kinds else ([], [])
    out = _outputs(system, outputs) if kinds else []
    for label in loads:
        load_vector(system, label)
    for label in out:
        label_index(system.dof_labels, label, "output")
    freq = _grid(frequencies_hz, bool(ground)) if frequencies_hz is not None else None
    modes = solve_modes(system, n=nmodes)
    records = [_RECORD164, _record2411(system, nodes), *_records55(system, nodes, modes, program)]
    if kinds and freq is None:  # spanning every mode, not only the nmodes written
        every = modes if nmodes is None else solve_modes(system)
        freq = _grid(default_frequencies(every.frequencies_hz,
                                         [f.frequency_hz for f in system.forcing], 50), False)
    for kind in kinds:
        assert freq is not None  # the default grid above, when none was given
        if kind == "transmissibility":
            transmitted = acceleration_transmissibility(system, freq, method=method)
            records += [_record58(system, nodes, program, kind, output, label, freq,
                                  transmitted.motion(output, label, "acceleration"))
                        for output in out for label in ground]
        else:
            response = frf(system, freq, loads, out, kind=kind, method=method)
            records += [_record58(system, nodes, program, kind, output, label, freq,
                                  response.values[:, o, i])
                        for o, output in enumerate(response.outputs)
                        for i, label in enumerate(response.inputs)]
    _write(pyuff, records, target)


def _write(pyuff, records: list[dict], target: Path) -> None:
    """Every record through pyuff, then the file at once: a record pyuff refuses leaves
    no half-written file."""
    with tempfile.TemporaryDirectory() as scratch_dir:
        scratch = Path(scratch_dir) / "record.uff"
        data = b"".join(_pyuff_bytes(pyuff, record, scratch) for record in records)
    try:
        target.write_bytes(data)
    except OSError as err:
        raise ModelError(f"cannot write the file: {err.strerror or err}",
                         file=str(target)) from None
