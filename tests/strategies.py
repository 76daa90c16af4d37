"""Hypothesis strategies for random, physically valid vibiso models.

Every model these strategies build is *valid*: each body has at least three
non-collinear isolators to the ground with positive definite translational
stiffness, so the stiffness matrix is positive definite and no mode is a
rigid-body mode (a :class:`~vibiso.RigidBodyModeWarning` would be an error
under ``filterwarnings = error``).

The ranges are those of real installations, 1 to 1e4 kg and 1e4 to 1e7 N/m.
A single model, though, spans at most :data:`MASS_SPREAD` in mass and
:data:`STIFFNESS_SPREAD` in stiffness: a 1 kg body on 1e7 N/m springs next to
a 1e4 kg body on 1e4 N/m ones would put the eigenvalues 1e10 apart, where the
comparisons of the solver paths against the direct solve lose the digits
their tolerances ask for.  For the same reason the attachment points lie near their
body (within 1.5 half-widths of its box, along its principal axes), and the
rotational stiffness of an element is its translational stiffness acting at
a radius of 2 to 20 cm.

Use them from other test modules with ``from tests.strategies import systems``
(pytest puts ``tests/`` on ``sys.path``).  Inside, the composites call plain
``_draw``-taking helpers and reuse module-level strategies: building
hypothesis strategies anew on every draw costs more than drawing from them.
"""

from __future__ import annotations

import functools
import itertools
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from hypothesis import strategies as st
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

import vibiso
from vibiso.model.system import DEFAULT_AXES, GROUND

__all__ = [
    "MASS_RANGE",
    "STIFFNESS_RANGE",
    "MASS_SPREAD",
    "STIFFNESS_SPREAD",
    "log_uniform",
    "rotations",
    "spd_matrices",
    "box_inertia",
    "Frame",
    "body_frames",
    "rigid_bodies",
    "stiffnesses",
    "isolators",
    "systems",
    "natural_frequencies",
    "off_resonance_frequencies",
]

MASS_RANGE = (1.0, 1e4)
STIFFNESS_RANGE = (1e4, 1e7)
#: Largest ratio between two masses, and between two translational stiffnesses, in one model.
MASS_SPREAD = 30.0
STIFFNESS_SPREAD = 30.0
#: Radius (m) at which an element's translational stiffness gives its rotational one.
ROTATIONAL_RADIUS = (0.02, 0.2)
#: Viscous damping as a time constant ``c / k`` (s).
DAMPING_TIME = (1e-4, 1e-2)
MAX_LOSS_FACTOR = 0.3
STIFFNESS_KINDS = ("diagonal", "spd", "translational")

_UNIT = st.floats(0.0, 1.0)
_SIGNED = st.floats(-1.0, 1.0)
_NEAR = st.floats(-1.5, 1.5)
#: A point near a body, in half-widths of its box along its axes.
_LOCAL_POINT = st.tuples(_NEAR, _NEAR, _NEAR).map(np.array)
_SIGNED_VECTOR = st.tuples(_SIGNED, _SIGNED, _SIGNED)
_OFFSET = _SIGNED_VECTOR.map(lambda v: 0.3 * np.array(v))
_BOOLEANS = st.booleans()


@functools.cache
def _integers(low: int, high: int) -> st.SearchStrategy[int]:
    return st.integers(low, high)


@functools.cache
def _choice(options: tuple) -> st.SearchStrategy:
    return st.sampled_from(options)


def _log_between(draw: st.DrawFn, low: float, high: float) -> float:
    return float(low * (high / low) ** draw(_UNIT))


def _between(draw: st.DrawFn, low: float, high: float) -> float:
    return float(low + (high - low) * draw(_UNIT))


def log_uniform(low: float, high: float) -> st.SearchStrategy[float]:
    """Floats spread evenly in ``log10`` between ``low`` and ``high``."""
    return _UNIT.map(lambda u: float(low * (high / low) ** u))


def _rotation_from_quaternion(q: tuple[float, float, float, float]) -> NDArray[np.float64]:
    quat = np.asarray(q, dtype=float)
    norm = np.linalg.norm(quat)
    if norm < 1e-3:  # the shrunk example (all zeros) is the identity
        return np.eye(3)
    return Rotation.from_quat(quat / norm).as_matrix()


_ROTATIONS = st.tuples(_SIGNED, _SIGNED, _SIGNED, _SIGNED).map(_rotation_from_quaternion)


def rotations() -> st.SearchStrategy[NDArray[np.float64]]:
    """Proper rotation matrices (3, 3) from a random, normalised quaternion."""
    return _ROTATIONS


_SEEDS = st.integers(0, 2**32 - 1)


