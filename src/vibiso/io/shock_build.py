"""The model file's shock additions, checked and built into the System.

* ``[[points]]``: named points on the bodies (``name``, ``body``, ``position``,
  optional ``sway_space``), :class:`~vibiso.model.points.Point`;
* ``max_shock_deflection`` (and ``lower_max_shock_deflection`` of a two-stage
  isolator) on an isolator: its snubber or rattle-space clearance;
* ``[[shock]]``: the shock cases, :class:`~vibiso.model.shock.ShockCase`,
  each a ``pulse`` (``peak_g``, ``duration_s``, and its shape's own keys) or a
  ``record`` (a CSV file, :func:`vibiso.io.shock_record.read_record`, found
  beside the model file), with its ``direction``, ``about``, ``end_s`` and
  ``time_step_s``.

:func:`vibiso.io.model_file.load` calls :func:`build_shock` after the rest of
the model is built, so every mistake names the file, the element and the key.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import TYPE_CHECKING, cast

from ..errors import ModelError

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

    from ..model.shock import ShockCase
    from ..model.system import System
    from .schema import ModelFile, ShockEntry

__all__ = ["build_shock", "PULSE_KEYS"]

#: The keys of a ``[[shock]]`` entry that describe a pulse (not a record).
PULSE_KEYS = ("peak_g", "duration_s", "rise_s", "fall_s", "second_peak_g", "second_duration_s")


def build_shock(model: ModelFile, system: System, base: Path) -> System:
    """``system`` with the file's points, shock clearances and shock cases.

    Parameters
    ----------
    model : ModelFile
        The validated file.
    system : System
        Built from the rest of the file.
    base : Path
        The folder record files are found in.

    Returns
    -------
    System
        ``system`` itself when the file has none of them.
    """
    clearances = {}
    for n, entry in enumerate(model.isolators):
        element = f'isolators[{n}] "{entry.name}"'
        if entry.intermediate is None:
            if entry.lower_max_shock_deflection is not None:
                raise ModelError("only a two-stage isolator (one with an intermediate mass) "
                                 "has a lower spring", element=element,
                                 key="lower_max_shock_deflection")
            targets = {entry.name: ("max_shock_deflection", entry.max_shock_deflection)}
        else:
            targets = {f"{entry.name}.upper": ("max_shock_deflection",
                                               entry.max_shock_deflection),
                       f"{entry.name}.lower": ("lower_max_shock_deflection",
                                               entry.lower_max_shock_deflection)}
        for name, (key, value) in targets.items():
            if value is not None:
                clearances[name] = (element, key, value)
    if not (clearances or model.points or model.shock):
        return system
    from ..model.points import Point

    isolators = []
    for iso in system.isolators:
        if iso.name in clearances:
            element, key, value = clearances[iso.name]
            try:
                # Isolator's __post_init__ coerces the file's list; mypy checks replace's
                # arguments against the field's stored type, not what the constructor takes.
                iso = dataclasses.replace(
                    iso, max_shock_deflection=cast("float | NDArray[np.float64]", value))
            except ModelError as err:
                raise ModelError(err.message, element=element, key=key) from None
        isolators.append(iso)
    points = []
    for n, point in enumerate(model.points):
        try:
            points.append(Point(name=point.name, body=point.body, position=point.position,
                                sway_space=point.sway_space))
        except ModelError as err:
            raise err.located(element=f'points[{n}] "{point.name}"') from None
    cases = []
    for n, shock in enumerate(model.shock):
        try:
            cases.append(_case(shock, base))
        except ModelError as err:
            # a mistake inside the record's CSV file: that file, then what is wrong there
            message = f"{err.file}: {err.message}" if err.file else err.message
            raise ModelError(message, element=f'shock[{n}] "{shock.name}"',
                             key="record" if err.file else err.key) from None
    return dataclasses.replace(system, isolators=tuple(isolators), points=tuple(points),
                               shock=tuple(cases))


def _case(entry: ShockEntry, base: Path) -> ShockCase:
    """The case of a ``[[shock]]`` entry, a pulse or a record (the schema has checked
    which keys each takes)."""
    from ..model.pulses import Pulse, Record
    from ..model.shock import ShockCase
    from .schema import RecordShockEntry
    from .shock_record import read_record

    excitation: Pulse | Record
    if isinstance(entry, RecordShockEntry):
        path = Path(entry.record)
        excitation = read_record(path if path.is_absolute() else base / path)
    else:
        given = [key for key in PULSE_KEYS if getattr(entry, key) is not None]
        try:
            excitation = Pulse(entry.pulse, **{key: getattr(entry, key) for key in given})
        except ModelError as err:
            raise ModelError(err.message, key=err.key) from None
    try:
        return ShockCase(entry.name, excitation, entry.direction,
                         about=[0.0, 0.0, 0.0] if entry.about is None else entry.about,
                         end_s=entry.end_s, time_step_s=entry.time_step_s)
    except ModelError as err:
        raise ModelError(err.message, key=err.key) from None
