"""What a verification case is, and how one is run and judged.

A case computes one or more :class:`Check` rows: a quantity, its reference
value (from a source independent of vibiso: a paper's table, a textbook's
example or closed form, a published formula, or another code), vibiso's
value, and a tolerance with the reason for it.
"""

from __future__ import annotations

import traceback
from collections.abc import Callable
from dataclasses import dataclass, field

__all__ = ["Check", "Case", "Outcome", "Skip", "run_case"]


class Skip(Exception):
    """Raised by a case that cannot run here (an independent code is missing)."""


@dataclass(frozen=True)
class Check:
    """One compared quantity.

    ``error`` is ``|value - reference| / |reference|``; where the reference is
    zero, ``|value - reference| / scale`` with the ``scale`` given (the size of
    the quantities around it), and the row says so.
    """

    quantity: str
    reference: float
    value: float
    tolerance: float
    unit: str = ""
    scale: float | None = None

    @property
    def error(self) -> float:
        diff = abs(self.value - self.reference)
        if self.reference != 0:
            return diff / abs(self.reference)
        return diff / (self.scale if self.scale else 1.0)

    @property
    def passed(self) -> bool:
        return bool(self.error <= self.tolerance)  # NaN fails


@dataclass(frozen=True)
class Case:
    """One verification case.

    Attributes
    ----------
    id : str
        Stable identifier, e.g. ``"VM-PUB-03"``.
    title : str
    checks : str
        The feature and the quantity it checks.
    source : str
        Where the reference comes from, so that a reader can find it.
    inputs : str
        Every input, so that the case can be rerun by hand or in another code.
    tolerance : str
        Why the tolerances are what they are.
    run : callable returning a list of Check
    published : bool
        The reference comes from outside the project (a textbook, a paper or
        another code), not from a derivation written for vibiso.
    """

    id: str
    title: str
    checks: str
    source: str
    inputs: str
    tolerance: str
    run: Callable[[], list[Check]]
    published: bool = False


@dataclass
class Outcome:
    case: Case
    checks: list[Check] = field(default_factory=list)
    skipped: str | None = None
    error: str | None = None

    @property
    def passed(self) -> bool:
        if self.skipped is not None:
            return True
        return self.error is None and bool(self.checks) and all(c.passed for c in self.checks)


def run_case(case: Case) -> Outcome:
    """Run one case; an exception is a failed case with its message, not a crash."""
    try:
        checks = case.run()
    except Skip as reason:
        return Outcome(case, skipped=str(reason))
    except Exception as exc:
        last = traceback.extract_tb(exc.__traceback__)[-1]
        return Outcome(case, error=f"{type(exc).__name__}: {exc} (at {last.name}, line "
                                   f"{last.lineno})")
    return Outcome(case, checks=list(checks))
