"""Where a :class:`~vibiso.analysis.foundation.coupling.Foundation` comes from: files and analytic models.

* :func:`read_foundation_csv`: a CSV file in long format, one matrix entry at
  one frequency per row.
* :func:`read_foundation_uff`: measured FRFs in a UFF/UNV type-58 file, read
  with ``pyuff`` (the ``uff`` extra).
* :class:`Springs`: uncoupled springs with a loss factor at each point.
* :class:`InfinitePlate`: an infinite thin plate's point mobility
  ``Y = 1 / (8 sqrt(B m''))``, optionally with the transfer mobilities
  between the points.
"""

from __future__ import annotations

import csv
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.special
from numpy.typing import ArrayLike, NDArray

from ...model import coerce
from ...errors import AnalysisError, ModelError, did_you_mean
from .coupling import POINT_DOFS, Foundation
from ...model.labels import DOF_NAMES

__all__ = ["Springs", "InfinitePlate", "plate_point_mobility", "read_foundation_csv",
           "read_foundation_uff", "FRF_KINDS"]

#: Power of ``i w`` that a receptance is multiplied by to give each kind.
FRF_KINDS = {"receptance": 0, "mobility": 1, "accelerance": 2}
#: UFF specific data types of a type-58 ordinate (numerator) and the FRF they make.
_UFF_NUMERATOR = {8: "receptance", 11: "mobility", 12: "accelerance"}
_UFF_FORCE, _UFF_UNKNOWN, _UFF_FREQUENCY = 13, 0, 18


@dataclass(frozen=True, eq=False)
class Springs:
    """Uncoupled springs to a rigid ground under each point.

    Parameters
    ----------
    stiffness : (3,) or (6,) or (npoints, 3) or (npoints, 6) array_like
        Along x, y, z (N/m) and about them (N m/rad), global axes; one row
        for every point or one per point; > 0.
    loss_factor : float
        Each spring is ``k (1 + i eta sign(w))``.
    npoints : int
    """

    stiffness: NDArray[np.float64]
    loss_factor: float
    npoints: int

    def __post_init__(self) -> None:
        k = coerce.as_float_array(self.stiffness, "stiffness")
        if k.ndim == 1:
            k = np.tile(k, (self.npoints, 1))
        if k.shape not in ((self.npoints, 3), (self.npoints, 6)):
            raise ModelError(f"expected 3 or 6 values, or {self.npoints} rows of them (one per "
                             f"point), got shape {np.shape(self.stiffness)}", key="stiffness")
        if np.any(k <= 0):
            raise ModelError("spring stiffnesses must be > 0", key="stiffness")
        object.__setattr__(self, "stiffness", k)
        object.__setattr__(self, "loss_factor",
                           coerce.as_scalar(self.loss_factor, "loss_factor", minimum=0.0))

    @property
    def dofs(self) -> int:
        return self.stiffness.shape[1]

    def receptance(self, omega: NDArray[np.float64]) -> NDArray[np.complex128]:
        """``(nfreq, n, n)`` diagonal: ``1 / (k (1 + i eta sign(w)))``."""
        w = np.asarray(omega, dtype=float)
        k = self.stiffness.ravel() * (1 + 1j * self.loss_factor * np.sign(w))[:, None]
        out = np.zeros((len(w), k.shape[1], k.shape[1]), dtype=complex)
        idx = np.arange(k.shape[1])
        out[:, idx, idx] = 1 / k
        return out


def plate_point_mobility(thickness: float, youngs_modulus: float, density: float,
                         poisson_ratio: float = 0.3) -> float:
    """The point mobility of an infinite thin plate, m/(N s): ``1 / (8 sqrt(B m''))``.

    ``B = E h^3 / (12 (1 - nu^2))`` is the bending stiffness and ``m'' = rho h``
    the mass per area; the mobility is real (a resistance) and independent of
    frequency (Cremer, Heckl and Petersson, *Structure-borne sound*).
    """
    h = coerce.as_scalar(thickness, "thickness", minimum=0.0, strict=True)
    e = coerce.as_scalar(youngs_modulus, "youngs_modulus", minimum=0.0, strict=True)
    rho = coerce.as_scalar(density, "density", minimum=0.0, strict=True)
    nu = coerce.as_scalar(poisson_ratio, "poisson_ratio")
    if not -1 < nu < 0.5:
        raise ModelError(f"must be between -1 and 0.5, got {nu:g}", key="poisson_ratio")
    bending = e * h**3 / (12 * (1 - nu**2))
    return 1 / (8 * np.sqrt(bending * rho * h))


