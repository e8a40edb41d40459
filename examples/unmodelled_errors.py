#!/usr/bin/env python3
"""What an unmodelled systematic error does to a five-angle calibration, and
what the model check and --estimate auto make of it (examples/REPRODUCTION.md,
"Today's instruments").

The paper's flight geometry (examples/paper_flight.yaml) with today's noise
(examples/noise_modern.yaml), flown N times with fresh noise (simulate --seed)
for each case: nothing unmodelled, a 50 ms POS latency, a 5 m laser range
bias. Each flight is calibrated twice with L4 and L5 held out: for the five
angles (the default), and with --estimate auto. Printed per case, over the
flights: the mean Mahalanobis^2 of the five angles' estimate against the
truth with the covariance the file reports (honest: 5), the angle with the
largest mean bias in its reported sigmas, the held-out 3-D RMS, the share
of sightings listed as outliers, how often the model check flagged each
term, and, with auto, the terms picked and the held-out RMS.

    python3 examples/unmodelled_errors.py [--eocal build/apps/eocal] [--flights 30]

Needs python3 with PyYAML (Debian: python3-yaml).
"""
import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile

import statistics
import yaml

ANGLES = ["pos_yaw", "pos_pitch", "pos_roll", "gimbal_azimuth", "gimbal_pitch"]
CASES = [("none", ""), ("POS latency 50 ms", "truth_terms: { time_offset_s: 0.050 }"),
         ("laser range bias 5 m", "truth_terms: { range_bias_m: 5.0 }")]


def scenario(root, extra):
    text = open(os.path.join(root, "examples/paper_flight.yaml")).read()
    noise = open(os.path.join(root, "examples/noise_modern.yaml")).read()
    sigmas = yaml.safe_load(noise)["noise"]
    inline = "noise: { " + ", ".join(f"{k}: {v}" for k, v in sigmas.items()) + " }"
    text = re.sub(r"^noise:.*?\}\n", inline + "\n", text, count=1, flags=re.S | re.M)
    return text.replace("truth_deg:", extra + "\ntruth_deg:", 1) if extra else text


def quadratic_form(d, cov):
    """d^T cov^-1 d, by Gaussian elimination with partial pivoting."""
    n = len(d)
    a = [list(cov[i]) + [d[i]] for i in range(n)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(a[r][c]))
        a[c], a[p] = a[p], a[c]
        for r in range(c + 1, n):
            f = a[r][c] / a[c][c]
            a[r] = [x - f * y for x, y in zip(a[r], a[c])]
    x = [0.0] * n
    for r in reversed(range(n)):
        x[r] = (a[r][n] - sum(a[r][k] * x[k] for k in range(r + 1, n))) / a[r][r]
    return sum(di * xi for di, xi in zip(d, x))


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        sys.exit(f"{' '.join(cmd)} exited {r.returncode}: {r.stderr.strip()}")
    return r


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser()
    ap.add_argument("--eocal", default=os.path.join(root, "build/apps/eocal"))
    ap.add_argument("--flights", type=int, default=30)
    args = ap.parse_args()
    noise = os.path.join(root, "examples/noise_modern.yaml")
    print("| unmodelled in the data | mean Mahalanobis^2 (honest: 5) | worst angle bias | held-out 3-D RMS "
          "| outliers listed | model check flags | auto picks | held-out RMS with auto |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    with tempfile.TemporaryDirectory() as work:
        for name, extra in CASES:
            path = os.path.join(work, "scenario.yaml")
            open(path, "w").write(scenario(root, extra))
            m2, rms, rms_auto, outliers, z = [], [], [], [], collections.defaultdict(list)
            flags, picks = collections.Counter(), collections.Counter()
            for seed in range(1, args.flights + 1):
                flight = os.path.join(work, f"f{seed}")
                run([args.eocal, "simulate", path, "-o", flight, "--seed", str(seed)])
                truth = yaml.safe_load(open(os.path.join(flight, "truth.yaml")))
                common = ["--measurements", f"{flight}/measurements.csv", "--control-points",
                          f"{flight}/control_points.csv", "--noise", noise, "--holdout-routes", "L4,L5"]
                run([args.eocal, "calibrate", *common, "-o", f"{flight}/five.yaml"])
                c = yaml.safe_load(open(f"{flight}/five.yaml"))
                d = [c["parameters_deg"][a] - truth["parameters_deg"][a] for a in ANGLES]
                s = [c["std_deg"][a] for a in ANGLES]
                cov = [[s[i] * s[j] * c["correlation"][i][j] for j in range(5)] for i in range(5)]
                m2.append(quadratic_form(d, cov))
                for a, da, sa in zip(ANGLES, d, s):
                    z[a].append(da / sa)
                rms.append(c["holdout"]["after"]["rms_m"])
                outliers.append(len(c.get("outliers") or []) / c["fit"]["n"])
                check = c.get("model_check_all_sightings") or c.get("model_check") or {"terms": {}}
                for key, t in check["terms"].items():
                    if t.get("flagged"):
                        flags[key] += 1
                run([args.eocal, "calibrate", *common, "--estimate", "auto", "-o", f"{flight}/auto.yaml"])
                a = yaml.safe_load(open(f"{flight}/auto.yaml"))
                picks[",".join(s["term"] for s in a["auto_estimate"]["path"][1:]) or "nothing"] += 1
                rms_auto.append(a["holdout"]["after"]["rms_m"])
            worst = max(ANGLES, key=lambda k: abs(statistics.mean(z[k])))
            n = args.flights
            flagged = ", ".join(f"{k} {v}/{n}" for k, v in flags.most_common()) or "none"
            picked = ", ".join(f"{k} {v}/{n}" for k, v in picks.most_common())
            print(f"| {name} | {statistics.mean(m2):,.1f} | {worst} {statistics.mean(z[worst]):+.1f} sigma | "
                  f"{statistics.mean(rms):.2f} m | {100 * statistics.mean(outliers):.0f} % | {flagged} | {picked} | "
                  f"{statistics.mean(rms_auto):.2f} m |")


if __name__ == "__main__":
    main()
