"""The paper's examples built in Exudyn (a benchmark-only dependency: `pip install ".[bench]"`).

Each rigid body becomes an Exudyn rigid body with the same mass, inertia
tensor and CoG (rotation-vector node, no constraints, no gravity); each
isolator an ``ObjectConnectorRigidBodySpringDamper`` with the same 6x6
stiffness and damping in the same local axes (p, q, r as the joint frame)
between the same points. The undamped eigen-solution is
``mbs.ComputeODE2Eigenvalues`` (dense, as for vibiso's small models).

Where an isolator's two points differ (the rafted example), the elements are
not the same: Exudyn's connector measures the relative displacement in a
frame that turns with its first body (and is in moment balance), the
paper's formulation measures point_a's motion minus point_b's in fixed axes,
so the frequencies differ; :func:`coincident` gives the variant with both
points at ``point_a``, on which the two must agree.
"""

from __future__ import annotations

import dataclasses

import numpy as np

import vibiso


def version() -> str:
    import exudyn
    return exudyn.__version__


def build(system: vibiso.System):
    """The Exudyn MainSystem of ``system``, assembled."""
    import exudyn as exu
    from exudyn.utilities import RigidBodyInertia

    container = exu.SystemContainer()
    mbs = container.AddSystem()
    items = {vibiso.GROUND: mbs.CreateGround(referencePosition=[0.0, 0.0, 0.0])}
    cogs = {vibiso.GROUND: np.zeros(3)}
    for body in system.bodies:
        items[body.name] = mbs.CreateRigidBody(
            inertia=RigidBodyInertia(mass=body.mass, inertiaTensor=body.inertia),
            referencePosition=list(body.cog), nodeType=exu.NodeType.RotationRotationVector,
            gravity=[0.0, 0.0, 0.0], show=False)
        cogs[body.name] = body.cog
    for iso in system.isolators:
        on_a, on_b = iso.force_points
        mbs.CreateRigidBodySpringDamper(
            itemNumbers=[items[iso.body_a], items[iso.body_b]],
            localPosition0=list(on_a - cogs[iso.body_a]),
            localPosition1=list(on_b - cogs[iso.body_b]),
            stiffness=iso.stiffness, damping=iso.damping, rotationMatrixJoint=iso.axes,
            useGlobalFrame=True, useIntrinsicFormulation=False, show=False)
    mbs.Assemble()
    return container, mbs


def eigenfrequencies_hz(system: vibiso.System) -> np.ndarray:
    """Exudyn's build + eigen-solution: the undamped natural frequencies, ascending (Hz)."""
    _container, mbs = build(system)  # the container owns mbs: keep it alive
    values, _ = mbs.ComputeODE2Eigenvalues(convert2Frequencies=True)
    return np.sort(np.asarray(values))


def differs(system: vibiso.System) -> bool:
    """True when some isolator's two force points differ (the formulations then differ)."""
    return any(np.any(a != b) for a, b in (iso.force_points for iso in system.isolators))


def coincident(system: vibiso.System) -> vibiso.System:
    """``system`` with every isolator's ``point_b`` moved to its ``point_a``."""
    return dataclasses.replace(system, isolators=tuple(
        dataclasses.replace(iso, point_b=iso.point_a) for iso in system.isolators))
