"""The verification manual: every case within tolerance, docs/verification.md as
the command writes it, and a changed physical convention caught by the cases."""

import sys
from pathlib import Path

import numpy as np
import pytest

from vibiso import verification
from vibiso.verification import report

ROOT = Path(__file__).resolve().parents[2]
MANUAL = ROOT / "docs" / "verification.md"


@pytest.fixture(scope="module")
def outcomes():
    return verification.run_all()


def _failures(outcomes):
    lines = []
    for o in outcomes:
        if o.error:
            lines.append(f"{o.case.id}: {o.error}")
        lines += [f"{o.case.id} {c.quantity}: reference {c.reference!r}, vibiso {c.value!r}, "
                  f"error {c.error:.3g} > {c.tolerance:.3g}" for c in o.checks if not c.passed]
    return lines


def test_every_case_is_within_its_tolerance(outcomes):
    assert not _failures(outcomes), "\n".join(_failures(outcomes))
    assert all(o.passed for o in outcomes)


def test_the_manual_has_what_the_issue_asks(outcomes):
    cases = [o.case for o in outcomes]
    assert sum(c.published and not c.id.startswith("VM-X") for c in cases) >= 10
    for c in cases:
        assert c.id and c.title and c.checks and c.source and c.inputs and c.tolerance, c.id
    for o in outcomes:
        assert o.skipped is not None or o.checks, o.case.id


def test_the_page_is_what_the_command_writes(outcomes):
    """docs/verification.md cannot drift: regenerate it with the command when this fails.

    The cross-code section depends on which independent codes (and versions) are
    installed; where they differ from the ones the page was written with, the
    rest of the page must still match exactly."""
    text = verification.render(outcomes)
    committed = MANUAL.read_text()
    if text != committed:
        assert report.strip_cross_code(text) == report.strip_cross_code(committed), (
            "docs/verification.md is stale: run python -m vibiso.verification")
        assert verification.runner.cross_code_note() not in committed, (
            "the cross-code section is stale: run python -m vibiso.verification")


def test_the_command_writes_the_page_and_exits_zero(outcomes, tmp_path, capsys):
    out = tmp_path / "verification.md"
    assert verification.main(["-o", str(out)]) == 0
    assert out.read_text() == verification.render(outcomes)
    assert "0 failed" in capsys.readouterr().out


def test_the_readme_links_the_manual():
    assert "docs/verification.md" in (ROOT / "README.md").read_text()


def _vibiso_modules_with(name):
    return [m for key, m in sorted(sys.modules.items())
            if key.startswith("vibiso") and m is not None and callable(getattr(m, name, None))]


def test_flipping_the_lever_arm_sign_fails_a_case(monkeypatch):
    """The skew (cross-product) matrix with the opposite sign: a point at lever arm r
    would move by x - alpha x r. Natural frequencies cannot see it (it is the same as
    mirroring the rotation coordinates), but signed rotations and moments can."""
    modules = _vibiso_modules_with("skew")
    assert modules, "no vibiso module defines skew(): update this test to the new layout"
    original = modules[0].skew

    def flipped(r):
        return -np.asarray(original(r))

    for module in modules:
        monkeypatch.setattr(module, "skew", flipped)
    failed = {o.case.id for o in verification.run_all() if not o.passed}
    assert failed, "no verification case noticed the flipped lever arm"
    assert {"VM-PUB-01", "VM-PUB-13"} & failed, failed


def test_a_wrong_check_fails_the_command(monkeypatch, tmp_path):
    """The runner's verdict: a case outside its tolerance makes the command exit 1."""
    bad = verification.Case("VM-T-01", "t", "t", "t", "t", "t",
                            lambda: [verification.Check("q", 1.0, 1.1, 1e-3)])
    monkeypatch.setattr(verification.runner, "all_cases", lambda: [bad])
    assert verification.main(["-o", str(tmp_path / "v.md")]) == 1
    assert "**FAIL**" in (tmp_path / "v.md").read_text()


def test_the_opposite_loss_factor_convention_fails_a_case(monkeypatch):
    """K (1 - i eta) instead of K (1 + i eta) with e^{i w t}: magnitudes are the same,
    the phase of the response is not. Simulated through the public Isolator class, so
    that it reaches every code path that reads the loss factor."""
    import vibiso

    original = vibiso.Isolator.__post_init__

    def opposite(self):
        original(self)
        object.__setattr__(self, "loss_factor", -self.loss_factor)

    monkeypatch.setattr(vibiso.Isolator, "__post_init__", opposite)
    failed = {o.case.id for o in verification.run_all() if not o.passed}
    assert "VM-PUB-08" in failed, failed