def _spd(draw: st.DrawFn, n: int, min_eigenvalue: float) -> NDArray[np.float64]:
    b = np.random.default_rng(draw(_SEEDS)).uniform(-1.0, 1.0, (n, n))
    out = b @ b.T + _between(draw, min_eigenvalue, 1.0) * np.eye(n)
    return 0.5 * (out + out.T)


@st.composite
def spd_matrices(draw: st.DrawFn, n: int = 6,
                 min_eigenvalue: float = 0.05) -> NDArray[np.float64]:
    """Symmetric positive definite ``B B^T + eps I``, entries of B uniform in [-1, 1].

    B comes from a seeded generator: one draw instead of ``n * n`` keeps
    example generation fast, at the price of shrinking B only as a whole.
    """
    return _spd(draw, n, min_eigenvalue)


def box_inertia(mass: float, dims: NDArray[np.float64],
                rotation: NDArray[np.float64]) -> NDArray[np.float64]:
    """Inertia tensor about the CoG of a uniform box of edges ``dims``, turned by ``rotation``.

    ``R diag(I1, I2, I3) R^T`` is symmetric positive definite and its principal
    moments satisfy the triangle inequality, as a real body's do.
    """
    a2, b2, c2 = np.asarray(dims, dtype=float) ** 2
    principal = mass / 12.0 * np.array([b2 + c2, a2 + c2, a2 + b2])
    out = rotation @ np.diag(principal) @ rotation.T
    return 0.5 * (out + out.T)


@dataclass(frozen=True)
class Frame:
    """A body with the box it was made from, to place attachment points on it.

    Attributes
    ----------
    body : vibiso.RigidBody
    rotation : (3, 3) ndarray
        The box's principal axes in global coordinates (columns).
    half_dims : (3,) ndarray
        Half the box's edges (m).
    """

    body: vibiso.RigidBody
    rotation: NDArray[np.float64]
    half_dims: NDArray[np.float64]

    def point(self, local: NDArray[np.float64]) -> NDArray[np.float64]:
        """Global position of ``local``, given in half-widths along the box's axes."""
        return self.body.cog + self.rotation @ (self.half_dims * np.asarray(local, dtype=float))


def _body_frame(draw: st.DrawFn, name: str, mass_range: tuple[float, float],
                dims: tuple[float, float], cog_extent: float) -> Frame:
    mass = _log_between(draw, *mass_range)
    edges = np.array([_between(draw, *dims) for _ in range(3)])
    rotation = draw(_ROTATIONS)
    cog = cog_extent * np.array(draw(_SIGNED_VECTOR))
    body = vibiso.RigidBody(name=name, mass=mass, inertia=box_inertia(mass, edges, rotation),
                            cog=cog)
    return Frame(body=body, rotation=rotation, half_dims=edges / 2)


@st.composite
def body_frames(draw: st.DrawFn, name: str = "body",
                mass_range: tuple[float, float] = MASS_RANGE,
                dims: tuple[float, float] = (0.1, 3.0), cog_extent: float = 3.0) -> Frame:
    """A rigid body made from a random box: mass, turned inertia, CoG within ``cog_extent`` m."""
    return _body_frame(draw, name, mass_range, dims, cog_extent)


def rigid_bodies(name: str = "body") -> st.SearchStrategy[vibiso.RigidBody]:
    """Physically valid rigid bodies (mass 1 to 1e4 kg, box inertia, CoG within 3 m)."""
    return body_frames(name).map(lambda frame: frame.body)


def _triangle(draw: st.DrawFn) -> list[NDArray[np.float64]]:
    """Three non-collinear points, in half-widths of a box.

    Their projections on the box's x-y plane are 120 +- 46 deg apart in angle
    about the CoG, so no gap reaches 180 deg and no line holds all three.
    """
    out = []
    for k in range(3):
        angle = 2 * np.pi * k / 3 + 0.4 * draw(_SIGNED)
        radius = _between(draw, 0.5, 1.5)
        out.append(np.array([radius * np.cos(angle), radius * np.sin(angle), draw(_NEAR)]))
    return out


def _stiffness(draw: st.DrawFn, scale: tuple[float, float],
               kinds: tuple[str, ...]) -> NDArray[np.float64]:
    kind = draw(_choice(kinds))
    radius = _between(draw, *ROTATIONAL_RADIUS)
    if kind == "spd":
        root = np.sqrt(_log_between(draw, *scale)) * np.array([1, 1, 1, radius, radius, radius])
        shape = _spd(draw, 6, 0.05)
        out = root[:, None] * (shape / np.diag(shape).max()) * root[None, :]
        return 0.5 * (out + out.T)
    translational = [_log_between(draw, *scale) for _ in range(3)]
    rotational = ([0.0] * 3 if kind == "translational"
                  else [_log_between(draw, *scale) * radius**2 for _ in range(3)])
    return np.array(translational + rotational)


