"""A foundation's FRF matrix from the type-58 sets of a UFF/UNV file.

Read with ``pyuff`` (the ``uff`` extra: ``pip install vibiso[uff]``), which
is imported only when a file is read.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ModelError, install_hint
from ..model.foundation import Foundation
from .foundation_entries import Entries, foundation_from_entries

__all__ = ["read_foundation_uff", "uff_available"]

#: UFF specific data types of a type-58 ordinate (numerator) and the FRF they make.
UFF_NUMERATOR = {8: "receptance", 11: "mobility", 12: "accelerance"}
UFF_FORCE, UFF_UNKNOWN, UFF_FREQUENCY = 13, 0, 18


def uff_available() -> bool:
    """Whether ``pyuff`` (the ``uff`` extra) can be imported."""
    try:
        import pyuff  # noqa: F401
    except ImportError:
        return False
    return True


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
        As for :func:`vibiso.io.foundation_csv.read_foundation_csv`.
    """
    try:
        import pyuff
    except ImportError:
        raise ModelError(f"reading UFF files needs pyuff: {install_hint('uff')}",
                         file=str(path)) from None
    path = Path(path)
    if not path.is_file():
        raise ModelError("cannot read the file: no such file", file=str(path))
    try:
        sets = pyuff.UFF(str(path)).read_sets()
    except Exception as err:  # pyuff raises bare Exceptions for bad files
        raise ModelError(f"not a readable UFF file ({err})", file=str(path)) from None
    sets = [sets] if isinstance(sets, dict) else list(sets)
    entries: Entries = {}
    kinds = set()
    for n, dset in enumerate(s for s in sets if s.get("type") == 58):
        if dset["rsp_node"] not in nodes or dset["ref_node"] not in nodes:
            continue
        where = f"set {n} (node {dset['rsp_node']} / {dset['ref_node']})"
        if dset.get("abscissa_spec_data_type", UFF_FREQUENCY) not in (UFF_FREQUENCY,
                                                                        UFF_UNKNOWN):
            raise ModelError(f"{where}: the abscissa is not frequency", file=str(path))
        numerator = dset.get("ordinate_spec_data_type", UFF_UNKNOWN)
        denominator = dset.get("orddenom_spec_data_type", UFF_UNKNOWN)
        if denominator not in (UFF_FORCE, UFF_UNKNOWN):
            raise ModelError(f"{where}: the FRF is not over an excitation force", file=str(path))
        set_kind = UFF_NUMERATOR.get(numerator, kind)
        if set_kind is None:
            raise ModelError(f"{where}: the file does not say whether it holds receptance, "
                             "mobility or accelerance; give kind", file=str(path))
        kinds.add(kind or set_kind)
        signs = []
        key: list[tuple[str, int]] = []
        for node, direction in ((dset["rsp_node"], dset["rsp_dir"]),
                                (dset["ref_node"], dset["ref_dir"])):
            if abs(direction) not in range(1, 7):
                raise ModelError(f"{where}: direction {direction} is not one of +-1 to +-6",
                                 file=str(path))
            signs.append(np.sign(direction))
            key.append((nodes[node], abs(direction) - 1))
        freq = np.asarray(dset["x"], dtype=float)
        values = signs[0] * signs[1] * np.asarray(dset["data"], dtype=complex)
        entries[key[0], key[1]] = (freq, values)
    if len(kinds) > 1:
        raise ModelError(f"the sets mix {', '.join(sorted(kinds))}", file=str(path))
    if not entries:
        raise ModelError(f"no type-58 set between the nodes "
                         f"{', '.join(map(str, nodes))}", file=str(path))
    return foundation_from_entries(entries, kinds.pop(), str(path), positions, dofs)
