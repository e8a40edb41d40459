# Type stubs of the eocal module (docs/python.md). Units: degrees, metres, seconds.
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

class InputError(ValueError):
    """Bad input: the eocal program's one-line message (file:line:column for a file)."""

class CalibrationFailed(RuntimeError):
    """A calibration whose verdict is 'failed' or 'model failure', refused where a command would refuse it.

    Raised by calibrate with .result, the CalibrationResult (to_yaml writes it anyway)."""
    result: "CalibrationResult"

class CalibrationResult:
    """What calibrate found: the estimate, its verdict and the calibration file's document."""
    @property
    def status(self) -> str:
        """calibrated, calibrated with warnings, model failure or failed."""
    @property
    def cause(self) -> str:
        """Why the verdict is what it is."""
    @property
    def usable(self) -> bool:
        """Whether geolocate and the other commands use it without accept_status."""
    @property
    def command(self) -> List[str]:
        """The eocal program's arguments that run the same calibration (add -o FILE)."""
    @property
    def document(self) -> Dict[str, Any]:
        """The calibration file as a dict: parameters_deg, std_deg, correlation, warnings, outliers, verdict, fit, ..."""
    def to_yaml(self, path: str) -> None:
        """Writes the calibration file exactly as `eocal calibrate` with `command` and -o path writes it."""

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

def calibrate(
    measurements: Union[str, "os.PathLike[str]", Mapping[str, Any]],
    control_points: Union[None, str, "os.PathLike[str]"] = None,
    *,
    estimate: Union[None, str, Sequence[str]] = None,
    method: Optional[str] = None,
    loss: Optional[str] = None,
    loss_scale: Optional[float] = None,
    holdout_routes: Optional[Sequence[str]] = None,
    noise: Union[None, str, "os.PathLike[str]"] = None,
    model: Union[None, str, "os.PathLike[str]"] = None,
    prior: Union[None, str, "os.PathLike[str]"] = None,
    tie_targets: bool = False,
    estimate_noise: bool = False,
    ignore_unknown_targets: bool = False,
    threads: Optional[int] = None,
    **options: Any,
) -> CalibrationResult:
    """`eocal calibrate` from a file or arrays: the result, its verdict and its file (to_yaml)."""

def write_calibration(calibration: CalibrationResult, path: Union[str, "os.PathLike[str]"]) -> None:
    """Writes a calibration file atomically, exactly as the program writes it."""

def read_truth(path: str) -> Dict[str, float]:
    """A truth file: every term's true value, in its file unit."""

def simulate(
    scenario: Union[str, "os.PathLike[str]", Mapping[str, Any]],
    seed: Optional[int] = None,
    output: Union[None, str, "os.PathLike[str]"] = None,
    **options: Any,
) -> Dict[str, Any]:
    """`eocal simulate`: measurements, control_points, truth, summary and folder."""

def run(args: Sequence[str]) -> str:
    """One of the eocal program's sub-commands, run in this process; returns what it prints."""

def locate(
    measurements: Union[str, "os.PathLike[str]"],
    calibration: Union[None, str, "os.PathLike[str]"] = None,
    *,
    noise: Union[None, str, "os.PathLike[str]"] = None,
    control_points: Union[None, str, "os.PathLike[str]"] = None,
    threads: Optional[int] = None,
    **options: Any,
) -> Dict[str, Any]:
    """`eocal locate`: the targets file's columns as arrays."""

def compare(a: Union[str, "os.PathLike[str]"], b: Union[str, "os.PathLike[str]"], **options: Any) -> Dict[str, Any]:
    """`eocal compare`: its JSON report."""

def plan(scenario: Union[str, "os.PathLike[str]"], **options: Any) -> Dict[str, Any]:
    """`eocal plan`: its JSON report."""
