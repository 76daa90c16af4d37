"""Real machine excitation as generalised loads: point loads and load cases,
rotating unbalance and engine orders, and the response to them.

A load anywhere on a body becomes a generalised load at its CoG: a force
``f`` at ``p`` gives ``f`` and the moment ``(p - cog) x f``; a moment stays a
moment.  Every response is one call of the dispatch
:func:`vibiso.engine.solvers.solve`, observing every DOF and every
isolator's deflection at once; the isolator forces and the forces on the
foundation follow from the element layer (:class:`LoadResponse`).  Base motion is in
:mod:`vibiso.analysis.base_motion`, random vibration in :mod:`vibiso.analysis.random_vibration`.

Amplitudes are complex and peak, with time dependence ``exp(i w t)``; speeds
are in rpm and an engine order ``n`` runs at ``n rpm / 60`` Hz.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from numbers import Number
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..engine.plan import Plan, plan_for
from ..errors import AnalysisError, ModelError, did_you_mean
from ..model import coerce
from ..model.geometry import point_transfer
from ..model.labels import LOAD_NAMES, pick
from ..model.units import angular
from .element_response import LOCAL_AXES, MOTION_KINDS, LoadResponse, element_response
from .response import default_excitation, frequency_grid, load_vector, model_frequencies

if TYPE_CHECKING:
    from ..model.system import System

__all__ = ["PointLoad", "Unbalance", "EngineOrder", "LoadResponse", "OrderResponse",
           "point_load_vector", "load_response", "unbalance_response", "order_response",
           "element_response", "complex_array", "load_columns",
           "MOTION_KINDS", "POINT_INPUTS", "LOCAL_AXES"]

#: Labels of the six unit loads at a point.
POINT_INPUTS = LOAD_NAMES
_LOAD_KINDS = ("force", "moment")


# --- coercion -----------------------------------------------------------------

def complex_array(value: object, key: str) -> NDArray[np.complex128]:
    """Finite complex numbers (real ones too); booleans and strings are refused."""
    items = np.asarray(value, dtype=object).ravel()
    bad = [v for v in items if isinstance(v, (bool, np.bool_)) or not isinstance(v, Number)]
    if bad:
        raise ModelError(f"expected numbers, got {bad[0]!r}", key=key)
    arr = np.asarray(value, dtype=complex)
    if not np.all(np.isfinite(arr)):
        raise ModelError(f"values must be finite, got {value!r}", key=key)
    return arr


def _unit(value: object, key: str) -> NDArray[np.float64]:
    vec = coerce.as_vector(value, key)
    norm = np.linalg.norm(vec)
    if norm == 0:
        raise ModelError("must not be the zero vector", key=key)
    return vec / norm


def _body_index(system: System, body: str) -> int:
    if body not in system.body_index:
        raise AnalysisError(f'unknown body "{body}"{did_you_mean(body, system.body_index)}; '
                            f"bodies are: {', '.join(system.body_index)}")
    return system.body_index[body]


def _point_loads(system: System, body: str, point: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(ndof, 6)``: generalised loads of unit Fx, Fy, Fz, Mx, My, Mz at ``point``."""
    n = _body_index(system, body)
    out = np.zeros((system.ndof, 6))
    out[6 * n:6 * n + 6] = point_transfer(point - system.bodies[n].cog).T
    return out


# --- excitation types ---------------------------------------------------------

