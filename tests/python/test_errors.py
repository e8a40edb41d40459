"""Every error path raises the documented exception with the program's message."""
import pytest

import eocal
from conftest import EXAMPLE, SOURCE, run_eocal

HEADER = "lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,gimbal_pitch_deg,range_m\n"


def programs_message(*args):
    r = run_eocal(*args)
    assert r.returncode == 2
    line = r.stderr.strip()
    assert line.startswith("eocal: error: ") and "\n" not in line
    return line[len("eocal: error: "):]


def test_a_bad_measurements_file_raises_input_error_with_the_programs_line(tmp_path):
    bad = tmp_path / "m.csv"
    bad.write_text(HEADER + "44.9,124.5,3000,0,0,0,10,40,4000\n95,124.5,3000,0,0,0,10,40,4000\n")
    message = programs_message("geolocate", "--measurements", bad, "-o", tmp_path / "t.csv")
    assert "m.csv:3:1" in message
    with pytest.raises(eocal.InputError) as raised:
        eocal.read_measurements(str(bad))
    assert str(raised.value) == message


def test_a_missing_file_raises_input_error_naming_it(tmp_path):
    missing = tmp_path / "none.csv"
    message = programs_message("geolocate", "--measurements", missing, "-o", tmp_path / "t.csv")
    with pytest.raises(eocal.InputError) as raised:
        eocal.read_measurements(str(missing))
    assert str(raised.value) == message


def test_a_bad_calibration_file_raises_input_error_with_the_programs_line(tmp_path):
    bad = tmp_path / "c.yaml"
    bad.write_text("format: eocal-calibration/2\nmethod: nonlinear\nparameters_deg: { pos_yaw: abc }\n")
    message = programs_message("geolocate", "--measurements", EXAMPLE / "measurements.csv", "--calibration", bad,
                               "-o", tmp_path / "t.csv")
    with pytest.raises(eocal.InputError) as raised:
        eocal.read_calibration(str(bad))
    assert str(raised.value) == message


def test_a_failed_calibration_is_refused_as_the_program_refuses_it(tmp_path):
    text = (SOURCE / "tests" / "fuzz" / "corpus" / "calibration" / "with_verdict.yaml").read_text()
    failed = tmp_path / "failed.yaml"
    failed.write_text(text.replace("status: calibrated with warnings", "status: failed"))
    r = run_eocal("geolocate", "--measurements", EXAMPLE / "measurements.csv", "--calibration", failed,
                  "-o", tmp_path / "t.csv")
    assert r.returncode == 1
    calibration = eocal.read_calibration(str(failed))
    assert calibration.status == "failed"
    with pytest.raises(eocal.CalibrationFailed) as raised:
        eocal.geolocate(eocal.read_measurements(str(EXAMPLE / "measurements.csv")), calibration)
    assert str(raised.value) in r.stderr


def test_input_error_is_a_value_error():
    assert issubclass(eocal.InputError, ValueError)
    assert issubclass(eocal.CalibrationFailed, RuntimeError)


def test_a_file_of_radians_in_degree_columns_is_refused_with_the_programs_message(tmp_path):
    rows = [HEADER.strip()] + [f"44.9,124.5,3000,0.01,0.02,{1.5 + 0.01 * k},{0.3 + 0.1 * k},0.7,4000" for k in range(20)]
    bad = tmp_path / "radians.csv"
    bad.write_text("\n".join(rows) + "\n")
    message = programs_message("geolocate", "--measurements", bad, "-o", tmp_path / "t.csv")
    assert "look like radians" in message
    with pytest.raises(eocal.InputError) as raised:
        eocal.read_measurements(str(bad))
    assert str(raised.value) == message
