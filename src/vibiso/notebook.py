"""HTML tables for Jupyter: how a system or a result shows in a notebook.

The model and the results know nothing of notebooks; the display is registered from
here, with IPython's HTML formatter, by the IPython extension::

    %load_ext vibiso.notebook

(or ``vibiso.notebook.register()`` in a running IPython).  Each class is registered by
its module and name (``for_type_by_name``), so nothing is imported until a value of it is
shown.  The functions below are usable on their own too.

Plain HTML, no dependencies.  Every piece of text, names included, goes
through :func:`html.escape` in :func:`_table` and :func:`_heading`, the only
places that write it.
"""

from __future__ import annotations

import html
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import ModelError

if TYPE_CHECKING:
    from .analysis.response import FrequencyResponse, TransmittedForces
    from .engine.modes import Modes
    from .model.system import System

__all__ = ["system_html", "modes_html", "frf_html", "transmitted_html", "HTML_FORMATTERS",
           "register", "load_ipython_extension", "unload_ipython_extension"]


def _expect(value: object, module: str, name: str) -> None:
    """Refuse an argument of the wrong type with a message, not an AttributeError."""
    import importlib

    kind = getattr(importlib.import_module(module, __package__), name)
    if not isinstance(value, kind):
        raise ModelError(f"expected a vibiso {name}, got {type(value).__name__}")


_CELL = ' style="text-align:left;vertical-align:top;padding:1px 8px"'


def _heading(text: str, detail: str = "") -> str:
    out = f"<strong>{html.escape(text)}</strong>"
    return out + (f" {html.escape(detail)}" if detail else "")


def _table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    head = "".join(f"<th{_CELL}>{html.escape(str(h))}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td{_CELL}>{html.escape(str(c))}</td>" for c in row)
                   + "</tr>" for row in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _block(*parts: str) -> str:
    return '<div class="vibiso">' + "".join(f"<div>{p}</div>" for p in parts) + "</div>"


def _numbers(values: np.ndarray) -> str:
    return "[" + ", ".join(f"{v:.4g}" for v in np.asarray(values, dtype=float).ravel()) + "]"


def _complex(value: complex) -> str:
    value = complex(value)
    return f"{value.real:.4g}" if value.imag == 0 else f"({value.real:.4g}{value.imag:+.4g}j)"


def _grid(frequencies_hz: np.ndarray) -> str:
    if len(frequencies_hz) == 0:
        return "no frequencies"
    return (f"{len(frequencies_hz)} frequencies, {frequencies_hz.min():.4g} to "
            f"{frequencies_hz.max():.4g} Hz")


def _peak(frequencies_hz: np.ndarray, magnitude: np.ndarray) -> tuple[str, str]:
    """(peak value, frequency) of a magnitude curve, as text."""
    if len(magnitude) == 0:
        return "", ""
    n = int(np.argmax(magnitude))
    return f"{magnitude[n]:.4g}", f"{frequencies_hz[n]:.4g}"


def system_html(system: System) -> str:
    """Bodies and isolators of ``system`` as two HTML tables.

    Parameters
    ----------
    system : System

    Returns
    -------
    str
    """
    _expect(system, ".model.system", "System")
    bodies = [(b.name, f"{b.mass:.6g}", _numbers(np.diag(b.inertia)), _numbers(b.cog))
              for b in system.bodies]
    isolators = [(i.name, f"{i.body_a} \N{RIGHTWARDS ARROW} {i.body_b}", _numbers(i.point_a),
                  _numbers(np.diag(i.stiffness)), f"{i.loss_factor:.4g}")
                 for i in system.isolators]
    title = f"System {system.name}" if system.name else "System"
    return _block(
        _heading(title, f"{len(system.bodies)} bodies, {len(system.isolators)} isolators, "
                        f"{system.ndof} DOF, total mass {system.total_mass:.6g} kg"),
        _table(["body", "mass (kg)", "inertia Ixx, Iyy, Izz (kg m²)", "cog (m)"], bodies),
        _table(["isolator", "body_a \N{RIGHTWARDS ARROW} body_b", "point_a (m)",
                "stiffness diagonal p, q, r (N/m), about p, q, r (N m/rad)", "loss factor"],
               isolators),
    )


