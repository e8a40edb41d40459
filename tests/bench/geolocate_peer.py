#!/usr/bin/env python3
"""The peer of `eocal geolocate`: the same job in pandas + numpy + pyproj.

What an engineer would write without eocal, vectorised as well as numpy
allows: read the measurements with pandas, turn the platform's WGS-84
position into ECEF with pyproj, apply the five installation angles of a
calibration (format 2, every other term zero) through the same rotation
chain (docs/geometry.md), turn the targets back into WGS-84 with
pyproj and write every input column and the three target columns with
pandas (floats in Python's shortest round-trip form, as eocal writes them).

    python3 tests/bench/geolocate_peer.py MEASUREMENTS.csv CALIBRATION.yaml OUT.csv

Used by tests/bench/geolocate_file.sh --peer, which times it in the same
run as eocal and checks that the two files place every target within 1 mm.
"""
import sys

import numpy as np
import pandas as pd
import pyproj


def read_angles(path):
    """The five installation angles (radians) of a calibration file."""
    angles, section = {}, None
    with open(path, encoding="utf-8") as f:
        for line in f:
            if not line.startswith(" "):
                section = line.split(":")[0].strip()
                continue
            if section == "parameters_deg":
                key, value = line.split(":")
                angles[key.strip()] = np.radians(float(value))
    return angles


def rot(axis, t):
    """Stacked active rotations about x, y or z by the angles t (n,) -> (n, 3, 3)."""
    c, s = np.cos(t), np.sin(t)
    o, z = np.ones_like(t), np.zeros_like(t)
    if axis == "x":
        m = [[o, z, z], [z, c, -s], [z, s, c]]
    elif axis == "y":
        m = [[c, z, s], [z, o, z], [-s, z, c]]
    else:
        m = [[c, -s, z], [s, c, z], [z, z, o]]
    return np.moveaxis(np.array(m), [0, 1], [-2, -1])


def main(measurements, calibration, out):
    a = read_angles(calibration)
    df = pd.read_csv(measurements, comment="#", dtype={"target_id": str, "route": str}, keep_default_na=False)
    to_ecef = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:4978", always_xy=True)
    x, y, z = to_ecef.transform(df.lon_deg.values, df.lat_deg.values, df.height_m.values)
    platform = np.stack([x, y, z], axis=1)
    lat, lon = np.radians(df.lat_deg.values), np.radians(df.lon_deg.values)
    roll, pitch, yaw = (np.radians(df[c].values) for c in ("roll_deg", "pitch_deg", "yaw_deg"))
    az, el = np.radians(df.gimbal_azimuth_deg.values), np.radians(df.gimbal_pitch_deg.values)
    los = np.stack([np.cos(az) * np.sin(el), np.sin(az) * np.sin(el), np.cos(el)], axis=1)
    one = np.ones(1)
    gimbal = (rot("z", a["gimbal_azimuth"] * one) @ rot("y", a["gimbal_pitch"] * one))[0]
    pos = (rot("z", a["pos_yaw"] * one) @ rot("y", a["pos_pitch"] * one) @ rot("x", a["pos_roll"] * one))[0]
    body = (los @ gimbal.T) * df.range_m.values[:, None]
    ned_from_body = rot("z", yaw) @ rot("y", pitch) @ rot("x", roll)
    ned = np.einsum("ij,njk,nk->ni", pos, ned_from_body, body)
    sb, cb, sl, cl = np.sin(lat), np.cos(lat), np.sin(lon), np.cos(lon)
    n, e, d = ned[:, 0], ned[:, 1], ned[:, 2]
    target = platform + np.stack([-sb * cl * n - sl * e - cb * cl * d,
                                  -sb * sl * n + cl * e - cb * sl * d,
                                  cb * n - sb * d], axis=1)
    to_geodetic = pyproj.Transformer.from_crs("EPSG:4978", "EPSG:4979", always_xy=True)
    tlon, tlat, th = to_geodetic.transform(target[:, 0], target[:, 1], target[:, 2])
    df["target_lat_deg"], df["target_lon_deg"], df["target_height_m"] = tlat, tlon, th
    df.to_csv(out, index=False)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
