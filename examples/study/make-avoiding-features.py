#!/usr/bin/env python3
"""Writes avoiding-features.csv: a stand-in for the features of trajectories recorded on a real robot.

40 made-up trajectories with the four features of the Avoiding environment (docs/env/avoiding.md),
scaled as dpb's Avoiding scales them, each within the range the simulated pool spans:
  height  mean height above the table / 0.25 m   (0.22 to 1.32)
  laptop  closest distance to the laptop / 0.2 m  (0.16 to 1.19); higher paths pass farther away
  length  path length / 1 m                       (1.00 to 1.98); high or wide paths are longer
  person  closest distance to the person / 0.4 m  (0.08 to 1.08)
Replace the file with the features of the trajectories you recorded (one row per trajectory, in
the order of the media files), e.g. computed with dpb::env::avoiding::features from their waypoints.

    python3 make-avoiding-features.py > avoiding-features.csv
"""
import random

rng = random.Random(2024)
print("height,laptop,length,person")
for _ in range(40):
    height = rng.uniform(0.25, 1.30)
    laptop = min(1.19, max(0.16, 0.16 + 0.75 * (height - 0.22) + rng.gauss(0.0, 0.12)))
    person = rng.uniform(0.08, 1.08)
    length = min(1.98, 1.0 + 0.45 * max(0.0, height - 0.5) + 0.25 * (1.08 - person) ** 2 + abs(rng.gauss(0.0, 0.08)))
    print(f"{height:.3f},{laptop:.3f},{length:.3f},{person:.3f}")
