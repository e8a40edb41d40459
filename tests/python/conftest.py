"""Shared by the tests of the Python module: the eocal program beside it.

ctest sets EOCAL_BINARY (the program), EOCAL_SOURCE_DIR and PYTHONPATH (the
built package, build/python)."""
import os
import pathlib
import subprocess

import numpy as np
import pytest

SOURCE = pathlib.Path(os.environ["EOCAL_SOURCE_DIR"])
EXAMPLE = SOURCE / "examples" / "flight"


def run_eocal(*args):
    """The eocal program's exit status, standard output and error."""
    return subprocess.run([os.environ["EOCAL_BINARY"], *map(str, args)], capture_output=True, text=True)


def read_csv(path):
    """A CSV of eocal's as numpy's own reader reads it: a structured array."""
    return np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")


def bits(a):
    """The float64 values' bit patterns: equal bits, not equal within a tolerance."""
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


@pytest.fixture
def example_measurements():
    return EXAMPLE / "measurements.csv"
