"""The report's shock section: the model file's ``[[shock]]`` cases in time.

For each case: the bodies' absolute acceleration (g) and their displacement
relative to the foundation (mm) against time, the peak of each body, isolator
and named point with its time, and every ``max_shock_deflection`` and
``sway_space`` exceeded.  All numbers are :func:`vibiso.run_shock_cases`'s.

The shock response spectrum of each case's excitation is one more figure
(:mod:`vibiso.report.shock_spectrum`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .. import solve_modes
from ..analysis.shock.case import direction_label, run_shock_cases
from ..model.pulses import Pulse
from ..model.units import GRAVITY
from .section import FONT, Section, fragment, text
from .shock_spectrum import excitation_spectrum, srs_figure

if TYPE_CHECKING:
    from .. import Plan
    from ..analysis.shock.result import ShockResponse
    from ..model.system import System

__all__ = ["section", "MAX_POINTS"]

#: Samples per curve drawn (a longer history is drawn at every k-th step).
MAX_POINTS = 2000

def section(system: System, plan: Plan) -> Section | None:
    """The shock section, or None when the model has no ``[[shock]]`` cases."""
    if not system.shock:
        return None
    modes = solve_modes(system, plan=plan)  # the SRS figures' markers, and, when complete, every
    # case's basis (a large model's lowest modes are not: its basis depends on each pulse)
    results = run_shock_cases(system, modes=modes if len(modes) == system.ndof else None,
                              plan=plan)
    modes_hz = modes.frequencies_hz
    cases, figures = [], {}
    for n, result in enumerate(results):
        ids = (f"shock-{n}-acc", f"shock-{n}-disp", f"shock-{n}-srs")
        figures[ids[0]] = _figure(result, system, "acceleration")
        figures[ids[1]] = _figure(result, system, "displacement")
        figures[ids[2]] = srs_figure(excitation_spectrum(system.shock[n].excitation),
                                     result.name, modes_hz)
        cases.append(_case(result, system, ids))
    return Section(id="shock", title="Shock",
                   html=fragment("shock.html.j2", cases=cases), figures=figures)


def _case(result: ShockResponse, system: System, ids: tuple[str, ...]) -> dict[str, Any]:
    step = result.times_s[1] - result.times_s[0]
    bodies = []
    for body in system.bodies:
        acc = max((result.peak("absolute acceleration", f"{body.name}.{a}") for a in "xyz"),
                  key=lambda p: abs(p.value))
        disp = max((result.peak("relative displacement", f"{body.name}.{a}") for a in "xyz"),
                   key=lambda p: abs(p.value))
        bodies.append({"name": body.name, "acc_g": acc.value / GRAVITY, "acc_label": acc.label,
                       "acc_ms": 1e3 * acc.time_s, "disp_mm": 1e3 * disp.value,
                       "disp_label": disp.label, "disp_ms": 1e3 * disp.time_s})
    flagged = {(x.kind, x.name) for x in result.exceedances}
    largest = np.abs(result.forces[:, :, :3]).max(initial=0.0)
    isolators = []
    for n, name in enumerate(result.isolators):
        magnitude = np.linalg.norm(result.deflections[:, n, :3], axis=1)
        k = int(np.argmax(magnitude))
        force = np.abs(result.forces[:, n, :3]).max(axis=0)
        force[force <= 1e-9 * largest] = 0.0  # zero by symmetry: what is left is roundoff
        isolators.append({"name": name, "deflection_mm": 1e3 * magnitude[k],
                          "at_ms": 1e3 * result.times_s[k],
                          "force_kn": (force / 1e3).tolist(),
                          "flagged": ("isolator", name) in flagged})
    points = []
    for name in result.points:
        peak = result.peak("point displacement", f"{name}.|xyz|")
        points.append({"name": name, "disp_mm": 1e3 * peak.value, "at_ms": 1e3 * peak.time_s,
                       "flagged": ("point", name) in flagged})
    excitation = system.shock[[c.name for c in system.shock].index(result.name)].excitation
    return {"name": result.name, "direction": direction_label(result.direction),
            "excitation": (excitation.shape if isinstance(excitation, Pulse)
                           else f"record {excitation.source}"),
            "peak_g": excitation.peak / GRAVITY, "method": result.method,
            "damping": result.damping, "steps": len(result.times_s) - 1,
            "step_ms": 1e3 * step, "end_ms": 1e3 * result.times_s[-1], "ids": ids,
            "bodies": bodies, "isolators": isolators, "points": points,
            "limits": len(result.shock_limits),
            "exceedances": [{"kind": x.kind, "name": x.name, "component": x.component,
                             "peak_mm": 1e3 * x.peak, "limit_mm": 1e3 * x.limit,
                             "ratio": x.ratio, "at_ms": 1e3 * x.time_s}
                            for x in result.exceedances]}


def _figure(result: ShockResponse, system: System, what: str) -> dict[str, Any]:
    stride = max(1, int(np.ceil(len(result.times_s) / MAX_POINTS)))
    t = (1e3 * result.times_s[::stride]).tolist()
    traces = []
    if what == "acceleration":
        title, unit = f"Absolute acceleration, {text(result.name)}", "g"
        traces.append({"type": "scatter", "mode": "lines", "x": t,
                       "y": (result.excitation[::stride] / GRAVITY).tolist(),
                       "name": "foundation", "line": {"dash": "dot", "color": "#555"}})
        array, scale = result.absolute_acceleration, 1 / GRAVITY
    else:
        title, unit = f"Displacement relative to the foundation, {text(result.name)}", "mm"
        array, scale = result.relative_displacement, 1e3
    largest = np.abs(array[:, [k for k, label in enumerate(result.dof_labels)
                               if label.rsplit(".", 1)[1] in "xyz"]]).max(initial=0.0)
    for b, body in enumerate(system.bodies):
        for a, axis in enumerate("xyz"):
            curve = array[::stride, 6 * b + a]
            if np.abs(array[:, 6 * b + a]).max() <= 1e-9 * largest:
                continue  # zero by symmetry
            traces.append({"type": "scatter", "mode": "lines", "x": t,
                           "y": (scale * curve).tolist(), "name": text(f"{body.name}.{axis}")})
    if what == "displacement":
        for n, name in enumerate(result.points):
            magnitude = np.linalg.norm(result.point_displacement[::stride, n], axis=1)
            traces.append({"type": "scatter", "mode": "lines", "x": t,
                           "y": (1e3 * magnitude).tolist(), "name": text(f"{name} |xyz|"),
                           "line": {"dash": "dash"}})
    layout = {"title": {"text": title, "x": 0.01}, "font": FONT, "height": 380,
              "margin": {"l": 60, "r": 20, "t": 50, "b": 50},
              "xaxis": {"title": {"text": "time (ms)"}},
              "yaxis": {"title": {"text": unit}}, "showlegend": True}
    return {"data": traces, "layout": layout}
