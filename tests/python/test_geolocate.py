"""eocal.geolocate is the program's geolocate, bit for bit, over numpy arrays."""
import threading
import time
import tracemalloc

import numpy as np
import pytest

import eocal
from conftest import EXAMPLE, bits, read_csv, run_eocal

TARGETS = ["target_lat_deg", "target_lon_deg", "target_height_m"]
COLUMNS = ["lat_deg", "lon_deg", "height_m", "roll_deg", "pitch_deg", "yaw_deg",
           "gimbal_azimuth_deg", "gimbal_pitch_deg", "range_m"]


@pytest.mark.parametrize("calibration", [None, EXAMPLE / "calibration_truth.yaml"])
def test_equals_the_programs_output_bit_for_bit_on_the_example(tmp_path, example_measurements, calibration):
    args = ["geolocate", "--measurements", example_measurements, "-o", tmp_path / "t.csv"]
    if calibration is not None:
        args += ["--calibration", calibration]
    assert run_eocal(*args).returncode == 0
    written = read_csv(tmp_path / "t.csv")
    cal = eocal.read_calibration(str(calibration)) if calibration is not None else None
    located = eocal.geolocate(eocal.read_measurements(str(example_measurements)), cal)
    for column in TARGETS:
        assert located[column].dtype == np.float64
        assert np.array_equal(bits(located[column]), bits(written[column])), column


def test_arrays_numpy_read_give_the_same_targets_as_the_reader(example_measurements):
    table = read_csv(example_measurements)
    from_numpy = eocal.geolocate({c: table[c] for c in COLUMNS})
    from_reader = eocal.geolocate(eocal.read_measurements(str(example_measurements)))
    for column in TARGETS:
        assert np.array_equal(bits(from_numpy[column]), bits(from_reader[column]))


def test_the_thread_count_does_not_change_a_bit(example_measurements):
    m = eocal.read_measurements(str(example_measurements))
    one, two = eocal.geolocate(m, threads=1), eocal.geolocate(m, threads=2)
    for column in TARGETS:
        assert np.array_equal(bits(one[column]), bits(two[column]))


def large_flight(rows):
    """`rows` sightings: the example's first row, its azimuth swept."""
    first = {c: float(v) for c, v in zip(COLUMNS, [44.975, 124.58, 3155, 0.1, 1.5, 92, 30, 44, 4200])}
    m = {c: np.full(rows, v) for c, v in first.items()}
    m["gimbal_azimuth_deg"] = np.linspace(-170, 170, rows)
    return m


def test_holds_no_copy_of_large_inputs():
    # 10^6 rows: 72 MB of float64 input read in place; what is allocated
    # while it runs is the three output columns (24 MB). Float32 input must
    # be converted, a copy of each column, which the measurement does see.
    rows = 1_000_000
    m = large_flight(rows)
    inputs = sum(a.nbytes for a in m.values())
    tracemalloc.start()
    eocal.geolocate(m)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 3 * 8 * rows + inputs * 0.05, f"peak {peak / 1e6:.1f} MB for {inputs / 1e6:.0f} MB of input"
    as_float32 = {c: a.astype(np.float32) for c, a in m.items()}
    tracemalloc.start()
    eocal.geolocate(as_float32)
    converted_peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert converted_peak > inputs * 0.9


def test_other_python_threads_run_while_it_does():
    # The GIL released: a Python thread counts while geolocate runs on
    # another at nearly the rate it counts alone. With the GIL held it
    # would get at most a switch interval or two (5 ms each) of the call.
    m = large_flight(2_000_000)
    counted, running = [0], threading.Event()

    def count():
        running.wait()
        while running.is_set():
            counted[0] += 1

    counter = threading.Thread(target=count)
    counter.start()
    running.set()
    start, alone = time.perf_counter(), counted[0]
    time.sleep(0.1)
    rate = (counted[0] - alone) / (time.perf_counter() - start)  # counts per second, alone
    before, start = counted[0], time.perf_counter()
    eocal.geolocate(m, threads=1)
    during, duration = counted[0] - before, time.perf_counter() - start
    running.clear()
    counter.join()
    assert duration > 0.05
    assert during > 0.3 * rate * duration, f"{during} counts in {duration:.3f} s; alone {rate:.0f}/s"


def test_a_value_out_of_range_names_the_column_and_the_row():
    m = large_flight(10)
    m["lat_deg"][7] = 95.0
    with pytest.raises(eocal.InputError, match=r"measurements\['lat_deg'\]\[7\] = 95: "):
        eocal.geolocate(m)


def test_a_missing_column_or_a_short_one_is_named():
    m = large_flight(10)
    del m["range_m"]
    with pytest.raises(eocal.InputError, match="no 'range_m' column"):
        eocal.geolocate(m)
    m = large_flight(10)
    m["yaw_deg"] = m["yaw_deg"][:5]
    with pytest.raises(eocal.InputError, match=r"measurements\['yaw_deg'\]: 5 values, the other columns 10"):
        eocal.geolocate(m)


def test_radians_in_degree_columns_are_refused_as_the_program_refuses_them():
    m = large_flight(100)
    for c in ["roll_deg", "pitch_deg", "yaw_deg", "gimbal_azimuth_deg", "gimbal_pitch_deg"]:
        m[c] = np.radians(m[c])
    with pytest.raises(eocal.InputError, match="measurements: every angle column stays within .* look like radians"):
        eocal.geolocate(m)
