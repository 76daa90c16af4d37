"""Results as JSON and CSV: one writer per result type, one schema each.

Every harmonic result is a :class:`~vibiso.analysis.harmonic.HarmonicResponse`
(or a view of one), so one frequency-first writer serves FRFs, load,
unbalance, engine-order, base-motion and foundation responses; the other
result types (:class:`~vibiso.engine.modes.Modes`,
:class:`~vibiso.engine.modes.EffectiveMass`, lists of
:class:`~vibiso.analysis.static.StaticResult` and
:class:`~vibiso.analysis.forcing.ForcingCheck`,
:class:`~vibiso.analysis.response.TransmittedForces` and
:class:`~vibiso.analysis.response.TransmittedSummary`,
:class:`~vibiso.analysis.random_vibration.RandomResponse`,
:class:`~vibiso.analysis.foundation.insertion.InsertionLoss`,
:class:`~vibiso.analysis.sensitivity.Sensitivities`) have theirs.
The schemas are in ``docs/cli.md``.

JSON is strict: a number that is not finite is ``null``.  Every JSON object
has ``"type"`` (the result's class name); a complex array is two arrays,
``real`` and ``imag``.  CSV numbers are Python's ``repr`` of the float, so
they read back to the last digit (``inf`` and ``nan`` where not finite).

The analysis types are imported when a result of theirs is written, so that
writing modes imports no analysis.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Sequence
from typing import IO, Any

import numpy as np

from ..engine.modes import EffectiveMass, Modes
from ..errors import VibisoError
from ..model.labels import DOF_NAMES, LOAD_NAMES

__all__ = ["finite", "to_json", "write_json", "csv_table", "write_csv"]


def finite(value: Any) -> Any:
    """``value`` with every nan or inf float as None (JSON null), lists and dicts walked."""
    if isinstance(value, dict):
        return {key: finite(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite(item) for item in value]
    if isinstance(value, (float, np.floating)):
        return float(value) if np.isfinite(value) else None
    return value


def _complex(values: np.ndarray) -> dict[str, Any]:
    values = np.asarray(values)
    return {"real": values.real.tolist(), "imag": values.imag.tolist()}


def _number(value: float) -> str:
    return repr(float(value))


def _complex_cells(values: np.ndarray) -> list[str]:
    return [_number(v) for z in np.asarray(values).ravel() for v in (z.real, z.imag)]


# --- the writers, one per result type ----------------------------------------------

def _modes(modes: Modes) -> dict[str, Any]:
    return {"type": "Modes", "method": modes.method, "nrigid": modes.nrigid,
            "frequencies_hz": modes.frequencies_hz.tolist(),
            "dof_labels": list(modes.dof_labels),
            "descriptions": list(modes.descriptions),
            "dominant_dofs": [[[label, share] for label, share in modes.dominant_dofs(k)]
                              for k in range(len(modes))],
            "kinetic_energy": modes.kinetic_energy.tolist(),
            "shapes": modes.shapes.tolist()}


def _modes_csv(modes: Modes) -> tuple[list[str], list[list[str]]]:
    header = ["mode", "frequency_hz", "description",
              *(f"shape.{d}" for d in modes.dof_labels),
              *(f"energy.{d}" for d in modes.dof_labels)]
    rows = [[str(k + 1), _number(modes.frequencies_hz[k]), modes.descriptions[k],
             *map(_number, modes.shapes[:, k]), *map(_number, modes.kinetic_energy[:, k])]
            for k in range(len(modes))]
    return header, rows


def _effective(mass: EffectiveMass) -> dict[str, Any]:
    return {"type": "EffectiveMass", "method": mass.method, "about": mass.about.tolist(),
            "directions": list(DOF_NAMES), "totals": mass.totals.tolist(),
            "masses": mass.masses.tolist(), "fractions": mass.mass_fractions.tolist()}


def _effective_csv(mass: EffectiveMass) -> tuple[list[str], list[list[str]]]:
    header = ["mode", *DOF_NAMES, *(f"{d}.fraction" for d in DOF_NAMES)]
    fractions = mass.mass_fractions
    rows = [[str(k + 1), *map(_number, mass.masses[:, k]), *map(_number, fractions[:, k])]
            for k in range(mass.masses.shape[1])]
    return header, rows


def _rows(labels: Sequence[str], outputs: Sequence[str] | None) -> list[int]:
    """The positions of ``outputs`` in ``labels`` (all of them when None)."""
    from ..model.labels import label_index

    if outputs is None:
        return list(range(len(labels)))
    return [label_index(labels, label, "output") for label in outputs]


def _harmonic(result, outputs=None) -> dict[str, Any]:
    from ..analysis.excitation import LoadResponse, OrderResponse
    from ..analysis.foundation import FoundationResponse
    from ..analysis.response import FrequencyResponse

    out: dict[str, Any] = {"type": type(result).__name__, "method": result.method}
    if isinstance(result, FrequencyResponse):
        out["kind"] = result.kind
    out["frequencies_hz"] = result.frequencies_hz.tolist()
    if isinstance(result, LoadResponse) and result.speeds_rpm is not None:
        out["speeds_rpm"] = result.speeds_rpm.tolist()
    if isinstance(result, OrderResponse):
        out["order_frequencies_hz"] = result.order_frequencies_hz.tolist()
    if isinstance(result, FoundationResponse):
        out.update(points=list(result.points), point_dofs=list(result.point_dofs),
                   input_power=result.input_power.tolist(), power=result.power.tolist(),
                   total_power=result.total_power.tolist())
    rows = _rows(result.outputs, outputs)
    values = result.values[:, rows]
    out.update(outputs=[result.outputs[r] for r in rows], inputs=list(result.inputs),
               real=values.real.tolist(), imag=values.imag.tolist())
    return out


def _harmonic_csv(result, outputs=None) -> tuple[list[str], list[list[str]]]:
    from ..analysis.excitation import LoadResponse
    from ..analysis.foundation import FoundationResponse

    extra: list[tuple[str, np.ndarray]] = []
    if isinstance(result, LoadResponse) and result.speeds_rpm is not None:
        extra.append(("speed_rpm", result.speeds_rpm))
    if isinstance(result, FoundationResponse):
        extra += [("input_power", result.input_power), ("total_power", result.total_power)]
    chosen = _rows(result.outputs, outputs)
    values = result.values[:, chosen]
    pairs = [f"{result.outputs[o]}/{i}" for o in chosen for i in result.inputs]
    header = ["frequency_hz", *(name for name, _ in extra),
              *(f"{p}.{part}" for p in pairs for part in ("re", "im"))]
    rows = [[_number(f), *(_number(column[n]) for _, column in extra),
             *_complex_cells(values[n])]
            for n, f in enumerate(result.frequencies_hz)]
    return header, rows


def _transmitted(result) -> dict[str, Any]:
    return {"type": "TransmittedForces", "method": result.method,
            "frequencies_hz": result.frequencies_hz.tolist(),
            "excitation": {label: [amp.real, amp.imag] for label, amp
                           in result.excitation.items()},
            "isolators": list(result.isolators), "points": result.points.tolist(),
            "components": list(result.components),
            "real": result.values.real.tolist(), "imag": result.values.imag.tolist(),
            "summed_magnitude": {c: result.summed_magnitude(c).tolist()
                                 for c in result.components}}


def _transmitted_csv(result) -> tuple[list[str], list[list[str]]]:
    summed = np.column_stack([result.summed_magnitude(c) for c in result.components])
    header = ["frequency_hz", *(f"sum|{c}|" for c in result.components),
              *(f"{iso}.{c}.{part}" for iso in result.isolators for c in result.components
                for part in ("re", "im"))]
    rows = [[_number(f), *map(_number, summed[n]), *_complex_cells(result.values[n])]
            for n, f in enumerate(result.frequencies_hz)]
    return header, rows


def _summary(result) -> dict[str, Any]:
    return {"type": "TransmittedSummary", "method": result.method,
            "frequencies_hz": result.frequencies_hz.tolist(),
            "isolators": list(result.isolators), "about": result.about.tolist(),
            "components": list(LOAD_NAMES),
            "summed_magnitude": result.summed_magnitude.tolist(),
            "resultant": _complex(result.resultant)}


def _summary_csv(result) -> tuple[list[str], list[list[str]]]:
    header = ["frequency_hz", *(f"sum|{c}|" for c in LOAD_NAMES),
              *(f"resultant.{c}.{part}" for c in LOAD_NAMES for part in ("re", "im"))]
    rows = [[_number(f), *map(_number, result.summed_magnitude[n]),
             *_complex_cells(result.resultant[n])]
            for n, f in enumerate(result.frequencies_hz)]
    return header, rows


def _random(result, outputs=None) -> dict[str, Any]:
    rows = _rows(result.outputs, outputs)
    psd = result.values[:, rows, 0]
    return {"type": "RandomResponse", "method": result.method,
            "frequencies_hz": result.frequencies_hz.tolist(),
            "input_psd": result.input_psd.tolist(), "inputs": list(result.inputs),
            "outputs": [result.outputs[r] for r in rows], "psd": psd.tolist(),
            "rms": result.rms[rows].tolist(),
            "acceleration_rms": {label: result.motion_rms(label, "acceleration")
                                 for label in result.dof_labels}}


def _random_csv(result, outputs=None) -> tuple[list[str], list[list[str]]]:
    rows = _rows(result.outputs, outputs)
    psd = result.values[:, rows, 0]
    header = ["frequency_hz", "input_psd", *(f"{result.outputs[r]}.psd" for r in rows)]
    table = [[_number(f), _number(result.input_psd[n]), *map(_number, psd[n])]
             for n, f in enumerate(result.frequencies_hz)]
    return header, table


def _insertion(result) -> dict[str, Any]:
    return {"type": "InsertionLoss", "method": result.method, "measure": result.measure,
            "frequencies_hz": result.frequencies_hz.tolist(),
            "values_db": result.values_db.tolist(), "reference": result.reference.tolist(),
            "isolated": result.isolated.tolist()}


def _insertion_csv(result) -> tuple[list[str], list[list[str]]]:
    header = ["frequency_hz", "insertion_loss_db", "reference", "isolated"]
    rows = [[_number(f), _number(result.values_db[n]), _number(result.reference[n]),
             _number(result.isolated[n])] for n, f in enumerate(result.frequencies_hz)]
    return header, rows


def _static(results) -> dict[str, Any]:
    from ..analysis.static import LOCAL_COMPONENTS

    return {"type": "StaticResult", "cases": [{
        "name": r.case, "method": r.method,
        "displacements": dict(zip(r.dof_labels, r.displacements.tolist())),
        "applied": r.applied.tolist(),
        "ground_reaction": r.ground_reaction.tolist(),
        "isolators": [{"name": iso.name, "axial_load": iso.axial_load,
                       "forces": dict(zip(LOCAL_COMPONENTS, iso.forces.tolist())),
                       "deflection": iso.deflection.tolist(), "flags": list(iso.flags)}
                      for iso in r.isolators]} for r in results]}


def _static_csv(results) -> tuple[list[str], list[list[str]]]:
    from ..analysis.element_response import LOCAL_AXES
    from ..analysis.static import LOCAL_COMPONENTS

    header = ["case", "isolator", "axial_load", *LOCAL_COMPONENTS,
              *(f"deflection.{a}" for a in LOCAL_AXES), "flags"]
    rows = [[r.case, iso.name, _number(iso.axial_load), *map(_number, iso.forces),
             *map(_number, iso.deflection), "; ".join(iso.flags)]
            for r in results for iso in r.isolators]
    return header, rows


def _forcing(checks) -> dict[str, Any]:
    return {"type": "ForcingCheck", "forcing": [{
        "name": c.forcing.name, "frequency_hz": c.forcing.frequency_hz, "method": c.method,
        "nearest": [{"mode": k + 1, "frequency_hz": f, "ratio": r} for k, f, r in c.nearest],
        "warnings": c.warnings, "transmissibility": c.transmissibility,
        "isolation_db": c.isolation_db, "transmitted": c.transmitted,
        "summed_vertical_force": c.summed_vertical_force} for c in checks]}


def _forcing_csv(checks) -> tuple[list[str], list[list[str]]]:
    header = ["name", "frequency_hz", "nearest_modes", "nearest_frequencies_hz",
              "nearest_ratios", "transmitted", "transmissibility", "isolation_db",
              "summed_vertical_force", "warnings"]
    rows = [[c.forcing.name, _number(c.forcing.frequency_hz),
             ";".join(str(k + 1) for k, _, _ in c.nearest),
             ";".join(_number(f) for _, f, _ in c.nearest),
             ";".join(_number(r) for _, _, r in c.nearest),
             _number(c.transmitted), _number(c.transmissibility), _number(c.isolation_db),
             _number(c.summed_vertical_force), " | ".join(c.warnings)] for c in checks]
    return header, rows


def _sensitivities(result) -> dict[str, Any]:
    from ..analysis.static import LOCAL_COMPONENTS

    return {"type": "Sensitivities", "method": result.method,
            "parameters": list(result.parameters), "values": result.values,
            "modes": list(result.modes), "natural_hz": result.natural_hz.tolist(),
            "d_natural_hz": result.d_natural_hz.tolist(),
            "repeated": [list(group) for group in result.repeated],
            "dof_labels": list(result.dof_labels),
            "kinetic_energy": result.kinetic_energy.tolist(),
            "d_kinetic_energy": result.d_kinetic_energy.tolist(),
            "isolators": list(result.isolators), "static_cases": list(result.static_cases),
            "static_components": list(LOCAL_COMPONENTS),
            "static_forces": result.static_forces.tolist(),
            "d_static_forces": result.d_static_forces.tolist(),
            "static_deflections": result.static_deflections.tolist(),
            "d_static_deflections": result.d_static_deflections.tolist(),
            "frequencies_hz": result.frequencies_hz.tolist(),
            "grounded": list(result.grounded), "components": list(LOAD_NAMES),
            "transmitted": _complex(result.transmitted),
            "d_transmitted": _complex(result.d_transmitted)}


def _sensitivities_csv(result) -> tuple[list[str], list[list[str]]]:
    """Long form, one row per value and parameter: the natural frequencies, the static
    axial loads and the transmitted force magnitudes."""
    header = ["quantity", "item", "frequency_hz", "parameter", "value", "derivative"]
    rows = []
    for j, name in enumerate(result.parameters):
        for k, mode in enumerate(result.modes):
            rows.append(["natural_hz", f"mode {mode}", "", name,
                         _number(result.natural_hz[k]), _number(result.d_natural_hz[k, j])])
        for c, case in enumerate(result.static_cases):
            for i, iso in enumerate(result.isolators):
                rows.append(["axial_load", f"{case}:{iso}", "", name,
                             _number(result.static_forces[c, i, 0]),
                             _number(result.d_static_forces[c, i, 0, j])])
        magnitude, d_magnitude = result.transmitted_magnitude, result.d_transmitted_magnitude
        for n, f in enumerate(result.frequencies_hz):
            for i, iso in enumerate(result.grounded):
                for m, component in enumerate(LOAD_NAMES):
                    rows.append([f"|transmitted.{component}|", iso, _number(f), name,
                                 _number(magnitude[n, i, m]), _number(d_magnitude[n, i, m, j])])
    return header, rows


def _writers(result: Any):
    """The (JSON, CSV) writers of ``result``'s type."""
    if isinstance(result, Modes):
        return _modes, _modes_csv
    if isinstance(result, EffectiveMass):
        return _effective, _effective_csv
    from ..analysis.forcing import ForcingCheck
    from ..analysis.foundation.insertion import InsertionLoss
    from ..analysis.harmonic import HarmonicResponse
    from ..analysis.random_vibration import RandomResponse
    from ..analysis.response import TransmittedForces, TransmittedSummary
    from ..analysis.sensitivity import Sensitivities
    from ..analysis.static import StaticResult

    if isinstance(result, Sequence) and not isinstance(result, str):
        items = list(result)
        if all(isinstance(item, StaticResult) for item in items) and items:
            return _static, _static_csv
        if all(isinstance(item, ForcingCheck) for item in items):
            return _forcing, _forcing_csv  # an empty list: no [[forcing]] entries
    for kind, writers in ((HarmonicResponse, (_harmonic, _harmonic_csv)),
                          (TransmittedForces, (_transmitted, _transmitted_csv)),
                          (TransmittedSummary, (_summary, _summary_csv)),
                          (RandomResponse, (_random, _random_csv)),
                          (InsertionLoss, (_insertion, _insertion_csv)),
                          (Sensitivities, (_sensitivities, _sensitivities_csv))):
        if isinstance(result, kind):
            return writers
    raise VibisoError(f"no JSON or CSV writer for {type(result).__name__}; results that have "
                      "one: Modes, EffectiveMass, lists of StaticResult or ForcingCheck, "
                      "HarmonicResponse and its views, TransmittedForces, TransmittedSummary, "
                      "RandomResponse, InsertionLoss, Sensitivities")


