"""How a parametrised model file's numbers move its System: the chain rule's inner part.

For each expression of a :class:`~vibiso.io.parametrised.ParametrisedModel`,
``d(number)/d(parameter)`` comes from the expression's tree on dual numbers
(:meth:`vibiso.io.expressions.Expression.gradient`), and ``d(System)/d(number)``
from the key it stands at, following exactly what :mod:`vibiso.io.model_file`
builds from that key: a body's mass, inertia (3, 6 or 3x3 values; products of
inertia enter with a minus sign) and CoG; an isolator's points (``point_b``
defaults to ``point_a``), stiffness and damping (6 values or 6x6, symmetrised),
loss factor and orientation (``rotations_deg`` angles, ``axes`` p and q,
normalised, or ``matrix``); a two-stage isolator's two springs and intermediate
mass (its inertia turns with the orientation, its CoG defaults to ``point_a``,
the lower spring takes the upper's values unless given its own); gravity and
the load cases' accelerations and loads.  The result is a
:class:`~vibiso.engine.tangent.SystemTangent`.

Keys that no computed quantity depends on (ratings, forcing entries) have no
derivative; a parameter that drives a frequency table or a foundation is
refused (:class:`~vibiso.errors.AnalysisError`): their sensitivities are not
computed.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..engine.tangent import SystemTangent
from ..errors import AnalysisError
from ..model import coerce
from ..model.geometry import AXES, rotation_matrix, skew
from ..model.system import DEFAULT_AXES

if TYPE_CHECKING:
    from ..model.system import System
    from .parametrised import ParametrisedModel

__all__ = ["system_tangent"]

#: Keys whose numbers nothing differentiated depends on.
_NO_EFFECT = ("rated_load", "max_deflection", "lower_rated_load", "lower_max_deflection")


def system_tangent(model: ParametrisedModel, parameters: Sequence[str],
                   values: Mapping[str, float] | None = None) -> tuple[System, SystemTangent]:
    """The system at ``values`` and its derivatives with respect to ``parameters``.

    Parameters
    ----------
    model : ParametrisedModel
    parameters : sequence of str
        Names of the model's parameters.
    values : mapping of str to float, optional
        Overrides of the parameters' values.

    Raises
    ------
    AnalysisError
        For a parameter that drives a frequency table or a foundation.
    """
    merged = model.values(values)
    system = model.system(values)
    data = model.filled(values)
    tangent = SystemTangent.zeros(system, tuple(parameters))
    layout = _layout(data)
    for site in model.sites:
        _, gradient = site.expression.gradient(merged, parameters)
        if not np.any(gradient):
            continue
        _add(tangent, system, data, layout, site.path, gradient,
             f"{site.element}.{site.key}" if site.element else site.key)
    return system, tangent


def _layout(data: Mapping[str, Any]) -> list[tuple[int, ...]]:
    """Per isolator entry of the file: ``(spring,)``, or ``(upper, lower, intermediate body)``
    for a two-stage isolator: the System's order (bodies, then intermediate masses)."""
    spring, body = 0, len(data["bodies"])
    out: list[tuple[int, ...]] = []
    for entry in data.get("isolators", []):
        if entry.get("intermediate") is not None:
            out.append((spring, spring + 1, body))
            spring, body = spring + 2, body + 1
        else:
            out.append((spring,))
            spring += 1
    return out


