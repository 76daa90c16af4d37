"""The response-spectrum design check (DDAM-like): peak shock response from a design spectrum.

A design shock spectrum gives, per direction of the foundation's shock, the
peak response of a single-DOF oscillator against its natural frequency: a
displacement ``D``, a pseudo-velocity ``V = w D`` or a pseudo-acceleration
``A = w^2 D`` (:class:`DesignSpectrum`).  Between its points it is
interpolated linearly in log-log (so the three forms interpolate alike);
outside its range a mode is an :class:`~vibiso.errors.AnalysisError`, or,
with ``outside="clamp"``, takes the end value of the form the table was given in.

For a shock along the global direction ``j`` every elastic mode ``k`` (mass
normalised shape ``phi_k``, frequency ``w_k``) responds with the modal peak::

    q_k = Gamma_k D(f_k),     Gamma_k = phi_k^T M r_j

``Gamma_k`` the participation factor (:func:`participation_factors`),
``Gamma_k^2`` the effective modal mass (:func:`vibiso.engine.modes.effective_mass`)
and ``r_j`` the rigid unit translation of every body along ``j``.  Each response quantity then has a
modal peak ``R_k``: relative displacements ``phi_k q_k``, absolute
accelerations ``w_k^2 phi_k q_k``, isolator deflections ``G phi_k q_k`` and
forces ``-K G phi_k q_k`` (through :mod:`vibiso.engine.elements`: the force on
body_a, docs/develop.md's sign convention), and the displacement of named
points relative to the foundation.  The modal peaks are combined by
:func:`combine_modes`: SRSS, CQC or the NRL sum (or the absolute sum, the
upper bound).  Modes whose effective mass along ``j`` is below
:data:`NEGLIGIBLE` of the total are left out (they need not lie in the
spectrum's range).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...engine import elements
from ...engine.modes import Modes, solve_modes
from ...engine.plan import Plan, plan_for
from ...errors import AnalysisError, ModelError, did_you_mean
from ...model import coerce
from ...model.geometry import point_transfer
from ...model.labels import DOF_NAMES
from ...model.points import Point
from ...model.units import GRAVITY, angular
from .result import Exceedance

if TYPE_CHECKING:
    from ...model.system import System

__all__ = ["DesignSpectrum", "ResponseSpectrumCheck", "response_spectrum_check",
           "combine_modes", "cqc_correlation", "participation_factors", "COMBINATIONS",
           "SPECTRUM_KINDS", "SPECTRUM_DIRECTIONS", "NEGLIGIBLE"]

#: The modal combination rules of :func:`combine_modes`.
COMBINATIONS = ("nrl", "srss", "cqc", "abs")
#: What a design spectrum tabulates, and the power of w that turns it into a displacement.
SPECTRUM_KINDS = {"displacement": 0, "velocity": 1, "acceleration": 2}
#: The directions a design spectrum may be given for (the foundation's translations).
SPECTRUM_DIRECTIONS = DOF_NAMES[:3]
#: Effective mass fraction below which a mode is left out of a direction's sum.
NEGLIGIBLE = 1e-9


@dataclass(frozen=True, eq=False)
class DesignSpectrum:
    """A design shock spectrum for one direction: displacement, velocity or acceleration.

    Parameters
    ----------
    direction : {"x", "y", "z"}
        The global direction of the foundation's shock.
    frequencies_hz : (npoints,) array_like
        > 0 Hz, increasing, at least 2.
    values : (npoints,) array_like
        > 0: m (``"displacement"``), m/s (pseudo-velocity ``"velocity"``) or m/s^2
        (pseudo-acceleration ``"acceleration"``).
    kind : {"displacement", "velocity", "acceleration"}
    outside : {"error", "clamp"}
        A frequency outside the table: an error, or the nearest end value held.
    source : str
        Where it came from, for labels.
    """

    direction: str
    frequencies_hz: NDArray[np.float64]
    values: NDArray[np.float64]
    kind: str = "acceleration"
    outside: str = "error"
    source: str = ""

    def __post_init__(self) -> None:
        try:
            self._check()
        except ModelError as err:
            raise err.located(element=f"design spectrum {self.direction!r}") from None

    def _check(self) -> None:
        for key, value, allowed in (("direction", self.direction, SPECTRUM_DIRECTIONS),
                                    ("kind", self.kind, tuple(SPECTRUM_KINDS)),
                                    ("outside", self.outside, ("error", "clamp"))):
            if value not in allowed:
                raise ModelError(f"{value!r} is not one of {', '.join(allowed)}"
                                 f"{did_you_mean(str(value), allowed)}", key=key)
        freq = coerce.as_float_array(self.frequencies_hz, "frequencies_hz")
        values = coerce.as_float_array(self.values, "values")
        if freq.ndim != 1 or len(freq) < 2:
            raise ModelError(f"expected at least 2 frequencies, got shape {freq.shape}",
                             key="frequencies_hz")
        if values.shape != freq.shape:
            raise ModelError(f"{values.size} values for {freq.size} frequencies; give one "
                             "value per frequency", key="values")
        if not (freq[0] > 0 and np.all(np.diff(freq) > 0)):
            raise ModelError("frequencies must be > 0 Hz and increase strictly",
                             key="frequencies_hz")
        if not np.all(values > 0):
            raise ModelError(f"values must be > 0 (the table is interpolated in log-log), got "
                             f"{values.min():g}", key="values")
        object.__setattr__(self, "frequencies_hz", freq)
        object.__setattr__(self, "values", values)

    def displacement(self, frequencies_hz: ArrayLike) -> NDArray[np.float64]:
        """``(nfreq,)`` the spectral displacement ``D`` at ``frequencies_hz``, m.

        The table is interpolated linearly in log-log, then turned into a
        displacement by ``D = V / w = A / w^2``.
        """
        f = np.asarray(frequencies_hz, dtype=float)
        table = self.frequencies_hz
        low, high = f < table[0] * (1 - 1e-12), f > table[-1] * (1 + 1e-12)
        if self.outside == "error" and np.any(low | high):
            bad = f[low | high]
            raise AnalysisError(f"design spectrum {self.direction!r}{self._from()}: "
                                f"{', '.join(f'{x:.4g}' for x in bad[:5])} Hz outside its "
                                f"{table[0]:g} to {table[-1]:g} Hz; extend the table, or give "
                                'outside="clamp" to hold its end values')
        logf = np.clip(np.log(f), np.log(table[0]), np.log(table[-1]))
        value = np.exp(np.interp(logf, np.log(table), np.log(self.values)))
        return value / angular(f) ** SPECTRUM_KINDS[self.kind]

    def _from(self) -> str:
        return f" ({self.source})" if self.source else ""


def cqc_correlation(frequencies_hz: ArrayLike, damping_ratio: ArrayLike) -> NDArray[np.float64]:
    """``(nmodes, nmodes)`` Der Kiureghian's (1981) modal correlation coefficients.

    With ``r = w_j / w_i``::

        rho_ij = 8 sqrt(z_i z_j) (z_i + r z_j) r^1.5
                 / ((1 - r^2)^2 + 4 z_i z_j r (1 + r^2) + 4 (z_i^2 + z_j^2) r^2)

    which for equal damping is ``8 z^2 (1 + r) r^1.5 / ((1 - r^2)^2 + 4 z^2 r (1 + r)^2)``;
    ``rho_ii = 1``.

    Parameters
    ----------
    frequencies_hz : (nmodes,) array_like
        > 0 Hz.
    damping_ratio : float or (nmodes,) array_like
        Each mode's damping ratio, > 0.
    """
    f = np.asarray(frequencies_hz, dtype=float)
    z = np.broadcast_to(np.asarray(damping_ratio, dtype=float), f.shape)
    r = f[None, :] / f[:, None]
    zi, zj = z[:, None], z[None, :]
    numerator = 8 * np.sqrt(zi * zj) * (zi + r * zj) * r**1.5
    denominator = (1 - r**2) ** 2 + 4 * zi * zj * r * (1 + r**2) + 4 * (zi**2 + zj**2) * r**2
    return numerator / denominator


def _damping(damping_ratio: ArrayLike, nmodes: int) -> NDArray[np.float64]:
    """``(nmodes,)`` damping ratios, each > 0 and finite, from one value or one per mode."""
    try:
        z = np.asarray(damping_ratio, dtype=float)
    except (TypeError, ValueError):
        z = np.array(np.nan)
    if not (z.shape in ((), (nmodes,)) and np.all(z > 0) and np.all(np.isfinite(z))):
        raise AnalysisError(f"damping_ratio: expected one ratio > 0, or one per mode "
                            f"({nmodes}), got {damping_ratio!r}")
    return np.broadcast_to(z, (nmodes,)).copy()


def _check_combination(combination: str) -> None:
    if combination not in COMBINATIONS:
        hint = did_you_mean(str(combination), COMBINATIONS)
        raise AnalysisError(f"combination {combination!r}{hint} is not one of "
                            f"{', '.join(COMBINATIONS)}")


def combine_modes(modal: ArrayLike, frequencies_hz: ArrayLike | None = None, *,
                  combination: str = "nrl", damping_ratio: ArrayLike = 0.05
                  ) -> NDArray[np.float64]:
    """Combine modal peak responses into one peak per response quantity.

    Parameters
    ----------
    modal : (nmodes, ...) array_like
        Each mode's signed peak of each quantity.
    frequencies_hz : (nmodes,) array_like, optional
        The modes' frequencies; needed by ``"cqc"``.
    combination : {"nrl", "srss", "cqc", "abs"}
        ``"srss"``: ``sqrt(sum R_k^2)``, for well-separated modes;
        ``"cqc"``: ``sqrt(sum_i sum_j rho_ij R_i R_j)`` with
        :func:`cqc_correlation`, for closely spaced modes; ``"nrl"``: the
        NRL sum ``|R_m| + sqrt(sum_{k != m} R_k^2)``, ``m`` the mode of the
        largest ``|R_k|`` for that quantity (NAVSEA's DDAM practice for
        shipboard equipment); ``"abs"``: ``sum |R_k|``, the upper bound.
    damping_ratio : float or (nmodes,) array_like
        The modes' damping ratios, for ``"cqc"``.

    Returns
    -------
    (...) ndarray
        The combined peaks, >= 0.
    """
    values = np.asarray(modal, dtype=float)
    _check_combination(combination)
    if values.ndim == 0 or values.shape[0] == 0:
        raise AnalysisError("combine_modes: expected at least one mode's peaks")
    if combination == "abs":
        return np.abs(values).sum(axis=0)
    if combination == "srss":
        return np.sqrt((values**2).sum(axis=0))
    if combination == "nrl":
        largest = np.abs(values).max(axis=0)
        rest = np.clip((values**2).sum(axis=0) - largest**2, 0.0, None)
        return largest + np.sqrt(rest)
    if frequencies_hz is None:
        raise AnalysisError("the CQC combination needs the modes' frequencies_hz")
    f = np.asarray(frequencies_hz, dtype=float)
    if f.shape != values.shape[:1] or not np.all(f > 0):
        raise AnalysisError(f"frequencies_hz: expected {values.shape[0]} frequencies > 0 Hz, "
                            f"one per mode, got {f.shape}")
    rho = cqc_correlation(f, _damping(damping_ratio, len(f)))
    flat = values.reshape(len(f), -1)
    total = np.einsum("ik,ij,jk->k", flat, rho, flat)
    return np.sqrt(np.clip(total, 0.0, None)).reshape(values.shape[1:])


@dataclass(frozen=True, eq=False)
class ResponseSpectrumCheck:
    """The peak shock response of a model to design spectra, one direction at a time.

    Every peak is a combination of modal peaks (:func:`combine_modes`), >= 0,
    per component; the directions are not combined with one another.

    Attributes
    ----------
    directions : tuple of str
        The direction of each spectrum, the first axis of every array.
    frequencies_hz : (nmodes,) ndarray
        The modes' natural frequencies.
    participation : (ndirections, nmodes) ndarray
        ``Gamma_k``, kg^0.5; its square is the effective modal mass.
    mass_fractions : (ndirections, nmodes) ndarray
        Effective mass over the total mass.
    spectral_displacement : (ndirections, nmodes) ndarray
        ``D(f_k)``, m; 0 for a mode left out (:data:`NEGLIGIBLE`).
    body_names : tuple of str
    body_motion : (ndirections, nbodies, 6) ndarray
        Displacement relative to the foundation, m and rad.
    body_accelerations : (ndirections, nbodies, 6) ndarray
        Absolute acceleration, m/s^2 and rad/s^2.
    isolators : tuple of str
    deflections : (ndirections, nisolators, 6) ndarray
        Local p, q, r, rp, rq, rr; m and rad.
    forces : (ndirections, nisolators, 6) ndarray
        Local, N and N m (the magnitude of the force on body_a).
    points : tuple of str
    sway : (ndirections, npoints, 3) ndarray
        Each named point's displacement relative to the foundation, global x, y, z, m.
    exceeded : tuple of tuple of Exceedance
        Per direction, every ``max_shock_deflection`` and ``sway_space`` exceeded
        (:meth:`exceedances`).
    combination : str
    damping_ratio : (nmodes,) ndarray
    method : str
        ``"response spectrum, <combination>"``.
    modes_method : str
        The eigen-solver of the modes (``Modes.method``).
    """

    directions: tuple[str, ...]
    frequencies_hz: NDArray[np.float64]
    participation: NDArray[np.float64]
    mass_fractions: NDArray[np.float64]
    spectral_displacement: NDArray[np.float64]
    body_names: tuple[str, ...]
    body_motion: NDArray[np.float64]
    body_accelerations: NDArray[np.float64]
    isolators: tuple[str, ...]
    deflections: NDArray[np.float64]
    forces: NDArray[np.float64]
    points: tuple[str, ...]
    sway: NDArray[np.float64]
    exceeded: tuple[tuple[Exceedance, ...], ...]
    combination: str
    damping_ratio: NDArray[np.float64]
    method: str
    modes_method: str

    @property
    def body_accelerations_g(self) -> NDArray[np.float64]:
        """``(ndirections, nbodies, 6)`` :attr:`body_accelerations` in g
        (:data:`~vibiso.model.units.GRAVITY`; rotations in rad/s^2 / g)."""
        return self.body_accelerations / GRAVITY

    @property
    def mass_captured(self) -> NDArray[np.float64]:
        """``(ndirections,)`` the share of the total mass in the modes, per direction
        (DDAM asks for enough modes to reach a stated share, e.g. 80 %)."""
        return self.mass_fractions.sum(axis=1)

    def exceedances(self, direction: str) -> tuple[Exceedance, ...]:
        """The clearances exceeded under the shock along ``direction``.

        An isolator's ``max_shock_deflection`` is checked against its combined
        deflection along p, q, r, a point's ``sway_space`` against its combined
        displacement along x, y, z: three values per axis, one value against
        the magnitude, ``sqrt`` of the sum of the squared component peaks (which
        need not occur together).  ``time_s`` is nan: a response-spectrum peak
        has no time.
        """
        return self.exceeded[self.direction(direction)]

    @property
    def flags(self) -> tuple[str, ...]:
        """Every clearance exceeded, one line each, naming the direction of the shock."""
        return tuple(f"{e.kind} {e.name} {e.component} {e.peak:.4g} m > {e.limit:.4g} m "
                     f"(shock along {direction})"
                     for direction, found in zip(self.directions, self.exceeded)
                     for e in found)

    def direction(self, name: str) -> int:
        """The index of direction ``name`` in the arrays."""
        if name not in self.directions:
            raise AnalysisError(f"no design spectrum for direction {name!r}"
                                f"{did_you_mean(str(name), self.directions)}; the directions "
                                f"are {', '.join(self.directions)}")
        return self.directions.index(name)


def participation_factors(system: System, modes: Modes, direction: int
                          ) -> NDArray[np.float64]:
    """``(nmodes,)`` the signed participation ``Gamma_k = phi_k^T M r`` of a translation.

    ``r`` moves every body by a unit translation along global ``direction``
    (0, 1, 2 for x, y, z); ``Gamma_k^2`` is the effective modal mass of
    :func:`vibiso.engine.modes.effective_mass`, whose squares lose the sign a
    modal combination needs.  ``M r`` is made body by body (the mass matrix is
    block-diagonal), so a large model's dense matrices are not assembled.
    """
    pull = np.concatenate([body.mass_matrix[:, direction] for body in system.bodies])
    return modes.shapes.T @ pull


def _spectra(spectra: DesignSpectrum | Sequence[DesignSpectrum]) -> tuple[DesignSpectrum, ...]:
    out = (spectra,) if isinstance(spectra, DesignSpectrum) else tuple(spectra)
    if not out or not all(isinstance(s, DesignSpectrum) for s in out):
        raise AnalysisError("spectra: expected a DesignSpectrum or a non-empty sequence of them")
    directions = [s.direction for s in out]
    twice = sorted({d for d in directions if directions.count(d) > 1})
    if twice:
        raise AnalysisError(f"spectra: direction {', '.join(twice)} given twice; one design "
                            "spectrum per direction")
    return out


def _points(system: System, points: Sequence[Point] | None) -> tuple[Point, ...]:
    """The points to report: those given (checked against the bodies), else the model's."""
    if points is None:
        return system.points
    points = tuple(points)
    names = [b.name for b in system.bodies]
    for point in points:
        if not isinstance(point, Point):
            raise AnalysisError(f"points: expected Point values (vibiso.Point), got "
                                f"{type(point).__name__}")
        if point.body not in system.body_index:
            raise AnalysisError(f"point {point.name!r}: unknown body {point.body!r}"
                                f"{did_you_mean(point.body, names)}; the bodies are "
                                f"{', '.join(names)}")
    return points


