"""Static analysis: displacements under gravity and quasi-static g-loads, and
the load, moment and deflection every isolator carries.

An isolator is rejected before any dynamics matter when it is overloaded, in
tension or deflects too much; :func:`solve_static` flags each.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..engine.elements import ground_forces
from ..engine.plan import Plan, plan_for
from ..engine.solvers import check_static
from ..errors import AnalysisError
from ..model import coerce
from ..model.units import GRAVITY
from .response import load_resultant, load_vector

if TYPE_CHECKING:
    from ..model.cases import LoadCase
    from ..model.system import Isolator, System

__all__ = ["GRAVITY", "LOCAL_COMPONENTS", "IsolatorLoads", "StaticResult",
           "solve_static", "ROUNDOFF"]

LOCAL_COMPONENTS = ("Fp", "Fq", "Fr", "Mp", "Mq", "Mr")
#: Below this fraction of a load case's largest isolator force, :meth:`StaticResult.clean`
#: shows a value as 0 (round-off of an exact zero).
ROUNDOFF = 1e-9


@dataclass(frozen=True, eq=False)
class IsolatorLoads:
    """What one isolator carries in one load case, in its local p, q, r axes.

    Attributes
    ----------
    name : str
    forces : (6,) ndarray
        Fp, Fq, Fr (N) and Mp, Mq, Mr (N m) that the isolator applies to
        ``body_a`` (the supported side) at its attachment point, ``-K d``:
        the sign convention of :mod:`vibiso.engine.elements`, the same as the
        dynamic :class:`~vibiso.analysis.excitation.LoadResponse`.
    deflection : (6,) ndarray
        Local deflection (m, rad): ``body_a``'s motion at its point minus
        ``body_b``'s, along and about p, q, r.
    axial_load : float
        Compression along p (N), positive when the isolator pushes ``body_a``
        along +p (p pointing from ``body_b`` to ``body_a``, as usual);
        negative is tension.
    flags : tuple of str
        Why the isolator is rejected, empty when it is not.
    """

    name: str
    forces: NDArray[np.float64]
    deflection: NDArray[np.float64]
    axial_load: float
    flags: tuple[str, ...]

    @property
    def translation(self) -> float:
        """Magnitude of the translational deflection (m)."""
        return float(np.linalg.norm(self.deflection[:3]))


@dataclass(frozen=True, eq=False)
class StaticResult:
    """The static equilibrium of one load case.

    Attributes
    ----------
    case : str
    displacements : (ndof,) ndarray
        Each body's CoG translation (m) and rotation (rad), in DOF order.
    dof_labels : tuple of str
    isolators : tuple of IsolatorLoads
        In the system's isolator order.
    ground_reaction : (6,) ndarray
        Total force and moment (about the global origin) the isolators apply
        to the foundation; it balances the applied loads.
    applied : (6,) ndarray
        Total applied force and moment about the global origin.
    method : str
        How ``K u = f`` was solved: ``"dense symmetric"`` (one LAPACK
        symmetric-indefinite solve for all load cases) or ``"sparse LU"`` (one
        factorisation of the sparse ``K``), whichever the plan estimates cheaper
        (:meth:`~vibiso.engine.plan.Plan.solve_static`).
    """

    case: str
    displacements: NDArray[np.float64]
    dof_labels: tuple[str, ...]
    isolators: tuple[IsolatorLoads, ...]
    ground_reaction: NDArray[np.float64]
    applied: NDArray[np.float64]
    method: str

    @property
    def flagged(self) -> tuple[IsolatorLoads, ...]:
        """The isolators with at least one flag."""
        return tuple(iso for iso in self.isolators if iso.flags)

    def clean(self, values: ArrayLike) -> NDArray[np.float64]:
        """``values`` for display: round-off of a zero shown as 0.

        A value below :data:`ROUNDOFF` of the largest isolator force or moment
        of this load case is round-off of an exact zero (a symmetric model's
        lateral force, say) and becomes 0.
        """
        scale = max((float(np.abs(iso.forces).max()) for iso in self.isolators), default=0.0)
        values = np.asarray(values, dtype=float)
        return np.where(np.abs(values) < ROUNDOFF * scale, 0.0, values)

    def isolator(self, name: str) -> IsolatorLoads:
        for iso in self.isolators:
            if iso.name == name:
                return iso
        raise AnalysisError(f'no isolator "{name}"')


def _load_vector(system: System, acceleration: NDArray[np.float64],
                 loads: Mapping[str, float]) -> NDArray[np.float64]:
    out = np.zeros(system.ndof)
    for n, body in enumerate(system.bodies):
        out[6 * n:6 * n + 3] = body.mass * acceleration
    for label, value in loads.items():
        out += value * load_vector(system, label)
    return out


def solve_static(system: System, gravity: ArrayLike | None = None,
                 load_cases: Sequence[LoadCase] | None = None, *,
                 plan: Plan | None = None) -> tuple[StaticResult, ...]:
    """Static equilibrium ``K u = f`` under gravity and each load case.

    Parameters
    ----------
    system : System
    gravity : (3,) array_like, optional
        m/s^2; by default the model's own (``system.gravity``, whose default is
        :data:`~vibiso.model.units.GRAVITY` along -z).
    load_cases : sequence of LoadCase, optional
        Solved after the gravity case, which is always first and named "gravity";
        by default the model's own ``[[load_cases]]`` (``system.load_cases``).

    Returns
    -------
    tuple of StaticResult
    """
    plan = plan_for(system, plan)
    gravity = system.gravity if gravity is None else coerce.as_vector(gravity, "gravity")
    load_cases = system.load_cases if load_cases is None else load_cases
    try:
        check_static(system, np.zeros(1), plan=plan)
    except AnalysisError:
        raise AnalysisError("no static equilibrium: the model has rigid-body modes "
                            "(some motion meets no spring)") from None
    cases: list[tuple[str, NDArray[np.float64], Mapping[str, float]]] = [("gravity", gravity, {})]
    cases += [(case.name, case.acceleration + (gravity if case.gravity else 0.0), case.loads)
              for case in load_cases]
    rhs = np.column_stack([_load_vector(system, acc, loads) for _, acc, loads in cases])
    displacements, method = plan.solve_static(rhs)
    isolators = system.isolators
    columns, local = plan.element_maps
    stiffness = np.array([iso.stiffness for iso in isolators], dtype=float).reshape(-1, 6, 6)
    # every isolator's local deflection and force on body_a (the spring resists its
    # deflection), batched over isolators: (ncases, nisolators, 6)
    padded = np.vstack([displacements, np.zeros((1, len(cases)))])  # row -1: the ground
    deflections = np.einsum("nij,njc->cni", local, padded[columns])
    forces = -np.einsum("nij,cnj->cni", stiffness, deflections)
    grounded = np.array([iso.grounded for iso in isolators], dtype=bool)
    arms = np.array([iso.force_points[1] for iso in isolators if iso.grounded],
                    dtype=float).reshape(-1, 3)
    on_ground = ground_forces([iso for iso in isolators if iso.grounded],
                              forces[:, grounded][..., None])[..., 0]
    reactions = on_ground.sum(axis=1)
    reactions[:, 3:] += np.cross(arms[None], on_ground[:, :, :3]).sum(axis=1)
    translations = np.linalg.norm(deflections[..., :3], axis=-1)  # (ncases, nisolators)
    results = []
    for n, (name, _, _) in enumerate(cases):
        per_isolator = tuple(
            IsolatorLoads(name=iso.name, forces=force, deflection=local_deflection,
                          axial_load=float(force[0]),
                          flags=_flags(iso, float(force[0]), float(translation)))
            for iso, force, local_deflection, translation
            in zip(isolators, forces[n], deflections[n], translations[n]))
        applied = np.asarray(load_resultant(system, rhs[:, n]), dtype=float)  # real loads
        results.append(StaticResult(case=name, displacements=displacements[:, n],
                                    dof_labels=system.dof_labels, isolators=per_isolator,
                                    ground_reaction=reactions[n], applied=applied,
                                    method=method))
    return tuple(results)


def _flags(iso: Isolator, axial: float, deflection: float) -> tuple[str, ...]:
    """What is wrong with an isolator's static load: ``axial`` its p force (N) and
    ``deflection`` the magnitude of its translation (m)."""
    flags = []
    if axial < 0:
        flags.append(f"in tension along p ({axial:.4g} N)")
    if iso.rated_load is not None and axial > iso.rated_load:
        flags.append(f"overloaded: {axial:.4g} N > rated {iso.rated_load:.4g} N")
    if iso.max_deflection is not None and deflection > iso.max_deflection:
        flags.append(f"deflects {deflection * 1e3:.3g} mm > limit "
                     f"{iso.max_deflection * 1e3:.3g} mm")
    return tuple(flags)

