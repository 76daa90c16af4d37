"""The response of every DOF and isolator: :class:`LoadResponse` and the one routine,
:func:`element_response`, that the load, unbalance, engine-order and base-motion
analyses share: one call of the dispatch :func:`vibiso.engine.solvers.solve`
observing every DOF and every isolator's deflection, then the isolator forces
and the forces on the foundation from the element layer.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..engine import elements, solvers
from ..engine.plan import Plan, plan_for
from ..errors import AnalysisError, did_you_mean
from ..model.labels import LOAD_NAMES, pick
from ..model.units import angular
from .harmonic import HarmonicResponse
from .response import TransmittedForces

if TYPE_CHECKING:
    from ..model.system import System

__all__ = ["LoadResponse", "element_response", "MOTION_KINDS", "LOCAL_AXES"]

#: Power of ``i w`` that turns a displacement into each kind of motion.
MOTION_KINDS = {"displacement": 0, "velocity": 1, "acceleration": 2}
#: Names of an isolator's local axes, in the order of its deflections and forces.
LOCAL_AXES = ("p", "q", "r", "rp", "rq", "rr")


def _motion_power(kind: str) -> int:
    if kind not in MOTION_KINDS:
        raise AnalysisError(f'unknown kind "{kind}"{did_you_mean(kind, MOTION_KINDS)}; '
                            f"use one of {', '.join(MOTION_KINDS)}")
    return MOTION_KINDS[kind]


@dataclass(frozen=True, eq=False)
class LoadResponse(HarmonicResponse):
    """Response of every DOF and isolator to load columns (or base motions).

    A :class:`~vibiso.analysis.harmonic.HarmonicResponse` whose outputs are,
    in order, the DOF labels; ``"<isolator>.deflection.<axis>"`` for every
    isolator, then ``"<isolator>.force.<axis>"`` for every isolator (local
    axes p, q, r, rp, rq, rr); and ``"<isolator>.Fx"`` ... ``"<isolator>.Mz"``
    for every grounded one.  The array attributes below are views of ``values``.

    Sign convention (the same as static :class:`~vibiso.analysis.static.IsolatorLoads`
    and :mod:`vibiso.engine.elements`): a deflection is the body_a side's
    motion minus the body_b side's, and an isolator's force is the force it
    applies to body_a, ``-Z_e(w) d``; ``transmitted`` is the opposite force,
    on the foundation, in global axes.

    Attributes
    ----------
    frequencies_hz : (nfreq,) ndarray
    displacements : (nfreq, ndof, ninputs) complex ndarray
        Absolute DOF displacements (m, rad).
    deflections, forces : (nfreq, nisolators, 6, ninputs) complex ndarray
        Each isolator's deflection, and its force and moment on body_a, along
        and about its local p, q, r.
    transmitted : (nfreq, ngrounded, 6, ninputs) complex ndarray
        Force and moment on the foundation, global axes, at each grounded
        isolator's ``force_points[1]`` (``point_b``; a bushing's elastic centre).
    dof_labels, isolators, grounded, inputs : tuple of str
    points : (ngrounded, 3) ndarray
        Where ``transmitted`` acts.
    speeds_rpm : (nfreq,) ndarray or None
        The shaft speeds, for responses against speed.
    method : str
        The solver path (:mod:`vibiso.engine.solvers`).
    """

    dof_labels: tuple[str, ...] = ()
    isolators: tuple[str, ...] = ()
    grounded: tuple[str, ...] = ()
    points: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 3)))
    speeds_rpm: NDArray[np.float64] | None = None

    def _block(self, start: int, count: int) -> NDArray[np.complex128]:
        nf, nin = len(self.frequencies_hz), len(self.inputs)
        return self.values[:, start:start + 6 * count].reshape(nf, count, 6, nin)

    @property
    def displacements(self) -> NDArray[np.complex128]:
        return self.values[:, :len(self.dof_labels)]

    @property
    def deflections(self) -> NDArray[np.complex128]:
        return self._block(len(self.dof_labels), len(self.isolators))

    @property
    def forces(self) -> NDArray[np.complex128]:
        return self._block(len(self.dof_labels) + 6 * len(self.isolators), len(self.isolators))

    @property
    def transmitted(self) -> NDArray[np.complex128]:
        return self._block(len(self.dof_labels) + 12 * len(self.isolators), len(self.grounded))

    def input_frequencies_hz(self, input: str | None = None) -> NDArray[np.float64]:
        """``(nfreq,)`` the frequencies at which the column ``input`` is excited.

        :attr:`frequencies_hz` for a response at one frequency per grid point;
        an :class:`~vibiso.analysis.excitation.OrderResponse` runs each order
        at its own multiple of the shaft speed.
        """
        pick(self.inputs, input, "input")
        return self.frequencies_hz

    def motion(self, output: str, input: str | None = None,
               kind: str = "displacement") -> NDArray[np.complex128]:
        """``(nfreq,)`` one DOF's displacement, velocity or acceleration."""
        row = pick(self.dof_labels, output, "output")
        power = _motion_power(kind)
        factor = (1j * angular(self.input_frequencies_hz(input))) ** power
        return factor * self.displacements[:, row, pick(self.inputs, input, "input")]

    def deflection(self, isolator: str, input: str | None = None) -> NDArray[np.complex128]:
        """``(nfreq, 6)`` one isolator's local deflection."""
        return self.deflections[:, pick(self.isolators, isolator, "isolator"), :,
                                pick(self.inputs, input, "input")]

    def isolator_force(self, isolator: str, input: str | None = None) -> NDArray[np.complex128]:
        """``(nfreq, 6)`` one isolator's local force and moment on its body_a."""
        return self.forces[:, pick(self.isolators, isolator, "isolator"), :,
                           pick(self.inputs, input, "input")]

    def transmitted_forces(self, input: str | None = None) -> TransmittedForces:
        """One input's forces on the foundation, as
        :class:`~vibiso.analysis.response.TransmittedForces`."""
        n = pick(self.inputs, input, "input")
        return TransmittedForces(frequencies_hz=self.input_frequencies_hz(self.inputs[n]),
                                 values=self.transmitted[..., n], isolators=self.grounded,
                                 points=self.points, excitation={self.inputs[n]: 1.0 + 0j},
                                 method=self.method)

    def _scaled(self, factor: NDArray[np.complex128]) -> LoadResponse:
        """A copy with every input scaled per frequency by ``factor``, ``(nfreq,)``."""
        return replace(self, values=self.values * factor[:, None, None])