def _exceeded(kind: str, name: str, peaks: NDArray[np.float64],
              limit: float | NDArray[np.float64] | None,
              axes: tuple[str, ...]) -> list[Exceedance]:
    """A (3,) translation's combined peaks beyond its clearance (one value: the magnitude)."""
    if limit is None:
        return []
    if np.ndim(limit) == 0:
        total = float(np.sqrt((peaks**2).sum()))
        return [Exceedance(kind, name, "|" + "".join(axes) + "|", total, float(limit),
                           math.nan)] if total > limit else []
    return [Exceedance(kind, name, axis, float(peak), float(lim), math.nan)
            for axis, peak, lim in zip(axes, peaks, np.asarray(limit)) if peak > lim]


def response_spectrum_check(system: System, spectra: DesignSpectrum | Sequence[DesignSpectrum],
                            points: Sequence[Point] | None = None, *,
                            combination: str = "nrl", damping_ratio: ArrayLike = 0.05,
                            modes: Modes | None = None,
                            plan: Plan | None = None) -> ResponseSpectrumCheck:
    """Peak isolator deflections and forces, body accelerations and sway from design spectra.

    Parameters
    ----------
    system : System
        Every body supported (no rigid-body mode may take part).
    spectra : DesignSpectrum or sequence of DesignSpectrum
        One per direction; each direction is analysed alone.
    points : sequence of Point, optional
        The named points whose displacement relative to the foundation is
        reported, and checked against their ``sway_space``; default the model's
        (``system.points``, the model file's ``[[points]]``).
    combination : {"nrl", "srss", "cqc", "abs"}
        The modal combination (:func:`combine_modes`); default the NRL sum.
    damping_ratio : float or (nmodes,) array_like
        The modes' damping ratios for CQC; default 0.05 (Q = 10).
    modes : Modes, optional
        The system's modes, if already solved (say the lowest ``n`` of a large
        model); default :func:`~vibiso.engine.modes.solve_modes` (all of them up
        to :data:`~vibiso.engine.modes.DENSE_LIMIT` DOFs).  What share of the mass
        they capture is :attr:`ResponseSpectrumCheck.mass_captured`.

    Returns
    -------
    ResponseSpectrumCheck
        Each isolator's deflection is checked against its ``max_shock_deflection``.
    """
    plan = plan_for(system, plan)
    spectra = _spectra(spectra)
    _check_combination(combination)
    modes = solve_modes(system, plan=plan) if modes is None else modes
    if modes.dof_labels != system.dof_labels:
        raise AnalysisError("modes: these are the modes of another model (their DOF labels "
                            "differ from the system's)")
    f = modes.frequencies_hz
    zeta = _damping(damping_ratio, len(f))
    chosen = _points(system, points)
    names = tuple(point.name for point in chosen)
    point_maps = []  # (body index, (3, 6) translation of the point per body motion)
    for point in chosen:
        n = system.body_index[point.body]
        point_maps.append((n, point_transfer(point.position - system.bodies[n].cog)[:3]))
    isolators = system.isolators
    iso_names = tuple(iso.name for iso in isolators)
    deflection_map = elements.deflection_map(system, isolators)
    nb, ni, nd = len(system.bodies), len(isolators), len(spectra)
    out = {key: np.zeros((nd, *shape)) for key, shape in (
        ("motion", (nb, 6)), ("acc", (nb, 6)), ("defl", (ni, 6)), ("force", (ni, 6)),
        ("sway", (len(names), 3)))}
    participation = np.zeros((nd, len(f)))
    fractions = np.zeros((nd, len(f)))
    spectral = np.zeros((nd, len(f)))
    exceedances: list[tuple[Exceedance, ...]] = []
    for d, spectrum in enumerate(spectra):
        j = DOF_NAMES.index(spectrum.direction)
        gamma = participation_factors(system, modes, j)
        participation[d] = gamma
        fractions[d] = gamma**2 / system.total_mass
        used = fractions[d] > NEGLIGIBLE
        rigid = used & (f <= 0)
        if np.any(rigid):
            raise AnalysisError(f"a rigid-body (zero-frequency) mode takes part in a shock along "
                                f"{spectrum.direction}: some body is not supported; a response "
                                "spectrum needs every body on isolators")
        spectral[d, used] = spectrum.displacement(f[used])
        q = gamma * spectral[d]  # modal peak of each mode, (nmodes,)
        motion = modes.shapes * q  # (ndof, nmodes), relative to the foundation
        omega2 = angular(f) ** 2
        keep = np.flatnonzero(used)

        def combine(modal, keep=keep):
            return combine_modes(modal[keep], f[keep], combination=combination,
                                 damping_ratio=zeta[keep])

        out["motion"][d] = combine(motion.T.reshape(-1, nb, 6))
        out["acc"][d] = combine((motion * omega2).T.reshape(-1, nb, 6))
        defl = np.asarray(deflection_map @ motion).T.reshape(-1, ni, 6)  # (nmodes, ni, 6)
        on_a = elements.isolator_forces(isolators, np.zeros(1),
                                        defl.transpose(1, 2, 0)[None].astype(complex))
        out["defl"][d] = combine(defl)
        out["force"][d] = combine(on_a[0].real.transpose(2, 0, 1))
        for p, (n, transfer) in enumerate(point_maps):
            out["sway"][d, p] = combine((transfer @ motion[6 * n:6 * n + 6]).T)
        found = []
        for n, iso in enumerate(isolators):
            found += _exceeded("isolator", iso.name, out["defl"][d, n, :3],
                               iso.max_shock_deflection, ("p", "q", "r"))
        for p, point in enumerate(chosen):
            found += _exceeded("point", point.name, out["sway"][d, p], point.sway_space,
                               ("x", "y", "z"))
        exceedances.append(tuple(found))
    return ResponseSpectrumCheck(
        directions=tuple(s.direction for s in spectra), frequencies_hz=f,
        participation=participation, mass_fractions=fractions,
        spectral_displacement=spectral, body_names=tuple(b.name for b in system.bodies),
        body_motion=out["motion"], body_accelerations=out["acc"], isolators=iso_names,
        deflections=out["defl"], forces=out["force"], points=names, sway=out["sway"],
        exceeded=tuple(exceedances), combination=combination, damping_ratio=zeta,
        method=f"response spectrum, {combination}", modes_method=modes.method)