@dataclass(frozen=True, eq=False)
class InfinitePlate:
    """An infinite thin plate, loaded normal to its plane at the points.

    The normal receptance at a point is ``Y / (i w)`` with ``Y`` from
    :func:`plate_point_mobility`; the plate is taken as rigid in its own
    plane (its in-plane receptance is negligible next to the bending one).
    Without ``positions`` the points are uncoupled, an approximation good
    when they are many bending wavelengths apart; with them the transfer
    receptance from the Green's function of the infinite plate is added::

        R(r) = Y / (i w) [H0^(2)(k r) - (2i/pi) K0(k r)],  k^4 = w^2 m'' / B

    (``e^{+i w t}``, outgoing waves), which is ``Y / (i w)`` at ``r = 0``.

    Parameters
    ----------
    thickness, youngs_modulus, density, poisson_ratio : float
        m, Pa, kg/m^3.
    normal : (3,) array_like
        The plate's normal in global axes.
    positions : (npoints, 3) array_like, optional
        The points, for the transfer terms (distances in the plate's plane).
    npoints : int
    """

    thickness: float
    youngs_modulus: float
    density: float
    poisson_ratio: float
    normal: NDArray[np.float64]
    positions: NDArray[np.float64] | None
    npoints: int

    def __post_init__(self) -> None:
        normal = coerce.as_vector(self.normal, "normal")
        if np.linalg.norm(normal) == 0:
            raise ModelError("must not be the zero vector", key="normal")
        object.__setattr__(self, "normal", normal / np.linalg.norm(normal))
        if self.positions is not None:
            object.__setattr__(self, "positions",
                               coerce.as_float_array(self.positions, "positions"))
        self.mobility  # validates the material

    @property
    def mobility(self) -> float:
        """The point mobility, m/(N s)."""
        return plate_point_mobility(self.thickness, self.youngs_modulus, self.density,
                                    self.poisson_ratio)

    def receptance(self, omega: NDArray[np.float64]) -> NDArray[np.complex128]:
        """``(nfreq, 3 npoints, 3 npoints)``: ``n n^T R(r_ij)`` per pair of points."""
        w = np.asarray(omega, dtype=float)
        if np.any(w <= 0):
            raise AnalysisError("an infinite plate has no static stiffness: its receptance at "
                                "0 Hz is infinite; use frequencies > 0 Hz")
        point = self.mobility / (1j * w)
        n = self.npoints
        if self.positions is None:
            transfer = point[:, None, None] * np.eye(n)
        else:
            rel = self.positions[:, None, :] - self.positions[None, :, :]
            rel -= (rel @ self.normal)[..., None] * self.normal
            r = np.linalg.norm(rel, axis=2)
            bending = self.youngs_modulus * self.thickness**3 / (12 * (1 - self.poisson_ratio**2))
            k = np.sqrt(w * np.sqrt(self.density * self.thickness / bending))
            kr = np.maximum(k[:, None, None] * r[None], 1e-300)
            green = scipy.special.hankel2(0, kr) - 2j / np.pi * scipy.special.k0(kr)
            transfer = point[:, None, None] * np.where(r[None] == 0, 1.0, green)
        return np.kron(transfer, np.outer(self.normal, self.normal))


def _to_receptance(values: NDArray[np.complex128], freq: NDArray[np.float64], kind: str,
                   source: str) -> NDArray[np.complex128]:
    if kind not in FRF_KINDS:
        raise ModelError(f'unknown kind "{kind}"{did_you_mean(kind, FRF_KINDS)}; use one of '
                         f"{', '.join(FRF_KINDS)}", key="kind")
    power = FRF_KINDS[kind]
    if power and np.any(freq <= 0):
        raise ModelError(f"a {kind} at 0 Hz says nothing about the receptance; "
                         "give frequencies > 0 Hz", file=source)
    return values / ((2j * np.pi * freq) ** power)[:, None, None]


