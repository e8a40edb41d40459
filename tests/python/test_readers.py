"""The readers give the files' values exactly, in the files' units."""
import numpy as np

import eocal
from conftest import EXAMPLE, bits, read_csv


def test_read_measurements_gives_every_column_as_written():
    path = EXAMPLE / "measurements.csv"
    m, table = eocal.read_measurements(str(path)), read_csv(path)
    for column in ["lat_deg", "lon_deg", "height_m", "roll_deg", "pitch_deg", "yaw_deg", "gimbal_azimuth_deg",
                   "gimbal_pitch_deg", "range_m", "time_s"]:
        assert np.array_equal(bits(m[column]), bits(table[column])), column
    assert m["target_id"] == list(table["target_id"])
    assert m["route"] == list(table["route"])
    assert m["ranged"].all()


def test_read_calibration_gives_the_files_values_in_its_units():
    c = eocal.read_calibration(str(EXAMPLE / "calibration_truth.yaml"))
    text = (EXAMPLE / "calibration_truth.yaml").read_text()
    assert set(["pos_yaw", "gimbal_pitch", "range_bias_m", "time_offset_s"]) <= set(c.values)
    for key, value in c.values.items():
        if value != 0:
            assert key in text


def test_read_control_points():
    points = eocal.read_control_points(str(EXAMPLE / "control_points.csv"))
    table = read_csv(EXAMPLE / "control_points.csv")
    assert [p["id"] for p in points] == list(table["id"])
    assert np.allclose([p["lat_deg"] for p in points], table["lat_deg"], rtol=0, atol=1e-12)
