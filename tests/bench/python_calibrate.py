"""Times eocal.calibrate from numpy arrays against the same calibration from the file (medians of 5,
after a first call of each): from arrays it must be no slower, the difference being what reading the
file costs inside the calibration (parsing in C++; read_measurements, which builds Python objects, is
timed beside it for scale).

    PYTHONPATH=build/python python3 tests/bench/python_calibrate.py BUILD_DIR [WORK_DIR] [SIGHTINGS]

The flight: make_bench_calibration's (the five angles, Table 1 noise), 10^5 sightings by default.
"""
import os
import statistics
import subprocess
import sys
import tempfile
import time

import eocal


def median_time(run, repeats=5):
    run()  # the first call starts the solver's threads
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    work = sys.argv[2] if len(sys.argv) > 2 else tempfile.mkdtemp()
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 100_000
    os.makedirs(work, exist_ok=True)
    subprocess.run([os.path.join(build, "tests", "bench", "make_bench_calibration"), str(n), work], check=True,
                   stdout=subprocess.DEVNULL)
    measurements = os.path.join(work, "measurements.csv")
    points = os.path.join(work, "control_points.csv")
    from_file = median_time(lambda: eocal.calibrate(measurements, points))
    reading = median_time(lambda: eocal.read_measurements(measurements))
    arrays = eocal.read_measurements(measurements)
    from_arrays = median_time(lambda: eocal.calibrate(arrays, points))
    print(f"eocal.calibrate, {n} sightings: from the file {from_file:.3f} s, from arrays {from_arrays:.3f} s "
          f"({from_file - from_arrays:+.3f} s: the file's reading; target: arrays no slower, "
          f"{'met' if from_arrays <= from_file else 'NOT met'}); read_measurements alone {reading:.3f} s")


if __name__ == "__main__":
    main()
