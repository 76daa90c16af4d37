"""Plain-language descriptions of mode shapes, in the style of the paper's Table 6.

A mode's kinetic energy is shared among *groups*: each ordinary body is a
group, and all intermediate masses of two-stage isolators together form one
("intermediate masses"), since they move as a set.  The ordinary body with
the most energy leads the description when it holds at least
:data:`LEAD_SHARE` of it (the supported body's motion is what the engineer
looks for first), otherwise the group with the most energy; any other group
holding at least
:data:`COUPLED_SHARE` of the energy is named as "coupled to".  Within a group,
the directions (x ... rz) holding at least :data:`DIRECTION_SHARE` of the
group's energy are the ones named.  An intermediate-mass group counts only
its moving members (those with at least :data:`MEMBER_SHARE` of the busiest
member's energy) and names them when they are not all of them.

The thresholds were set on the paper's two-stage example: an isolator
inclined by 30 deg moves its intermediate mass along an axis that puts 25 %
of the energy in the second direction, which Table 6 calls "coupled y and z
translation".
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..model.labels import DOF_NAMES

if TYPE_CHECKING:
    from collections.abc import Sequence

    from ..model.system import System

__all__ = ["describe_mode", "COUPLED_SHARE", "DIRECTION_SHARE", "MEMBER_SHARE", "LEAD_SHARE"]

COUPLED_SHARE = 0.15
DIRECTION_SHARE = 0.2
MEMBER_SHARE = 0.5
LEAD_SHARE = 1 / 3


def _join(words: list[str]) -> str:
    return words[0] if len(words) == 1 else f"{', '.join(words[:-1])} and {words[-1]}"


def _directions(energy: NDArray[np.float64], leading: bool = True) -> str:
    """``"x translation"``, ``"coupled y and z translation"``, ``"coupled y translation
    and rx rotation"`` from a (6,) energy per direction."""
    energy = np.clip(energy, 0.0, None)
    picked = [k for k in np.argsort(-energy) if energy[k] >= DIRECTION_SHARE * energy.sum()]
    picked.sort()
    moves = [DOF_NAMES[k] for k in picked if k < 3]
    turns = [DOF_NAMES[k] for k in picked if k >= 3]
    phrases = [f"{_join(names)} {kind}" for names, kind in
               ((moves, "translation"), (turns, "rotation")) if names]
    text = " and ".join(phrases)
    return f"coupled {text}" if len(picked) > 1 and leading else text


def describe_mode(system: System | Sequence[tuple[str, str | None]],
                  dof_energy: NDArray[np.float64], body_energy: NDArray[np.float64]) -> str:
    """Describe one mode from its kinetic-energy shares.

    Parameters
    ----------
    system : System or sequence of (name, intermediate_of)
        The bodies: a system, or each body's name and the isolator it is the
        intermediate mass of (None for an ordinary body).
    dof_energy : (ndof,) array_like
        Kinetic-energy fraction of every DOF.
    body_energy : (nbodies,) array_like
        The same summed per body.

    Returns
    -------
    str
        e.g. ``"rz rotation of machine coupled to y translation of intermediate
        masses I1, I2, I5, I6"``.
    """
    named = ([(b.name, b.intermediate_of) for b in system.bodies]
             if hasattr(system, "bodies") else list(system))
    per_direction = np.asarray(dof_energy).reshape(len(named), len(DOF_NAMES))
    groups: dict[str, list[int]] = {}
    for n, (name, intermediate_of) in enumerate(named):
        key = "intermediate" if intermediate_of else name
        groups.setdefault(key, []).append(n)
    shares = {key: float(body_energy[members].sum()) for key, members in groups.items()}
    ranked = sorted(shares, key=shares.__getitem__, reverse=True)
    bodies = [key for key in ranked if key != "intermediate"]
    if bodies and bodies[0] != ranked[0] and shares[bodies[0]] >= LEAD_SHARE:
        ranked.remove(bodies[0])
        ranked.insert(0, bodies[0])

    def phrase(key: str, leading: bool) -> str:
        members = groups[key]
        if key != "intermediate":
            return f"{_directions(per_direction[members].sum(axis=0), leading)} of {key}"
        energy = body_energy[members]
        moving_members = [n for n, e in zip(members, energy) if e >= MEMBER_SHARE * energy.max()]
        text = _directions(per_direction[moving_members].sum(axis=0), leading)
        # an intermediate mass's intermediate_of is its isolator's name, never None
        moving = [m for n in moving_members if (m := named[n][1]) is not None]
        if len(moving) == len(members):
            return f"{text} of {'intermediate masses' if leading else 'all intermediate masses'}"
        if len(moving) == 1:
            return f"{text} of intermediate mass {moving[0]}"
        return f"{text} of intermediate masses {', '.join(moving)}"

    coupled = [phrase(key, False) for key in ranked[1:] if shares[key] >= COUPLED_SHARE]
    text = phrase(ranked[0], True)
    return f"{text} coupled to {' and '.join(coupled)}" if coupled else text
