"""The one place where the benchmarks reach past vibiso's public API.

Everything else in benchmarks/ uses ``vibiso.*`` names, the model value types
and ``method=`` arguments only, so that it runs before and after the engine
rewrite (issue 8).  What is imported here is looked up in each place it has
lived, and a missing name degrades to ``None`` instead of an ImportError.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect

import vibiso


def _find(name: str, *modules: str):
    for module in modules:
        try:
            value = getattr(importlib.import_module(module), name, None)
        except ImportError:
            continue
        if value is not None:
            return value
    return getattr(vibiso, name, None)


#: The frequency-table value type (for the benchmark models' rubber mounts).
FrequencyTable = _find("FrequencyTable", "vibiso.model.frequency_table", "vibiso.model",
                       "vibiso.frequency_table")
#: Summed and resultant ground forces computed in chunks, if vibiso has it.
transmitted_summary = _find("transmitted_summary", "vibiso.analysis.response",
                            "vibiso.analysis", "vibiso.response")


def summed_vertical_force(system, frequencies_hz, load: str):
    """``(nfreq,)`` sum over the grounded isolators of ``|Fz|`` and the path that ran."""
    if transmitted_summary is not None:
        result = transmitted_summary(system, frequencies_hz, load)
        return result.summed_magnitude[:, 2], result.method
    result = vibiso.transmitted_forces(system, frequencies_hz, load)
    return result.summed_magnitude("Fz"), result.method


def method_of(result) -> str:
    """The solver path a result says it used (``"-"`` where it has no ``method``)."""
    method = getattr(result, "method", None)
    if method is None and getattr(result, "responses", None):  # OrderResponse
        method = getattr(result.responses[0], "method", None)
    return str(method) if method is not None else "-"


def frequency_table(frequencies_hz, ratio, loss_factor):
    """A ``FrequencyTable`` whichever name its grid has (``frequency_hz`` before issue 8)."""
    names = {f.name for f in dataclasses.fields(FrequencyTable)}
    key = "frequencies_hz" if "frequencies_hz" in names else "frequency_hz"
    return FrequencyTable(**{key: frequencies_hz}, ratio=ratio, loss_factor=loss_factor)


def against_speed(function, system, speeds_rpm, excitation, **options):
    """``unbalance_response`` or ``order_response`` in either argument order: the speeds
    before the excitation since issue 8, after it before."""
    first = list(inspect.signature(function).parameters)[1]
    if first == "speeds_rpm":
        return function(system, speeds_rpm, excitation, **options)
    return function(system, excitation, speeds_rpm, **options)


#: SuperLU's options for vibiso's symmetric matrices, for a sparse LU baseline that
#: factorises exactly as vibiso's sparse path does.
SPLU_OPTIONS = _find("SPLU_OPTIONS", "vibiso.engine.solvers") or {}
