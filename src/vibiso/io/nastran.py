"""Nastran bulk-data export: a deck that runs unchanged as SOL 103 or SOL 111.

The deck is written in large-field fixed format (16-character fields), so
every real keeps 10 to 11 significant digits.  Its cards, their fields and the
sign convention of the products of inertia are described in
``docs/nastran.md``.  In short, for a :class:`~vibiso.model.system.System`:

- a GRID and a CONM2 (mass and full inertia tensor) at each body's CoG;
- for each isolator, a GRID on each side where it acts
  (:attr:`~vibiso.model.system.Isolator.force_points`), joined to its body's
  CoG by one RBE2 (123456) per body, or fixed by SPC1 123456 on the ground
  side;
- a zero-length CBUSH between the two, whose CID is a CORD2R with the
  isolator's axes p, q, r as its x, y, z, and a PBUSH with the diagonal local
  stiffness (K), viscous damping (B) and loss factor (GE);
- where the paper's formulation joins two bodies at different points, an MPC
  gives the CBUSH's second GRID the motion of ``body_b`` at ``point_b``
  (the rigid-arm form of a CBUSH between non-coincident grids would measure
  the deflection at one point instead);
- EIGRL for the modes and, for SOL 111, FREQ, DAREA, RLOAD1 and TABLED1
  (one subcase per unit load), with PBUSHT and TABLED1 for the isolators'
  frequency tables.

Numbering, with ``N`` the smallest power of ten above the number of bodies
and of isolators (at least 10): body ``k`` (1-based) has GRID and CONM2
``k`` and RBE2 ``2N + k``; isolator ``j`` has CBUSH ``N + j``, PBUSH and
CORD2R ``j``, GRIDs ``N + j`` (body_a side), ``2N + j`` (body_b side or
ground) and ``3N + j`` (the MPC image of ``point_b``, when needed), and
TABLED1 ``(2 + a) N + j`` for axis ``a`` = 1..6 (stiffness) and ``9N + j``
(loss factor).

>>> import vibiso
>>> from vibiso.io.nastran import write_bdf
>>> system = vibiso.load("examples/paper_single_stage.toml")   # doctest: +SKIP
>>> write_bdf(system, "single_stage.bdf")                      # doctest: +SKIP
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Iterable, Sequence
from itertools import count
from os import PathLike
from typing import IO

import numpy as np
from numpy.typing import ArrayLike

from ..engine.modes import solve_modes
from ..errors import AnalysisError, ModelError
from ..model.labels import split_label

__all__ = ["LOAD_COMPONENTS", "OFF_DIAGONAL_TOLERANCE", "SOLS", "to_bdf", "write_bdf"]

#: The solution sequences the deck can be written for.
SOLS = (103, 111)
#: Off-diagonal terms of a local 6x6 stiffness or damping up to this fraction
#: of its largest diagonal term are round-off and are dropped; larger ones
#: are refused, since PBUSH holds only the six diagonal values.
OFF_DIAGONAL_TOLERANCE = 1e-12
#: A load label's suffix and the Nastran component it is applied in.
LOAD_COMPONENTS = {"Fx": 1, "Fy": 2, "Fz": 3, "Mx": 4, "My": 5, "Mz": 6}

_GROUND = "ground"
_FIELD = 16
_MAX_ID = 99_999_999


# --------------------------------------------------------------------------- fields

def _real(value: float | np.floating) -> str:
    """A real in at most 16 characters, with a decimal point, as precise as fits."""
    x = float(value)
    if not math.isfinite(x):
        raise ModelError(f"cannot write the non-finite value {x!r} to a Nastran deck")
    if x == 0.0:
        return "0.0"
    text = repr(x).upper()
    if len(text) <= _FIELD and "." in text:
        return text
    for digits in range(_FIELD - 5, 0, -1):
        text = f"{x:.{digits}E}"
        if len(text) <= _FIELD:
            return text
    raise ModelError(f"cannot write {x!r} in a 16-character field")  # pragma: no cover


def _field(value: object) -> str:
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        raise TypeError("a Nastran field is an integer, a real or a word")  # pragma: no cover
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return _real(value)
    text = str(value)
    if len(text) > _FIELD or " " in text:  # pragma: no cover - the writer's own words
        raise ValueError(f"bad Nastran field {text!r}")
    return text


class _Deck:
    """Collects comment lines and cards; writes them in large-field format."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        self._tags = count(1)

    def comment(self, text: str = "") -> None:
        text = text.encode("ascii", "replace").decode("ascii")
        for line in text.splitlines() or [""]:
            indent = " " * (len(line) - len(line.lstrip()))
            for piece in textwrap.wrap(line, 77, subsequent_indent=indent + "  ") or [""]:
                self.lines.append(("$ " + piece).rstrip())

    def card(self, name: str, *fields: object) -> None:
        """One card: ``fields`` are fields 2, 3, ... of its logical lines,
        eight to a line (pad with None to start a continuation)."""
        values = [_field(v) for v in fields]
        values += [""] * (-len(values) % 8)
        halves = [values[n:n + 4] for n in range(0, len(values), 4)]
        while len(halves) > 1 and not any(halves[-1]):
            halves.pop()
        tag = f"{name}*"
        for n, half in enumerate(halves):
            last = n == len(halves) - 1
            nxt = "" if last else f"*{self._tag()}"
            line = f"{tag:<8}" + "".join(f"{v:<16}" for v in half)
            self.lines.append((line + nxt).rstrip() if last else line + nxt)
            tag = nxt

    def _tag(self) -> str:
        n, digits = next(self._tags), ""
        while n:
            n, d = divmod(n, 36)
            digits = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ"[d] + digits
        if len(digits) > 7:  # pragma: no cover - 78 billion lines
            raise ModelError("too many continuation lines for one Nastran deck")
        return digits

    def text(self) -> str:
        return "\n".join(self.lines) + "\n"


