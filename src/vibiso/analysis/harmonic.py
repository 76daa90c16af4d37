"""The one harmonic result: labelled, frequency first, with the solver path that made it.

:class:`HarmonicResponse` holds ``values (nfreq, noutputs, ninputs)`` with
the frequency grid and the output and input labels.  Every harmonic
result is this type or a thin view of it: FRFs
(:class:`~vibiso.analysis.response.FrequencyResponse`); the response of every
DOF and isolator to loads, unbalance or base motion
(:class:`~vibiso.analysis.excitation.LoadResponse`); engine orders, speed
first with one input per order (:class:`~vibiso.analysis.excitation.OrderResponse`);
a flexible foundation, one input for the load case
(:class:`~vibiso.analysis.foundation.coupling.FoundationResponse`); forces on
the foundation (:class:`~vibiso.analysis.response.TransmittedForces`, whose
``response`` is one); and random vibration
(:class:`~vibiso.analysis.random_vibration.RandomResponse`, PSDs ``|H|^2 S``
of its ``response``).  Amplitudes are complex peak values with time
dependence ``exp(i w t)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import AnalysisError
from ..model.labels import label_index

__all__ = ["HarmonicResponse"]


@dataclass(frozen=True, eq=False)
class HarmonicResponse:
    """Harmonic responses between labelled inputs and outputs on a frequency grid.

    Attributes
    ----------
    frequencies_hz : (nfreq,) ndarray
    values : (nfreq, noutputs, ninputs) complex ndarray
    outputs, inputs : tuple of str
        Labels of ``values``' second and third axes.
    method : str
        The solver path that computed it (:mod:`vibiso.engine.solvers`).
    """

    frequencies_hz: NDArray[np.float64]
    values: NDArray[np.complex128]
    outputs: tuple[str, ...]
    inputs: tuple[str, ...]
    method: str

    def __post_init__(self) -> None:
        shape = (len(self.frequencies_hz), len(self.outputs), len(self.inputs))
        if self.values.shape != shape:
            raise AnalysisError(f"values must be (nfreq, noutputs, ninputs) = {shape}, got "
                                f"{self.values.shape}")

    def select(self, output: str, input: str) -> NDArray[np.complex128]:
        """``(nfreq,)`` the response of ``output`` to ``input``."""
        return self.values[:, label_index(self.outputs, output, "output"),
                           label_index(self.inputs, input, "input")]
