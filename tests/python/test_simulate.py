"""eocal.simulate is the program's simulate (the same files, from a path or from the same scenario as a
dict), and the example notebook runs headless and shows the calibration working on held-out routes."""
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import eocal
from conftest import SOURCE, bits, run_eocal

EXAMPLES = SOURCE / "examples"
FILES = ("measurements.csv", "control_points.csv", "truth.yaml")

# A short flight of paper_simulation.yaml's, as a dict and as the YAML the program reads.
SCENARIO = {
    "format": "eocal-scenario/1", "name": "short", "seed": 3132, "speed_mps": 60, "turn_s": 60,
    "truth_deg": {"pos_yaw": 0.3, "pos_pitch": -0.05, "pos_roll": 0.2, "gimbal_azimuth": -0.2, "gimbal_pitch": 0.1},
    "noise": {"lat_deg": 0.0001, "lon_deg": 0.00012, "height_m": 10, "roll_deg": 0.02, "pitch_deg": 0.02,
              "yaw_deg": 0.05, "gimbal_azimuth_deg": 0.027, "gimbal_pitch_deg": 0.027, "range_m": 5},
    "control_points": [{"id": "CP", "lat_deg": 33.980849, "lon_deg": 107.523239, "height_m": 3132.10, "sigma_m": 0}],
    "segments": [
        {"route": "N", "use": "solve", "target": "CP", "height_m": 6132.1, "count": 16,
         "line": {"from": [34.0078, 107.4590], "to": [34.0078, 107.5875], "direction": "forward"}},
        {"route": "OR", "use": "solve", "target": "CP", "height_m": 6132.1, "count": 32,
         "orbit": {"centre": [33.980849, 107.523239], "radius_m": 3000, "direction": "clockwise"}},
    ],
}
SCENARIO_YAML = """format: eocal-scenario/1
name: short
seed: 3132
speed_mps: 60
turn_s: 60
truth_deg: { pos_yaw: 0.3, pos_pitch: -0.05, pos_roll: 0.2, gimbal_azimuth: -0.2, gimbal_pitch: 0.1 }
noise: { lat_deg: 0.0001, lon_deg: 0.00012, height_m: 10, roll_deg: 0.02, pitch_deg: 0.02,
         yaw_deg: 0.05, gimbal_azimuth_deg: 0.027, gimbal_pitch_deg: 0.027, range_m: 5 }
control_points:
  - { id: CP, lat_deg: 33.980849, lon_deg: 107.523239, height_m: 3132.10, sigma_m: 0 }
segments:
  - { route: N, use: solve, target: CP, height_m: 6132.1, count: 16,
      line: { from: [34.0078, 107.4590], to: [34.0078, 107.5875], direction: forward } }
  - { route: OR, use: solve, target: CP, height_m: 6132.1, count: 32,
      orbit: { centre: [33.980849, 107.523239], radius_m: 3000, direction: clockwise } }
"""


def test_simulate_writes_the_programs_files_and_returns_them_read(tmp_path):
    flight = eocal.simulate(EXAMPLES / "modern_flight.yaml", seed=7, output=tmp_path / "module")
    r = run_eocal("simulate", EXAMPLES / "modern_flight.yaml", "-o", tmp_path / "program", "--seed", 7)
    assert r.returncode == 0, r.stderr
    for name in FILES:
        assert (tmp_path / "module" / name).read_bytes() == (tmp_path / "program" / name).read_bytes(), name
    assert flight["summary"] == r.stdout.replace(str(tmp_path / "program"), str(tmp_path / "module"))
    programs = eocal.read_measurements(str(tmp_path / "program" / "measurements.csv"))
    assert (bits(flight["measurements"]["gimbal_azimuth_deg"]) == bits(programs["gimbal_azimuth_deg"])).all()
    assert flight["measurements"]["target_id"] == programs["target_id"]
    assert [p["id"] for p in flight["control_points"]] == ["A", "B", "C"]
    assert flight["truth"]["range_bias_m"] != 0 and flight["folder"] == str(tmp_path / "module")
    # Another seed, another flight; no folder given, none kept.
    other = eocal.simulate(EXAMPLES / "modern_flight.yaml", seed=8)
    assert other["folder"] is None
    assert not (bits(other["measurements"]["gimbal_azimuth_deg"]) == bits(programs["gimbal_azimuth_deg"])).all()


def test_a_scenario_given_as_a_dict_flies_as_its_yaml_does(tmp_path):
    eocal.simulate(SCENARIO, output=tmp_path / "module")
    (tmp_path / "program").mkdir()
    (tmp_path / "program" / "scenario.yaml").write_text(SCENARIO_YAML)
    r = run_eocal("simulate", tmp_path / "program" / "scenario.yaml", "-o", tmp_path / "program")
    assert r.returncode == 0, r.stderr
    for name in FILES:
        ours = (tmp_path / "module" / name).read_text().replace(str(tmp_path / "module"), str(tmp_path / "program"))
        assert ours == (tmp_path / "program" / name).read_text(), name  # truth.yaml names the scenario file


def test_a_bad_scenario_raises_input_error_with_the_programs_message(tmp_path):
    bad = dict(SCENARIO, speed_mps=-5)
    with pytest.raises(eocal.InputError) as raised:
        eocal.simulate(bad, output=tmp_path / "module")
    (tmp_path / "bad.yaml").write_text(SCENARIO_YAML.replace("speed_mps: 60", "speed_mps: -5"))
    r = run_eocal("simulate", tmp_path / "bad.yaml", "-o", tmp_path / "program")
    assert r.returncode == 2
    # The same message, naming the YAML written from the dict (the same line and column as ours).
    programs = r.stderr.strip()[len("eocal: error: "):]
    assert programs.endswith(":4:12: key 'speed_mps': must be > 0")
    assert str(raised.value) == str(tmp_path / "module" / "scenario.yaml") + ":4:12: key 'speed_mps': must be > 0"
    with pytest.raises(eocal.InputError, match="--seed"):
        eocal.simulate(SCENARIO, seed="seven")


def test_the_notebook_runs_headless_and_the_calibration_corrects_the_held_out_routes(tmp_path):
    png = tmp_path / "errors.png"
    r = subprocess.run([sys.executable, str(EXAMPLES / "notebook.py"), str(png)], capture_output=True, text=True,
                       env=dict(os.environ, MPLBACKEND="Agg"))
    assert r.returncode == 0, r.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    line = next(l for l in r.stdout.splitlines() if l.startswith("held-out routes"))
    before, after = (float(w) for w in line.replace(" m", "").split("error ")[1].split(" before, ")[0:1] +
                     line.split(" before, ")[1].split(" m after")[0:1])
    # The unmodelled terms leave tens of metres; corrected, the noise's metre or less.
    assert before > 10 and after < 0.2 * before