#: The writers that take ``outputs`` (a selection of output labels).
_SELECTABLE = (_harmonic, _random)


def _write(result: Any, which: int, outputs: Sequence[str] | None) -> Any:
    writer = _writers(result)[which]
    if outputs is None:
        return writer(result)
    if _writers(result)[0] not in _SELECTABLE:
        raise VibisoError(f"outputs select among the outputs of a harmonic or random response, "
                          f"not of {type(result).__name__}")
    return writer(result, outputs)


def to_json(result: Any, *, outputs: Sequence[str] | None = None) -> dict[str, Any]:
    """``result`` as a JSON-ready dict of its type's schema, every non-finite number None.

    Parameters
    ----------
    result : Modes, EffectiveMass, HarmonicResponse, TransmittedForces, TransmittedSummary,
             RandomResponse, InsertionLoss, or a list of StaticResult or of ForcingCheck
    outputs : sequence of str, optional
        Only these outputs, in this order (a harmonic or random response).
    """
    return finite(_write(result, 0, outputs))


def write_json(result: Any, stream: IO[str], *, outputs: Sequence[str] | None = None,
               indent: int | None = None) -> None:
    """Write ``result`` to ``stream`` as strict JSON (:func:`to_json`), then a newline."""
    json.dump(to_json(result, outputs=outputs), stream, indent=indent, allow_nan=False)
    stream.write("\n")


def csv_table(result: Any, *, outputs: Sequence[str] | None = None
              ) -> tuple[list[str], list[list[str]]]:
    """``result`` as a CSV header and rows of strings (numbers as ``repr`` of the float).

    Harmonic results, transmitted forces, summaries, random responses and
    insertion losses have one row per frequency; modes and effective masses
    one per mode; static results one per load case and isolator; forcing
    checks one per forcing.  ``outputs`` as for :func:`to_json`.
    """
    return _write(result, 1, outputs)


def write_csv(result: Any, stream: IO[str], *, outputs: Sequence[str] | None = None) -> None:
    """Write ``result`` to ``stream`` as CSV (:func:`csv_table`)."""
    header, rows = csv_table(result, outputs=outputs)
    writer = csv.writer(stream, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
