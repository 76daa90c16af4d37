"""How the report summarises a model too large to show body by body or mount by mount.

The intermediate masses of two-stage isolators are grouped by the two bodies their
mounts join (``"M1 to raft mounts"``), and isolators by the (grouped) ends they join,
with the stage of a two-stage mount (``"M1 to raft mounts, upper"``). An ordinary body is
a group of its own. Energies add up over a group; a mode shape is summarised by the
root mean square of each direction over the group's masses.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..model.labels import GROUND

if TYPE_CHECKING:
    from ..model.system import System

__all__ = ["Groups", "body_groups", "isolator_groups", "type_groups", "group_sums",
           "largest_rows", "ROWS"]

#: Most rows a heat map shows one by one; a larger model's rows are grouped.
ROWS = 60


@dataclass(frozen=True)
class Groups:
    """Rows gathered into labelled groups.

    Attributes
    ----------
    labels : tuple of str
        One per group, in order of first appearance.
    members : tuple of (n,) int ndarray
        The indices (of bodies or isolators) in each group.
    """

    labels: tuple[str, ...]
    members: tuple[NDArray[np.intp], ...]

    def __len__(self) -> int:
        return len(self.labels)


def _gather(keys: list[str]) -> Groups:
    order: dict[str, list[int]] = {}
    for n, key in enumerate(keys):
        order.setdefault(key, []).append(n)
    return Groups(labels=tuple(order),
                  members=tuple(np.array(m, dtype=np.intp) for m in order.values()))


def _mount_names(system: System) -> dict[str, str]:
    """Each intermediate mass's group label: the bodies its mount joins."""
    top: dict[str, str] = {}
    bottom: dict[str, str] = {}
    for iso in system.isolators:
        top.setdefault(iso.body_b, iso.body_a)
        bottom.setdefault(iso.body_a, iso.body_b)
    out = {}
    for body in system.bodies:
        if body.intermediate_of is not None:
            upper, lower = top.get(body.name, "?"), bottom.get(body.name, GROUND)
            out[body.name] = f"{upper} to {lower} mounts"
    return out


def body_groups(system: System) -> Groups:
    """Ordinary bodies one by one, then the intermediate masses by the bodies they join."""
    mounts = _mount_names(system)
    return _gather([mounts.get(b.name, b.name) for b in system.bodies])


def isolator_groups(system: System) -> Groups:
    """Isolators by the bodies they join, two-stage mounts by their stage."""
    mounts = _mount_names(system)
    keys = []
    for iso in system.isolators:
        if iso.body_b in mounts:
            keys.append(f"{mounts[iso.body_b]}, upper")
        elif iso.body_a in mounts:
            keys.append(f"{mounts[iso.body_a]}, lower")
        else:
            keys.append(f"{iso.body_a} to {iso.body_b} isolators")
    return _gather(keys)


def type_groups(system: System) -> Groups:
    """Isolators by mount type (the same stiffness, damping, loss factor and table: the
    types the engine evaluates once each), labelled by their axial stiffness, in order of
    first appearance."""
    types: dict[bytes, str] = {}
    keys = []
    for iso in system.isolators:
        key = b"".join([iso.stiffness.tobytes(), iso.damping.tobytes(),
                        np.array([iso.loss_factor, -1.0 if iso.table is None
                                  else id(iso.table)]).tobytes()])
        if key not in types:
            types[key] = f"type {len(types) + 1}: k_p {iso.stiffness[0, 0]:.4g} N/m"
        keys.append(types[key])
    return _gather(keys)


def group_sums(values: NDArray[np.float64], groups: Groups) -> NDArray[np.float64]:
    """``(ngroups, ncols)`` the rows of ``values`` summed over each group."""
    return np.array([values[m].sum(axis=0) for m in groups.members]).reshape(
        len(groups), *values.shape[1:])


def largest_rows(values: NDArray[np.float64], labels: list[str], what: str,
                 limit: int = ROWS) -> tuple[NDArray[np.float64], list[str]]:
    """At most ``limit`` rows: all of them, or the ``limit - 1`` whose largest value is the
    largest (in their order) and one row summing the others, labelled "the other N <what>"."""
    if len(labels) <= limit:
        return values, labels
    keep = np.sort(np.argsort(-values.max(axis=1), kind="stable")[:limit - 1])
    rest = np.setdiff1d(np.arange(len(labels)), keep)
    return (np.vstack([values[keep], values[rest].sum(axis=0, keepdims=True)]),
            [labels[n] for n in keep] + [f"the other {len(rest)} {what}"])