def _add(t: SystemTangent, system: System, data: Mapping[str, Any],
         layout: list[tuple[int, ...]], path: tuple[str | int, ...],
         g: NDArray[np.float64], where: str) -> None:
    """Add ``g`` times the System's derivative with respect to the number at ``path``."""
    head = path[0]
    if head == "bodies":
        n, key, tail = path[1], path[2], path[3:]
        assert isinstance(n, int) and isinstance(key, str)  # a list's index, a table's key
        _body(t, n, key, tail, np.asarray(data["bodies"][n]["inertia"]).shape, g, np.eye(3))
    elif head == "isolators":
        n, key = path[1], path[2]
        assert isinstance(n, int) and isinstance(key, str)
        _isolator(t, data["isolators"][n], layout[n], key, path[3:], g, where)
    elif head == "gravity":
        axis = path[1]
        assert isinstance(axis, int)
        t.gravity[:, axis] += g
    elif head == "load_cases":
        case, key = path[1], path[2]
        assert isinstance(case, int)
        if key == "acceleration":
            axis = path[3]
            assert isinstance(axis, int)
            t.acceleration[:, case, axis] += g
        elif key == "loads":
            from ..analysis.response import load_vector

            t.loads[:, case] += g[:, None] * load_vector(system, str(path[3]))[None]
    elif head == "forcing":
        return  # the forcing's frequencies and amplitudes enter no differentiated quantity
    else:
        raise AnalysisError(f"{where}: the sensitivities do not follow a {head} entry; "
                            "a parameter used there cannot be differentiated")


def _body(t: SystemTangent, n: int, key: str, tail: tuple, shape: tuple[int, ...],
          g: NDArray[np.float64], turn: NDArray[np.float64]) -> None:
    if key == "mass":
        t.mass[:, n] += g
    elif key == "cog":
        t.cog[:, n, tail[0]] += g
    elif key == "inertia":
        unit = turn @ _inertia_unit(shape, tail) @ turn.T
        t.inertia[:, n] += g[:, None, None] * unit


def _inertia_unit(shape: tuple[int, ...], tail: tuple) -> NDArray[np.float64]:
    """The inertia tensor's derivative with respect to one of the numbers it is given by."""
    unit = np.zeros((3, 3))
    if shape == (3, 3):
        i, j = tail
        unit[i, j] += 0.5
        unit[j, i] += 0.5
    elif tail[0] < 3:
        unit[tail[0], tail[0]] = 1.0
    else:  # Ixy, Iyz, Ixz: the tensor holds minus the product of inertia
        i, j = {3: (0, 1), 4: (1, 2), 5: (0, 2)}[tail[0]]
        unit[i, j] = unit[j, i] = -1.0
    return unit


def _six_unit(shape: tuple[int, ...], tail: tuple) -> NDArray[np.float64]:
    unit = np.zeros((6, 6))
    if shape == (6,):
        unit[tail[0], tail[0]] = 1.0
    else:
        i, j = tail
        unit[i, j] += 0.5
        unit[j, i] += 0.5
    return unit


