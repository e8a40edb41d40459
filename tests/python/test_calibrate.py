"""eocal.calibrate is the program's calibrate: the same file, byte for byte, from the same inputs and
options; from arrays, the same estimate as from the file they were read from; its failures and bad
input raise as documented."""
import os
import subprocess

import numpy as np
import pytest

import eocal
from conftest import EXAMPLE, run_eocal

MEASUREMENTS = str(EXAMPLE / "measurements.csv")
CONTROL_POINTS = str(EXAMPLE / "control_points.csv")
BINARY = os.path.abspath(os.environ["EOCAL_BINARY"])  # the tests change directory


def programs_file(command, directory):
    """The calibration file `eocal` writes, run with `command` and -o cal.yaml in `directory`."""
    r = subprocess.run([BINARY, *command, "-o", "cal.yaml"], cwd=directory,
                       capture_output=True, text=True)
    return r, (directory / "cal.yaml")


@pytest.mark.parametrize("options", [
    {},
    {"estimate": "auto", "holdout_routes": ["L4"], "loss": "cauchy"},
    {"method": "nonlinear", "estimate": ["pos_yaw", "pos_pitch", "pos_roll", "gimbal_azimuth", "gimbal_pitch",
                                      "range_bias_m"]},
])
def test_to_yaml_writes_the_programs_file_byte_for_byte(tmp_path, monkeypatch, options):
    result = eocal.calibrate(MEASUREMENTS, CONTROL_POINTS, **options)
    (tmp_path / "module").mkdir()
    (tmp_path / "program").mkdir()
    monkeypatch.chdir(tmp_path / "module")
    result.to_yaml("cal.yaml")
    r, programs = programs_file(result.command, tmp_path / "program")
    assert r.returncode == 0, r.stderr
    ours = (tmp_path / "module" / "cal.yaml").read_bytes()
    assert ours == programs.read_bytes()
    # The digests recorded are of the files given.
    assert result.document["inputs"]["measurements"]["path"] == MEASUREMENTS
    # write_calibration writes the same file.
    eocal.write_calibration(result, tmp_path / "module" / "again.yaml")
    assert eocal.read_calibration(str(tmp_path / "module" / "again.yaml")).values == \
        eocal.read_calibration(str(programs)).values


def test_from_arrays_the_estimate_is_the_files_bit_for_bit():
    from_file = eocal.calibrate(MEASUREMENTS, CONTROL_POINTS, holdout_routes=["L4"]).document
    arrays = eocal.read_measurements(MEASUREMENTS)
    from_arrays = eocal.calibrate(arrays, CONTROL_POINTS, holdout_routes=["L4"]).document
    for key in ("parameters_deg", "std_deg", "correlation", "holdout", "fit", "status", "outliers"):
        assert from_arrays[key] == from_file[key], key
    measurements = from_arrays["inputs"]["measurements"]
    assert measurements["path"] == "<arrays>"
    assert measurements["rows"] == len(arrays["target_id"])
    assert len(measurements["sha256"]) == 64
    assert measurements["sha256"] != from_file["inputs"]["measurements"]["sha256"]


def test_a_changed_array_changes_the_estimate_and_the_digest():
    arrays = eocal.read_measurements(MEASUREMENTS)
    before = eocal.calibrate(arrays, CONTROL_POINTS).document
    arrays["gimbal_azimuth_deg"] = arrays["gimbal_azimuth_deg"] + 0.1
    after = eocal.calibrate(arrays, CONTROL_POINTS).document
    # The gimbal azimuth's offset moves by the 0.1 deg added (less than its std of the sum with yaw).
    shift = after["parameters_deg"]["gimbal_azimuth"] + after["parameters_deg"]["pos_yaw"] - \
        (before["parameters_deg"]["gimbal_azimuth"] + before["parameters_deg"]["pos_yaw"])
    assert shift == pytest.approx(-0.1, abs=0.01)
    assert after["inputs"]["measurements"]["sha256"] != before["inputs"]["measurements"]["sha256"]


