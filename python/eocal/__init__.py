"""eocal in Python: the library's readers, simulation, geo-location and calibration over numpy arrays.

Units are the files' (docs/formats.md): degrees for angles, metres, seconds.
Bad input raises eocal.InputError with the message the eocal program prints
(file, line and column for a file); a calibration whose verdict is failed
raises eocal.CalibrationFailed where a command would refuse it.
"""
import json
import os
import pathlib
import tempfile

import numpy as np

from ._eocal import (
    Calibration,
    CalibrationFailed,
    CalibrationResult,
    InputError,
    _calibrate,
    _simulate,
    geolocate,
    read_calibration,
    read_control_points,
    read_measurements,
    read_truth,
    run,
)


def _arguments(options):
    """eocal calibrate's arguments for keyword options: estimate=["a", "b"] -> --estimate a,b."""
    args = []
    for key, value in options.items():
        if value is None or value is False:
            continue
        flag = "--" + key.replace("_", "-")
        if value is True:
            args.append(flag)
        elif isinstance(value, (list, tuple)):
            args += [flag, ",".join(str(v) for v in value)]
        else:
            args += [flag, os.fspath(value) if isinstance(value, os.PathLike) else str(value)]
    return args


def calibrate(measurements, control_points=None, *, estimate=None, method=None, loss=None, loss_scale=None,
              holdout_routes=None, noise=None, model=None, prior=None, tie_targets=False, estimate_noise=False,
              ignore_unknown_targets=False, threads=None, **options):
    """Estimates the sensor model's terms from sightings of control points, as `eocal calibrate` does.

    measurements: a measurements file's path, or a dict of arrays keyed by its columns (read_measurements
        gives one; target_id is required, range_m NaN for a sighting without a range).
    control_points: the control-points file's path (None only with tie_targets=True).
    estimate: the terms to estimate (a list of keys, or "auto": chosen by the model check); default the
        paper's five angles.
    method: "linear", "nonlinear" or "both" (default both: the nonlinear estimate is the one used).
    loss, loss_scale: the nonlinear solve's robust loss ("none", "huber", "cauchy") and its scale.
    holdout_routes: routes kept out of the solve and used to validate it (a list of route names).
    noise, model, prior: paths of a noise file, a model (the held terms' values), a prior.
    tie_targets, estimate_noise, ignore_unknown_targets: as the program's flags.
    threads: threads of the solve (default: one per core).
    options: any other option of `eocal calibrate` (docs/command_line.md), by its name with _ for -.

    Returns an eocal.CalibrationResult (status, cause, document, to_yaml, command). Raises eocal.InputError
    for bad input, with the program's message; eocal.CalibrationFailed when the verdict is 'model failure'
    or 'failed' (its .result holds the result: to_yaml writes it anyway, as --write-failed).
    """
    args = _arguments(dict(estimate=estimate, method=method, loss=loss, loss_scale=loss_scale,
                           holdout_routes=holdout_routes, noise=noise, model=model, prior=prior,
                           tie_targets=tie_targets, estimate_noise=estimate_noise,
                           ignore_unknown_targets=ignore_unknown_targets, threads=threads, **options))
    if isinstance(measurements, os.PathLike):
        measurements = os.fspath(measurements)
    if isinstance(control_points, os.PathLike):
        control_points = os.fspath(control_points)
    result = _calibrate(measurements, control_points, args)
    if not result.usable:
        kind = "calibration failed" if result.status == "failed" else "model failure"
        error = CalibrationFailed(kind + ": " + result.cause)
        error.result = result
        raise error
    return result


