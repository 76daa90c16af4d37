"""Cross-code cases: the paper's examples solved again in Exudyn, an open
multibody code (rigid bodies joined by 6-DOF spring-dampers), when it is
installed (``pip install exudyn``, or ``pip install ".[verify]"``); skipped,
saying why, otherwise.

Exudyn reads only the model's inputs (masses, inertia tensors, CoGs, isolator
points, local axes and local 6x6 stiffness), never a vibiso result.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np

import vibiso

from .case import Case, Check, Skip
from .models import example

NAME = "Exudyn"


def exudyn_version() -> str | None:
    try:
        import exudyn
    except ImportError:
        return None
    return str(exudyn.__version__)


def _exudyn_frequencies(system: vibiso.System, intrinsic: bool) -> np.ndarray:
    """Undamped natural frequencies of ``system`` by Exudyn's ODE2 eigen-solver.

    Each isolator is an ``ObjectConnectorRigidBodySpringDamper`` with its joint
    frame on the isolator's local axes and the local 6x6 stiffness; an offset
    equal to the initial separation of its two points leaves it unstressed.
    """
    import exudyn
    from exudyn.utilities import RigidBodyInertia

    sc = exudyn.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.CreateGround(referencePosition=[0.0, 0.0, 0.0])
    index = {}
    for body in system.bodies:
        inertia = RigidBodyInertia(mass=body.mass, inertiaTensor=np.asarray(body.inertia),
                                   com=[0.0, 0.0, 0.0])
        index[body.name] = mbs.CreateRigidBody(referencePosition=list(map(float, body.cog)),
                                              inertia=inertia, returnDict=False)
    for iso in system.isolators:
        cog_a = system.body(iso.body_a).cog
        if iso.body_b == vibiso.GROUND:
            other, cog_b = ground, np.zeros(3)
        else:
            other, cog_b = index[iso.body_b], system.body(iso.body_b).cog
        axes = np.asarray(iso.axes, dtype=float)
        gap = np.asarray(iso.point_a, dtype=float) - np.asarray(iso.point_b, dtype=float)
        offset = np.concatenate([axes.T @ gap, np.zeros(3)])
        mbs.CreateRigidBodySpringDamper(
            itemNumbers=[other, index[iso.body_a]],
            localPosition0=list(map(float, np.asarray(iso.point_b) - cog_b)),
            localPosition1=list(map(float, np.asarray(iso.point_a) - cog_a)),
            stiffness=np.asarray(iso.stiffness, dtype=float), offset=list(map(float, offset)),
            rotationMatrixJoint=axes, useGlobalFrame=True, useIntrinsicFormulation=intrinsic,
            show=False)
    mbs.Assemble()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        values, _ = mbs.ComputeODE2Eigenvalues(convert2Frequencies=True)
    return np.sort(np.asarray(values, dtype=float))


def _compare(system: vibiso.System, intrinsic: bool, label: str) -> list[Check]:
    if exudyn_version() is None:
        raise Skip("Exudyn is not installed (pip install exudyn)")
    theirs = _exudyn_frequencies(system, intrinsic)
    ours = system.modes().frequencies_hz
    if len(theirs) != len(ours):
        return [Check(f"{label}: number of modes", float(len(theirs)), float(len(ours)), 0.0)]
    return [Check(f"{label}: mode {n}", float(t), float(o), 1e-6, "Hz")
            for n, (t, o) in enumerate(zip(theirs, ours), start=1)]


def single_stage():
    return _compare(example("paper_single_stage"), False, "single stage")


def two_stage():
    return _compare(example("paper_two_stage"), False, "two-stage")


def rafted_bushing():
    system = example("paper_rafted")
    isolators = tuple(dataclasses.replace(iso, formulation="bushing")
                      if iso.body_b != vibiso.GROUND else iso for iso in system.isolators)
    return _compare(dataclasses.replace(system, isolators=isolators), True, "rafted, bushings")


_EXUDYN = ("J. Gerstmayr, Exudyn - a C++-based Python package for flexible multibody "
           "systems, *Multibody System Dynamics*, 2024; "
           "`ObjectConnectorRigidBodySpringDamper` and `ComputeODE2Eigenvalues`")
_TOLERANCE = ("1e-6: Exudyn linearises its connectors numerically for the eigen-solution; "
              "the agreement is at round-off for the single and two-stage examples and about "
              "1e-7 for the intrinsic (bushing) formulation")

CASES = [
    Case("VM-X-01", "Single-stage example in Exudyn", "modes: all 6 natural frequencies",
         _EXUDYN, "examples/paper_single_stage.toml; each isolator a rigid-body spring-damper "
         "between the ground and the machine at its point, joint frame = the isolator's axes",
         _TOLERANCE, single_stage, published=True),
    Case("VM-X-02", "Two-stage example in Exudyn", "modes: all 42 natural frequencies",
         _EXUDYN, "examples/paper_two_stage.toml; upper and lower springs as rigid-body "
         "spring-dampers at each intermediate mass", _TOLERANCE, two_stage, published=True),
    Case("VM-X-03", "Rafted example in Exudyn, upper isolators as bushings",
         "modes: all 12 natural frequencies of the rafted example with its upper isolators "
         "as bushings (elastic centre at the midpoint of their two points)",
         _EXUDYN + ". Exudyn's intrinsic formulation (`useIntrinsicFormulation=True`) measures "
         "the deflection at the midpoint of the two markers, which is vibiso's "
         '`formulation = "bushing"`. The paper\'s own element, with the machine\'s and the '
         "raft's motion each taken at its own point 0.35 m apart, has no counterpart in "
         "Exudyn, so the rafted example is compared in this form",
         "examples/paper_rafted.toml with the six upper isolators switched to "
         '`formulation = "bushing"`', _TOLERANCE, rafted_bushing, published=True),
]
