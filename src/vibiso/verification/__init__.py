"""The verification manual: every case with an independent reference, run by
``python -m vibiso.verification``, which writes ``docs/verification.md``.

Cases are grouped by topic: the paper's examples, closed forms and
conservation laws (:mod:`.cases_paper`), published textbook cases
(:mod:`.cases_published`) and cross-code cases (:mod:`.cases_crosscode`).
They use vibiso's public API only.
"""

from __future__ import annotations

from .case import Case, Check, Outcome, Skip, run_case
from .runner import all_cases, main, render, run_all

__all__ = ["Case", "Check", "Outcome", "Skip", "run_case", "all_cases", "run_all", "render",
           "main"]