def _assemble(entries: dict[tuple[tuple[str, int], tuple[str, int]],
                            tuple[NDArray[np.float64], NDArray[np.complex128]]],
              kind: str, source: str, positions: Mapping[str, ArrayLike] | None,
              dofs: int | None) -> Foundation:
    """A Foundation from matrix entries ``((point, dof), (point, dof)) -> (freq, values)``."""
    if not entries:
        raise ModelError("no FRF entries", file=source)
    points: list[str] = []
    for row, col in entries:
        for point, _ in (row, col):
            if point not in points:
                points.append(point)
    used = max(dof for pair in entries for _, dof in pair)
    dofs = dofs if dofs is not None else (6 if used >= 3 else 3)
    if used >= dofs:
        raise ModelError(f"a rotation ({DOF_NAMES[used]}) is given but the foundation "
                         f"has {dofs} DOFs per point", file=source)
    first_key, (freq, _) = next(iter(entries.items()))
    for key, (f, _) in entries.items():
        if f.shape != freq.shape or not np.allclose(f, freq, rtol=1e-9, atol=0):
            label = "/".join(f"{p}.{DOF_NAMES[d]}" for p, d in key)
            first = "/".join(f"{p}.{DOF_NAMES[d]}" for p, d in first_key)
            raise ModelError(f"the entry {label} has {f.size} frequencies "
                             f"({f.min():g} to {f.max():g} Hz), not those of {first} "
                             f"({freq.size}, {freq.min():g} to {freq.max():g} Hz): every entry "
                             "needs the same frequencies", file=source)
    if np.any(np.diff(freq) <= 0):
        raise ModelError("the frequencies must increase strictly", file=source)
    size = dofs * len(points)
    matrix = np.zeros((len(freq), size, size), dtype=complex)
    for (row, col), (_, values) in entries.items():
        matrix[:, dofs * points.index(row[0]) + row[1],
               dofs * points.index(col[0]) + col[1]] = values
    missing = [f"{p}.{d}" for p in points for j, d in enumerate(POINT_DOFS[dofs])
               if ((p, j), (p, j)) not in entries]
    if missing:
        raise ModelError(f"no diagonal (driving-point) entry for {', '.join(missing)}; "
                         "give 0 for a direction in which the foundation is rigid", file=source)
    pos = None
    if positions is not None:
        absent = [p for p in points if p not in positions]
        if absent:
            raise ModelError(f"no position for the points {', '.join(absent)}",
                             key="positions")
        pos = np.array([coerce.as_vector(positions[p], f"positions.{p}") for p in points])
    return Foundation(points=tuple(points), dofs=dofs, frequencies_hz=freq,
                      receptance=_to_receptance(matrix, freq, kind, source), positions=pos,
                      source=source)


_CSV_COLUMNS = ("frequency_hz", "row", "col", "re", "im")


def _csv_dof(label: str, path: Path, line: int) -> tuple[str, int]:
    point, _, dof = label.strip().rpartition(".")
    if not point or dof not in DOF_NAMES:
        raise ModelError(f'line {line}: "{label}" is not <point>.<dof> with a dof of '
                         f"{', '.join(DOF_NAMES)}", file=str(path))
    return point, DOF_NAMES.index(dof)


def read_foundation_csv(path: str | Path, kind: str = "receptance",
                        positions: Mapping[str, ArrayLike] | None = None,
                        dofs: int | None = None) -> Foundation:
    """Read a foundation's FRF matrix from a CSV file in long format.

    A header row ``frequency_hz,row,col,re,im`` (any order), then one row
    per matrix entry and frequency: ``row`` and ``col`` are
    ``<point>.<dof>`` (``I1.z``, ``P3.rx``), ``re`` and ``im`` the complex
    value.  Every entry must be given at the same frequencies, in increasing
    order down the file; entries not listed are zero (no reciprocity is
    assumed), and every point needs its driving-point entries in all its
    directions (0 for a rigid one).

    Parameters
    ----------
    path : path
    kind : {"receptance", "mobility", "accelerance"}
        What the values are; they are turned into receptances.
    positions : mapping of str to (3,), optional
        Where the points are; without, the points are grounded isolators' names.
    dofs : {3, 6}, optional
        DOFs per point; default 6 if any rotation appears, else 3.
    """
    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8") as handle:
            rows = [row for row in csv.reader(handle) if row and any(c.strip() for c in row)]
    except OSError as err:
        raise ModelError(f"cannot read the file: {err.strerror}",
                         file=str(path)) from None
    if len(rows) < 2:
        raise ModelError("expected a header row and rows of numbers", file=str(path))
    header = [cell.strip() for cell in rows[0]]
    if sorted(header) != sorted(_CSV_COLUMNS):
        wrong = [h for h in header if h not in _CSV_COLUMNS]
        hint = f' ("{wrong[0]}"{did_you_mean(wrong[0], _CSV_COLUMNS)})' if wrong else ""
        raise ModelError(f"the columns must be {', '.join(_CSV_COLUMNS)}{hint}",
                         file=str(path))
    col = {name: header.index(name) for name in _CSV_COLUMNS}
    raw: dict[tuple, tuple[list[float], list[complex]]] = {}
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise ModelError(f"line {line}: expected {len(header)} values", file=str(path))
        try:
            f = float(row[col["frequency_hz"]])
            value = complex(float(row[col["re"]]), float(row[col["im"]]))
        except ValueError as err:
            raise ModelError(f"line {line}: {err}", file=str(path)) from None
        key = (_csv_dof(row[col["row"]], path, line), _csv_dof(row[col["col"]], path, line))
        freqs, values = raw.setdefault(key, ([], []))
        if freqs and f <= freqs[-1]:
            raise ModelError(f"line {line}: {f:g} Hz after {freqs[-1]:g} Hz for the "
                             "same entry: the frequencies must increase", file=str(path))
        freqs.append(f)
        values.append(value)
    entries = {key: (np.array(f), np.array(v)) for key, (f, v) in raw.items()}
    return _assemble(entries, kind, str(path), positions, dofs)


