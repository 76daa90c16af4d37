"""The model file's ``[foundation]`` table as a
:class:`~vibiso.model.foundation.Foundation`.

The table is described in ``docs/model-file.md``.  ``vibiso.load`` checks it
(:func:`~vibiso.io.foundation_build.build_foundation`) and builds the system,
a model being the machine and its mounts; :func:`load_foundation` gives the
same file's foundation for :func:`vibiso.foundation_response` and
:func:`vibiso.insertion_loss`.
"""

from __future__ import annotations

from collections.abc import Mapping
from os import PathLike
from pathlib import Path
from typing import Any

from ..errors import ModelError, install_hint
from ..model.foundation import Foundation
from ..model.system import System
from .foundation_build import FOUNDATION_TYPES, build_foundation
from .parametrised import ParametrisedModel
from .schema import ModelFile

__all__ = ["load_foundation", "FOUNDATION_TYPES"]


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
    model = ParametrisedModel.read(source)  # validated, expressions evaluated
    file = model.file
    built = model.system() if system is None else system
    entry = ModelFile.model_validate(model.filled()).foundation
    if entry is None:
        return None
    base = Path(file).parent if file is not None else Path.cwd()
    foundation = build_foundation(entry, built, base, file)
    if foundation is None:
        raise ModelError(f"reading UFF files needs pyuff: {install_hint('uff')}", file=file,
                         key="foundation.file")
    return foundation
