"""Every shipped example loads, and gives numbers checked independently."""

import numpy as np
import pytest

import vibiso
from tests.conftest import EXAMPLES

G = 9.81


def test_every_example_loads_and_has_no_rigid_body_mode():
    files = sorted(EXAMPLES.glob("*.toml"))
    assert len(files) >= 4
    for path in files:
        system = vibiso.load(path)
        assert vibiso.solve_modes(system).frequencies_hz.min() > 0, path.name


@pytest.fixture(scope="module")
def genset():
    return vibiso.load(EXAMPLES / "genset_on_raft.toml")


def test_genset_vertical_modes_are_the_two_mass_closed_form(genset):
    """Vertical mounts symmetric about both CoGs: z decouples into m0-K1-m1-K2-ground."""
    m0, m1, k1, k2 = 3000.0, 1500.0, 6 * 1.26e6, 4 * 1.2e6
    a, b, c = m0 * m1, -(k1 * m1 + (k1 + k2) * m0), k1 * k2
    w2 = (-b + np.array([-1, 1]) * np.sqrt(b * b - 4 * a * c)) / (2 * a)
    modes = vibiso.solve_modes(genset)
    z = [k for k, text in enumerate(modes.descriptions) if text.startswith("z translation")]
    np.testing.assert_allclose(modes.frequencies_hz[z], np.sqrt(w2) / (2 * np.pi), rtol=1e-12)


def test_genset_static_loads_share_the_weight_equally(genset):
    gravity = vibiso.solve_static(genset)[0]
    for iso in gravity.isolators:
        share = 3000 * G / 6 if iso.name.startswith("U") else 4500 * G / 4
        k = 1.26e6 if iso.name.startswith("U") else 1.2e6
        assert iso.axial_load == pytest.approx(share, rel=1e-10)
        assert iso.translation == pytest.approx(share / k, rel=1e-10)
        assert iso.flags == ()


def test_genset_forcing_frequencies_from_rpm(genset):
    checks = vibiso.check_forcing(genset)
    assert [c.forcing.frequency_hz for c in checks] == pytest.approx([50.0, 50.0, 25.0, 20.0])
    # the idle order lies between the raft modes and must be warned about
    assert checks[3].warnings
