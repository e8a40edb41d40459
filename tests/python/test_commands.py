"""eocal.locate, compare, plan and run are the program's commands: the same outputs, read back."""
import json

import numpy as np
import pytest

import eocal
from conftest import EXAMPLE, SOURCE, bits, read_csv, run_eocal

MEASUREMENTS = str(EXAMPLE / "measurements.csv")
CONTROL_POINTS = str(EXAMPLE / "control_points.csv")


@pytest.fixture(scope="module")
def calibration(tmp_path_factory):
    path = tmp_path_factory.mktemp("cal") / "cal.yaml"
    eocal.calibrate(MEASUREMENTS, CONTROL_POINTS).to_yaml(str(path))
    return path


def test_locate_gives_the_programs_targets(tmp_path, calibration):
    ours = eocal.locate(MEASUREMENTS, calibration, control_points=CONTROL_POINTS)
    r = run_eocal("locate", "--measurements", MEASUREMENTS, "--calibration", calibration, "--control-points",
                  CONTROL_POINTS, "-o", tmp_path / "t.csv")
    assert r.returncode == 0, r.stderr
    programs = read_csv(tmp_path / "t.csv")
    assert list(ours) == list(programs.dtype.names)
    assert ours["target_id"] == [str(v) for v in programs["target_id"]]
    for column in ("lat_deg", "lon_deg", "height_m", "ce90_m"):
        assert (bits(ours[column]) == bits(programs[column])).all(), column


def test_compare_and_plan_give_the_programs_reports(tmp_path, calibration):
    later = tmp_path / "later.yaml"
    eocal.calibrate(MEASUREMENTS, CONTROL_POINTS, holdout_routes=["L4"]).to_yaml(str(later))
    ours = eocal.compare(calibration, later)
    r = run_eocal("compare", calibration, later, "--json", tmp_path / "c.json")
    assert r.returncode in (0, 1), r.stderr
    assert ours == json.loads((tmp_path / "c.json").read_text())
    scenario = SOURCE / "examples" / "modern_flight.yaml"
    ours = eocal.plan(scenario, seed=3)
    r = run_eocal("plan", scenario, "--seed", 3, "--json", tmp_path / "p.json")
    assert r.returncode == 0, r.stderr
    assert ours == json.loads((tmp_path / "p.json").read_text())


def test_run_is_the_program_and_its_errors_are_the_programs(tmp_path):
    text = eocal.run(["geolocate", "--measurements", MEASUREMENTS, "-o", str(tmp_path / "t.csv")])
    r = run_eocal("geolocate", "--measurements", MEASUREMENTS, "-o", tmp_path / "p.csv")
    assert text == r.stdout.replace(str(tmp_path / "p.csv"), str(tmp_path / "t.csv"))
    assert (tmp_path / "t.csv").read_bytes() == (tmp_path / "p.csv").read_bytes()
    missing = tmp_path / "none.csv"
    r = run_eocal("locate", "--measurements", missing, "-o", tmp_path / "x.csv")
    assert r.returncode == 2
    with pytest.raises(eocal.InputError) as raised:
        eocal.locate(missing)
    assert str(raised.value) == r.stderr.strip()[len("eocal: error: "):]
    with pytest.raises(eocal.InputError, match="--no-such-option"):
        eocal.plan(SOURCE / "examples" / "modern_flight.yaml", no_such_option=1)