def _isolator(t: SystemTangent, entry: Mapping[str, Any], springs: tuple[int, ...], key: str,
              tail: tuple, g: NDArray[np.float64], where: str) -> None:
    two_stage = len(springs) == 3
    upper = springs[0]
    lower = springs[1] if two_stage else None
    lowers = springs[1:2]  # the lower spring of a two-stage isolator, or none
    everyone = springs[:2] if two_stage else springs
    if key in _NO_EFFECT:
        return
    if key == "point_a":
        t.point_a[:, upper, tail[0]] += g
        t.point_b[:, upper, tail[0]] += g if (two_stage or entry.get("point_b") is None) else 0.0
        if two_stage:
            if entry["intermediate"].get("cog") is None:
                t.cog[:, springs[2], tail[0]] += g
            if entry.get("point_b") is None:
                t.point_a[:, lower, tail[0]] += g
                t.point_b[:, lower, tail[0]] += g
    elif key == "point_b":
        target = lower if two_stage else upper
        if two_stage:
            t.point_a[:, target, tail[0]] += g
        t.point_b[:, target, tail[0]] += g
    elif key == "elastic_centre":
        t.elastic_centre[:, upper, tail[0]] += g
    elif key in ("stiffness", "damping", "lower_stiffness", "lower_damping"):
        field = key.removeprefix("lower_")
        unit = _six_unit(np.asarray(entry[key]).shape, tail)
        targets = ([*lowers] if key.startswith("lower_") else
                   [upper, *lowers] if entry.get(f"lower_{field}") is None else [upper])
        for s in targets:
            getattr(t, field)[:, s] += g[:, None, None] * unit
    elif key in ("loss_factor", "lower_loss_factor"):
        targets = ([*lowers] if key == "lower_loss_factor" else
                   [upper, *lowers] if entry.get("lower_loss_factor") is None else [upper])
        for s in targets:
            t.loss_factor[:, s] += g
    elif key == "orientation":
        axes, daxes = _axes_derivative(entry["orientation"], tail)
        for s in everyone:
            t.axes[:, s] += g[:, None, None] * daxes
        if two_stage:  # the intermediate mass's inertia turns with the isolator
            local = coerce.as_inertia(entry["intermediate"]["inertia"])
            turn, dturn = axes @ DEFAULT_AXES.T, daxes @ DEFAULT_AXES.T
            part = dturn @ local @ turn.T
            t.inertia[:, springs[2]] += g[:, None, None] * (part + part.T)
    elif key == "intermediate" and two_stage:
        axes, _ = _axes_derivative(entry.get("orientation"), None)
        shape = np.asarray(entry["intermediate"]["inertia"]).shape
        _body(t, springs[2], tail[0], tail[1:], shape, g, axes @ DEFAULT_AXES.T)
    else:
        raise AnalysisError(f"{where}: the sensitivities do not follow an isolator's {key}; "
                            "a parameter used there cannot be differentiated")


def _axes_derivative(orientation: Mapping[str, Any] | None, tail: tuple | None
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The isolator's axes and their derivative with respect to the number at ``tail``
    inside its ``orientation`` table (None: the axes only)."""
    if not orientation:
        return DEFAULT_AXES.copy(), np.zeros((3, 3))
    if orientation.get("rotations_deg") is not None:
        steps = [rotation_matrix(axis, angle) for axis, angle in orientation["rotations_deg"]]
        total = np.eye(3)
        for rotation in steps:
            total = rotation @ total
        axes = total @ DEFAULT_AXES
        if tail is None:
            return axes, np.zeros((3, 3))
        k = tail[1]
        before, after = np.eye(3), np.eye(3)
        for rotation in steps[:k]:
            before = rotation @ before
        for rotation in steps[k + 1:]:
            after = rotation @ after
        unit = np.zeros(3)
        unit[AXES[orientation["rotations_deg"][k][0]]] = 1.0
        # d/d(angle in degrees) of R(angle) = (pi/180) skew(axis) R(angle)
        change = np.radians(1.0) * skew(unit) @ steps[k]
        return axes, after @ change @ before @ DEFAULT_AXES
    if orientation.get("axes") is not None:
        p = np.asarray(orientation["axes"]["p"], dtype=float)
        q = np.asarray(orientation["axes"]["q"], dtype=float)
        p_hat, q_hat = p / np.linalg.norm(p), q / np.linalg.norm(q)
        axes = np.column_stack([p_hat, q_hat, np.cross(p_hat, q_hat)])
        if tail is None:
            return axes, np.zeros((3, 3))
        which, i = tail[1], tail[2]
        vector, hat = (p, p_hat) if which == "p" else (q, q_hat)
        unit = np.zeros(3)
        unit[i] = 1.0
        dhat = (unit - hat * hat[i]) / np.linalg.norm(vector)   # d(v / |v|) / d v_i
        if which == "p":
            daxes = np.column_stack([dhat, np.zeros(3), np.cross(dhat, q_hat)])
        else:
            daxes = np.column_stack([np.zeros(3), dhat, np.cross(p_hat, dhat)])
        return axes, daxes
    axes = np.asarray(orientation["matrix"], dtype=float)
    daxes = np.zeros((3, 3))
    if tail is not None:
        daxes[tail[1], tail[2]] = 1.0
    return axes, daxes
