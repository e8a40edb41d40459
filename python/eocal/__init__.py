"""eocal in Python: the library's readers, geo-location and calibration over numpy arrays.

Units are the files' (docs/formats.md): degrees for angles, metres, seconds.
Bad input raises eocal.InputError with the message the eocal program prints
(file, line and column for a file); a calibration whose verdict is failed
raises eocal.CalibrationFailed where a command would refuse it.
"""
import os

from ._eocal import (
    Calibration,
    CalibrationFailed,
    CalibrationResult,
    InputError,
    _calibrate,
    geolocate,
    read_calibration,
    read_control_points,
    read_measurements,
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
    "geolocate",
    "read_calibration",
    "read_control_points",
    "read_measurements",
    "write_calibration",
]