def element_response(system: System, freq: NDArray[np.float64], loads: NDArray[np.complex128],
                     inputs: tuple[str, ...], method: str = "auto",
                     ground: NDArray[np.complex128] | None = None, *,
                     plan: Plan | None = None) -> LoadResponse:
    """The :class:`LoadResponse` to ``loads``, by one call of the dispatch.

    Parameters
    ----------
    system : System
    freq : (nfreq,) ndarray
    loads : (ndof, ninputs) or (nfreq, ndof, ninputs) complex ndarray
    inputs : tuple of str
    method : str
        For :func:`vibiso.engine.solvers.solve`.
    ground : (nfreq, ngrounded, 6, ninputs) complex ndarray, optional
        The part of each grounded isolator's local deflection made by the
        ground's motion (base motion), or None for a still foundation.
    plan : Plan, optional
        The solver plan of ``system``.
    """
    plan = plan_for(system, plan)
    isolators = system.isolators
    grounded = [n for n, iso in enumerate(isolators) if iso.grounded]
    ndof, niso, nf = system.ndof, len(isolators), len(freq)
    observe = plan.observe_all
    observed, used = solvers.solve(system, freq, loads, observe, method, plan=plan)
    nin = observed.shape[2]
    deflections = observed[:, ndof:].reshape(nf, niso, 6, nin)
    if ground is not None:
        deflections[:, grounded] += ground
    omega = angular(freq)
    forces = elements.isolator_forces(isolators, omega, deflections, plan.mount_types)
    g_isolators = [isolators[n] for n in grounded]
    # on the foundation: the opposite of the force on body_a, in global axes
    transmitted = elements.ground_forces(g_isolators, forces[:, grounded])
    values = np.concatenate([observed, forces.reshape(nf, 6 * niso, nin),
                             transmitted.reshape(nf, -1, nin)], axis=1)
    outputs = (*system.dof_labels,
               *(f"{iso.name}.deflection.{a}" for iso in isolators for a in LOCAL_AXES),
               *(f"{iso.name}.force.{a}" for iso in isolators for a in LOCAL_AXES),
               *(f"{iso.name}.{c}" for iso in g_isolators for c in LOAD_NAMES))
    return LoadResponse(
        frequencies_hz=freq, values=values, outputs=outputs, inputs=inputs, method=used,
        dof_labels=system.dof_labels, isolators=tuple(iso.name for iso in isolators),
        grounded=tuple(iso.name for iso in g_isolators),
        points=np.array([iso.force_points[1] for iso in g_isolators]).reshape(-1, 3))