def simulate(scenario, seed=None, output=None, **options):
    """Flies a scenario as `eocal simulate` does: the measurements a platform with its installation errors
    logs (with noise), its control points, and the truth.

    scenario: a scenario file's path, or the same as a dict (written beside the flight as scenario.yaml).
    seed: the random seed (default: the scenario's); the same seed gives the same flight.
    output: the folder the program's files are written to and kept in (default: a temporary one, removed
        once read).
    options: any other option of `eocal simulate` (raw=True, klv=True, trajectory_format="sbet", ...).

    Returns a dict: measurements (as read_measurements gives them), control_points (as read_control_points),
    truth (every term's true value, in its file unit), summary (what the program prints) and folder (output,
    or None).
    """
    args = _arguments(dict(seed=seed, **options))
    if isinstance(scenario, os.PathLike):
        scenario = os.fspath(scenario)

    def run(folder):
        summary = _simulate(scenario, str(folder), args)
        folder = pathlib.Path(folder)
        return dict(measurements=read_measurements(str(folder / "measurements.csv")),
                    control_points=read_control_points(str(folder / "control_points.csv")),
                    truth=read_truth(str(folder / "truth.yaml")), summary=summary,
                    folder=None if output is None else str(folder))

    if output is not None:
        return run(os.fspath(output))
    with tempfile.TemporaryDirectory() as folder:
        return run(folder)


def _read_targets(path):
    """A CSV eocal wrote, as a dict of arrays: numbers as float64 (NaN where empty), text as lists of str."""
    table = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8", ndmin=1,
                          missing_values="", filling_values=np.nan)
    out = {}
    for name in table.dtype.names:
        column = table[name]
        out[name] = column.astype(np.float64) if column.dtype.kind in "fiub" else [str(v) for v in column]
    return out


def locate(measurements, calibration=None, *, noise=None, control_points=None, threads=None, **options):
    """Each target's position from all its sightings, as `eocal locate` writes it (docs/command_line.md):
    a dict of arrays keyed by the targets file's columns (target_id, lat_deg, lon_deg, height_m, the
    sigmas, ce90_m, le90_m, ...; m and deg).

    measurements: a measurements file's path (with target_id); calibration: a calibration file's path or
    None; noise, control_points: paths; options: any other option of `eocal locate`.
    """
    args = ["locate", "--measurements", os.fspath(measurements)]
    if calibration is not None:
        args += ["--calibration", os.fspath(calibration)]
    args += _arguments(dict(noise=noise, control_points=control_points, threads=threads, **options))
    with tempfile.TemporaryDirectory() as folder:
        out = os.path.join(folder, "targets.csv")
        run(args + ["-o", out])
        return _read_targets(out)


def compare(a, b, **options):
    """Two calibrations of one platform (earlier a, later b), as `eocal compare` judges them: the dict of
    its --json report (docs/command_line.md, compare)."""
    with tempfile.TemporaryDirectory() as folder:
        out = os.path.join(folder, "compare.json")
        run(["compare", os.fspath(a), os.fspath(b), "--json", out] + _arguments(options))
        with open(out) as f:
            return json.load(f)


def plan(scenario, **options):
    """What a planned flight would determine, as `eocal plan` predicts it: the dict of its --json report
    (docs/command_line.md, plan). scenario: a scenario file's path; options: e.g. estimate=[...], seed=."""
    with tempfile.TemporaryDirectory() as folder:
        out = os.path.join(folder, "plan.json")
        run(["plan", os.fspath(scenario), "--json", out] + _arguments(options))
        with open(out) as f:
            return json.load(f)


def write_calibration(calibration, path):
    """Writes a calibration file (atomically): a CalibrationResult's, exactly as the program writes it."""
    if not isinstance(calibration, CalibrationResult):
        raise TypeError("write_calibration: an eocal.CalibrationResult is required (eocal.calibrate returns one)")
    calibration.to_yaml(os.fspath(path))


__all__ = [
    "Calibration",
    "CalibrationFailed",
    "CalibrationResult",
    "InputError",
    "calibrate",
    "compare",
    "geolocate",
    "locate",
    "plan",
    "read_calibration",
    "read_control_points",
    "read_measurements",
    "read_truth",
    "run",
    "simulate",
    "write_calibration",
]
