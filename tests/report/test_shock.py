"""The report's shock section: present only with [[shock]] cases, its numbers the API's."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import vibiso
from vibiso.model.points import Point
from vibiso.model.pulses import Pulse
from vibiso.model.shock import ShockCase
from vibiso.model.units import GRAVITY
from vibiso.report import SECTIONS
from vibiso.report.shock import section

pytest.importorskip("jinja2")


def _system():
    system = vibiso.load("examples/paper_rafted.toml")
    isolators = tuple(dataclasses.replace(iso, max_shock_deflection=0.016)
                      for iso in system.isolators)
    return dataclasses.replace(
        system, isolators=isolators,
        points=(Point("pipe <flange>", "machine", [1.0, 0.5, 0.75], sway_space=1.0),),
        shock=(ShockCase("drop", Pulse("half-sine", 15, 0.011), "z", end_s=0.3),))


def test_listed_and_absent_without_cases():
    assert section in SECTIONS
    rafted = vibiso.load("examples/paper_rafted.toml")
    assert section(rafted, vibiso.Plan(rafted)) is None


def test_section_shows_the_results_and_flags_the_exceedances():
    system = _system()
    result = vibiso.run_shock_cases(system)[0]
    part = section(system, vibiso.Plan(system))
    assert part.id == "shock"
    flagged = part.html.count('class="flagged"')
    # one row per exceedance, one per isolator exceeding it, none for the point
    names = {x.name for x in result.exceedances}
    assert names and flagged == len(result.exceedances) + len(names)
    assert "pipe &lt;flange&gt;" in part.html
    assert f"{abs(result.peak('absolute acceleration', 'machine.z').value) / GRAVITY:+.4g}" \
        in part.html
    acc = part.figures["shock-0-acc"]
    machine_z = next(t for t in acc["data"] if t["name"] == "machine.z")
    stride = max(1, int(np.ceil(len(result.times_s) / 2000)))
    np.testing.assert_allclose(machine_z["y"], result.motion("machine.z", kind="acceleration")
                               [::stride] / GRAVITY)
    for fig_id in part.figures:
        assert f'id="{fig_id}"' in part.html
