"""Small models the cases share, built with vibiso's public API only.

An isolator's local axes default to p = global z (axial), q = x, r = y, so a
stiffness list is ``[k_z, k_x, k_y, k_about_z, k_about_x, k_about_y]``.
"""

from __future__ import annotations

from pathlib import Path

import vibiso

from ..model.units import hertz


def repository_root() -> Path:
    """The clone the manual belongs to: the source tree vibiso runs from, or else the
    working directory (for an installed vibiso run from a clone's root)."""
    for candidate in (Path(__file__).resolve().parents[3], Path.cwd()):
        if (candidate / "examples" / "paper_two_stage.toml").is_file():
            return candidate
    raise FileNotFoundError("the verification cases read the paper's examples from "
                            "examples/: run them from the root of a clone of vibiso")


def example(name: str) -> vibiso.System:
    """One of the paper's example systems, from ``examples/``."""
    return vibiso.load(repository_root() / "examples" / f"{name}.toml")


def oscillator(mass: float, k: float, *, c: float = 0.0, eta: float = 0.0,
               inertia=(10.0, 12.0, 14.0)) -> vibiso.System:
    """A body on one isolator at its CoG: z is a single-DOF oscillator ``m, k, c, eta``.

    The other five directions get stiffnesses that keep them far from the
    vertical mode; at the CoG they are uncoupled from it anyway.
    """
    body = vibiso.RigidBody("m", mass, list(inertia))
    stiffness = [k, 3.1 * k, 4.3 * k, 50.0 * k, 60.0 * k, 70.0 * k]
    iso = vibiso.Isolator("k", "m", [0.0, 0.0, 0.0], stiffness, damping=[c, 0, 0, 0, 0, 0],
                          loss_factor=eta)
    return vibiso.System((body,), (iso,))


def mode_in(modes: vibiso.Modes, labels: list[str]) -> list[int]:
    """The modes whose kinetic energy lies (more than 99.9 %) in the DOFs ``labels``."""
    rows = [modes.dof_labels.index(label) for label in labels]
    share = modes.kinetic_energy[rows].sum(axis=0)
    return [k for k in range(len(modes)) if share[k] > 0.999]


def hz(omega: float) -> float:
    return float(hertz(omega))
