"""The model file's ``[foundation]`` table as a :class:`~vibiso.analysis.foundation.coupling.Foundation`.

The table is described in ``docs/model-file.md``.  ``vibiso.load`` builds
the system and leaves the foundation alone (a model is the machine and its
mounts); :func:`load_foundation` reads the same file's foundation for
:func:`vibiso.foundation_response` and :func:`vibiso.insertion_loss`.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from os import PathLike
from pathlib import Path
from typing import Any

from ..errors import ModelError, did_you_mean
from ..analysis.foundation.coupling import Foundation
from ..analysis.foundation.sources import read_foundation_csv, read_foundation_uff
from ..model.system import System
from .model_file import load
from .schema import FoundationEntry, ModelFile

__all__ = ["load_foundation", "FOUNDATION_TYPES"]

#: The keys each foundation type takes, besides ``type``; the first ones listed are required.
FOUNDATION_TYPES = {
    "springs": (("stiffness",), ("loss_factor", "points", "positions")),
    "infinite_plate": (("thickness", "youngs_modulus", "density"),
                       ("poisson_ratio", "normal", "coupled", "points", "positions")),
    "csv": (("file",), ("kind", "positions", "dofs")),
    "uff": (("file", "nodes"), ("kind", "positions", "dofs")),
}


def load_foundation(source: str | PathLike[str] | Mapping[str, Any],
                    system: System | None = None) -> Foundation | None:
    """The ``[foundation]`` of a model file or dict, or None when it has none.

    Parameters
    ----------
    source : path or mapping
        As for :func:`vibiso.load`; the whole model is validated.
    system : System, optional
        The model built from ``source`` (built here if not given): its
        grounded isolators are the default points.
    """
    file = None if isinstance(source, Mapping) else str(source)
    built = load(source) if system is None else system
    data = source if isinstance(source, Mapping) else \
        tomllib.loads(Path(source).read_text(encoding="utf-8"))
    entry = ModelFile.model_validate(dict(data)).foundation
    if entry is None:
        return None
    base = Path(file).parent if file is not None else Path.cwd()
    try:
        return _build(entry, built, base)
    except ModelError as err:
        key = f"foundation.{err.key}" if err.key else "foundation"
        raise ModelError(err.message, file=err.file or file, key=key) from None


def _build(entry: FoundationEntry, system: System, base: Path) -> Foundation:
    if entry.type not in FOUNDATION_TYPES:
        raise ModelError(f'unknown type "{entry.type}"{did_you_mean(entry.type, FOUNDATION_TYPES)};'
                         f" use one of {', '.join(FOUNDATION_TYPES)}", key="type")
    required, optional = FOUNDATION_TYPES[entry.type]
    given = {k for k, v in entry.model_dump().items() if v is not None and k != "type"}
    for key in required:
        if key not in given:
            raise ModelError(f'missing required key for type = "{entry.type}"', key=key)
    extra = sorted(given - set(required) - set(optional))
    if extra:
        raise ModelError(f'not a key of type = "{entry.type}"; it takes '
                         f"{', '.join((*required, *optional))}", key=extra[0])
    positions = entry.positions
    if entry.type in ("csv", "uff"):
        path = base / entry.file
        if entry.type == "csv":
            return read_foundation_csv(path, entry.kind or "receptance", positions, entry.dofs)
        try:
            nodes = {int(node): label for node, label in entry.nodes.items()}
        except ValueError:
            raise ModelError("node numbers must be whole numbers, e.g. \"101\" = \"I1\"",
                             key="nodes") from None
        return read_foundation_uff(path, nodes, entry.kind, positions, entry.dofs)
    if positions is not None and entry.points is not None:
        raise ModelError("give points (isolator names) or positions (point name = [x, y, z]), "
                         "not both", key="points")
    if positions is not None:
        points, coordinates = list(positions), list(positions.values())
    else:
        points = entry.points or [iso.name for iso in system.isolators if iso.grounded]
        coordinates = None
    if entry.type == "springs":
        return Foundation.springs(points, entry.stiffness, entry.loss_factor or 0.0,
                                  positions=coordinates)
    if entry.coupled and coordinates is None:
        # the transfer terms need distances: the named isolators' ground points
        where = {iso.name: iso.point_b for iso in system.isolators if iso.grounded}
        unknown = [name for name in points if name not in where]
        if unknown:
            raise ModelError(f"a coupled plate needs the points' positions; {', '.join(unknown)} "
                             "are no grounded isolators: give positions", key="points")
        coordinates = [where[name] for name in points]
    return Foundation.infinite_plate(points, entry.thickness, entry.youngs_modulus,
                                     entry.density, _or(entry.poisson_ratio, 0.3),
                                     normal=_or(entry.normal, (0.0, 0.0, 1.0)),
                                     coupled=bool(entry.coupled), positions=coordinates)


def _or(value: Any, default: Any) -> Any:
    return default if value is None else value
