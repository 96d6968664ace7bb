#!/usr/bin/env python3
"""Writes tests/data/spheric2.csv from the SPHERIC benchmark's Test 2 series.

The measured series of SPHERIC Test 2 (Kleefsman et al. 2005, MARIN's dam break against a
box; columns Time, P1..P8 in Pa, H1..H4 in m, about 1 kHz over 0-7.39 s, file sha256
427f4f3952b0dfccbf8c2687148fdc83b3b9579421805935f4e872a5bbe6403e) is averaged over 5 ms
windows from 0 to 2 s. Kept: the four height gauges in the file's order (H1 at x = 1.488 m,
H2 at 0.992, H3 at 0.496, H4 at 2.638; the labels do not follow position) and P1, the
pressure sensor lowest on the box's face towards the water.

Usage: scripts/spheric-data.py path/to/spheric_test2_exp_data.dat
"""
import sys

WINDOW = 0.005
END = 2.0

rows = []
with open(sys.argv[1]) as f:
    next(f)
    for line in f:
        cols = [float(c) for c in line.split()]
        if cols and cols[0] <= END:
            rows.append(cols)

out = ["time,H1,H2,H3,H4,P1"]
start = 0.0
while start < END - 1e-9:
    window = [r for r in rows if start <= r[0] < start + WINDOW]
    if window:
        mean = lambda k: sum(r[k] for r in window) / len(window)
        t = start + WINDOW / 2
        out.append(f"{t:.4f},{mean(9):.5f},{mean(10):.5f},{mean(11):.5f},{mean(12):.5f},{mean(1):.1f}")
    start += WINDOW

with open("tests/data/spheric2.csv", "w") as f:
    f.write("\n".join(out) + "\n")
