"""Forcing frequencies: resonance warnings only for excited modes, isolation by closed form."""

import numpy as np
import pytest

import vibiso
from vibiso.analysis.forcing import check_forcing
from vibiso.model.cases import Forcing


def test_isolation_of_a_mass_on_a_spring_is_the_closed_form():
    m, k = 100.0, 4e5
    fn = np.sqrt(k / m) / (2 * np.pi)
    system = vibiso.System((vibiso.RigidBody("m", m, [1, 1, 1]),),
                           (vibiso.Isolator("k", "m", [0, 0, 0], [k, 2 * k, 3 * k, 1, 2, 3]),))
    (check,) = check_forcing(system, Forcing("3 x f_n", 3 * fn, "m.Fz", amplitude=250.0))
    assert check.transmissibility == pytest.approx(1 / 8, rel=1e-12)  # |1 / (1 - 9)|
    assert check.isolation_db == pytest.approx(20 * np.log10(8), rel=1e-12)
    assert check.transmitted == pytest.approx(250 / 8, rel=1e-12)
    assert check.resonant == []


def test_warns_only_for_modes_the_load_excites(single_stage):
    modes = vibiso.solve_modes(single_stage)
    z_mode = 2  # 11.11 Hz: z translation; rz at 15.88 Hz is inside the band too
    f = 1.1 * modes.frequencies_hz[z_mode]
    (check,) = check_forcing(single_stage, Forcing("blade pass", f, "machine.Fz"), modes=modes)
    in_band = [k for k, fk in enumerate(modes.frequencies_hz)
               if 1 / np.sqrt(2) <= f / fk <= np.sqrt(2)]
    assert len(in_band) > 1
    assert [mode for mode, *_ in check.resonant] == [z_mode]
    assert check.warnings[0].startswith("blade pass at 12.22 Hz is near mode 3 at 11.11 Hz")
    assert [mode for mode, *_ in check.nearest] == [2, 3]


def test_rpm_and_order_from_the_model_file():
    data = {"bodies": [{"name": "m", "mass": 10.0, "inertia": [1.0, 1.0, 1.0]}],
            "isolators": [{"name": "k", "body_a": "m", "point_a": [0, 0, 0],
                           "stiffness": [1e4] * 6}],
            "forcing": [{"name": "2nd order", "rpm": 1500.0, "order": 2.0,
                         "input": {"m.Fz": 1.0, "m.Mx": 0.5}, "band": [0.8, 1.25]}]}
    (forcing,) = vibiso.load(data).forcing
    assert forcing.frequency_hz == pytest.approx(50.0)
    assert forcing.band == (0.8, 1.25)
    assert forcing.excitation == {"m.Fz": 1.0, "m.Mx": 0.5}


@pytest.mark.parametrize(("entry", "message"), [
    ({"input": "m.Fz"}, r'forcing\[0\] "f".frequency_hz: give exactly one of frequency_hz'),
    ({"input": "m.Fz", "frequency_hz": 5.0, "rpm": 300.0}, r"give exactly one"),
    ({"input": "m.Fz", "frequency_hz": 5.0, "order": 2.0}, r"forcing\[0\] \"f\".order: order "
                                                           r"goes with rpm"),
    ({"input": "m.Fw", "frequency_hz": 5.0}, r'forcing\[0\] "f".input: unknown input "m.Fw"'),
    ({"input": {"m.Fz": 1.0, "n.Fz": 1.0}, "frequency_hz": 5.0},
     r'forcing\[0\] "f".input.n.Fz: unknown input'),
    ({"input": "m.Fz", "frequency_hz": -5.0}, r"frequency_hz: must be > 0"),
    ({"input": "m.Fz", "frequency_hz": 5.0, "band": [1.2, 2.0]}, r"band: expected \[low, high\]"),
])
def test_bad_forcing_entries(entry, message):
    data = {"bodies": [{"name": "m", "mass": 10.0, "inertia": [1.0, 1.0, 1.0]}],
            "forcing": [{"name": "f", **entry}]}
    with pytest.raises(vibiso.ModelError, match=message):
        vibiso.load(data)


def test_bad_load_case_entries():
    data = {"bodies": [{"name": "m", "mass": 10.0, "inertia": [1.0, 1.0, 1.0]}],
            "load_cases": [{"name": "shock", "acceleration": [0, 30.0]}]}
    with pytest.raises(vibiso.ModelError, match=r'load_cases\[0\] "shock".acceleration: '
                                                r"expected 3 values, got 2 values"):
        vibiso.load(data)
    data["load_cases"] = [{"name": "torque", "loads": {"m.Tz": 5.0}}]
    with pytest.raises(vibiso.ModelError, match=r'load_cases\[0\] "torque".loads.m.Tz: unknown'):
        vibiso.load(data)
