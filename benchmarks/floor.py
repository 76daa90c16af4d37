"""The hand-written numpy floor for P1 (issue 8).

P1 is the paper's two-stage example with one loss factor on every spring, so
its forces on the foundation are exactly a modal sum: with the eigenbasis
``K Phi = M Phi diag(l)`` cached, the force in the grounded isolators is

    F(w) = A @ W(w),   A = (B K G Phi) * (Phi^T f),
    W[m, w] = (1 + i eta) / (l_m (1 + i eta) - w^2)

per call one in-place complex weight array ``W`` (modes x frequencies) and
one real matrix product of ``A`` with its float view. Nothing can do P1 in
less work than this in numpy; vibiso's P1 is measured against it.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

import vibiso
from baseline import _rotation, element_map, load_vector


class P1Floor:
    """The cached eigenbasis and output map for one load; :meth:`__call__` per sweep."""

    def __init__(self, system: vibiso.System, load: str) -> None:
        etas = {float(iso.loss_factor) for iso in system.isolators}
        if len(etas) != 1 or any(iso.table is not None or np.any(iso.damping)
                                 for iso in system.isolators):
            raise ValueError("the floor needs one loss factor on every spring, no tables, "
                             "no viscous damping")
        self.eta = etas.pop()
        ndof = system.ndof
        mass = np.zeros((ndof, ndof))
        stiffness = np.zeros((ndof, ndof))
        for n, body in enumerate(system.bodies):
            mass[6 * n:6 * n + 3, 6 * n:6 * n + 3] = body.mass * np.eye(3)
            mass[6 * n + 3:6 * n + 6, 6 * n + 3:6 * n + 6] = body.inertia
        rows = []
        for iso in system.isolators:
            dofs, g = element_map(system, iso)
            stiffness[np.ix_(dofs, dofs)] += g.T @ iso.stiffness @ g
            if iso.grounded:
                full = np.zeros((6, ndof))
                full[:, dofs] = _rotation(iso.axes) @ iso.stiffness @ g
                rows.append(full)
        self.eigenvalues, shapes = scipy.linalg.eigh(stiffness, mass)
        self.ngrounded = len(rows)
        participation = shapes.T @ load_vector(system, load)
        self.A = np.ascontiguousarray((np.vstack(rows) @ shapes) * participation)
        self.poles = self.eigenvalues * (1 + 1j * self.eta)

    def __call__(self, frequencies_hz: np.ndarray) -> np.ndarray:
        """``(nfreq, n_grounded, 6)`` complex forces (a view of the ``(nout, nfreq)`` product)."""
        omega2 = (2 * np.pi * np.asarray(frequencies_hz, dtype=float)) ** 2
        w = np.empty((len(self.poles), len(omega2)), dtype=complex)
        w[:] = self.poles[:, None]
        w -= omega2
        np.divide(1 + 1j * self.eta, w, out=w)
        out = (self.A @ w.view(float)).view(complex)
        return out.T.reshape(len(omega2), self.ngrounded, 6)
