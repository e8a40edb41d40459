"""eocal in Python: the library's readers and geo-location over numpy arrays.

Units are the files' (docs/formats.md): degrees for angles, metres, seconds.
Bad input raises eocal.InputError with the message the eocal program prints
(file, line and column for a file); a calibration whose verdict is failed
raises eocal.CalibrationFailed where a command would refuse it.
"""
from ._eocal import (
    Calibration,
    CalibrationFailed,
    InputError,
    geolocate,
    read_calibration,
    read_control_points,
    read_measurements,
)

__all__ = [
    "Calibration",
    "CalibrationFailed",
    "InputError",
    "geolocate",
    "read_calibration",
    "read_control_points",
    "read_measurements",
]
