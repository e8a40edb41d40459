"""A flight analysed in Python with eocal (docs/python.md), runnable headless:

    PYTHONPATH=build/python python3 examples/notebook.py [OUT.png]

It simulates the modern flight (examples/modern_flight.yaml: today's POS and gimbal, a latency, a
range bias and a lever arm), calibrates it with the terms chosen by the model check (estimate="auto"),
holding out the validation routes, and plots each held-out sighting's horizontal error before and after
the correction into a PNG (held_out_errors.png by default).
"""
import pathlib
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import eocal  # noqa: E402

EXAMPLES = pathlib.Path(__file__).resolve().parent
HELD_OUT = ["V1", "V2"]


def horizontal_errors_m(measurements, targets, points):
    """Each sighting's target minus its control point, east and north (m; a local plane, metres per degree
    at the point: exact to a part in 10^5 over these tens of metres)."""
    by_id = {p["id"]: p for p in points}
    lat0 = np.array([by_id[i]["lat_deg"] for i in measurements["target_id"]])
    lon0 = np.array([by_id[i]["lon_deg"] for i in measurements["target_id"]])
    north = (targets["target_lat_deg"] - lat0) * (111132.954 - 559.822 * np.cos(2 * np.radians(lat0)))
    east = (targets["target_lon_deg"] - lon0) * 111412.84 * np.cos(np.radians(lat0))
    return east, north


def main(png):
    with tempfile.TemporaryDirectory() as folder:
        flight = eocal.simulate(EXAMPLES / "modern_flight.yaml", output=folder)
        result = eocal.calibrate(flight["measurements"], pathlib.Path(folder) / "control_points.csv",
                                 estimate="auto", holdout_routes=HELD_OUT, noise=EXAMPLES / "noise_modern.yaml")
        calibration_file = pathlib.Path(folder) / "calibration.yaml"
        result.to_yaml(str(calibration_file))
        calibration = eocal.read_calibration(str(calibration_file))
    document = result.document
    print(f"verdict: {result.status}; terms estimated: {', '.join(document['estimated'])}")
    m = flight["measurements"]
    held_out = np.isin(np.array(m["route"]), HELD_OUT)
    rows = {k: (v[held_out] if isinstance(v, np.ndarray) else [x for x, h in zip(v, held_out) if h])
            for k, v in m.items()}
    before = horizontal_errors_m(rows, eocal.geolocate(rows), flight["control_points"])
    after = horizontal_errors_m(rows, eocal.geolocate(rows, calibration), flight["control_points"])
    rms = [float(np.sqrt(np.mean(e ** 2 + n ** 2))) for e, n in (before, after)]
    print(f"held-out routes {', '.join(HELD_OUT)}: {held_out.sum()} sightings, horizontal RMS error "
          f"{rms[0]:.2f} m before, {rms[1]:.2f} m after")
    figure, axes = plt.subplots(figsize=(6, 6))
    axes.scatter(*before, s=6, label=f"before: RMS {rms[0]:.1f} m")
    axes.scatter(*after, s=6, label=f"after: RMS {rms[1]:.1f} m")
    axes.set_xlabel("east error (m)")
    axes.set_ylabel("north error (m)")
    axes.set_title("held-out sightings, target minus control point")
    axes.set_aspect("equal")
    axes.legend()
    figure.savefig(png, dpi=100)
    print(f"plot written to {png}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "held_out_errors.png")
