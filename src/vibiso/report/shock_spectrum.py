"""The shock section's SRS figure: the maximax shock response spectrum of a case's excitation.

The spectrum is :func:`vibiso.analysis.shock.srs.shock_response_spectrum`'s, Q = 10 on
its default grid, drawn log-log in g, with the model's elastic natural frequencies
marked, so that the figure shows what each mode would see were it a single DOF.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..analysis.shock.srs import ShockSpectrum, shock_response_spectrum
from ..model.pulses import Pulse, Record
from .section import FONT, text

__all__ = ["excitation_spectrum", "srs_figure"]



def excitation_spectrum(excitation: Pulse | Record) -> ShockSpectrum:
    """The Q = 10 SRS of a case's excitation; a record is first resampled at its shortest
    step (from t = 0, the leading zeros changing nothing)."""
    if isinstance(excitation, Record):
        excitation = excitation.sample(excitation.time_step_s)
    return shock_response_spectrum(excitation)


def srs_figure(spectrum: ShockSpectrum, name: str, modes_hz: np.ndarray) -> dict[str, Any]:
    """A plotly figure (dict) of ``spectrum``'s acceleration in g, the modes marked."""
    f = spectrum.frequencies_hz
    shown = [m for m in np.asarray(modes_hz, dtype=float) if f[0] <= m <= f[-1]]
    traces = [{"type": "scatter", "mode": "lines", "x": f.tolist(),
               "y": spectrum.acceleration_g.tolist(),
               "name": f"maximax acceleration, Q = {spectrum.q:g}"}]
    if shown:
        traces.append({"type": "scatter", "mode": "markers", "x": shown,
                       "y": np.interp(np.log(shown), np.log(f),
                                      spectrum.acceleration_g).tolist(),
                       "name": "natural frequencies", "marker": {"symbol": "x", "size": 9}})
    layout = {"title": {"text": f"Shock response spectrum, {text(name)}",
                        "x": 0.01},
              "font": FONT, "height": 380, "margin": {"l": 60, "r": 20, "t": 50, "b": 50},
              "xaxis": {"title": {"text": "natural frequency (Hz)"}, "type": "log"},
              "yaxis": {"title": {"text": "g"}, "type": "log"}, "showlegend": True}
    return {"data": traces, "layout": layout}