@st.composite
def stiffnesses(draw: st.DrawFn, scale: tuple[float, float] = STIFFNESS_RANGE,
                kinds: tuple[str, ...] = STIFFNESS_KINDS) -> NDArray[np.float64]:
    """A local stiffness: 6 positive values, a full SPD 6x6, or translations only.

    Translational stiffness (N/m) is log-uniform in ``scale``; the rotational
    one is a translational stiffness at a radius of :data:`ROTATIONAL_RADIUS`
    (N m/rad).  ``"translational"`` has none (positive semi-definite).
    """
    return _stiffness(draw, scale, kinds)


def _dissipation(draw: st.DrawFn, stiffness: NDArray[np.float64],
                 damped: bool | None) -> tuple[float, NDArray[np.float64]]:
    """A loss factor and a positive diagonal viscous damping (a time constant times k)."""
    if damped is False:
        return 0.0, np.zeros(6)
    if damped or draw(_BOOLEANS):
        loss = _between(draw, 0.01 if damped else 0.0, MAX_LOSS_FACTOR)
    else:
        loss = 0.0
    diagonal = np.diag(stiffness) if stiffness.ndim == 2 else stiffness
    viscous = draw(_BOOLEANS)
    damping = diagonal * _log_between(draw, *DAMPING_TIME) if viscous else np.zeros(6)
    return loss, damping


def _isolator(draw: st.DrawFn, name: str, body_a: str, point_a: NDArray[np.float64],
              body_b: str, point_b: NDArray[np.float64] | None, scale: tuple[float, float],
              kinds: tuple[str, ...], damped: bool | None) -> vibiso.Isolator:
    stiffness = _stiffness(draw, scale, kinds)
    loss, damping = _dissipation(draw, stiffness, damped)
    return vibiso.Isolator(name=name, body_a=body_a, point_a=point_a, body_b=body_b,
                           point_b=point_b, stiffness=stiffness,
                           axes=draw(_ROTATIONS) @ DEFAULT_AXES, loss_factor=loss,
                           damping=damping)


@st.composite
def isolators(draw: st.DrawFn, name: str, body_a: str, point_a: NDArray[np.float64],
              body_b: str = GROUND, point_b: NDArray[np.float64] | None = None, *,
              scale: tuple[float, float] = STIFFNESS_RANGE,
              kinds: tuple[str, ...] = STIFFNESS_KINDS,
              damped: bool | None = None) -> vibiso.Isolator:
    """An isolator between given points, randomly oriented (``R @ DEFAULT_AXES``).

    ``damped``: True gives it a loss factor (>= 0.01) and maybe viscous
    damping, False neither, None either, both or none.
    """
    return _isolator(draw, name, body_a, point_a, body_b, point_b, scale, kinds, damped)


def _two_stage(draw: st.DrawFn, name: str, frames: list[Frame], scale: tuple[float, float],
               damped: bool | None) -> tuple[vibiso.RigidBody, vibiso.Isolator,
                                             vibiso.Isolator]:
    """A two-stage isolator from a body to the ground or to another body.

    A two-stage mount is compact: its intermediate mass (5 to 30 % of the
    supported body's) sits near ``point_a``, ``point_b`` is within 30 cm of it,
    and both lie near the bodies they join.
    """
    n_a = draw(_integers(0, len(frames) - 1))
    n_b = draw(_choice((-1, *(n for n in range(len(frames)) if n != n_a))))
    frame = frames[n_a]
    if n_b < 0:
        body_b, point_a = GROUND, frame.point(draw(_LOCAL_POINT))
    else:  # between the two bodies
        body_b = frames[n_b].body.name
        point_a = 0.5 * (frame.point(draw(_LOCAL_POINT)) + frames[n_b].point(draw(_LOCAL_POINT)))
    offset = draw(_OFFSET)
    apart = draw(_BOOLEANS)
    mass = frame.body.mass * _between(draw, 0.05, 0.3)
    edges = np.array([_between(draw, 0.1, 0.5) for _ in range(3)])
    upper = _stiffness(draw, scale, ("diagonal", "spd"))
    lower = _stiffness(draw, scale, ("diagonal", "spd")) if draw(_BOOLEANS) else None
    loss, damping = _dissipation(draw, upper, damped)
    return vibiso.two_stage_isolator(
        name, frame.body.name, point_a, upper, mass=mass,
        inertia=box_inertia(mass, edges, draw(_ROTATIONS)), body_b=body_b,
        point_b=point_a + offset if apart else None, axes=draw(_ROTATIONS) @ DEFAULT_AXES,
        loss_factor=loss, damping=damping,
        cog=point_a + 0.5 * offset if draw(_BOOLEANS) else None, lower_stiffness=lower)