def test_a_failed_calibration_raises_calibration_failed_holding_the_result(tmp_path, monkeypatch):
    # Noise on the range alone: no residual can be whitened, the nonlinear solve cannot run.
    noise = tmp_path / "noise.yaml"
    noise.write_text("format: eocal-noise/1\n"
                     "noise: {lat_deg: 0, lon_deg: 0, height_m: 0, roll_deg: 0, pitch_deg: 0, yaw_deg: 0,\n"
                     "        gimbal_azimuth_deg: 0, gimbal_pitch_deg: 0, range_m: 5}\n")
    with pytest.raises(eocal.CalibrationFailed) as raised:
        eocal.calibrate(MEASUREMENTS, CONTROL_POINTS, noise=noise, write_failed=True)
    assert str(raised.value).startswith("calibration failed: the nonlinear estimate failed")
    result = raised.value.result
    assert result.status == "failed" and not result.usable
    (tmp_path / "module").mkdir()
    (tmp_path / "program").mkdir()
    monkeypatch.chdir(tmp_path / "module")
    result.to_yaml("cal.yaml")
    r, programs = programs_file(result.command, tmp_path / "program")
    assert r.returncode == 1
    assert "eocal: calibration failed: the nonlinear estimate failed" in r.stderr
    assert (tmp_path / "module" / "cal.yaml").read_bytes() == programs.read_bytes()
    # And geolocate refuses it, as the program does.
    with pytest.raises(eocal.CalibrationFailed):
        eocal.geolocate(eocal.read_measurements(MEASUREMENTS), eocal.read_calibration("cal.yaml"))


def test_bad_input_raises_input_error_with_the_programs_message(tmp_path):
    with pytest.raises(eocal.InputError, match="--loss"):
        eocal.calibrate(MEASUREMENTS, CONTROL_POINTS, loss="quadratic")
    with pytest.raises(eocal.InputError, match="--control-points is required"):
        eocal.calibrate(MEASUREMENTS)
    missing = tmp_path / "none.csv"
    r = run_eocal("calibrate", "--measurements", MEASUREMENTS, "--control-points", missing, "-o", tmp_path / "c.yaml")
    assert r.returncode == 2
    with pytest.raises(eocal.InputError) as raised:
        eocal.calibrate(MEASUREMENTS, missing)
    assert str(raised.value) == r.stderr.strip()[len("eocal: error: "):]
    arrays = eocal.read_measurements(MEASUREMENTS)
    arrays["gimbal_pitch_deg"][7] = 400.0
    with pytest.raises(eocal.InputError, match=r"measurements\['gimbal_pitch_deg'\]\[7\] = 400"):
        eocal.calibrate(arrays, CONTROL_POINTS)
    arrays = eocal.read_measurements(MEASUREMENTS)
    arrays["target_id"][3] = "P99"
    with pytest.raises(eocal.InputError, match="P99 .1 row, first line 3.*--ignore-unknown-targets"):
        eocal.calibrate(arrays, CONTROL_POINTS)
    del arrays["target_id"]
    with pytest.raises(eocal.InputError, match="no 'target_id' column"):
        eocal.calibrate(arrays, CONTROL_POINTS)


def test_arrays_of_radians_are_refused_as_the_program_refuses_them():
    arrays = eocal.read_measurements(MEASUREMENTS)
    for column in ("roll_deg", "pitch_deg", "yaw_deg", "gimbal_azimuth_deg", "gimbal_pitch_deg"):
        arrays[column] = np.radians(arrays[column])
    with pytest.raises(eocal.InputError, match="radians"):
        eocal.calibrate(arrays, CONTROL_POINTS)


def test_a_model_failure_gives_the_programs_advice_which_reruns_with_estimate_auto(tmp_path, monkeypatch):
    # The modern flight (a latency, a range bias, a lever arm) calibrated for the five angles alone.
    flight = tmp_path / "flight"
    r = run_eocal("simulate", EXAMPLE.parent / "modern_flight.yaml", "-o", flight, "--raw")
    assert r.returncode == 0, r.stderr
    noise = str(EXAMPLE.parent / "noise_modern.yaml")
    with pytest.raises(eocal.CalibrationFailed) as raised:
        eocal.calibrate(str(flight / "measurements.csv"), str(flight / "control_points.csv"), noise=noise,
                        write_failed=True)
    assert str(raised.value).startswith("model failure: ")
    result = raised.value.result
    assert result.status == "model failure"
    (tmp_path / "module").mkdir()
    (tmp_path / "program").mkdir()
    monkeypatch.chdir(tmp_path / "module")
    result.to_yaml("cal.yaml")
    command_line = [line for line in (tmp_path / "module" / "cal.yaml").read_text().splitlines()
                    if line.startswith("  command: ")]
    assert len(command_line) == 1 and "-o cal.yaml" in command_line[0] and "--estimate auto" in command_line[0]
    r, programs = programs_file(result.command, tmp_path / "program")
    assert r.returncode == 1
    assert (tmp_path / "module" / "cal.yaml").read_bytes() == programs.read_bytes()
    # The advice, as Python options, calibrates.
    fixed = eocal.calibrate(str(flight / "measurements.csv"), str(flight / "control_points.csv"), noise=noise,
                            estimate="auto")
    assert fixed.status.startswith("calibrated")
