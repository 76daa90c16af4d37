"""Analytic sensitivities of a parametrised model: frequencies, energies, forces, static loads.

For parameters ``p`` of a :class:`~vibiso.io.parametrised.ParametrisedModel`,
:func:`sensitivities` evaluates the model once and differentiates every
parameter from that one evaluation.  The chain rule runs in two parts, neither
a finite difference:

1. ``d(number)/dp`` for every number of the file written as an expression,
   forward-mode on the expression's tree (dual numbers), and
   ``d(System)/d(number)`` from the key it stands at (:mod:`vibiso.io.tangent`);
2. ``dM/dp``, ``dK/dp`` and the dynamic stiffness's ``dZ/dp`` from the element
   layer's maps, analytically (:mod:`vibiso.engine.tangent`).

Then, with mass-normalised shapes ``phi`` (``phi^T M phi = 1``):

- **eigenvalues** ``lambda = w^2``: ``dlambda = phi^T (dK - lambda dM) phi``, and
  ``df = dlambda / (2 w) / (2 pi)``;
- **mode shapes**, for a simple eigenvalue, exactly as Nelson's method gives them
  (not by a truncated modal expansion), from the bordered system of Lee and Jung
  (the "algebraic method", Computers & Structures 62, 1997),
  ``[[K - lambda M, M phi], [phi^T M, 0]] [dphi; mu] =
  [-(dK - lambda dM - dlambda M) phi; -phi^T dM phi / 2]``, one LU per mode for
  all parameters at once;
- **kinetic-energy fractions** ``e = phi * (M phi)`` (as
  :attr:`vibiso.engine.modes.Modes.kinetic_energy`):
  ``de = dphi * (M phi) + phi * (dM phi + M dphi)``;
- **transmitted forces** ``T = B Z_e(w) G x`` with ``Z(w) x = f``:
  ``dx = -Z^-1 (dZ x)``, then ``dT = dB Z_e G x + B dZ_e G x + B Z_e (dG x + G dx)``;
- **static displacements, deflections and forces**: ``du = K^-1 (df - dK u)``,
  ``dd = dG u + G du`` and ``d(-K_e d) = -dK_e d - K_e dd``.

**Repeated modes.** Modes whose eigenvalues differ by less than
``cluster_tolerance`` times their size form a group (so do the rigid-body
modes).  A group's eigenvalue derivatives are, for each parameter, the
eigenvalues of the projected matrix ``Phi_c^T (dK - lambda dM) Phi_c``, in
ascending order: the one-sided derivatives of the group's ascending
eigenvalues as the parameter increases (equal to the two-sided ones when the
parameter keeps the degeneracy).  Their shape and energy derivatives are
undefined (NaN) and a :class:`~vibiso.errors.RepeatedModeWarning` says so.
Rigid-body modes have NaN frequency, shape and energy derivatives.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..engine import solvers
from ..engine.modes import solve_modes
from ..engine.plan import Plan
from ..engine.tangent import (
    dynamic_action,
    element_dynamic_derivatives,
    local_map_derivatives,
    matrix_derivatives,
    transmitted_derivatives,
)
from ..errors import AnalysisError, RepeatedModeWarning, did_you_mean
from ..model.units import angular, hertz
from .response import frequency_grid, load_vector, transmitted_forces
from .static import solve_static

if TYPE_CHECKING:
    from ..engine.tangent import SystemTangent
    from ..io.parametrised import ParametrisedModel
    from ..model.system import System

__all__ = ["Sensitivities", "sensitivities", "CLUSTER_TOLERANCE", "MAX_DOF"]

#: Eigenvalues closer than this, relative to their size, are treated as repeated.
CLUSTER_TOLERANCE = 1e-6
#: The most DOFs: the derivatives are dense ``(npar, ndof, ndof)`` matrices.
MAX_DOF = 600
#: Matrix entries per batched solve of the shape derivatives.
CHUNK_ENTRIES = 2_000_000

METHOD = ("analytic: dlambda = phi^T (dK - lambda dM) phi; shapes by the bordered "
          "(algebraic) solve; forces by dx = -Z^-1 dZ x; static by du = K^-1 (df - dK u)")


@dataclass(frozen=True, eq=False)
class Sensitivities:
    """Values and their derivatives with respect to parameters, parameter axis last.

    Attributes
    ----------
    parameters : tuple of str
        The parameters differentiated, in the order of the last axis.
    values : dict of str to float
        Every parameter's value where the model was evaluated.
    dof_labels : tuple of str
    modes : tuple of int
        Mode numbers, from 1, ascending in frequency.
    natural_hz, d_natural_hz : (nmodes,), (nmodes, npar) ndarray
        Natural frequencies (Hz) and their derivatives (Hz per unit of each
        parameter); NaN for rigid-body modes.
    eigenvalues, d_eigenvalues : (nmodes,), (nmodes, npar) ndarray
        ``w^2`` (rad^2/s^2) and their derivatives.
    shapes, d_shapes : (ndof, nmodes), (ndof, nmodes, npar) ndarray
        Mass-normalised shapes with :class:`~vibiso.engine.modes.Modes`' sign
        (largest component positive) and their derivatives; NaN for repeated
        and rigid-body modes.
    kinetic_energy, d_kinetic_energy : (ndof, nmodes), (ndof, nmodes, npar) ndarray
        :attr:`~vibiso.engine.modes.Modes.kinetic_energy` and its derivatives.
    repeated : tuple of tuple of int
        Groups of repeated modes (mode numbers from 1), rigid-body modes included.
    isolators : tuple of str
        Every isolator of the system, in its order.
    static_cases : tuple of str
        ``"gravity"``, then the model's load cases (empty when not computed).
    static_displacements, d_static_displacements : (ncases, ndof), (ncases, ndof, npar)
    static_deflections, d_static_deflections : (ncases, nisolators, 6), (..., npar)
        Local deflections (m, rad) of every isolator, as
        :class:`~vibiso.analysis.static.IsolatorLoads`.
    static_forces, d_static_forces : (ncases, nisolators, 6), (..., npar)
        Local forces on body_a, ``-K d`` (``[..., 0]`` is the axial load).
    frequencies_hz : (nfreq,) ndarray
        Where the transmitted forces are evaluated (empty when not asked).
    grounded : tuple of str
        The grounded isolators, in the order of the forces' second axis.
    transmitted, d_transmitted : (nfreq, ngrounded, 6), (..., npar) complex ndarray
        :func:`~vibiso.analysis.response.transmitted_forces` values and derivatives.
    excitation : dict of str to complex
        The input of the transmitted forces.
    method : str
    """

    parameters: tuple[str, ...]
    values: dict[str, float]
    dof_labels: tuple[str, ...]
    modes: tuple[int, ...]
    natural_hz: NDArray[np.float64]
    d_natural_hz: NDArray[np.float64]
    eigenvalues: NDArray[np.float64]
    d_eigenvalues: NDArray[np.float64]
    shapes: NDArray[np.float64]
    d_shapes: NDArray[np.float64]
    kinetic_energy: NDArray[np.float64]
    d_kinetic_energy: NDArray[np.float64]
    repeated: tuple[tuple[int, ...], ...]
    isolators: tuple[str, ...]
    static_cases: tuple[str, ...]
    static_displacements: NDArray[np.float64]
    d_static_displacements: NDArray[np.float64]
    static_deflections: NDArray[np.float64]
    d_static_deflections: NDArray[np.float64]
    static_forces: NDArray[np.float64]
    d_static_forces: NDArray[np.float64]
    frequencies_hz: NDArray[np.float64]
    grounded: tuple[str, ...]
    transmitted: NDArray[np.complex128]
    d_transmitted: NDArray[np.complex128]
    excitation: dict[str, complex]
    method: str = METHOD

    def index(self, parameter: str) -> int:
        """The position of ``parameter`` on the last axis."""
        if parameter not in self.parameters:
            raise AnalysisError(f'no parameter "{parameter}"'
                                f"{did_you_mean(parameter, self.parameters)}; differentiated: "
                                f"{', '.join(self.parameters)}")
        return self.parameters.index(parameter)

    @property
    def transmitted_magnitude(self) -> NDArray[np.float64]:
        """``(nfreq, ngrounded, 6)`` ``|T|``."""
        return np.abs(self.transmitted)

    @property
    def d_transmitted_magnitude(self) -> NDArray[np.float64]:
        """``(nfreq, ngrounded, 6, npar)`` ``d|T| = Re(conj(T) dT) / |T|`` (NaN where T = 0)."""
        magnitude = np.abs(self.transmitted)[..., None]
        with np.errstate(invalid="ignore", divide="ignore"):
            out = (np.conj(self.transmitted)[..., None] * self.d_transmitted).real / magnitude
        return np.where(magnitude > 0, out, np.nan)


def sensitivities(model: ParametrisedModel, parameters: Sequence[str] | None = None, *,
                  values: Mapping[str, float] | None = None,
                  frequencies_hz: ArrayLike | None = None,
                  inputs: str | Mapping[str, complex] | None = None,
                  static: bool = True,
                  cluster_tolerance: float = CLUSTER_TOLERANCE) -> Sensitivities:
    """Values and analytic derivatives of the modes, static loads and transmitted forces.

    Parameters
    ----------
    model : ParametrisedModel
    parameters : sequence of str, optional
        The parameters to differentiate with respect to; default all of the model's.
    values : mapping of str to float, optional
        Where to evaluate: overrides of the model's parameter values.
    frequencies_hz : (nfreq,) array_like, optional
        Frequencies of the transmitted forces; with ``inputs``.
    inputs : str or mapping of str to complex, optional
        The load of the transmitted forces, as for
        :func:`~vibiso.analysis.response.transmitted_forces`.
    static : bool, optional
        Whether to differentiate the static equilibrium (default True; it needs
        a model without rigid-body modes).
    cluster_tolerance : float, optional
        Relative gap below which eigenvalues count as repeated.

    Returns
    -------
    Sensitivities

    Raises
    ------
    AnalysisError
        For an unknown parameter, ``frequencies_hz`` without ``inputs`` (or the
        reverse), a parameter that drives a frequency table or a foundation, or
        a static analysis of a model with rigid-body modes.
    """
    names = _names(model, parameters)
    if (frequencies_hz is None) != (inputs is None):
        raise AnalysisError("give frequencies_hz and inputs together (the transmitted forces "
                            "at those frequencies for that load), or neither")
    if not (isinstance(cluster_tolerance, (int, float)) and 0 <= cluster_tolerance < 1):
        raise AnalysisError(f"cluster_tolerance must be a number from 0 to 1, got "
                            f"{cluster_tolerance!r}")
    system, tangent = model.tangent(names, values)
    if system.ndof > MAX_DOF:
        raise AnalysisError(f"the sensitivities use dense matrices, for at most {MAX_DOF} DOFs "
                            f"({MAX_DOF // 6} bodies); this model has {system.ndof}")
    dlocal = local_map_derivatives(system, tangent) if system.isolators else None
    dmass, dstiff, _, _ = matrix_derivatives(system, tangent, dlocal)
    plan = Plan(system)  # one plan for the model at these values, shared by the three parts
    modal = _modal(plan, dmass, dstiff, float(cluster_tolerance))
    statics = _static(plan, tangent, dlocal, dstiff) if static else _no_static(system, names)
    if frequencies_hz is not None:
        forces = _transmitted(plan, tangent, dlocal, frequency_grid(frequencies_hz), inputs)
    else:
        grounded = tuple(iso.name for iso in system.isolators if iso.grounded)
        forces = (np.zeros(0), grounded, np.zeros((0, len(grounded), 6), dtype=complex),
                  np.zeros((0, len(grounded), 6, len(names)), dtype=complex), {})
    return Sensitivities(parameters=names, values=model.values(values),
                         dof_labels=system.dof_labels, **modal, **statics,
                         isolators=tuple(iso.name for iso in system.isolators),
                         frequencies_hz=forces[0], grounded=forces[1], transmitted=forces[2],
                         d_transmitted=forces[3], excitation=forces[4])


def _names(model: ParametrisedModel, parameters: Sequence[str] | None) -> tuple[str, ...]:
    known = tuple(model.parameters)
    names = known if parameters is None else (
        (parameters,) if isinstance(parameters, str) else tuple(parameters))
    if not names:
        raise AnalysisError("no parameters to differentiate: the model file has no "
                            "[parameters] table" if not known else "give at least one parameter")
    for name in names:
        if name not in known:
            raise AnalysisError(f'unknown parameter "{name}"{did_you_mean(str(name), known)}; '
                                f"the model's parameters are: {', '.join(known) or 'none'}")
    if len(set(names)) != len(names):
        raise AnalysisError(f"a parameter is named twice: {', '.join(names)}")
    return names


def _clusters(eigenvalues: NDArray[np.float64], nrigid: int, tolerance: float
              ) -> list[list[int]]:
    groups: list[list[int]] = []
    for k, value in enumerate(eigenvalues):
        if groups and (k < nrigid or value - eigenvalues[groups[-1][-1]] <= tolerance * value):
            groups[-1].append(k)
        else:
            groups.append([k])
    return groups


def _modal(plan: Plan, dmass, dstiff, tolerance: float) -> dict:
    system = plan.system
    modes = solve_modes(system, plan=plan)
    mass = plan.matrices.mass
    stiffness = plan.matrices.stiffness
    phi = modes.shapes
    lam = np.zeros(len(modes.frequencies_hz))
    lam[modes.nrigid:] = angular(modes.frequencies_hz[modes.nrigid:]) ** 2
    npar, ndof, nmodes = dmass.shape[0], system.ndof, len(lam)
    # (npar, ndof, nmodes): (dK - lambda dM) phi for every mode and parameter
    change = dstiff @ phi - lam * (dmass @ phi)
    dlam = np.einsum("im,pim->mp", phi, change)
    dphi = np.full((ndof, nmodes, npar), np.nan)
    groups = _clusters(lam, modes.nrigid, tolerance)
    simple = [g[0] for g in groups if len(g) == 1 and g[0] >= modes.nrigid]
    for group in groups:
        if len(group) > 1:
            basis = phi[:, group]
            projected = np.einsum("ia,pib->pab", basis,
                                  dstiff @ basis - lam[group[0]] * (dmass @ basis))
            dlam[group] = np.linalg.eigvalsh(0.5 * (projected + projected.transpose(0, 2, 1))).T
    elastic_groups = [g for g in groups if len(g) > 1 and g[0] >= modes.nrigid]
    if elastic_groups:
        shown = "; ".join(", ".join(str(k + 1) for k in g) for g in elastic_groups)
        warnings.warn(f"repeated modes ({shown}, within {tolerance:g} of each other): their "
                      "shape and energy derivatives are undefined (NaN); their frequency "
                      "derivatives are the group's (ascending, for an increasing parameter)",
                      RepeatedModeWarning, stacklevel=3)
    if simple:
        k = np.array(simple)
        mphi = mass @ phi[:, k]                                      # (ndof, ns)
        bordered = _Bordered(stiffness, mass, lam[k], mphi)
        rhs = np.zeros((len(k), ndof + 1, npar))
        rhs[:, :ndof] = -(change[:, :, k] - dlam[k].T[:, None, :] * mphi[None]).transpose(2, 1, 0)
        rhs[:, ndof] = -0.5 * np.einsum("im,pim->mp", phi[:, k], dmass @ phi[:, k])
        chunk = max(1, CHUNK_ENTRIES // (ndof + 1) ** 2)  # modes per batched solve
        for start in range(0, len(k), chunk):
            part = slice(start, start + chunk)
            try:
                solved = np.linalg.solve(bordered[part], rhs[part])
            except np.linalg.LinAlgError:
                raise AnalysisError("a mode's derivative is singular: give a larger "
                                    "cluster_tolerance") from None
            dphi[:, k[part]] = solved[:, :ndof].transpose(1, 0, 2)
    mphi_all = mass @ phi
    denergy = (dphi * mphi_all[:, :, None]
               + phi[:, :, None] * (np.einsum("pij,jm->imp", dmass, phi)
                                    + np.einsum("ij,jmp->imp", mass, dphi)))
    omega = np.sqrt(lam)
    with np.errstate(divide="ignore", invalid="ignore"):
        dfreq = np.where(omega[:, None] > 0, hertz(dlam / (2 * omega[:, None])), np.nan)
    return dict(modes=tuple(range(1, nmodes + 1)), natural_hz=modes.frequencies_hz,
                d_natural_hz=dfreq, eigenvalues=lam, d_eigenvalues=dlam, shapes=phi,
                d_shapes=dphi, kinetic_energy=modes.kinetic_energy, d_kinetic_energy=denergy,
                repeated=tuple(tuple(k + 1 for k in g) for g in groups if len(g) > 1))


class _Bordered:
    """The bordered matrices ``[[K - lambda M, M phi], [phi^T M, 0]]`` of a few modes at a
    time (built when sliced, so that all of them are never in memory at once)."""

    def __init__(self, stiffness, mass, eigenvalues, mphi) -> None:
        self.stiffness, self.mass, self.eigenvalues, self.mphi = (stiffness, mass, eigenvalues,
                                                                  mphi)

    def __getitem__(self, part: slice) -> NDArray[np.float64]:
        lam, mphi = self.eigenvalues[part], self.mphi[:, part]
        ndof = len(self.stiffness)
        out = np.zeros((len(lam), ndof + 1, ndof + 1))
        out[:, :ndof, :ndof] = self.stiffness[None] - lam[:, None, None] * self.mass[None]
        out[:, :ndof, ndof] = mphi.T
        out[:, ndof, :ndof] = mphi.T
        return out


def _no_static(system: System, names: tuple[str, ...]) -> dict:
    n, p = len(system.isolators), len(names)
    return dict(static_cases=(), static_displacements=np.zeros((0, system.ndof)),
                d_static_displacements=np.zeros((0, system.ndof, p)),
                static_deflections=np.zeros((0, n, 6)), d_static_deflections=np.zeros((0, n, 6, p)),
                static_forces=np.zeros((0, n, 6)), d_static_forces=np.zeros((0, n, 6, p)))


def _static(plan: Plan, tangent: SystemTangent, dlocal, dstiff) -> dict:
    system = plan.system
    results = solve_static(system, plan=plan)
    u = np.array([r.displacements for r in results])                 # (ncases, ndof)
    npar = len(tangent.parameters)
    cases = [(system.gravity, tangent.gravity, np.zeros((npar, system.ndof)))]
    for c, case in enumerate(system.load_cases):
        acc = case.acceleration + (system.gravity if case.gravity else 0.0)
        dacc = tangent.acceleration[:, c] + (tangent.gravity if case.gravity else 0.0)
        cases.append((acc, dacc, tangent.loads[:, c]))
    dforce = np.zeros((len(cases), system.ndof, npar))
    for c, (acc, dacc, dloads) in enumerate(cases):
        for n, body in enumerate(system.bodies):
            dforce[c, 6 * n:6 * n + 3] = (np.outer(acc, tangent.mass[:, n])
                                          + body.mass * dacc.T)
        dforce[c] += dloads.T
    rhs = dforce - np.einsum("pij,cj->cip", dstiff, u)
    ncases, ndof = u.shape
    du, _ = plan.solve_static(rhs.transpose(1, 0, 2).reshape(ndof, -1))
    du = du.reshape(ndof, ncases, npar).transpose(1, 0, 2)
    deflections = np.array([[iso.deflection for iso in r.isolators] for r in results])
    forces = np.array([[iso.forces for iso in r.isolators] for r in results])
    niso = len(system.isolators)
    if niso:
        columns, local = plan.element_maps
        pad = np.concatenate([u, np.zeros((ncases, 1))], axis=1)[:, columns]
        dpad = np.concatenate([du, np.zeros((ncases, 1, npar))], axis=1)[:, columns]
        ddefl = (np.einsum("pnij,cnj->cnip", dlocal, pad)
                 + np.einsum("nij,cnjp->cnip", local, dpad))
        stiffness = np.array([iso.stiffness for iso in system.isolators])
        dforces = -(np.einsum("pnij,cnj->cnip", tangent.stiffness, deflections)
                    + np.einsum("nij,cnjp->cnip", stiffness, ddefl))
    else:
        ddefl = dforces = np.zeros((ncases, 0, 6, npar))
        deflections = forces = np.zeros((ncases, 0, 6))
    return dict(static_cases=tuple(r.case for r in results), static_displacements=u,
                d_static_displacements=du, static_deflections=deflections,
                d_static_deflections=ddefl, static_forces=forces, d_static_forces=dforces)


def _transmitted(plan: Plan, tangent: SystemTangent, dlocal, freq, inputs):
    system = plan.system
    values = transmitted_forces(system, freq, inputs, method="direct", plan=plan)
    load = sum(amp * load_vector(system, label) for label, amp in values.excitation.items())
    identity = np.eye(system.ndof)
    motion, _ = solvers.solve(system, freq, np.asarray(load, dtype=complex)[:, None], identity,
                              "direct", plan=plan)
    motion = motion[:, :, 0]
    omega = angular(freq)
    elements = element_dynamic_derivatives(system, tangent, omega)
    action = dynamic_action(system, tangent, omega, motion, dlocal, elements)
    dmotion, _ = solvers.solve(system, freq, -action, identity, "direct", plan=plan)
    grounded = np.array([n for n, iso in enumerate(system.isolators) if iso.grounded],
                        dtype=np.intp)
    dforces = transmitted_derivatives(system, tangent, grounded, omega, motion, dmotion,
                                      dlocal, elements)
    return (freq, values.isolators, values.values, dforces, values.excitation)
