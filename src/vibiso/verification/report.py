"""docs/verification.md from the outcomes: deterministic, so that it is
regenerated identically and a test can tell when it has drifted.

Values are printed to 6 significant digits and errors to 2, with every error
below a floor printed as "< floor" (1e-9, or a power of ten within 1 % of a looser
tolerance, and never above the tolerance): the digits that could differ between BLAS builds
or numpy versions never reach the file, while the pass/fail judgement uses the
full values.
"""

from __future__ import annotations

import math

from .case import Check, Outcome

ERROR_FLOOR = 1e-9
CROSS_BEGIN = "<!-- cross-code: regenerated with the independent codes installed -->"
CROSS_END = "<!-- end of cross-code -->"

SECTIONS = [
    ("VM-PAP", "The paper's examples",
     "Reference numbers printed in the paper the engine implements."),
    ("VM-CF", "Closed forms and conservation laws",
     "References derived by hand for the project (they are also in the test suite)."),
    ("VM-PUB", "Published cases",
     "Textbook examples and classical published results from outside the project."),
]


def value(x: float) -> str:
    if x != x:
        return "nan"
    if x == 0:
        return "0"
    text = f"{x:.6g}"
    return "0" if text in ("-0", "0") else text


def floor(check: Check) -> float:
    """Errors below this print as "< floor": 1e-9, or a power of ten at most 1 % of the
    tolerance where that is larger (a search or a numerical derivative's last digits)."""
    if check.tolerance <= 0:
        return ERROR_FLOOR
    level = max(ERROR_FLOOR, 10.0 ** math.floor(math.log10(check.tolerance / 100)))
    # never above the tolerance itself: "< 1e-09" against a tolerance of 1e-12 would not
    # say that the case passed
    return min(level, 10.0 ** math.floor(math.log10(check.tolerance)))


def error(check: Check) -> str:
    e = check.error
    if e != e:
        return "nan"
    if e < floor(check):
        return f"< {floor(check):.0e}"
    return f"{e:.1e}"


def tolerance(t: float) -> str:
    return f"{t:.2g}"


def _escape(text: str) -> str:
    return text.replace("|", "\\|")


def _case(outcome: Outcome) -> list[str]:
    case = outcome.case
    status = ("skipped" if outcome.skipped is not None
              else "pass" if outcome.passed else "**FAIL**")
    lines = [f"### {case.id}: {case.title}", "",
             f"- **Checks:** {case.checks}",
             f"- **Source:** {case.source}",
             f"- **Inputs:** {case.inputs}",
             f"- **Tolerance:** {case.tolerance}",
             f"- **Result:** {status}", ""]
    if outcome.skipped is not None:
        lines += [f"Skipped: {outcome.skipped}.", ""]
        return lines
    if outcome.error is not None:
        lines += [f"Error: `{outcome.error}`", ""]
        return lines
    lines += ["| quantity | unit | reference | vibiso | error | tolerance | |",
              "|---|---|---:|---:|---:|---:|---|"]
    for c in outcome.checks:
        kind = "" if c.reference != 0 else (f" (abs. / {value(c.scale)})" if c.scale else
                                            " (abs.)")
        shown = "~0" if c.reference == 0 and c.error < floor(c) else value(c.value)
        lines.append(f"| {_escape(c.quantity)} | {c.unit} | {value(c.reference)} | "
                     f"{shown} | {error(c)}{kind} | {tolerance(c.tolerance)} | "
                     f"{'ok' if c.passed else '**FAIL**'} |")
    lines.append("")
    return lines


def _count(outcomes: list[Outcome]) -> str:
    checks = sum(len(o.checks) for o in outcomes)
    failed = [o.case.id for o in outcomes if not o.passed]
    skipped = [o.case.id for o in outcomes if o.skipped is not None]
    text = f"{len(outcomes)} cases, {checks} compared quantities"
    text += f"; failed: {', '.join(failed)}" if failed else "; all within tolerance"
    if skipped:
        text += f"; skipped: {', '.join(skipped)}"
    return text


def markdown(outcomes: list[Outcome], cross_code_note: str) -> str:
    own = [o for o in outcomes if not o.case.id.startswith("VM-X")]
    cross = [o for o in outcomes if o.case.id.startswith("VM-X")]
    published = sum(o.case.published for o in own)
    lines = [
        "# Verification manual",
        "",
        "Every case below compares a number vibiso computes with a reference that does not",
        "come from vibiso: a table of the paper the engine implements, a textbook example or",
        "closed form, a published result, or another code. No reference is a number vibiso",
        "printed. Regenerate this page, and see every case's error against its tolerance, with",
        "",
        "```sh",
        "python -m vibiso.verification            # writes docs/verification.md",
        "```",
        "",
        "It exits non-zero when any case is outside its tolerance, and the test suite",
        "(`tests/verification/test_verification.py`) fails when this page differs from what",
        "the command writes, so the page cannot drift from the code. Errors are relative,",
        "|vibiso - reference| / |reference|, except where the reference is zero (marked abs.,",
        "divided by the scale shown). Values are rounded to 6 significant digits here; the",
        "pass/fail judgement uses the full values.",
        "",
        f"**Summary:** {_count(own)}; {published} published cases from outside the project, "
        "and the cross-code cases below.",
        "",
    ]
    placed: set[int] = set()
    for prefix, title, blurb in SECTIONS:
        part = [o for o in own if o.case.id.startswith(prefix + "-")]
        placed.update(id(o) for o in part)
        lines += [f"## {title}", "", blurb, ""]
        for outcome in part:
            lines += _case(outcome)
    others = [o for o in own if id(o) not in placed]
    if others:
        lines += ["## Other cases", ""]
        for outcome in others:
            lines += _case(outcome)
    lines += [CROSS_BEGIN, "", "## Cross-code cases", "",
              "The same models solved in an independent open code, when it is installed; "
              "skipped, saying why, otherwise.", "",
              f"{cross_code_note}", "", f"**Summary:** {_count(cross)}.", ""]
    for outcome in cross:
        lines += _case(outcome)
    lines += [CROSS_END, "",
              "## Not reproduced", "",
              "The paper's text names a rafted mode with \"coupled motion in the y and α "
              "directions\" at 7.53 Hz; vibiso's mode of that description is at 7.41 Hz while "
              "the two z modes of the same paragraph match to the printed digits "
              "(`tests/reference/README.md` says why this is left as found). It is not a "
              "case here.", ""]
    return "\n".join(lines)


def strip_cross_code(text: str) -> str:
    """The page without its cross-code section (which depends on what is installed)."""
    head, _, rest = text.partition(CROSS_BEGIN)
    _, _, tail = rest.partition(CROSS_END)
    return head + tail
