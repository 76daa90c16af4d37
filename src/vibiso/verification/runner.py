"""Run every case, write the manual, and say which cases failed."""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

from . import cases_crosscode, cases_paper, cases_published
from .case import Case, Outcome, run_case
from .models import repository_root
from .report import markdown


def all_cases() -> list[Case]:
    cases = [*cases_paper.CASES, *cases_published.CASES, *cases_crosscode.CASES]
    ids = [c.id for c in cases]
    if len(set(ids)) != len(ids):
        raise RuntimeError(f"duplicate case ids: {sorted(i for i in ids if ids.count(i) > 1)}")
    return cases


def run_all(cases: list[Case] | None = None) -> list[Outcome]:
    with warnings.catch_warnings():
        # a verification run reports numbers; vibiso's warnings are not failures here
        warnings.simplefilter("ignore")
        return [run_case(case) for case in (all_cases() if cases is None else cases)]


def cross_code_note() -> str:
    exudyn = cases_crosscode.exudyn_version()
    mystran = cases_crosscode.mystran.mystran_version() if \
        cases_crosscode.mystran.mystran_binary() else None
    return "; ".join([f"Exudyn: {exudyn or 'not installed'}",
                      f"MYSTRAN: {mystran or 'not installed'}"]) + "."


def render(outcomes: list[Outcome]) -> str:
    return markdown(outcomes, cross_code_note())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m vibiso.verification",
                                     description="Run every verification case and write the "
                                                 "verification manual.")
    parser.add_argument("-o", "--output", type=Path, default=None,
                        help="where to write the markdown (default: docs/verification.md)")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 also when the file differs")
    args = parser.parse_args(argv)
    if args.output is None:
        args.output = repository_root() / "docs" / "verification.md"
    outcomes = run_all()
    text = render(outcomes)
    failed = [o for o in outcomes if not o.passed]
    for o in outcomes:
        state = ("skipped: " + o.skipped if o.skipped is not None
                 else "ok" if o.passed else "FAIL" + (f": {o.error}" if o.error else ""))
        print(f"{o.case.id:<10} {o.case.title}: {state}")
        for c in o.checks:
            if not c.passed:
                print(f"    {c.quantity}: reference {c.reference!r}, vibiso {c.value!r}, "
                      f"error {c.error:.3g} > {c.tolerance:.3g}")
    stale = False
    if args.check:
        stale = not args.output.exists() or args.output.read_text() != text
        if stale:
            print(f"{args.output} differs from what this run would write")
    else:
        args.output.write_text(text)
        print(f"wrote {args.output}")
    print(f"{len(outcomes) - len(failed)} passed, {len(failed)} failed")
    return 1 if failed or stale else 0


if __name__ == "__main__":
    sys.exit(main())
