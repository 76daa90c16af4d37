"""Where the machine meets the foundation: which isolator stands on which point,
and the loads and power at the CoGs.

Shared by :mod:`.coupling` (the mounted machine) and :mod:`.insertion` (the
machine bolted down), so public here.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ...errors import AnalysisError, ModelError, did_you_mean
from ...model.foundation import Foundation
from ..response import load_vector, model_frequencies

if TYPE_CHECKING:
    from ...engine.plan import Plan
    from ...model.system import Isolator, System

__all__ = ["Attachments", "attachments", "excitation_of", "combined_load", "input_power",
           "model_foundation", "foundation_frequencies",
           "POSITION_TOLERANCE"]

#: Points closer than this fraction of the model's size are the same point.
POSITION_TOLERANCE = 1e-6


@dataclass(frozen=True, eq=False)
class Attachments:
    """The grounded isolators and the foundation points they stand on.

    Attributes
    ----------
    isolators : tuple of Isolator
        The grounded isolators, in the model's order.
    point_index : (nisolators,) int ndarray
        The point each stands on (an index into ``Foundation.points``).
    positions : (npoints, 3) ndarray
        Where the points are.
    """

    isolators: tuple[Isolator, ...]
    point_index: NDArray[np.intp]
    positions: NDArray[np.float64]


def attachments(system: System, foundation: Foundation) -> Attachments:
    """Match the system's grounded isolators to the foundation's points.

    Without ``foundation.positions`` each point is named after one grounded
    isolator and stands at its ``point_b``; with them every grounded isolator
    stands on the point at its ``point_b`` (to :data:`POSITION_TOLERANCE` of
    the model's size).  A mismatch is a :class:`~vibiso.errors.ModelError`
    at ``foundation.points`` or ``foundation.positions``.
    """
    grounded = [iso for iso in system.isolators if iso.grounded]
    if not grounded:
        raise AnalysisError('the model has no isolator to the ground (body_b = "ground")')
    if foundation.positions is None:
        names = [iso.name for iso in grounded]
        unknown = [p for p in foundation.points if p not in names]
        missing = [n for n in names if n not in foundation.points]
        if unknown or missing or len(names) != len(foundation.points):
            detail = "; ".join(part for part in (
                unknown and "unknown: " + ", ".join(
                    f'"{p}"{did_you_mean(p, names)}' for p in unknown),
                missing and "missing: " + ", ".join(missing)) if part)
            raise ModelError(
                f"the foundation has {len(foundation.points)} points and the model "
                f"{len(names)} grounded isolators; without positions each point is named "
                f"after one grounded isolator ({detail})", key="foundation.points")
        index = [foundation.points.index(iso.name) for iso in grounded]
        positions = np.array([grounded[names.index(p)].point_b for p in foundation.points])
        return Attachments(tuple(grounded), np.array(index, dtype=np.intp), positions)
    positions = foundation.positions
    scale = max(1.0, np.abs(positions).max(),
                max(np.abs(iso.point_b).max() for iso in grounded))
    index = []
    for iso in grounded:
        dist = np.linalg.norm(positions - iso.point_b, axis=1)
        if dist.min() > POSITION_TOLERANCE * scale:
            raise ModelError(f'isolator "{iso.name}" stands at {iso.point_b.tolist()}, which is '
                             f"no point of the foundation (the nearest, "
                             f'"{foundation.points[int(dist.argmin())]}", is {dist.min():.3g} m '
                             "away)", key="foundation.positions")
        index.append(int(dist.argmin()))
    unused = [p for k, p in enumerate(foundation.points) if k not in index]
    if unused:
        raise ModelError(f"no grounded isolator stands on the points {', '.join(unused)}",
                         key="foundation.positions")
    return Attachments(tuple(grounded), np.array(index, dtype=np.intp), positions)


def model_foundation(system: System, foundation: Foundation | None) -> Foundation:
    """``foundation``, or by default the model's own ``[foundation]`` (``system.foundation``)."""
    if foundation is not None:
        return foundation
    if system.foundation is None:
        raise AnalysisError("the model has no [foundation]: give a Foundation")
    return system.foundation


def foundation_frequencies(system: System, foundation: Foundation, *,
                           points_per_decade: int = 200,
                           plan: Plan | None = None) -> NDArray[np.float64]:
    """The default grid of a foundation analysis.

    :func:`~vibiso.analysis.response.model_frequencies`, kept inside a
    measured foundation's table (nothing is extrapolated).
    """
    freq = model_frequencies(system, points_per_decade=points_per_decade, plan=plan)
    if foundation.frequencies_hz is not None:
        low, high = foundation.frequencies_hz[0], foundation.frequencies_hz[-1]
        inside = freq[(freq >= low) & (freq <= high)]
        freq = inside if inside.size >= 2 else foundation.frequencies_hz
    return freq


def excitation_of(input: str | Mapping[str, complex]) -> dict[str, complex]:
    """A unit load label or a load case as ``{label: complex amplitude}``."""
    out = {input: 1.0 + 0j} if isinstance(input, str) else \
        {label: complex(amp) for label, amp in input.items()}
    if not out:
        raise AnalysisError("give at least one input")
    if not all(np.isfinite(amp) for amp in out.values()):
        raise AnalysisError("every load amplitude must be finite")
    return out


def combined_load(system: System, excitation: Mapping[str, complex]) -> NDArray[np.complex128]:
    """``(ndof,)`` the generalised load at the CoGs of a load case."""
    return np.asarray(sum(amp * load_vector(system, label)
                          for label, amp in excitation.items()), dtype=complex)


def input_power(load: NDArray[np.complex128], q: NDArray[np.complex128],
                omega: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(nfreq,)`` ``1/2 Re(F . v*)`` of the load ``F`` on the motion ``q``, W."""
    return 0.5 * np.real(load[None] * np.conj(1j * omega[:, None] * q)).sum(axis=1)
