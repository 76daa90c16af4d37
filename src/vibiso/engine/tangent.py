"""Derivatives of the assembled matrices and of the element layer with respect to parameters.

A :class:`SystemTangent` holds the derivative of every number of a
:class:`~vibiso.model.system.System` that the analyses use (body mass,
inertia and CoG; isolator points, axes, stiffness, damping and loss factor;
gravity and the load cases' loads) with respect to ``npar`` parameters,
parameter axis first.  From it, and from the same element maps the assembly
uses (:func:`vibiso.engine.elements.element_maps`), this module gives

- :func:`local_map_derivatives`: ``dG/dp`` of every isolator's local deflection
  map, analytic: ``G = sign [[A^T, A^T S(r)^T], [0, A^T]]`` for each side, so
  ``dG = sign [[dA^T, dA^T S(r)^T + A^T S(dr)^T], [0, dA^T]]`` with ``r`` the
  lever arm from the body's CoG to the point where the force acts;
- :func:`matrix_derivatives`: ``dM/dp``, ``dK/dp``, ``dS/dp`` (structural) and
  ``dC/dp`` (viscous), every element's ``dG^T K G + G^T dK G + G^T K dG``
  scattered as :func:`vibiso.engine.assembly.assemble` scatters ``G^T K G``;
- :func:`dynamic_action`: ``dZ(w)/dp @ x`` for the dynamic stiffness, with each
  element's own ``K*(w) + i w C`` (:func:`vibiso.engine.elements.type_stiffness`,
  frequency tables included).

Nothing here is a finite difference: every derivative is exact to rounding.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..model.frequency_table import complex_scaling
from ..model.geometry import block_rotation, skew
from ..model.units import hertz
from .assembly import scatter
from .elements import element_maps, element_points, mount_types, type_stiffness

if TYPE_CHECKING:
    from ..model.system import System

__all__ = ["SystemTangent", "local_map_derivatives", "mass_derivative", "matrix_derivatives",
           "element_dynamic_derivatives", "dynamic_action", "transmitted_derivatives"]


@dataclass(frozen=True, eq=False)
class SystemTangent:
    """The derivatives of a system's numbers with respect to ``npar`` parameters.

    Every array has the parameter axis first.

    Attributes
    ----------
    parameters : tuple of str
    mass : (npar, nbodies) ndarray
    inertia : (npar, nbodies, 3, 3) ndarray
    cog : (npar, nbodies, 3) ndarray
    point_a, point_b : (npar, nisolators, 3) ndarray
    elastic_centre : (npar, nisolators, 3) ndarray
        Of bushings with an explicit elastic centre (otherwise unused).
    axes : (npar, nisolators, 3, 3) ndarray
    stiffness, damping : (npar, nisolators, 6, 6) ndarray
    loss_factor : (npar, nisolators) ndarray
    gravity : (npar, 3) ndarray
    acceleration : (npar, ncases, 3) ndarray
        Of each load case's acceleration.
    loads : (npar, ncases, ndof) ndarray
        Of each load case's load vector from its ``loads`` table.
    """

    parameters: tuple[str, ...]
    mass: NDArray[np.float64]
    inertia: NDArray[np.float64]
    cog: NDArray[np.float64]
    point_a: NDArray[np.float64]
    point_b: NDArray[np.float64]
    elastic_centre: NDArray[np.float64]
    axes: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    damping: NDArray[np.float64]
    loss_factor: NDArray[np.float64]
    gravity: NDArray[np.float64]
    acceleration: NDArray[np.float64]
    loads: NDArray[np.float64]

    @classmethod
    def zeros(cls, system: System, parameters: tuple[str, ...]) -> SystemTangent:
        """The tangent of ``system`` with every derivative zero (filled in by its maker)."""
        p, nb, ni = len(parameters), len(system.bodies), len(system.isolators)
        nc = len(system.load_cases)
        return cls(parameters=tuple(parameters), mass=np.zeros((p, nb)),
                   inertia=np.zeros((p, nb, 3, 3)), cog=np.zeros((p, nb, 3)),
                   point_a=np.zeros((p, ni, 3)), point_b=np.zeros((p, ni, 3)),
                   elastic_centre=np.zeros((p, ni, 3)), axes=np.zeros((p, ni, 3, 3)),
                   stiffness=np.zeros((p, ni, 6, 6)), damping=np.zeros((p, ni, 6, 6)),
                   loss_factor=np.zeros((p, ni)), gravity=np.zeros((p, 3)),
                   acceleration=np.zeros((p, nc, 3)), loads=np.zeros((p, nc, system.ndof)))

    def force_points(self, system: System) -> NDArray[np.float64]:
        """``(npar, nisolators, 2, 3)`` derivatives of each isolator's
        :attr:`~vibiso.model.system.Isolator.force_points`."""
        out = np.stack([self.point_a, self.point_b], axis=2)
        for n, iso in enumerate(system.isolators):
            if iso.formulation == "bushing":
                centre = (self.elastic_centre[:, n] if iso.elastic_centre is not None
                          else (self.point_a[:, n] + self.point_b[:, n]) / 2)
                out[:, n, 0] = out[:, n, 1] = centre
        return out


def local_map_derivatives(system: System, tangent: SystemTangent) -> NDArray[np.float64]:
    """``(npar, nisolators, 6, 12)`` derivatives of the local deflection maps ``G``
    of :func:`~vibiso.engine.elements.element_maps` (the ground's columns zero)."""
    isolators = system.isolators
    n = len(isolators)
    bodies, points = element_points(system)
    axes = np.array([i.axes for i in isolators], dtype=float).reshape(n, 3, 3)
    cogs = np.array([b.cog for b in system.bodies], dtype=float).reshape(-1, 3)
    dpoints = tangent.force_points(system)
    daxes_t = tangent.axes.transpose(0, 1, 3, 2)
    axes_t = axes.transpose(0, 2, 1)
    out = np.zeros((len(tangent.parameters), n, 6, 12))
    for side, sign in ((0, 1.0), (1, -1.0)):
        on = bodies[:, side] >= 0
        which = np.where(on, bodies[:, side], 0)
        arm = points[:, side] - cogs[which]
        darm = dpoints[:, :, side] - tangent.cog[:, which]
        skew_t = skew(arm).transpose(0, 2, 1)
        dskew_t = skew(darm).transpose(0, 1, 3, 2)
        block = np.zeros_like(out[:, :, :, :6])
        block[..., :3, :3] = daxes_t
        block[..., :3, 3:] = daxes_t @ skew_t + axes_t @ dskew_t
        block[..., 3:, 3:] = daxes_t
        out[..., 6 * side:6 * side + 6] = np.where(on[None, :, None, None], sign * block, 0.0)
    return out


def _scatter(system: System, values: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(npar, ndof, ndof)``: element matrices ``(npar, nisolators, 12, 12)`` summed."""
    ndof = system.ndof
    return np.array([scatter(system, v) for v in values]).reshape(-1, ndof, ndof)


def _congruence_derivative(local, dlocal, matrix, dmatrix):
    """``d(G^T A G) = dG^T A G + G^T A dG + G^T dA G`` per parameter and element."""
    local_t = local.transpose(0, 2, 1)
    part = dlocal.transpose(0, 1, 3, 2) @ matrix @ local
    return part + part.transpose(0, 1, 3, 2) + local_t @ dmatrix @ local


def matrix_derivatives(system: System, tangent: SystemTangent,
                       dlocal: NDArray[np.float64] | None = None) -> tuple[NDArray, ...]:
    """``(dM, dK, dS, dC)``, each ``(npar, ndof, ndof)``: the derivatives of the mass,
    stiffness, structural damping (``sum(eta_i K_i)``) and viscous damping matrices."""
    npar, ndof = len(tangent.parameters), system.ndof
    dmass = mass_derivative(system, tangent)
    isolators = system.isolators
    if not isolators:
        zero = np.zeros((npar, ndof, ndof))
        return dmass, zero, zero.copy(), zero.copy()
    _, local = element_maps(system)
    dlocal = local_map_derivatives(system, tangent) if dlocal is None else dlocal
    stiffness = np.array([i.stiffness for i in isolators])
    damping = np.array([i.damping for i in isolators])
    eta = np.array([i.loss_factor for i in isolators])
    dk = _congruence_derivative(local, dlocal, stiffness, tangent.stiffness)
    k = local.transpose(0, 2, 1) @ stiffness @ local
    ds = eta[None, :, None, None] * dk + tangent.loss_factor[:, :, None, None] * k[None]
    dc = _congruence_derivative(local, dlocal, damping, tangent.damping)
    return dmass, _scatter(system, dk), _scatter(system, ds), _scatter(system, dc)


def element_dynamic_derivatives(system: System, tangent: SystemTangent,
                                omega: NDArray[np.float64]
                                ) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """Every isolator's local ``Z_e(w) = K*(w) + i w C`` and its derivatives.

    Returns
    -------
    z : (nisolators, nfreq, 6, 6) complex ndarray
    dz : (npar, nisolators, nfreq, 6, 6) complex ndarray
        ``dK (1 + i eta sign(w)) + i sign(w) d(eta) K + i w dC``, or with a
        frequency table ``dK`` scaled by the table (whose loss factor replaces
        ``eta``) plus ``i w dC``.
    """
    isolators = system.isolators
    w = np.asarray(omega, dtype=float)
    types = mount_types(isolators)
    z = type_stiffness(types.representatives, w)[types.type_of]
    sgn = np.sign(w)[:, None, None]
    dz = np.empty((len(tangent.parameters), len(isolators), len(w), 6, 6), dtype=complex)
    for n, iso in enumerate(isolators):
        dk = tangent.stiffness[:, n, None]
        viscous = 1j * w[None, :, None, None] * tangent.damping[:, n, None]
        if iso.table is None:
            dz[:, n] = (dk * (1 + 1j * iso.loss_factor * sgn)
                        + 1j * sgn * tangent.loss_factor[:, n, None, None, None] * iso.stiffness
                        + viscous)
        else:
            ratio, loss = iso.table.at(hertz(w), iso.name, warn=False)
            dz[:, n] = dk * complex_scaling(ratio, loss, w) + viscous
    return z, dz


def dynamic_action(system: System, tangent: SystemTangent, omega: NDArray[np.float64],
                   motion: NDArray[np.complex128], dlocal: NDArray[np.float64] | None = None,
                   elements: tuple[NDArray, NDArray] | None = None) -> NDArray[np.complex128]:
    """``(nfreq, ndof, npar)``: ``dZ(w)/dp @ x`` for the motion ``x`` ``(nfreq, ndof)``.

    ``dZ = sum_e d(G_e^T Z_e G_e) - w^2 dM`` over the isolators, each with its
    own dynamic stiffness (frequency tables included).
    """
    w = np.asarray(omega, dtype=float)
    npar = len(tangent.parameters)
    dmass = mass_derivative(system, tangent)
    out = -(w[:, None, None] ** 2) * np.einsum("pij,fj->fip", dmass, motion)
    if not system.isolators:
        return out
    columns, local = element_maps(system)
    dlocal = local_map_derivatives(system, tangent) if dlocal is None else dlocal
    z, dz = element_dynamic_derivatives(system, tangent, w) if elements is None else elements
    padded = np.concatenate([motion, np.zeros((len(w), 1))], axis=1)  # column -1: the ground
    gathered = padded[:, columns]                                     # (nfreq, niso, 12)
    d = np.einsum("nij,fnj->fni", local, gathered)                    # deflections
    dd = np.einsum("pnij,fnj->pfni", dlocal, gathered)                # their derivatives
    zd = np.einsum("nfij,fnj->fni", z, d)
    per_element = (np.einsum("pnji,fnj->pfni", dlocal, zd)
                   + np.einsum("nji,pnfjk,fnk->pfni", local, dz, d)
                   + np.einsum("nji,nfjk,pfnk->pfni", local, z, dd))  # (npar, nfreq, niso, 12)
    keep = columns >= 0
    for p in range(npar):
        # transposed, to index the first axis: out[:, columns, p] += per_element[p]
        np.add.at(out[:, :, p].T, columns[keep], per_element[p][:, keep].T)
    return out


def mass_derivative(system: System, tangent: SystemTangent) -> NDArray[np.float64]:
    """``(npar, ndof, ndof)`` the derivative of the (block-diagonal) mass matrix."""
    npar, ndof = len(tangent.parameters), system.ndof
    dmass = np.zeros((npar, ndof, ndof))
    for n in range(len(system.bodies)):
        block = slice(6 * n, 6 * n + 3)
        dmass[:, block, block] = tangent.mass[:, n, None, None] * np.eye(3)
        dmass[:, 6 * n + 3:6 * n + 6, 6 * n + 3:6 * n + 6] = tangent.inertia[:, n]
    return dmass


def transmitted_derivatives(system: System, tangent: SystemTangent, grounded: NDArray[np.intp],
                            omega: NDArray[np.float64], motion: NDArray[np.complex128],
                            dmotion: NDArray[np.complex128],
                            dlocal: NDArray[np.float64] | None = None,
                            elements: tuple[NDArray, NDArray] | None = None
                            ) -> NDArray[np.complex128]:
    """``(nfreq, ngrounded, 6, npar)``: the derivatives of the forces ``B Z_e G x`` that
    the isolators ``grounded`` (indices) apply to the ground, in global axes.

    ``motion`` is ``x`` ``(nfreq, ndof)`` and ``dmotion`` its derivative ``(nfreq, ndof, npar)``.
    """
    w = np.asarray(omega, dtype=float)
    columns, local = element_maps(system)
    dlocal = local_map_derivatives(system, tangent) if dlocal is None else dlocal
    z, dz = element_dynamic_derivatives(system, tangent, w) if elements is None else elements
    g = np.asarray(grounded, dtype=np.intp)
    cols = columns[g]
    padded = np.concatenate([motion, np.zeros((len(w), 1))], axis=1)
    dpadded = np.concatenate([dmotion, np.zeros((len(w), 1, dmotion.shape[2]))], axis=1)
    x = padded[:, cols]                                              # (nfreq, ng, 12)
    dx = dpadded[:, cols]                                            # (nfreq, ng, 12, npar)
    rotation = np.array([block_rotation(system.isolators[n].axes) for n in g]).reshape(-1, 6, 6)
    drotation = np.zeros((len(tangent.parameters), len(g), 6, 6))
    drotation[..., :3, :3] = tangent.axes[:, g]
    drotation[..., 3:, 3:] = tangent.axes[:, g]
    d = np.einsum("nij,fnj->fni", local[g], x)
    dd = (np.einsum("pnij,fnj->fnip", dlocal[:, g], x)
          + np.einsum("nij,fnjp->fnip", local[g], dx))
    zd = np.einsum("nfij,fnj->fni", z[g], d)
    return (np.einsum("pnij,fnj->fnip", drotation, zd)
            + np.einsum("nij,pnfjk,fnk->fnip", rotation, dz[:, g], d)
            + np.einsum("nij,nfjk,fnkp->fnip", rotation, z[g], dd))
