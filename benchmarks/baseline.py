"""The straightforward method every timing is compared with.

At each frequency: assemble the full dynamic stiffness (with the frequency
tables), solve it densely for the load, and form each grounded isolator's
force from its deflection. Written once, plainly, from the model's public
fields (bodies, isolator points, axes, stiffness, damping, loss factor and
frequency table) with no vibiso solver or assembly code, so it is also an
independent check of vibiso's numbers.
"""

from __future__ import annotations

import numpy as np

import vibiso

LOADS = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")


def _skew(r):
    x, y, z = r
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def _rotation(axes):
    out = np.zeros((6, 6))
    out[:3, :3] = out[3:, 3:] = axes
    return out


def element_map(system: vibiso.System, iso: vibiso.Isolator):
    """``(dofs, G)``: the isolator's local deflection is ``G @ q[dofs]``.

    Each body's motion is taken at its force point (the attachment point, or
    a bushing's elastic centre): translation ``u + theta x r``, rotation ``theta``.
    """
    index = {b.name: n for n, b in enumerate(system.bodies)}
    dofs, blocks = [], []
    for name, point, sign in zip((iso.body_a, iso.body_b), iso.force_points, (1.0, -1.0)):
        if name not in index:          # the ground
            continue
        n = index[name]
        transfer = np.eye(6)
        transfer[:3, 3:] = -_skew(point - system.bodies[n].cog)
        dofs.append(np.arange(6 * n, 6 * n + 6))
        blocks.append(sign * _rotation(iso.axes).T @ transfer)
    return np.concatenate(dofs), np.hstack(blocks)


def element_stiffness(iso: vibiso.Isolator, omega: float) -> np.ndarray:
    """(6, 6) local complex stiffness ``K*(w)`` (tables per axis, loss factor), no viscous part."""
    sign = np.sign(omega)
    if iso.table is None:
        return iso.stiffness * (1 + 1j * iso.loss_factor * sign)
    ratio, loss = iso.table.at([omega / (2 * np.pi)], iso.name)
    c = ratio[0] * (1 + 1j * loss[0] * sign)
    scale = np.sqrt(c[:, None] * c[None, :])
    scale[np.arange(6), np.arange(6)] = c
    return iso.stiffness * scale


def load_vector(system: vibiso.System, label: str) -> np.ndarray:
    """``(ndof,)`` a unit load ``"<body>.Fz"`` at a CoG."""
    body, _, load = label.rpartition(".")
    out = np.zeros(system.ndof)
    out[6 * [b.name for b in system.bodies].index(body) + LOADS.index(load)] = 1.0
    return out


def transmitted_forces(system: vibiso.System, frequencies_hz, load: str) -> np.ndarray:
    """``(nfreq, n_grounded, 6)`` forces on the foundation, one frequency at a time."""
    ndof = system.ndof
    mass = np.zeros((ndof, ndof))
    for n, body in enumerate(system.bodies):
        mass[6 * n:6 * n + 3, 6 * n:6 * n + 3] = body.mass * np.eye(3)
        mass[6 * n + 3:6 * n + 6, 6 * n + 3:6 * n + 6] = body.inertia
    maps = [element_map(system, iso) for iso in system.isolators]
    force = load_vector(system, load).astype(complex)
    grounded = [n for n, iso in enumerate(system.isolators) if iso.grounded]
    out = np.empty((len(frequencies_hz), len(grounded), 6), dtype=complex)
    for k, f in enumerate(frequencies_hz):
        omega = 2 * np.pi * f
        z = -omega ** 2 * mass.astype(complex)
        stiff = []
        for iso, (dofs, g) in zip(system.isolators, maps):
            local = element_stiffness(iso, omega) + 1j * omega * iso.damping
            stiff.append(local)
            z[np.ix_(dofs, dofs)] += g.T @ local @ g
        q = np.linalg.solve(z, force)
        for m, n in enumerate(grounded):
            dofs, g = maps[n]
            out[k, m] = _rotation(system.isolators[n].axes) @ (stiff[n] @ (g @ q[dofs]))
    return out
