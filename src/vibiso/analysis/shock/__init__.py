"""Shock: the transient response to foundation shock pulses and records.

The excitations (:class:`~vibiso.model.pulses.Pulse`, :class:`~vibiso.model.pulses.Record`)
and the model file's shock cases (:class:`~vibiso.model.shock.ShockCase`) are model
values; here :mod:`.transient` holds the time integration (:func:`shock_response`),
:mod:`.result` its result and :mod:`.case` the run of the model's cases
(:func:`run_shock_cases`); the shock response spectrum and the response-spectrum design
check are modules of their own here.
"""

from .case import run_shock_cases
from .result import Exceedance, Peak, ShockResponse
from .transient import shock_response

__all__ = ["run_shock_cases", "shock_response", "ShockResponse", "Peak", "Exceedance"]