@dataclass(frozen=True, eq=False)
class PointLoad:
    """A force or moment at a point of a body, in any direction.

    Parameters
    ----------
    body : str
    point : (3,) array_like
        Global position (m) where a force acts; a moment is the same about
        every point, so it is only recorded.
    direction : (3,) array_like
        Any length; normalised to a unit vector.
    kind : {"force", "moment"}
    amplitude : complex
        N or N m, peak, with its phase.
    """

    body: str
    point: NDArray[np.float64]
    direction: NDArray[np.float64]
    kind: str = "force"
    amplitude: complex = 1.0 + 0j

    if TYPE_CHECKING:
        def __init__(self, body: str, point: ArrayLike, direction: ArrayLike,
                     kind: str = "force", amplitude: complex = 1.0 + 0j) -> None: ...

    def __post_init__(self) -> None:
        try:
            if not isinstance(self.body, str) or not self.body:
                raise ModelError(f"expected a body name, got {self.body!r}", key="body")
            object.__setattr__(self, "point", coerce.as_vector(self.point, "point"))
            object.__setattr__(self, "direction", _unit(self.direction, "direction"))
            if self.kind not in _LOAD_KINDS:
                raise ModelError(f'expected "force" or "moment", got {self.kind!r}'
                                 f"{did_you_mean(str(self.kind), _LOAD_KINDS)}", key="kind")
            amplitude = complex_array(self.amplitude, "amplitude")
            if amplitude.ndim != 0:
                raise ModelError(f"expected one (complex) number, got {self.amplitude!r}",
                                 key="amplitude")
            object.__setattr__(self, "amplitude", complex(amplitude))
        except ModelError as err:
            raise err.located(element=f'point load on "{self.body}"') from None

    def at(self, cog: ArrayLike) -> NDArray[np.complex128]:
        """``(6,)`` the equivalent force and moment at the point ``cog``."""
        unit = point_transfer(self.point - np.asarray(cog, dtype=float)).T
        columns = slice(0, 3) if self.kind == "force" else slice(3, 6)
        return np.asarray(self.amplitude * (unit[:, columns] @ self.direction), dtype=complex)

    def vector(self, system: System) -> NDArray[np.complex128]:
        """``(ndof,)`` its generalised load at the body's CoG."""
        n = _body_index(system, self.body)
        out = np.zeros(system.ndof, dtype=complex)
        out[6 * n:6 * n + 6] = self.at(system.bodies[n].cog)
        return out


def point_load_vector(system: System,
                      loads: PointLoad | Sequence[PointLoad]) -> NDArray[np.complex128]:
    """``(ndof,)`` the generalised load of one point load or of a load case (their sum)."""
    if isinstance(loads, PointLoad):
        return loads.vector(system)
    loads = list(loads)
    if not loads or not all(isinstance(load, PointLoad) for load in loads):
        raise AnalysisError("a load case is a non-empty sequence of PointLoad")
    return np.sum([load.vector(system) for load in loads], axis=0)


