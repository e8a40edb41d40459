# Type stubs of the eocal module (docs/python.md). Units: degrees, metres, seconds.
from typing import Dict, List, Mapping, Optional, Union

import numpy as np
import numpy.typing as npt

class InputError(ValueError):
    """Bad input: the eocal program's one-line message (file:line:column for a file)."""

class CalibrationFailed(RuntimeError):
    """A calibration whose verdict is 'failed' or 'model failure', refused where a command would refuse it."""

class Calibration:
    """A calibration file (formats 1 and 2), as geolocate reads it."""
    @property
    def path(self) -> str: ...
    @property
    def status(self) -> str:
        """calibrated, calibrated with warnings, model failure or failed ('' before verdicts)."""
    @property
    def values(self) -> Dict[str, float]:
        """Every term's value keyed as in the file, in its file unit (deg, m, ppm, s)."""
    @property
    def std(self) -> Optional[Dict[str, float]]:
        """The estimated terms' 1-sigma in their file units; None when the file gives none."""
    @property
    def estimated(self) -> List[str]:
        """The estimated terms, in the order of the file's correlation."""

def read_measurements(path: str) -> Dict[str, Union[npt.NDArray[np.float64], npt.NDArray[np.bool_], List[str]]]:
    """Every row of a measurements file as numpy arrays keyed by column, in the file's units."""

def read_control_points(path: str) -> List[Dict[str, Union[str, float]]]:
    """The control points: id, lat_deg, lon_deg, height_m (m), sigma_m (m)."""

def read_calibration(path: str) -> Calibration:
    """A calibration file."""

def geolocate(
    measurements: Mapping[str, npt.ArrayLike],
    calibration: Optional[Calibration] = None,
    threads: int = ...,
    accept_status: str = "",
) -> Dict[str, npt.NDArray[np.float64]]:
    """Each sighting's target_lat_deg, target_lon_deg (deg) and target_height_m (m), as `eocal geolocate` writes them."""
