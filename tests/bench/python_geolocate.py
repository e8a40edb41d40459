"""Times eocal.geolocate on 10^6 rows held in numpy (the model alone: no
parsing, no formatting), and two Python threads geo-locating at once
against one (the GIL released): medians of 5.

    PYTHONPATH=build/python python3 tests/bench/python_geolocate.py
"""
import statistics
import threading
import time

import numpy as np

import eocal

ROWS = 1_000_000


def flight(rows):
    values = dict(lat_deg=44.975, lon_deg=124.58, height_m=3155, roll_deg=0.1, pitch_deg=1.5, yaw_deg=92,
                  gimbal_azimuth_deg=30, gimbal_pitch_deg=44, range_m=4200)
    m = {c: np.full(rows, float(v)) for c, v in values.items()}
    m["gimbal_azimuth_deg"] = np.linspace(-170, 170, rows)
    return m


def median_time(run, repeats=5):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    m = flight(ROWS)
    calibration = None
    both = median_time(lambda: eocal.geolocate(m, calibration))
    one = median_time(lambda: eocal.geolocate(m, calibration, threads=1))

    def two_python_threads():
        workers = [threading.Thread(target=eocal.geolocate, args=(m, calibration), kwargs=dict(threads=1))
                   for _ in range(2)]
        for w in workers:
            w.start()
        for w in workers:
            w.join()

    two = median_time(two_python_threads)
    print(f"eocal.geolocate, {ROWS} rows in numpy: {both:.3f} s on two threads ({ROWS / both / 1e6:.2f} M rows/s), "
          f"{one:.3f} s on one ({ROWS / one / 1e6:.2f} M rows/s)")
    print(f"two Python threads, one thread each, at once: {two:.3f} s = {two / one:.2f} x one's time")


if __name__ == "__main__":
    main()