@dataclass(frozen=True, eq=False)
class Unbalance:
    """A rotating unbalance: mass times eccentricity on a shaft.

    At ``w`` the force ``m e w^2`` turns in the plane normal to ``axis``, in
    the positive (right-hand) sense: ``m e w^2 (u cos(w t + phi) + v sin(w t + phi))``
    with ``v = axis x u``, i.e. the complex amplitude ``m e w^2 (u - i v) exp(i phi)``.
    ``u`` is the global axis least aligned with ``axis``, made normal to it.

    Parameters
    ----------
    body : str
    point : (3,) array_like
        A point on the spin axis (m), where the force acts.
    axis : (3,) array_like
        The spin axis; normalised.
    mass_eccentricity : float
        ``m e``, kg m, > 0.
    phase_deg : float
        Angle of the force from ``u`` at ``t = 0``.
    """

    body: str
    point: NDArray[np.float64]
    axis: NDArray[np.float64]
    mass_eccentricity: float
    phase_deg: float = 0.0

    def __post_init__(self) -> None:
        try:
            if not isinstance(self.body, str) or not self.body:
                raise ModelError(f"expected a body name, got {self.body!r}", key="body")
            object.__setattr__(self, "point", coerce.as_vector(self.point, "point"))
            object.__setattr__(self, "axis", _unit(self.axis, "axis"))
            object.__setattr__(self, "mass_eccentricity", coerce.as_scalar(
                self.mass_eccentricity, "mass_eccentricity", minimum=0.0, strict=True))
            object.__setattr__(self, "phase_deg", coerce.as_scalar(self.phase_deg, "phase_deg"))
        except ModelError as err:
            raise err.located(element=f'unbalance on "{self.body}"') from None

    @property
    def plane(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(u, v)``: the unit vectors of the plane of rotation, ``v = axis x u``."""
        seed = np.eye(3)[np.argmin(np.abs(self.axis))]
        u = seed - (seed @ self.axis) * self.axis
        u /= np.linalg.norm(u)
        return u, np.cross(self.axis, u)

    def vector(self, system: System) -> NDArray[np.complex128]:
        """``(ndof,)`` the generalised load per ``w^2`` (rad^2/s^2)."""
        u, v = self.plane
        force = self.mass_eccentricity * (u - 1j * v) * np.exp(1j * np.radians(self.phase_deg))
        return _point_loads(system, self.body, self.point)[:, :3] @ force


@dataclass(frozen=True, eq=False)
class EngineOrder:
    """One engine order: a force and a moment at a point, at ``order`` times the shaft speed.

    Parameters
    ----------
    order : float
        > 0; the frequency is ``order * rpm / 60`` Hz.
    body : str
    force, moment : (3,) or (ntable, 3) array_like
        Peak amplitudes in global axes (N, N m): constant, or one row per
        speed of ``speeds_rpm``.  Between table speeds every component is
        interpolated linearly in rpm; a speed outside the table is an error.
    point : (3,) array_like, optional
        Where the force acts (m); default the body's CoG.
    phase_deg : float
        Phase of the whole order.
    speeds_rpm : (ntable,) array_like, optional
        Strictly increasing table speeds; required when the amplitudes are tables.
    name : str
        Default ``"order <order>"``.
    """

    order: float
    body: str
    force: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    moment: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    point: NDArray[np.float64] | None = None
    phase_deg: float = 0.0
    speeds_rpm: NDArray[np.float64] | None = None
    name: str = ""

    def __post_init__(self) -> None:
        where = f'engine order "{self.name or self.order}"'
        try:
            object.__setattr__(self, "order", coerce.as_scalar(self.order, "order", minimum=0.0,
                                                                strict=True))
            if not self.name:
                object.__setattr__(self, "name", f"order {self.order:g}")
            if not isinstance(self.body, str) or not self.body:
                raise ModelError(f"expected a body name, got {self.body!r}", key="body")
            if self.point is not None:
                object.__setattr__(self, "point", coerce.as_vector(self.point, "point"))
            object.__setattr__(self, "phase_deg", coerce.as_scalar(self.phase_deg, "phase_deg"))
            rows = None
            if self.speeds_rpm is not None:
                speeds = coerce.as_float_array(self.speeds_rpm, "speeds_rpm")
                if speeds.ndim != 1 or speeds.size < 2 or np.any(np.diff(speeds) <= 0):
                    raise ModelError("expected at least two strictly increasing speeds, got "
                                     f"{np.asarray(self.speeds_rpm).tolist()}", key="speeds_rpm")
                object.__setattr__(self, "speeds_rpm", speeds)
                rows = speeds.size
            for key in ("force", "moment"):
                arr = coerce.as_float_array(getattr(self, key), key)
                if arr.shape != (3,) and arr.shape != (rows, 3):
                    table = f" or {rows}x3 (one row per table speed)" if rows else ""
                    raise ModelError(f"expected 3 values{table}, got shape {arr.shape}", key=key)
                object.__setattr__(self, key, arr)
            if rows and self.force.ndim == 1 and self.moment.ndim == 1:
                raise ModelError("speeds_rpm goes with a force or moment table (one row per "
                                 "speed); both are constant", key="speeds_rpm")
        except ModelError as err:
            raise err.located(element=where) from None

    def amplitudes(self, speeds_rpm: ArrayLike) -> NDArray[np.complex128]:
        """``(nspeed, 6)`` force and moment at ``point`` at each speed, phase included."""
        speeds = frequency_grid(speeds_rpm, "speeds_rpm")
        if self.speeds_rpm is not None:
            low, high = self.speeds_rpm[0], self.speeds_rpm[-1]
            outside = speeds[(speeds < low) | (speeds > high)]
            if outside.size:
                raise AnalysisError(f'{self.name}: speed {outside[0]:g} rpm is outside its '
                                    f"table, {low:g} to {high:g} rpm")
        columns = []
        for arr in (self.force, self.moment):
            if arr.ndim == 1:
                columns.append(np.broadcast_to(arr, (len(speeds), 3)))
            else:
                assert self.speeds_rpm is not None  # a table comes with its speeds
                columns.append(np.column_stack([np.interp(speeds, self.speeds_rpm, arr[:, j])
                                                for j in range(3)]))
        return np.hstack(columns) * np.exp(1j * np.radians(self.phase_deg))


def load_columns(system: System, loads: object) -> NDArray[np.complex128]:
    """``(ndof, ncols)`` from an array, a PointLoad or a load case of them."""
    if isinstance(loads, PointLoad) or (isinstance(loads, (list, tuple)) and loads
                                        and all(isinstance(x, PointLoad) for x in loads)):
        return point_load_vector(system, loads)[:, None]
    try:
        arr = complex_array(loads, "load")
    except ModelError as err:
        raise AnalysisError(f"a load is a PointLoad, a sequence of them or an (ndof,) or "
                            f"(ndof, nloads) array: {err.message}") from None
    if arr.ndim == 1:
        arr = arr[:, None]
    if arr.ndim != 2 or arr.shape[0] != system.ndof:
        raise AnalysisError(f"a load array must be ({system.ndof},) or ({system.ndof}, nloads) "
                            f"for this model's {system.ndof} DOFs, got shape {arr.shape}")
    return arr


def load_response(system: System, frequencies_hz: ArrayLike | None = None,
                  loads: PointLoad | Sequence[PointLoad] | ArrayLike | Mapping[str, object]
                  | None = None, *, method: str = "auto", plan: Plan | None = None
                  ) -> LoadResponse:
    """Response of the DOFs and isolators to arbitrary generalised loads.

    Parameters
    ----------
    system : System
    frequencies_hz : (nfreq,) array_like, optional
        Default :func:`~vibiso.analysis.response.model_frequencies`.
    loads : PointLoad, sequence of PointLoad, (ndof,) or (ndof, nloads) array_like, or mapping
        A point load; a load case (the sum of point loads, one input); load
        columns at the CoGs; or a mapping of input names to any of these
        (each one column).  Default the model's own load cases, one input
        each (:func:`~vibiso.analysis.response.default_excitation`).
    method : {"auto", "direct", "modal", "complex-modal", "condensed", "sparse"}
        The solver path (:mod:`vibiso.engine.solvers`).

    Returns
    -------
    LoadResponse
        Inputs named by the mapping's keys, else ``"load"`` or ``"load 1"``, ...
    """
    plan = plan_for(system, plan)
    if loads is None:
        loads = {name: sum(amp * load_vector(system, label) for label, amp in case.items())
                 for name, case in default_excitation(system).items()}
    if frequencies_hz is None:
        frequencies_hz = model_frequencies(system, plan=plan)
    if isinstance(loads, Mapping):
        if not loads:
            raise AnalysisError("give at least one load")
        parts = [load_columns(system, value) for value in loads.values()]
        if any(part.shape[1] != 1 for part in parts):
            raise AnalysisError("each named load must be one column")
        columns, inputs = np.hstack(parts), tuple(loads)
    else:
        columns = load_columns(system, loads)
        inputs = ("load",) if columns.shape[1] == 1 else \
            tuple(f"load {n + 1}" for n in range(columns.shape[1]))
    freq = frequency_grid(frequencies_hz, "frequencies_hz")
    return element_response(system, freq, columns, inputs, method, plan=plan)


def unbalance_response(system: System, speeds_rpm: ArrayLike,
                       unbalance: Unbalance | Sequence[Unbalance], *,
                       method: str = "auto", plan: Plan | None = None) -> LoadResponse:
    """Response and transmitted forces against shaft speed of rotating unbalance.

    Parameters
    ----------
    system : System
    speeds_rpm : (nspeed,) array_like
        > 0; the frequency is ``rpm / 60``.
    unbalance : Unbalance or sequence of Unbalance
        Several turn together at the same speed (their loads add).
    method : {"auto", "direct", "modal", "complex-modal", "condensed", "sparse"}

    Returns
    -------
    LoadResponse
        Against ``frequencies_hz = speeds_rpm / 60``, with ``speeds_rpm`` set;
        one input, ``"unbalance"``.
    """
    plan = plan_for(system, plan)
    speeds = frequency_grid(speeds_rpm, "speeds_rpm", positive=True)
    items = [unbalance] if isinstance(unbalance, Unbalance) else list(unbalance)
    if not items or not all(isinstance(u, Unbalance) for u in items):
        raise AnalysisError("expected an Unbalance or a non-empty sequence of them")
    load = np.sum([u.vector(system) for u in items], axis=0)
    freq = speeds / 60
    loads = angular(freq)[:, None, None] ** 2 * load[None, :, None]  # m e w^2
    return replace(element_response(system, freq, loads, ("unbalance",), method, plan=plan),
                   speeds_rpm=speeds)


@dataclass(frozen=True, eq=False)
class OrderResponse(LoadResponse):
    """Responses against shaft speed, one input column per engine order.

    A :class:`LoadResponse` on the speed grid: ``values`` is
    ``(nspeed, noutputs, norders)``, frequency (speed) first, with the outputs
    of :class:`LoadResponse` and one input per order, labelled by the order's
    name.  Column ``k`` is excited at ``order_k * rpm / 60`` Hz
    (:attr:`order_frequencies_hz`); :attr:`frequencies_hz` is the shaft's
    rotation frequency ``rpm / 60``.  :meth:`motion` and
    :meth:`~LoadResponse.transmitted_forces` use each order's own frequencies.

    Attributes
    ----------
    speeds_rpm : (nspeed,) ndarray
    orders : tuple of EngineOrder
    method : str
        The solver path (:mod:`vibiso.engine.solvers`).
    """

    orders: tuple[EngineOrder, ...] = ()

    @property
    def order_frequencies_hz(self) -> NDArray[np.float64]:
        """``(nspeed, norders)`` the frequency of each order at each speed, Hz."""
        return self.frequencies_hz[:, None] * np.array([o.order for o in self.orders])

    def input_frequencies_hz(self, input: str | None = None) -> NDArray[np.float64]:
        """``(nspeed,)`` the frequencies of the order called ``input``."""
        return self.order_frequencies_hz[:, pick(self.inputs, input, "order")]

    @property
    def responses(self) -> tuple[LoadResponse, ...]:
        """One :class:`LoadResponse` per order, at that order's frequencies (views)."""
        return tuple(LoadResponse(
            frequencies_hz=self.order_frequencies_hz[:, k], values=self.values[..., k:k + 1],
            outputs=self.outputs, inputs=(self.inputs[k],), method=self.method,
            dof_labels=self.dof_labels, isolators=self.isolators, grounded=self.grounded,
            points=self.points, speeds_rpm=self.speeds_rpm) for k in range(len(self.orders)))

    def response(self, name: str) -> LoadResponse:
        """The response to the order called ``name`` (e.g. ``"order 2"``)."""
        return self.responses[pick(self.inputs, name, "order")]

    def _rms(self, parts: list[NDArray[np.complex128]]) -> NDArray[np.float64]:
        """Combine peak phasors: coherent within an order number, in power across them."""
        groups: dict[float, NDArray[np.complex128]] = {}
        for order, part in zip(self.orders, parts):
            groups[order.order] = groups.get(order.order, 0) + part
        return np.sqrt(sum(np.abs(g) ** 2 for g in groups.values()) / 2)

    def rms_motion(self, output: str, kind: str = "displacement") -> NDArray[np.float64]:
        """``(nspeed,)`` RMS of one DOF's motion over all orders at each speed.

        Orders of different numbers run at different frequencies, so their
        mean squares add; orders with the same number add as phasors first.
        """
        return self._rms([r.motion(output, kind=kind) for r in self.responses])

    def rms_transmitted(self) -> NDArray[np.float64]:
        """``(nspeed, ngrounded, 6)`` RMS force and moment on the foundation over all orders."""
        return self._rms([self.transmitted[..., k] for k in range(len(self.orders))])


def order_response(system: System, speeds_rpm: ArrayLike,
                   orders: EngineOrder | Sequence[EngineOrder], *,
                   method: str = "auto", plan: Plan | None = None) -> OrderResponse:
    """Response and transmitted forces against shaft speed for each engine order.

    All orders are solved in one call of the dispatch: each at its own
    frequencies ``order * rpm / 60``, with its load at each speed.

    Parameters
    ----------
    system : System
    speeds_rpm : (nspeed,) array_like
        > 0.
    orders : EngineOrder or sequence of EngineOrder
    method : {"auto", "direct", "modal", "complex-modal", "condensed", "sparse"}

    Returns
    -------
    OrderResponse
        ``values`` is ``(nspeed, noutputs, norders)``.
    """
    plan = plan_for(system, plan)
    speeds = frequency_grid(speeds_rpm, "speeds_rpm", positive=True)
    orders = (orders,) if isinstance(orders, EngineOrder) else tuple(orders)
    if not orders or not all(isinstance(o, EngineOrder) for o in orders):
        raise AnalysisError("expected an EngineOrder or a non-empty sequence of them")
    freqs, loads = [], []
    for order in orders:
        body = system.bodies[_body_index(system, order.body)]
        point = body.cog if order.point is None else order.point
        amplitudes = order.amplitudes(speeds)  # (nspeed, 6) at the point
        freqs.append(order.order * speeds / 60)
        loads.append((_point_loads(system, order.body, point) @ amplitudes.T).T[:, :, None])
    everything = element_response(system, np.concatenate(freqs), np.concatenate(loads),
                                  ("order",), method, plan=plan)
    n, nout = len(speeds), len(everything.outputs)
    # (norders * nspeed, nout, 1), order-major, to speed first and one column per order
    values = everything.values.reshape(len(orders), n, nout).transpose(1, 2, 0)
    return OrderResponse(
        frequencies_hz=speeds / 60, values=np.ascontiguousarray(values),
        outputs=everything.outputs, inputs=tuple(o.name for o in orders),
        method=everything.method, dof_labels=everything.dof_labels,
        isolators=everything.isolators, grounded=everything.grounded,
        points=everything.points, speeds_rpm=speeds, orders=orders)