def _case_set(number: int, ids: Sequence[int]) -> list[str]:
    """A case-control ``SET n = a, b, ...`` wrapped at 72 columns."""
    lines, line = [], f"SET {number} ="
    for n, value in enumerate(ids):
        piece = f" {value}" + ("," if n < len(ids) - 1 else "")
        if len(line) + len(piece) > 72:
            lines.append(line)
            line = "   "
        line += piece
    lines.append(line)
    return lines


# --------------------------------------------------------------------------- checks

def _diagonal(matrix: np.ndarray, what: str, name: str) -> np.ndarray:
    """The six diagonal values; refuse a 6x6 with real off-diagonal coupling."""
    diag = np.diag(matrix).copy()
    off = matrix - np.diag(diag)
    scale = np.abs(diag).max()
    worst = np.unravel_index(np.argmax(np.abs(off)), off.shape)
    if np.abs(off[worst]) > OFF_DIAGONAL_TOLERANCE * scale:
        i, j = (int(k) for k in worst)
        raise ModelError(
            f"the local {what} has off-diagonal terms ({what}[{i}][{j}] = {off[worst]:g}); "
            "Nastran's PBUSH holds only the six values along and about p, q, r, so the "
            f"deck would drop the coupling. Give the {what} as six values along the "
            "isolator's principal axes (orientation) to export it",
            element=f'isolator "{name}"', key=what)
    return diag


def _frequencies(values: ArrayLike) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    if arr.ndim != 1 or arr.size == 0:
        raise AnalysisError("frequencies_hz: expected a non-empty list of frequencies")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise AnalysisError("frequencies_hz: SOL 111 frequencies must be finite and > 0 Hz")
    return np.unique(arr)


def _default_frequencies(system) -> np.ndarray:
    """The FRF grid of :func:`~vibiso.analysis.response.default_frequencies`, at 50 points
    a decade (a deck's FREQ1 cards stay short)."""
    from ..analysis.response import default_frequencies

    return default_frequencies(solve_modes(system).frequencies_hz,
                               [f.frequency_hz for f in system.forcing], points_per_decade=50)


def _inputs(system, inputs: Sequence[str] | None) -> list[tuple[str, int, int]]:
    """``(label, body_index, component)`` for each unit load of SOL 111."""
    names = [b.name for b in system.bodies]
    if inputs is None:
        inputs = [f"{names[0]}.Fz"]
    if isinstance(inputs, str):
        inputs = [inputs]
    if not inputs:
        raise AnalysisError("inputs: SOL 111 needs at least one load")
    out = []
    for label in inputs:
        body, load = split_label(str(label))
        if body not in names or load not in LOAD_COMPONENTS:
            raise AnalysisError(
                f'inputs: unknown load "{label}"; a load is "<body>.<{"|".join(LOAD_COMPONENTS)}>"'
                f" with a body among: {', '.join(names)}")
        out.append((str(label), names.index(body), LOAD_COMPONENTS[load]))
    return out


