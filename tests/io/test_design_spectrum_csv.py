"""Design shock spectra read from CSV, through the one CSV reader."""

from __future__ import annotations

import math

import pytest

from vibiso.errors import ModelError
from vibiso.io.design_spectrum_csv import read_design_spectra
from vibiso.model.units import GRAVITY


def test_one_column_per_direction(tmp_path):
    path = tmp_path / "spectrum.csv"
    path.write_text("frequency_hz,acceleration_g_z,velocity_m_s_y,displacement_mm_x\n"
                    "1,0.8,0.5,20\n10,30,1.5,10\n")
    z, y, x = read_design_spectra(path)
    assert (z.direction, z.kind, y.kind, x.kind) == ("z", "acceleration", "velocity",
                                                      "displacement")
    w = 2 * math.pi * 10.0
    assert z.displacement([10.0])[0] == pytest.approx(30 * GRAVITY / w**2, rel=1e-12)
    assert y.displacement([10.0])[0] == pytest.approx(1.5 / w, rel=1e-12)
    assert x.displacement([1.0])[0] == pytest.approx(0.020, rel=1e-12)
    assert z.source == str(path) and z.outside == "error"
    (clamped, *_) = read_design_spectra(path, outside="clamp")
    assert clamped.displacement([100.0])[0] == pytest.approx(30 * GRAVITY / (10 * w) ** 2)


@pytest.mark.parametrize(("text", "match"), [
    ("frequency_hz,acceleration_g_w\n1,1\n2,2\n",
     r'spectrum.csv: unknown column "acceleration_g_w" \(did you mean "acceleration_g_'),
    ("frequency_hz,acceleration_g_z,velocity_m_s_z\n1,1,1\n2,2,2\n",
     r"direction z has 2 columns \(acceleration_g_z, velocity_m_s_z\)"),
    ("frequency_hz\n1\n2\n", r"no spectrum column"),
    ("frequency_hz,acceleration_g_z\n1,1\n2,-2\n",
     r"column acceleration_g_z: values: values must be > 0"),
    ("frequency_hz,acceleration_g_z\n2,1\n1,2\n", r"increase strictly"),
    ("frequency_hz,acceleration_g_z\n1,1\n2,x\n", r'line 3, column acceleration_g_z: "x" is not'),
])
def test_bad_files_name_the_file_and_what_is_wrong(tmp_path, text, match):
    path = tmp_path / "spectrum.csv"
    path.write_text(text)
    with pytest.raises(ModelError, match=match):
        read_design_spectra(path)