def modes_html(modes: Modes) -> str:
    """The modes as a table: number, frequency, dominant DOFs, description.

    Parameters
    ----------
    modes : Modes

    Returns
    -------
    str
    """
    _expect(modes, ".engine.modes", "Modes")
    rows = [(k + 1, f"{modes.frequencies_hz[k]:.2f}",
             ", ".join(f"{label} {100 * share:.0f}%" for label, share in modes.dominant_dofs(k)),
             modes.descriptions[k]) for k in range(len(modes))]
    return _block(
        _heading("Modes", f"{len(modes)} modes of {len(modes.dof_labels)} DOF"),
        _table(["mode", "frequency (Hz)", "dominant DOFs (kinetic energy)", "description"], rows),
    )


def frf_html(result: FrequencyResponse) -> str:
    """A summary of an FRF result: kind, labels, grid, and each pair's peak.

    Parameters
    ----------
    result : FrequencyResponse

    Returns
    -------
    str
    """
    _expect(result, ".analysis.response", "FrequencyResponse")
    rows = [(output, input, *_peak(result.frequencies_hz, np.abs(result.values[:, o, i])))
            for o, output in enumerate(result.outputs) for i, input in enumerate(result.inputs)]
    return _block(
        _heading(f"Frequency response ({result.kind})", _grid(result.frequencies_hz)),
        _heading("inputs:", ", ".join(result.inputs)),
        _heading("outputs:", ", ".join(result.outputs)),
        _table(["output", "input", "peak |H|", "at (Hz)"], rows),
    )


def transmitted_html(result: TransmittedForces) -> str:
    """A summary of transmitted forces: excitation, isolators, grid, each component's peak.

    Parameters
    ----------
    result : TransmittedForces

    Returns
    -------
    str
    """
    _expect(result, ".analysis.response", "TransmittedForces")
    excitation = ", ".join(label if amplitude == 1 else
                           f"{label} \N{MULTIPLICATION SIGN} {_complex(amplitude)}"
                           for label, amplitude in result.excitation.items())
    rows = [(name, *_peak(result.frequencies_hz, result.summed_magnitude(name)))
            for name in result.components]
    return _block(
        _heading("Transmitted forces", _grid(result.frequencies_hz)),
        _heading("excitation:", excitation),
        _heading(f"{len(result.isolators)} grounded isolators:", ", ".join(result.isolators)),
        _table(["component", "peak sum over isolators of |component| (N, N m)", "at (Hz)"],
               rows),
    )


#: The classes shown as HTML in a notebook: (module, class name) -> the function that
#: draws one.
HTML_FORMATTERS: dict[tuple[str, str], Callable[[Any], str]] = {
    ("vibiso.model.system", "System"): system_html,
    ("vibiso.engine.modes", "Modes"): modes_html,
    ("vibiso.analysis.response", "FrequencyResponse"): frf_html,
    ("vibiso.analysis.response", "TransmittedForces"): transmitted_html,
}


def _html_formatter(ipython: Any) -> Any:
    return ipython.display_formatter.formatters["text/html"]


def register(ipython: Any = None) -> None:
    """Show systems, modes, FRFs and transmitted forces as HTML tables in ``ipython``
    (by default the running IPython; without one, nothing is done)."""
    if ipython is None:
        try:
            from IPython import get_ipython
        except ImportError:
            return
        ipython = get_ipython()
        if ipython is None:
            return
    formatter = _html_formatter(ipython)
    for (module, name), draw in HTML_FORMATTERS.items():
        formatter.for_type_by_name(module, name, draw)


def load_ipython_extension(ipython: Any) -> None:
    """``%load_ext vibiso.notebook``: :func:`register` the HTML display."""
    register(ipython)


def unload_ipython_extension(ipython: Any) -> None:
    """``%unload_ext vibiso.notebook``: remove what :func:`load_ipython_extension` added."""
    formatter = _html_formatter(ipython)
    for module, name in HTML_FORMATTERS:
        formatter.pop(f"{module}.{name}", None)