# --------------------------------------------------------------------------- deck

def to_bdf(system, sol: int = 103, frequencies_hz: ArrayLike | None = None,
           nmodes: int | None = None, inputs: Sequence[str] | None = None,
           eigen: str | None = None) -> str:
    """The Nastran deck of ``system`` as a string; see :func:`write_bdf`."""
    if isinstance(sol, bool) or not isinstance(sol, (int, np.integer)) or sol not in SOLS:
        raise AnalysisError(f"sol: expected 103 (modes) or 111 (modal frequency response), "
                            f"got {sol!r}")
    sol = int(sol)
    bodies, isolators = list(system.bodies), list(system.isolators)
    ndof = 6 * len(bodies)
    if nmodes is None:
        nmodes = ndof
    if isinstance(nmodes, bool) or not isinstance(nmodes, (int, np.integer)) \
            or not 1 <= nmodes <= ndof:
        raise AnalysisError(f"nmodes: expected a whole number from 1 to {ndof} "
                            f"(the model's DOFs), got {nmodes!r}")
    if eigen is None:
        eigen = "EIGR" if nmodes == ndof else "EIGRL"
    if eigen not in ("EIGR", "EIGRL"):
        raise AnalysisError(f'eigen: expected "EIGRL" (Lanczos) or "EIGR" (modified Givens), '
                            f"got {eigen!r}")
    if sol == 103 and (frequencies_hz is not None or inputs is not None):
        raise AnalysisError("frequencies_hz and inputs go with sol=111; SOL 103 finds the modes")
    if sol == 111:
        freq = (_default_frequencies(system) if frequencies_hz is None
                else _frequencies(frequencies_hz))
        loads = _inputs(system, inputs)

    base = 10 ** max(1, len(str(max(len(bodies), len(isolators)))))
    if 10 * base > _MAX_ID:
        raise ModelError(f"too many bodies or isolators for Nastran's 8-digit IDs "
                         f"({len(bodies)} bodies, {len(isolators)} isolators)")
    index = {b.name: k for k, b in enumerate(bodies)}
    for iso in isolators:
        for key in ("body_a", "body_b"):
            target = getattr(iso, key)
            if target != _GROUND and target not in index:
                raise ModelError(f'unknown body "{target}"', element=f'isolator "{iso.name}"',
                                 key=key)

    # Per isolator: its stiffness, damping, grids and the MPC image if needed.
    plan = []
    for j, iso in enumerate(isolators, start=1):
        k = _diagonal(np.asarray(iso.stiffness, dtype=float), "stiffness", iso.name)
        c = _diagonal(np.asarray(iso.damping, dtype=float), "damping", iso.name)
        on_a, on_b = (np.asarray(p, dtype=float) for p in iso.force_points)
        grounded = iso.body_b == _GROUND
        image = (not grounded) and not np.array_equal(on_a, on_b)
        plan.append({"j": j, "iso": iso, "k": k, "c": c, "on_a": on_a, "on_b": on_b,
                     "grounded": grounded, "image": image, "ga": base + j, "gb": 2 * base + j,
                     "gi": 3 * base + j if image else None})
        if sol == 111 and iso.table is not None:
            loss = np.asarray(iso.table.loss_factor, dtype=float)
            if not np.all(loss == loss[:, :1]):
                raise ModelError(
                    "its frequency table has a different loss factor per axis; PBUSHT takes "
                    "one structural-damping table for all six, so SOL 111 cannot be written "
                    "(SOL 103 can: it uses the static stiffness)",
                    element=f'isolator "{iso.name}"', key="frequency_table")

    deck = _Deck()
    title = " ".join((system.name or "vibiso model").split())
    title = title.encode("ascii", "replace").decode("ascii")
    deck.comment(f"{title}: exported by vibiso, large-field format.")
    deck.comment("Units: kg, m, s, N (N/m, N m/rad, N s/m; inertia kg m^2).")
    deck.comment(f"{len(bodies)} bodies ({ndof} DOF), {len(isolators)} isolators; "
                 "conventions: vibiso docs/nastran.md.")
    cog_grids = list(range(1, len(bodies) + 1))
    ground_grids = [p["gb"] for p in plan if p["grounded"]]
    deck.lines.append(f"SOL {sol}")
    deck.lines.append("CEND")
    deck.lines.append(f"TITLE = {title}"[:72])
    deck.lines.append("ECHO = NONE")
    if ground_grids:
        deck.lines.append("SPC = 1")
    if any(p["image"] for p in plan):
        deck.lines.append("MPC = 1")
    deck.lines.append("METHOD = 1")
    deck.lines.extend(_case_set(1, cog_grids))
    if sol == 103:
        deck.lines.append("DISPLACEMENT = 1")
    else:
        if ground_grids:
            deck.lines.extend(_case_set(2, ground_grids))
        deck.lines.append("FREQUENCY = 1")
        for n, (label, _, _) in enumerate(loads, start=1):
            deck.lines.append(f"SUBCASE {n}")
            deck.lines.append(f"  LABEL = unit load {label}"[:72])
            deck.lines.append(f"  DLOAD = {n}")
            deck.lines.append("  DISPLACEMENT(PHASE) = 1")
            if ground_grids:
                deck.lines.append("  SPCFORCES(PHASE) = 2")
    deck.lines.append("BEGIN BULK")

    deck.comment()
    if eigen == "EIGRL":
        deck.comment(f"EIGRL (Lanczos): the lowest {nmodes} modes, mass-normalised.")
        deck.card("EIGRL", 1, None, None, nmodes)
    else:
        deck.comment(f"EIGR (modified Givens, dense): the lowest {nmodes} of {ndof} modes,")
        deck.comment("mass-normalised; Lanczos cannot return every mode of a small a-set.")
        deck.card("EIGR", 1, "MGIV", None, None, None, nmodes, None, None, "MASS")

    deck.comment()
    deck.comment("Bodies: GRID and CONM2 at each CoG (basic system).")
    deck.comment("CONM2 I21, I31, I32 are the integrals of x*y, x*z, y*z dm: Nastran puts")
    deck.comment("them in the tensor with a minus sign, so they are minus the tensor's")
    deck.comment("off-diagonal terms (vibiso's six-value Ixy, Ixz, Iyz).")
    for n, body in enumerate(bodies, start=1):
        inertia = np.asarray(body.inertia, dtype=float)
        deck.comment(f'body "{body.name}": GRID {n}, CONM2 {n}')
        deck.card("GRID", n, None, *map(float, body.cog))
        deck.card("CONM2", n, n, 0, float(body.mass), 0.0, 0.0, 0.0, None,
                  float(inertia[0, 0]), float(-inertia[1, 0]), float(inertia[1, 1]),
                  float(-inertia[2, 0]), float(-inertia[2, 1]), float(inertia[2, 2]))

    deck.comment()
    deck.comment("Isolators: GRIDs where each acts, CORD2R (x, y, z = p, q, r), CBUSH, PBUSH.")
    dependents: dict[int, list[int]] = {k: [] for k in range(len(bodies))}
    for p in plan:
        iso, j = p["iso"], p["j"]
        other = _GROUND if p["grounded"] else f'body "{iso.body_b}"'
        gb_cbush = p["gi"] if p["image"] else p["gb"]
        deck.comment(f'isolator "{iso.name}" ({iso.formulation}): body "{iso.body_a}" to '
                     f"{other}; CBUSH {base + j} GA {p['ga']} GB {gb_cbush}; "
                     f"PBUSH {j}; CORD2R {j}")
        deck.card("GRID", p["ga"], None, *map(float, p["on_a"]))
        dependents[index[iso.body_a]].append(p["ga"])
        if p["grounded"]:
            deck.comment(f"  GRID {p['gb']}: the ground side, fixed by SPC1 123456")
            deck.card("GRID", p["gb"], None, *map(float, p["on_a"]))
        else:
            deck.card("GRID", p["gb"], None, *map(float, p["on_b"]))
            dependents[index[iso.body_b]].append(p["gb"])
        if p["image"]:
            deck.comment(f"  GRID {p['gi']} at point_a moves as body \"{iso.body_b}\" at "
                         f"point_b (MPC): the paper's formulation")
            deck.card("GRID", p["gi"], None, *map(float, p["on_a"]))
        axes = np.asarray(iso.axes, dtype=float)
        origin = p["on_a"]
        deck.card("CORD2R", j, 0, *map(float, origin), *map(float, origin + axes[:, 2]),
                  *map(float, origin + axes[:, 0]))
        deck.card("CBUSH", base + j, j, p["ga"], gb_cbush, None, None, None, j)
        deck.card("PBUSH", j, "K", *map(float, p["k"]),
                  None, "B", *map(float, p["c"]),
                  None, "GE", float(iso.loss_factor))
        if iso.table is not None:
            if sol == 111:
                _write_table(deck, p, base, freq)
            else:
                deck.comment("  its frequency table is used in SOL 111 only (PBUSHT); the")
                deck.comment("  modes use the static stiffness, as vibiso's modes() does")

    if any(dependents.values()):
        deck.comment()
        deck.comment("RBE2: each body's CoG carries its attachment GRIDs rigidly (123456).")
        for b, grids in dependents.items():
            if grids:
                deck.card("RBE2", 2 * base + b + 1, b + 1, 123456, *grids)

    images = [p for p in plan if p["image"]]
    if images:
        deck.comment()
        deck.comment("MPC: u(image) = u(CoG) + theta x (point_b - CoG), theta(image) = theta(CoG).")
        for p in images:
            body = bodies[index[p["iso"].body_b]]
            r = p["on_b"] - np.asarray(body.cog, dtype=float)
            cog = index[p["iso"].body_b] + 1
            # u_i(image) - u_i(cog) - sum_c L[i, c] theta_c(cog) = 0, L = skew(r)^T.
            lever = {1: {5: r[2], 6: -r[1]}, 2: {6: r[0], 4: -r[2]}, 3: {4: r[1], 5: -r[0]}}
            for comp in range(1, 7):
                terms = [(p["gi"], comp, 1.0), (cog, comp, -1.0)]
                for rot, coef in lever.get(comp, {}).items():
                    if coef != 0.0:
                        terms.append((cog, rot, -float(coef)))
                deck.card("MPC", 1, *_mpc_fields(terms))

    if ground_grids:
        deck.comment()
        deck.comment("SPC1: the ground side of every grounded isolator is fixed.")
        deck.card("SPC1", 1, 123456, *ground_grids)

    if sol == 111:
        deck.comment()
        deck.comment(f"SOL 111: {len(freq)} frequencies (Hz); a unit load per subcase,")
        deck.comment("{P(f)} = DAREA * TABLED1 1 (= 1.0) through RLOAD1 (TYPE 0, a force).")
        deck.card("FREQ", 1, *[float(f) for f in freq])
        deck.card("TABLED1", 1, "LINEAR", "LINEAR", None, None, None, None, None,
                  0.0, 1.0, 1.0, 1.0, "ENDT")
        for n, (label, body, comp) in enumerate(loads, start=1):
            deck.comment(f"subcase {n}: unit {label} at GRID {body + 1}")
            deck.card("DAREA", n, body + 1, comp, 1.0)
            deck.card("RLOAD1", n, n, None, None, 1)
    deck.lines.append("ENDDATA")
    return deck.text()


