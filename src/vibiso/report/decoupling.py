"""The report's decoupling section: each body's elastic centre and whether its mounting
decouples its modes in its principal axes (:mod:`vibiso.analysis.decoupling`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..errors import AnalysisError
from .section import Section, fragment

if TYPE_CHECKING:
    from .. import Plan
    from ..model.system import System

__all__ = ["section"]


def _vector(values) -> str:
    return "[" + ", ".join(f"{v + 0.0:.4g}" for v in np.round(np.asarray(values, float), 12)) \
        + "]"


def section(system: System, plan: Plan) -> Section | None:
    """The decoupling section, for every body that is not an intermediate mass (None
    when there is none)."""
    from .. import check_decoupling, principal_axes

    rows: list[dict[str, object]] = []
    for body in system.bodies:
        if body.intermediate_of:
            continue
        principal = principal_axes(system, body.name, plan=plan)
        try:
            check = check_decoupling(system, body.name, plan=plan)
        except AnalysisError as err:
            rows.append({"name": body.name, "error": str(err)})
            continue
        centre = check.elastic_centre
        rows.append({
            "name": body.name, "error": None,
            "moments": _vector(principal.moments),
            "tilt": float(np.degrees(np.arccos(np.clip(np.abs(np.diag(principal.axes)).min(),
                                                       -1, 1)))),
            "centre": _vector(centre.point), "offset": float(np.linalg.norm(centre.offset)),
            "exact": centre.exact, "residual": float(np.abs(centre.residual).max()),
            "lines": [(_vector(d), _vector(p)) for d, p in zip(centre.translation_axes.T,
                                                                centre.force_lines.T)],
            "decoupled": ", ".join(check.decoupled_dofs) or "none",
            "reasons": list(check.reasons),
        })
    if not rows:
        return None
    return Section(id="decoupling", title="Decoupling",
                   html=fragment("decoupling.html.j2", rows=rows))
