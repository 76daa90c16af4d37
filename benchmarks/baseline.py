"""The straightforward method every timing is compared with.

At each frequency: assemble the full dynamic stiffness (with the frequency
tables), solve it densely for the load, and form each grounded isolator's
force from its deflection. Written once, plainly, with no vibiso solver path.
"""

from __future__ import annotations

import numpy as np

import vibiso
from vibiso.analysis.response import load_vector
from vibiso.engine.assembly import element_map, element_stiffness
from vibiso.model.geometry import block_rotation


def transmitted_forces(system: vibiso.System, frequencies_hz, load: str) -> np.ndarray:
    """``(nfreq, n_grounded, 6)`` forces on the foundation, one frequency at a time."""
    mats = system.matrices
    force = load_vector(system, load).astype(complex)
    grounded = [iso for iso in system.isolators if iso.grounded]
    maps = [element_map(system, iso) for iso in grounded]
    out = np.empty((len(frequencies_hz), len(grounded), 6), dtype=complex)
    for n, f in enumerate(frequencies_hz):
        omega = np.array([2 * np.pi * f])
        q = np.linalg.solve(mats.dynamic_stiffness(omega)[0], force)
        for k, (iso, emap) in enumerate(zip(grounded, maps)):
            local = emap.local @ q[emap.dofs]
            local_force = element_stiffness(iso, omega)[0] @ local \
                + 1j * omega[0] * (iso.damping @ local)
            out[n, k] = block_rotation(iso.axes) @ local_force
    return out
