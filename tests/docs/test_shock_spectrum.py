"""docs/shock-spectrum.md: its examples run, and its numbers are what the code gives."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

import vibiso

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "shock-spectrum.md"


def _blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", PAGE.read_text(), flags=re.S)


def _flat() -> str:
    return " ".join(PAGE.read_text().split())


def test_srs_example_runs_and_its_table_is_the_code(monkeypatch):
    monkeypatch.chdir(ROOT)
    namespace: dict = {}
    exec(compile(_blocks()[0], str(PAGE), "exec"), namespace)
    text = _flat()
    undamped, q10 = namespace["undamped"], namespace["q10"]
    row = " | ".join(f"{x:.2f}" for x in undamped.acceleration_g)
    assert f"| acceleration, undamped (g) | {row} |" in text
    row = " | ".join(f"{x:.2f}" for x in q10.acceleration_g)
    assert f"| acceleration, Q = 10 (g) | {row} |" in text
    row = " | ".join(f"{x:.3f}" for x in undamped.pseudo_velocity)
    assert f"| pseudo-velocity, undamped (m/s) | {row} |" in text
    # the velocity change the low-frequency pseudo-velocity tends to: 2 A T / pi
    assert f"2 A T / pi = {2 * 15 * 9.81 * 0.011 / math.pi:.3f} m/s" in text
    assert undamped.pseudo_velocity[0] == pytest.approx(2 * 15 * 9.81 * 0.011 / math.pi,
                                                        rel=0.02)


def test_design_check_example_runs_and_its_table_is_the_code(monkeypatch):
    monkeypatch.chdir(ROOT)
    namespace: dict = {}
    exec(compile(_blocks()[1], str(PAGE), "exec"), namespace)
    system, spectra = namespace["system"], namespace["spectra"]
    assert namespace["check"].flags == vibiso.response_spectrum_check(system, spectra).flags
    text = _flat()
    checks = {}
    for rule in ("nrl", "srss", "cqc", "abs"):
        check = vibiso.response_spectrum_check(system, spectra, combination=rule)
        checks[rule] = check
        z = check.direction("z")
        l1 = check.isolators.index("L1")
        cells = [1e3 * np.linalg.norm(check.deflections[z, l1, :3]),
                 check.forces[z, l1, 0] / 1e3, check.body_accelerations_g[z, 0, 2],
                 check.body_accelerations_g[z, 1, 2], 1e3 * np.linalg.norm(check.sway[z, 0])]
        formats = (".1f", ".1f", ".2f", ".2f", ".1f")
        row = " | ".join(format(value, f) for value, f in zip(cells, formats))
        assert f"| {rule} | {row} |" in text, row
    nrl, srss, cqc = checks["nrl"], checks["srss"], checks["cqc"]
    z, y = nrl.direction("z"), nrl.direction("y")
    fractions = nrl.mass_fractions[z]
    f = nrl.frequencies_hz
    top = np.argsort(fractions)[::-1][:2]
    assert (f"the vertical bounce at {f[top[0]]:.2f} Hz ({100 * fractions[top[0]]:.1f} % of the "
            f"mass, `D = 1.5 / (2 pi {f[top[0]]:.2f}) = {1e3 * 1.5 / (2 * math.pi * f[top[0]]):.1f}"
            f" mm`)") in text
    assert f"at {f[top[1]]:.2f} Hz ({100 * fractions[top[1]]:.1f} %)" in text
    assert np.count_nonzero(fractions > 1e-9) == 2  # "two modes take part"
    assert nrl.spectral_displacement[z, top[0]] == pytest.approx(1.5 / (2 * math.pi * f[top[0]]))
    assert f"({len(nrl.flags)} exceedances in all)" in text
    assert len(nrl.exceedances("z")) == 6  # the six lower mounts
    assert f"past its 50 mm ({1e3 * np.linalg.norm(nrl.sway[y, 0]):.1f} mm)" in text
    assert f"by SRSS only the flange, at {1e3 * np.linalg.norm(srss.sway[y, 0]):.1f} mm" in text
    assert len(srss.flags) == 1 and srss.exceedances("y")[0].name == "pipe flange"
    # "CQC is within 0.5 % of SRSS" (vertically, for every quantity)
    for a, b in ((cqc.deflections, srss.deflections), (cqc.forces, srss.forces),
                 (cqc.body_accelerations, srss.body_accelerations)):
        big = b[z] > 1e-6 * b[z].max()
        assert np.abs(a[z][big] / b[z][big] - 1).max() < 5e-3
    assert "CQC is within 0.5 % of SRSS" in text
    assert f"{f[-1]:.2f} Hz" in text and f"{f[0]:.2f} to" in text
