"""Builders for the common configurations: two-stage isolators, and the paper's
single-stage, two-stage and two-stage rafted systems.

A two-stage isolator is three plain elements: its intermediate mass (a body
named ``<name>.mass``), an upper spring ``<name>.upper`` from ``body_a`` to the
mass at ``point_a``, and a lower spring ``<name>.lower`` from the mass to
``body_b`` at ``point_b``.  Each spring's two attachment points coincide, so
the intermediate mass itself adds no lever-arm coupling of its own.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ModelError
from . import coerce
from .frequency_table import FrequencyTable
from .system import DEFAULT_AXES, GROUND, Isolator, RigidBody, System

__all__ = ["two_stage_isolator", "single_stage", "two_stage", "rafted"]


def two_stage_isolator(
    name: str,
    body_a: str,
    point_a: ArrayLike,
    stiffness: ArrayLike,
    *,
    mass: float,
    inertia: ArrayLike,
    body_b: str = GROUND,
    point_b: ArrayLike | None = None,
    axes: ArrayLike = DEFAULT_AXES,
    loss_factor: float = 0.0,
    damping: ArrayLike = (0.0,) * 6,
    cog: ArrayLike | None = None,
    lower_stiffness: ArrayLike | None = None,
    lower_loss_factor: float | None = None,
    lower_damping: ArrayLike | None = None,
    rated_load: float | None = None,
    max_deflection: float | None = None,
    lower_rated_load: float | None = None,
    lower_max_deflection: float | None = None,
    table: FrequencyTable | None = None,
    lower_table: FrequencyTable | None = None,
    formulation: str = "paper",
) -> tuple[RigidBody, Isolator, Isolator]:
    """A two-stage isolator: upper spring, intermediate mass, lower spring.

    Parameters
    ----------
    name, body_a, point_a, body_b, point_b, stiffness, axes, loss_factor, damping
        As for :class:`~vibiso.model.system.Isolator`; ``stiffness``, ``loss_factor``
        and ``damping`` are the upper spring's.
    mass : float
        The intermediate mass (kg).
    inertia : (3,) or (6,) or (3, 3) array_like
        Its inertia about its CoG, along the axes that coincide with global
        x, y, z before the isolator's orientation is applied; it turns with
        the isolator (the paper's eq. 14).
    cog : (3,) array_like, optional
        Its CoG; default ``point_a``.
    rated_load, max_deflection : float, optional
        The upper spring's ratings (see :class:`~vibiso.model.system.Isolator`).
    table : FrequencyTable, optional
        The upper spring's frequency table.
    lower_stiffness, lower_loss_factor, lower_damping, lower_rated_load, lower_max_deflection
        The lower spring's; default the upper spring's.
    lower_table : FrequencyTable, optional
        The lower spring's frequency table; default none (unlike the others:
        a table belongs to one spring's material).
    formulation : {"paper", "bushing"}
        Both springs'.  Each spring's two points coincide, and a bushing's
        elastic centre defaults to them, so the two give the same element.

    Returns
    -------
    (RigidBody, Isolator, Isolator)
        The intermediate mass, the upper spring and the lower spring.
    """
    # The points, axes, stiffness and damping go to the mass and to both springs: each
    # value is checked once (vibiso.model.coerce.checked_once).
    with coerce.checked_once():
        try:
            # Neither spring alone joins a body to itself; the element as a whole can.
            # (body_a = ground is the upper spring's own error.)
            if body_a == body_b != GROUND:
                raise ModelError(f'joins body "{body_a}" to itself', key="body_b")
            point_a = coerce.as_vector(point_a, "point_a")
            point_b = point_a if point_b is None else coerce.as_vector(point_b, "point_b")
            axes = coerce.as_axes(axes, "orientation")
        except ModelError as err:
            raise err.located(element=f'isolator "{name}"') from None
        # The inertia is given in the isolator's unrotated frame; the frame turns by
        # the rotation that takes the default axes to these axes.
        turn = axes @ DEFAULT_AXES.T
        try:
            tensor = coerce.as_inertia(inertia)
            body = RigidBody(name=f"{name}.mass", mass=mass, inertia=turn @ tensor @ turn.T,
                             cog=point_a if cog is None else cog, intermediate_of=name)
        except ModelError as err:
            raise ModelError(err.message, element=f'isolator "{name}"',
                             key=f"intermediate.{err.key}") from None
        upper = Isolator(name=f"{name}.upper", body_a=body_a, point_a=point_a, body_b=body.name,
                         stiffness=stiffness, axes=axes, loss_factor=loss_factor, damping=damping,
                         rated_load=rated_load, max_deflection=max_deflection, table=table,
                         formulation=formulation)
        try:
            lower = Isolator(
                name=f"{name}.lower", body_a=body.name, point_a=point_b, body_b=body_b,
                stiffness=stiffness if lower_stiffness is None else lower_stiffness, axes=axes,
                loss_factor=loss_factor if lower_loss_factor is None else lower_loss_factor,
                damping=damping if lower_damping is None else lower_damping,
                rated_load=rated_load if lower_rated_load is None else lower_rated_load,
                max_deflection=max_deflection if lower_max_deflection is None
                else lower_max_deflection, table=lower_table, formulation=formulation)
        except ModelError as err:
            key = err.key if err.key in ("body_b", "point_b") else f"lower_{err.key}"
            raise ModelError(err.message, element=f'isolator "{name}"', key=key) from None
        return body, upper, lower


def _per_mount(axes: ArrayLike | None, n: int) -> NDArray[np.float64]:
    if axes is None:
        return np.repeat(DEFAULT_AXES[None], n, axis=0)
    arr = np.asarray(axes, dtype=float)
    return np.repeat(arr[None], n, axis=0) if arr.shape == (3, 3) else arr


def single_stage(
    body: RigidBody,
    lever_arms: ArrayLike,
    stiffness: ArrayLike,
    *,
    axes: ArrayLike | None = None,
    loss_factor: float = 0.0,
    damping: ArrayLike = (0.0,) * 6,
    name: str = "single stage",
) -> System:
    """A body on isolators to the ground, the paper's Figure 1.

    Parameters
    ----------
    body : RigidBody
    lever_arms : (n, 3) array_like
        Each isolator's position relative to the body's CoG (the paper's r_0i).
    stiffness : (6,) or (6, 6) array_like
        Every isolator's local stiffness.
    axes : (3, 3) or (n, 3, 3) array_like, optional
        Local axes, one for all or one per isolator.
    loss_factor, damping
        As for :class:`~vibiso.model.system.Isolator`, the same for every isolator.
    name : str

    Returns
    -------
    System
        Isolators named ``I1`` ... ``In``.
    """
    arms = np.atleast_2d(np.asarray(lever_arms, dtype=float))
    all_axes = _per_mount(axes, len(arms))
    isolators = [Isolator(name=f"I{n + 1}", body_a=body.name, point_a=body.cog + arm,
                          stiffness=stiffness, axes=all_axes[n], loss_factor=loss_factor,
                          damping=damping)
                 for n, arm in enumerate(arms)]
    return System(bodies=(body,), isolators=tuple(isolators), name=name)


def two_stage(
    body: RigidBody,
    lever_arms: ArrayLike,
    stiffness: ArrayLike,
    *,
    intermediate_mass: float,
    intermediate_inertia: ArrayLike,
    axes: ArrayLike | None = None,
    lower_stiffness: ArrayLike | None = None,
    loss_factor: float = 0.0,
    damping: ArrayLike = (0.0,) * 6,
    name: str = "two stage",
) -> System:
    """A body on two-stage isolators to the ground, the paper's Figures 4 and 5.

    Parameters are those of :func:`single_stage`, plus the intermediate mass and
    inertia of every isolator (see :func:`two_stage_isolator`) and the lower
    springs' stiffness (default the upper's).

    Returns
    -------
    System
        Isolators ``I1`` ... ``In``, each as ``I<k>.mass``, ``I<k>.upper``, ``I<k>.lower``.
    """
    arms = np.atleast_2d(np.asarray(lever_arms, dtype=float))
    all_axes = _per_mount(axes, len(arms))
    masses, springs = [], []
    for n, arm in enumerate(arms):
        mass, upper, lower = two_stage_isolator(
            f"I{n + 1}", body.name, body.cog + arm, stiffness, mass=intermediate_mass,
            inertia=intermediate_inertia, axes=all_axes[n], loss_factor=loss_factor,
            damping=damping, lower_stiffness=lower_stiffness)
        masses.append(mass)
        springs += [upper, lower]
    return System(bodies=(body, *masses), isolators=tuple(springs), name=name)


def rafted(
    body: RigidBody,
    raft: RigidBody,
    upper_arms: ArrayLike,
    upper_raft_arms: ArrayLike,
    lower_arms: ArrayLike,
    stiffness: ArrayLike,
    *,
    lower_stiffness: ArrayLike | None = None,
    upper_axes: ArrayLike | None = None,
    lower_axes: ArrayLike | None = None,
    loss_factor: float = 0.0,
    damping: ArrayLike = (0.0,) * 6,
    name: str = "two-stage rafted",
) -> System:
    """A body on a raft on the ground, the paper's Figures 6 and 7.

    Parameters
    ----------
    body, raft : RigidBody
    upper_arms : (n, 3) array_like
        Upper isolators' attachments relative to the body's CoG (r_0i).
    upper_raft_arms : (n, 3) array_like
        The same isolators' attachments relative to the raft's CoG (r_1i).
    lower_arms : (m, 3) array_like
        Lower isolators' attachments relative to the raft's CoG (r_1j).
    stiffness, lower_stiffness : (6,) or (6, 6) array_like
        Upper and lower isolators' local stiffness (lower defaults to upper).
    upper_axes, lower_axes : (3, 3) or (n, 3, 3) array_like, optional
    loss_factor, damping
        The same for every isolator.

    Returns
    -------
    System
        Upper isolators ``U1`` ... ``Un`` and lower ``L1`` ... ``Lm``.
    """
    up = np.atleast_2d(np.asarray(upper_arms, dtype=float))
    up_raft = np.atleast_2d(np.asarray(upper_raft_arms, dtype=float))
    low = np.atleast_2d(np.asarray(lower_arms, dtype=float))
    if up.shape != up_raft.shape:
        raise ModelError(f"upper_arms has {len(up)} rows but upper_raft_arms has {len(up_raft)}",
                         key="upper_raft_arms")
    u_axes, l_axes = _per_mount(upper_axes, len(up)), _per_mount(lower_axes, len(low))
    uppers = [Isolator(name=f"U{n + 1}", body_a=body.name, point_a=body.cog + up[n],
                       body_b=raft.name, point_b=raft.cog + up_raft[n], stiffness=stiffness,
                       axes=u_axes[n], loss_factor=loss_factor, damping=damping)
              for n in range(len(up))]
    lowers = [Isolator(name=f"L{n + 1}", body_a=raft.name, point_a=raft.cog + low[n],
                       stiffness=stiffness if lower_stiffness is None else lower_stiffness,
                       axes=l_axes[n], loss_factor=loss_factor, damping=damping)
              for n in range(len(low))]
    return System(bodies=(body, raft), isolators=(*uppers, *lowers), name=name)