def read_foundation_uff(path: str | Path, nodes: Mapping[int, str], kind: str | None = None,
                        positions: Mapping[str, ArrayLike] | None = None,
                        dofs: int | None = None) -> Foundation:
    """Read a foundation's FRF matrix from the type-58 sets of a UFF/UNV file.

    Each set is one entry: response node and direction the row, reference
    node and direction the column (directions 1-3 are +x, +y, +z and 4-6
    +rx, +ry, +rz in the global axes; a negative direction flips the sign).
    Sets at nodes not in ``nodes`` are skipped.

    Parameters
    ----------
    path : path
    nodes : mapping of int to str
        Node number to point label (a grounded isolator's name, or a key of
        ``positions``).
    kind : {"receptance", "mobility", "accelerance"}, optional
        Default from each set's ordinate type (displacement, velocity or
        acceleration over force); needed when the file does not say.
    positions, dofs
        As for :func:`read_foundation_csv`.
    """
    try:
        import pyuff
    except ImportError:
        raise ModelError("reading UFF files needs pyuff: pip install vibiso[uff]",
                         file=str(path)) from None
    path = Path(path)
    if not path.is_file():
        raise ModelError("cannot read the file: no such file", file=str(path))
    try:
        sets = pyuff.UFF(str(path)).read_sets()
    except Exception as err:  # pyuff raises bare Exceptions for bad files
        raise ModelError(f"not a readable UFF file ({err})", file=str(path)) from None
    sets = [sets] if isinstance(sets, dict) else list(sets)
    entries = {}
    kinds = set()
    for n, dset in enumerate(s for s in sets if s.get("type") == 58):
        if dset["rsp_node"] not in nodes or dset["ref_node"] not in nodes:
            continue
        where = f"set {n} (node {dset['rsp_node']} / {dset['ref_node']})"
        if dset.get("abscissa_spec_data_type", _UFF_FREQUENCY) not in (_UFF_FREQUENCY,
                                                                        _UFF_UNKNOWN):
            raise ModelError(f"{where}: the abscissa is not frequency", file=str(path))
        numerator = dset.get("ordinate_spec_data_type", _UFF_UNKNOWN)
        denominator = dset.get("orddenom_spec_data_type", _UFF_UNKNOWN)
        if denominator not in (_UFF_FORCE, _UFF_UNKNOWN):
            raise ModelError(f"{where}: the FRF is not over an excitation force", file=str(path))
        set_kind = _UFF_NUMERATOR.get(numerator, kind)
        if set_kind is None:
            raise ModelError(f"{where}: the file does not say whether it holds receptance, "
                             "mobility or accelerance; give kind", file=str(path))
        kinds.add(kind or set_kind)
        signs = []
        key = []
        for node, direction in ((dset["rsp_node"], dset["rsp_dir"]),
                                (dset["ref_node"], dset["ref_dir"])):
            if abs(direction) not in range(1, 7):
                raise ModelError(f"{where}: direction {direction} is not one of +-1 to +-6",
                                 file=str(path))
            signs.append(np.sign(direction))
            key.append((nodes[node], abs(direction) - 1))
        freq = np.asarray(dset["x"], dtype=float)
        entries[tuple(key)] = (freq, signs[0] * signs[1] * np.asarray(dset["data"], dtype=complex))
    if len(kinds) > 1:
        raise ModelError(f"the sets mix {', '.join(sorted(kinds))}", file=str(path))
    if not entries:
        raise ModelError(f"no type-58 set between the nodes "
                         f"{', '.join(map(str, nodes))}", file=str(path))
    return _assemble(entries, kinds.pop(), str(path), positions, dofs)