@st.composite
def systems(draw: st.DrawFn, *, max_bodies: int = 3, max_two_stage: int = 2,
            max_links: int = 3, coincident_points: bool = False,
            damped: bool | None = None) -> vibiso.System:
    """A random valid system: 1 to ``max_bodies`` bodies on the ground.

    Each body has three non-collinear isolators to the ground and maybe a
    fourth; up to ``max_links`` isolators join pairs of bodies and up to
    ``max_two_stage`` two-stage isolators add an intermediate mass each
    (at most 5 bodies, 30 DOF, with the defaults).  ``coincident_points``
    gives every element ``point_b == point_a`` (the elements then conserve
    moment); otherwise each may or may not.  ``damped`` as for :func:`isolators`.
    """
    n_bodies = draw(_integers(1, max_bodies))
    m0 = _log_between(draw, MASS_RANGE[0], MASS_RANGE[1] / MASS_SPREAD)
    k0 = _log_between(draw, STIFFNESS_RANGE[0], STIFFNESS_RANGE[1] / STIFFNESS_SPREAD)
    scale = (k0, k0 * STIFFNESS_SPREAD)
    frames = [_body_frame(draw, f"B{n}", (m0, m0 * MASS_SPREAD), (0.1, 3.0), 3.0)
              for n in range(n_bodies)]

    def apart() -> bool:
        return not coincident_points and draw(_BOOLEANS)

    elements: list[vibiso.Isolator] = []
    for frame in frames:
        extra = [draw(_LOCAL_POINT)] if draw(_BOOLEANS) else []
        for local in [*_triangle(draw), *extra]:
            point = frame.point(local)
            elements.append(_isolator(
                draw, f"G{len(elements)}", frame.body.name, point, GROUND,
                point + draw(_OFFSET) if apart() else None, scale, STIFFNESS_KINDS, damped))
    for n in range(draw(_integers(0, max_links)) if n_bodies > 1 else 0):
        a = draw(_integers(0, n_bodies - 1))
        b = (a + draw(_integers(1, n_bodies - 1))) % n_bodies
        on_a, on_b = frames[a].point(draw(_LOCAL_POINT)), frames[b].point(draw(_LOCAL_POINT))
        if apart():
            point_a, point_b = on_a, on_b
        else:  # one point, between the bodies, so neither lever arm is huge
            point_a, point_b = 0.5 * (on_a + on_b), None
        elements.append(_isolator(draw, f"L{n}", frames[a].body.name, point_a,
                                  frames[b].body.name, point_b, scale, STIFFNESS_KINDS, damped))
    bodies = [frame.body for frame in frames]
    for n in range(draw(_integers(0, max_two_stage))):
        mass_body, upper, lower = _two_stage(draw, f"T{n}", frames, scale, damped)
        bodies.append(mass_body)
        elements += [upper, lower]
    return vibiso.System(bodies=tuple(bodies), isolators=tuple(elements), name="random")


def natural_frequencies(system: vibiso.System) -> NDArray[np.float64]:
    """Natural frequencies (Hz), ascending, straight from scipy rather than vibiso.engine.modes."""
    mats = vibiso.assemble(system)
    eigenvalues = scipy.linalg.eigh(mats.stiffness, mats.mass, eigvals_only=True)
    return np.sqrt(np.clip(eigenvalues, 0.0, None)) / (2 * np.pi)


@st.composite
def off_resonance_frequencies(draw: st.DrawFn, system: vibiso.System,
                              count: int = 3) -> NDArray[np.float64]:
    """``count`` frequencies (Hz) > 0, each well inside a gap between natural frequencies.

    The gaps are from 0 to the first natural frequency, between neighbours
    at least 1 % apart, and from the last to twice it; each frequency lies 10
    to 90 % of the way across one.  Away from resonance the dynamic stiffness
    is well conditioned, so two ways of solving it must agree closely.
    """
    natural = natural_frequencies(system)
    edges = np.concatenate([[0.0], natural, [2 * natural[-1]]])
    gaps = [(lo, hi) for lo, hi in itertools.pairwise(edges) if hi - lo >= 0.01 * hi]
    out = []
    for _ in range(count):
        lo, hi = gaps[draw(st.integers(0, len(gaps) - 1))]
        out.append(lo + _between(draw, 0.1, 0.9) * (hi - lo))
    return np.array(out)
