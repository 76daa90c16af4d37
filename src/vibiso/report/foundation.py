"""The report's section for a model file with a ``[foundation]``: the power into the
flexible foundation and the insertion loss of the mounting, for a vertical unit load on
each body (not on the intermediate masses).

The numbers are the public API's (:func:`vibiso.foundation_response`,
:func:`vibiso.insertion_loss`, :func:`vibiso.rigid_insertion_loss`) on a log
grid from a decade below the lowest mode to three times the highest
(:func:`vibiso.analysis.response.default_frequencies`), kept inside a measured
foundation's table.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..analysis.foundation import foundation_response, insertion_loss, rigid_insertion_loss
from ..analysis.foundation.interface import foundation_frequencies
from ..errors import AnalysisError
from .section import Section, fragment, text

if TYPE_CHECKING:
    from .. import Plan
    from ..model.system import System

__all__ = ["section", "text", "POINTS_PER_DECADE"]

#: The density of the section's frequency grid.
POINTS_PER_DECADE = 50
_COLOURS = ("#3b6ea5", "#c0504d", "#4f9a4f", "#8064a2", "#e08a2c", "#4bacc6")


def _grid(system: System, foundation, plan: Plan) -> np.ndarray:
    freq = foundation_frequencies(system, foundation, points_per_decade=POINTS_PER_DECADE,
                                  plan=plan)
    return freq[freq > 0]


def _curve(x: np.ndarray, y, name: str, colour: str, dash: str = "solid",
           axis: str = "") -> dict[str, Any]:
    return {"type": "scatter", "mode": "lines", "x": x.tolist(),
            "y": [float(v) if np.isfinite(v) else None for v in np.asarray(y, dtype=float)],
            "name": name, "line": {"color": colour, "width": 1.5, "dash": dash},
            **({"xaxis": f"x{axis}", "yaxis": f"y{axis}"} if axis else {})}


def section(system: System, plan: Plan) -> Section | None:
    """The flexible foundation's section, or None when the model file has no ``[foundation]``."""
    foundation = system.foundation
    if foundation is None or not any(iso.grounded for iso in system.isolators):
        return None
    freq = _grid(system, foundation, plan)
    bodies = [b.name for b in system.bodies if b.intermediate_of is None]
    power_traces, loss_traces, rows, notes = [], [], [], []
    for n, body in enumerate(bodies):
        load, colour = f"{body}.Fz", _COLOURS[n % len(_COLOURS)]
        mounted = foundation_response(system, foundation, freq, load, plan=plan)
        power_traces.append(_curve(freq, mounted.total_power, text(f"unit {load}"), colour))
        measure = "power"
        try:
            flexible = insertion_loss(system, foundation, freq, load, measure=measure, plan=plan)
        except AnalysisError:  # a foundation without loss takes no power: compare velocity
            measure = "velocity"
            flexible = insertion_loss(system, foundation, freq, load, measure=measure, plan=plan)
            notes.append(f"The foundation absorbs no power under {load} (it has no loss): its "
                         "insertion loss compares the velocity at the points.")
        loss_traces.append(_curve(freq, flexible.values_db,
                                  text(f"unit {load}: on this foundation ({measure})"), colour))
        try:
            rigid = rigid_insertion_loss(system, freq, load, plan=plan)
        except AnalysisError:
            rigid = None
        if rigid is not None:
            loss_traces.append(_curve(freq, rigid.values_db,
                                      text(f"unit {load}: on a rigid foundation (force)"),
                                      colour, dash="dash"))
        peak = int(np.argmax(mounted.total_power))
        rows.append({"load": load, "measure": measure,
                     "peak_power": float(mounted.total_power[peak]),
                     "peak_hz": float(freq[peak]),
                     "flexible": _at_forcing(system, lambda f, m, load=load: insertion_loss(
                         system, foundation, f, load, measure=m, plan=plan), measure),
                     "rigid": None if rigid is None else _at_forcing(
                         system, lambda f, m, load=load: rigid_insertion_loss(
                             system, f, load, measure=m, plan=plan),
                         "force")})
    layout = {"font": {"size": 12}, "margin": {"l": 60, "r": 20, "t": 50, "b": 50},
              "height": 440, "xaxis": {"type": "log", "title": {"text": "frequency (Hz)"}},
              "showlegend": True,  # the legend names the load even for one curve
              "legend": {"orientation": "h", "x": 0, "y": -0.2, "yanchor": "top"}}
    figures = {
        "foundation-power": {"data": power_traces, "layout": {
            **layout, "title": {"text": "Power into the foundation", "x": 0.01},
            "yaxis": {"type": "log", "title": {"text": "W per (unit load)^2"}}}},
        "foundation-loss": {"data": loss_traces, "layout": {
            **layout, "title": {"text": "Insertion loss of the mounting", "x": 0.01},
            "yaxis": {"title": {"text": "dB (positive: the mounts help)"}}}},
    }
    html = fragment("foundation.html.j2", source=foundation.source or "a table",
                    points=len(foundation.points), dofs=foundation.dofs, rows=rows,
                    forcing=[f.name for f in system.forcing], notes=notes,
                    low=float(freq[0]), high=float(freq[-1]), count=len(freq))
    return Section(id="foundation", title="Flexible foundation", html=html, figures=figures)


def _at_forcing(system: System, loss, measure: str) -> list[str]:
    """The insertion loss at each forcing frequency, computed there (``loss`` is the
    function of the frequencies that gives it)."""
    out = []
    for forcing in system.forcing:
        try:
            value = float(loss([forcing.frequency_hz], measure).values_db[0])
        except AnalysisError as err:  # outside a measured table, or no power at that frequency
            out.append(f"undefined ({err})")
            continue
        out.append(f"{value:.1f} dB" if np.isfinite(value) else "undefined")
    return out