def _mpc_fields(terms: list[tuple[int, int, float]]) -> list[object]:
    """MPC fields from field 3 on: two (G, C, A) triples a line, field 9 blank,
    continuations starting in field 3."""
    out: list[object] = []
    for n in range(0, len(terms), 2):
        if n:
            out.append(None)
        pair = terms[n:n + 2]
        for g, c, a in pair:
            out += [g, c, a]
        out += [None] * (7 - 3 * len(pair))
    return out


def _write_table(deck: _Deck, p: dict, base: int, freq: np.ndarray) -> None:
    """PBUSHT and its TABLED1s: stiffness k_i * ratio_i(f) (log-log, as vibiso
    interpolates the ratio) and the loss factor (linear), each held at its end
    values out to the SOL 111 frequencies, as vibiso holds them."""
    iso, j = p["iso"], p["j"]
    table = iso.table
    f = np.asarray(table.frequencies_hz, dtype=float)
    ratio = np.asarray(table.ratio, dtype=float)
    loss = np.asarray(table.loss_factor, dtype=float)[:, 0]
    lo, hi = min(freq.min(), f[0]), max(freq.max(), f[-1])

    def held(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        xs, ys = list(f), list(values)
        if lo < f[0]:
            xs.insert(0, lo)
            ys.insert(0, values[0])
        if hi > f[-1]:
            xs.append(hi)
            ys.append(values[-1])
        return np.array(xs), np.array(ys)

    ids = []
    deck.comment(f"  PBUSHT {j}: isolator \"{iso.name}\"'s frequency table"
                 + (f" ({table.source})" if table.source else ""))
    for a in range(6):
        if p["k"][a] == 0.0:
            ids.append(0)
            continue
        tid = (3 + a) * base + j
        xs, ys = held(p["k"][a] * ratio[:, a])
        deck.card("TABLED1", tid, "LOG", "LOG", None, None, None, None, None,
                  *_pairs(xs, ys))
        ids.append(tid)
    tge = 9 * base + j
    xs, ys = held(loss)
    deck.card("TABLED1", tge, "LINEAR", "LINEAR", None, None, None, None, None,
              *_pairs(xs, ys))
    deck.card("PBUSHT", j, "K", *ids, None, "GE", tge)


def _pairs(xs: Iterable[float], ys: Iterable[float]) -> list[object]:
    out: list[object] = []
    for x, y in zip(xs, ys):
        out += [float(x), float(y)]
    out.append("ENDT")
    out += [None] * (-len(out) % 8)
    return out


def write_bdf(system, path_or_stream: str | PathLike | IO[str], sol: int = 103,
              frequencies_hz: ArrayLike | None = None, nmodes: int | None = None,
              inputs: Sequence[str] | None = None, eigen: str | None = None) -> None:
    """Write ``system`` as a Nastran bulk-data deck that runs as SOL 103 or 111.

    Parameters
    ----------
    system : System
        The model; every isolator's local stiffness and damping must be
        diagonal (PBUSH holds six values each).
    path_or_stream : str, path-like or text stream
        Where to write the deck (``.bdf``, ``.dat`` or ``.nas``).
    sol : {103, 111}
        103: normal modes (EIGRL).  111: modal frequency response with one
        subcase per unit load in ``inputs``; damping from the PBUSH B and GE
        fields and the PBUSHT frequency tables.
    frequencies_hz : array_like, optional
        SOL 111 only: the frequencies (Hz, > 0).  Default: whole decades from a
        decade below the lowest mode to three times the highest, 50 points a
        decade, widened to hold the model's forcing frequencies.
    nmodes : int, optional
        The number of modes EIGRL asks for; default all (6 per body), which
        makes SOL 111's modal solution exact for these rigid bodies.
    inputs : sequence of str, optional
        SOL 111 only: the unit loads, ``"<body>.Fx"`` ... ``"<body>.Mz"`` at
        the body's CoG in global axes; default the first body's ``Fz``.
    eigen : {"EIGR", "EIGRL"}, optional
        The eigenvalue card: ``"EIGR"`` (modified Givens, dense, every mode)
        or ``"EIGRL"`` (Lanczos, for the lowest modes of a large model).
        Default ``"EIGR"`` when all modes are asked for, else ``"EIGRL"``:
        Lanczos solvers such as MYSTRAN's ARPACK cannot return every mode.

    Raises
    ------
    ModelError
        An isolator Nastran's PBUSH cannot hold: a 6x6 stiffness or damping
        with off-diagonal coupling, or (SOL 111) a frequency table with a
        different loss factor per axis.
    AnalysisError
        A bad ``sol``, ``nmodes``, ``frequencies_hz`` or ``inputs``.

    Notes
    -----
    A bushing (``formulation="bushing"``) is written as a zero-length CBUSH
    at its elastic centre, both GRIDs there and carried rigidly to their
    bodies: exactly vibiso's bushing.  The paper's formulation is a
    zero-length CBUSH at ``point_a``; when ``point_b`` differs, the CBUSH's
    second GRID gets the motion of ``body_b`` at ``point_b`` through an MPC.
    """
    text = to_bdf(system, sol=sol, frequencies_hz=frequencies_hz, nmodes=nmodes,
                  inputs=inputs, eigen=eigen)
    if hasattr(path_or_stream, "write"):
        path_or_stream.write(text)
        return
    with open(path_or_stream, "w", encoding="ascii", errors="replace", newline="\n") as out:
        out.write(text)

