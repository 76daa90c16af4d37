"""Forcing frequencies: how close each lies to a natural frequency whose mode
it excites, and how well the mounting isolates it."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..engine.modes import solve_modes
from ..engine.plan import Plan, plan_for
from ..model.cases import Forcing
from ..model.labels import LOAD_NAMES, split_label
from .response import load_resultant, load_vector, transmitted_forces

if TYPE_CHECKING:
    from ..engine.modes import Modes
    from ..model.system import System

__all__ = ["ForcingCheck", "check_forcing", "EXCITED_SHARE"]

#: A mode is excited when its modal force is at least this fraction of the largest.
EXCITED_SHARE = 1e-3


@dataclass(frozen=True, eq=False)
class ForcingCheck:
    """One forcing frequency checked against the modes.

    Attributes
    ----------
    forcing : Forcing
    nearest : list of (mode, frequency_hz, ratio)
        The natural frequencies just below and just above the forcing
        frequency (either may be missing), ``ratio = forcing / natural``.
    resonant : list of (mode, frequency_hz, ratio, description)
        Excited modes whose ratio lies inside the band: each a warning.
    transmitted : float
        Magnitude of the resultant the foundation receives, of the same kind
        as the input (force for forces, moment about the input body's CoG for
        moments), per the excitation as given.
    transmissibility : float
        ``transmitted`` over the excitation's magnitude.
    isolation_db : float
        ``-20 log10(transmissibility)``: positive when the mounting isolates.
    summed_vertical_force : float
        Sum over grounded isolators of ``|Fz|`` (N), the paper's Figure 9 quantity.
    method : str
        The solver path of the transmitted forces (:mod:`vibiso.engine.solvers`).
    """

    forcing: Forcing
    nearest: list[tuple[int, float, float]]
    resonant: list[tuple[int, float, float, str]]
    transmitted: float
    transmissibility: float
    isolation_db: float
    summed_vertical_force: float
    method: str

    @property
    def warnings(self) -> list[str]:
        f = self.forcing
        return [f'{f.name} at {f.frequency_hz:.4g} Hz is near mode {mode + 1} at {fn:.4g} Hz '
                f"(ratio {ratio:.3f}), which it excites: {description}"
                for mode, fn, ratio, description in self.resonant]


def _excited(modes: Modes, load: NDArray[np.complex128]) -> NDArray[np.bool_]:
    modal_force = np.abs(modes.shapes.T @ load)
    return modal_force >= EXCITED_SHARE * max(modal_force.max(), 1e-300)


def check_forcing(system: System, forcing: Forcing | Sequence[Forcing] | None = None, *,
                  modes: Modes | None = None,
                  plan: Plan | None = None) -> tuple[ForcingCheck, ...]:
    """Check forcing frequencies: nearby excited modes and the isolation achieved.

    Parameters
    ----------
    system : System
    forcing : Forcing or sequence of Forcing, optional
        What to check; by default every ``[[forcing]]`` entry of the model
        (``system.forcing``).
    modes : Modes, optional
        The system's modes, if already computed.

    Returns
    -------
    tuple of ForcingCheck
        One per forcing entry, in order.
    """
    plan = plan_for(system, plan)
    entries = system.forcing if forcing is None else (
        (forcing,) if isinstance(forcing, Forcing) else tuple(forcing))
    if not entries:
        return ()
    modes = solve_modes(system, plan=plan) if modes is None else modes
    return tuple(_check_one(system, entry, modes, plan) for entry in entries)


def _check_one(system: System, forcing: Forcing, modes: Modes, plan: Plan) -> ForcingCheck:
    excitation = forcing.excitation
    load = np.asarray(sum(amp * load_vector(system, label) for label, amp in excitation.items()),
                      dtype=complex)
    freq = modes.frequencies_hz
    ratio = np.divide(forcing.frequency_hz, freq, out=np.full(len(freq), np.inf),
                      where=freq > 0)
    below = np.flatnonzero(freq <= forcing.frequency_hz)
    above = np.flatnonzero(freq > forcing.frequency_hz)
    nearest = [(int(k), float(freq[k]), float(ratio[k]))
               for k in ([below[-1]] if below.size else []) + ([above[0]] if above.size else [])]
    inside = (ratio >= forcing.band[0]) & (ratio <= forcing.band[1]) & _excited(modes, load)
    resonant = [(int(k), float(freq[k]), float(ratio[k]), modes.descriptions[k])
                for k in np.flatnonzero(inside)]

    result = transmitted_forces(system, [forcing.frequency_hz], excitation, plan=plan)
    bodies = {split_label(label)[0] for label in excitation}
    kinds = {split_label(label)[1] for label in excitation}
    moments = kinds <= set(LOAD_NAMES[3:])
    if moments and len(bodies) == 1:
        about = system.body(bodies.pop()).cog
    else:
        about = np.zeros(3)
    rows = slice(3, 6) if moments else slice(0, 3)
    transmitted = float(np.linalg.norm(result.resultant(about)[0, rows]))
    magnitude = float(np.linalg.norm(load_resultant(system, load, about)[rows]))
    transmissibility = transmitted / magnitude if magnitude else np.nan
    with np.errstate(divide="ignore"):
        isolation = float(-20 * np.log10(transmissibility))
    return ForcingCheck(forcing=forcing, nearest=nearest, resonant=resonant,
                        transmitted=transmitted, transmissibility=transmissibility,
                        isolation_db=isolation,
                        summed_vertical_force=float(result.summed_magnitude("Fz")[0]),
                        method=result.method)

