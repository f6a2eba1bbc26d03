#!/usr/bin/env python3
"""Writes the depth world's development set, eval/depth-dev-set.csv (eval/README.md).

Every recording of the shared data folder gets one row: a body, a scene, a sensor model, a seed
and a split. Training: IRDS (patient 215) and KIMORE (p1) on six bodies; validation: UI-PRMD
(s01), WMFT (s01, seated) and CMU (subject 13) on the other four, so validation never shares a
subject or a body with training. The choices follow the sorted file names and fixed rules, and
each seed is a hash of the file name: the same data always gives the same file, byte for byte.
Python 3 standard library only.

Usage: eval/make-dev-set.py [--data DIR] [-o OUT]
  --data DIR  the recordings (default: ../shared/data beside the repository)
  -o OUT      where to write (default: eval/depth-dev-set.csv)
"""
import argparse
import csv
import hashlib
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# The ten bodies of ../shared/assets/human, split 6 / 4 so that each side keeps both sexes and a
# spread of builds and heights.
TRAIN_BODIES = ["male_average", "female_average", "male_heavy", "female_thin",
                "male_elderly_short", "female_tall"]
VALIDATION_BODIES = ["female_heavy", "male_thin", "female_elderly_short", "male_tall_muscular"]

# Dataset by file-name prefix: (split, seated). WMFT is seated (data/README.md); IRDS patient 215,
# KIMORE, UI-PRMD and CMU stand.
DATASETS = [
    ("irds_", "train", False),
    ("kimore_", "train", False),
    ("uiprmd_", "validation", False),
    ("wmft_", "validation", True),
    ("cmu_", "validation", False),
]
# Expected counts (data/README.md: 77 CSV files + cmu_13_29.bvh).
EXPECTED = {"irds_": 45, "kimore_": 1, "uiprmd_": 24, "wmft_": 7, "cmu_": 1}

# The arms-in-front scene (issue #19): a standing validation recording whose nearer wrist is at
# least ARMS_IN_FRONT_M in front of SpineMid (toward its sensor, the CSV's -z) in at least
# ARMS_IN_FRONT_SHARE of its frames. The depth world turns such a person to face the sensor. The
# training rows keep their scenes, so the command that made the shipped part model
# (config/models/README.md) still makes it.
ARMS_IN_FRONT_M = 0.28
ARMS_IN_FRONT_SHARE = 0.25

BLEND_WEIGHTS = ["0.25", "0.5", "0.75"]
SEATED_SCENES = ["chair", "wheelchair", "table"]


def seed_of(name):
    """A 32-bit seed from the file name (stable across runs, machines and Python versions)."""
    return int.from_bytes(hashlib.sha256(name.encode("utf-8")).digest()[:4], "big")


def dataset_of(name):
    for prefix, split, seated in DATASETS:
        if name.startswith(prefix):
            return prefix, split, seated
    return None


def holds_arms_in_front(path):
    """Whether the skeleton-stream CSV at `path` holds a wrist in front of the trunk (above)."""
    if not path.endswith(".csv"):
        return False
    with open(path, encoding="utf-8") as f:
        frames = list(csv.DictReader(line for line in f if not line.startswith("#")))
    ahead = 0
    for frame in frames:
        try:
            wrist_z = min(float(frame["WristLeft.z"]), float(frame["WristRight.z"]))
            ahead += float(frame["SpineMid.z"]) - wrist_z >= ARMS_IN_FRONT_M
        except (KeyError, ValueError):
            continue  # a joint not tracked in this frame
    return bool(frames) and ahead >= ARMS_IN_FRONT_SHARE * len(frames)


def recordings(data_dir):
    names = sorted(n for n in os.listdir(data_dir)
                   if (n.endswith(".csv") and n != "labels.csv") or n.endswith(".bvh"))
    counts = {prefix: 0 for prefix, _, _ in DATASETS}
    for n in names:
        d = dataset_of(n)
        if d is None:
            sys.exit(f"make-dev-set: {n}: no dataset for this file name")
        counts[d[0]] += 1
    if counts != EXPECTED:
        sys.exit(f"make-dev-set: {data_dir}: expected {EXPECTED} recordings, found {counts}")
    return names


def rows(names, data_dir):
    out = []
    index = {"train": 0, "validation": 0}
    for name in names:
        _, split, seated = dataset_of(name)
        i = index[split]
        index[split] += 1
        bodies = TRAIN_BODIES if split == "train" else VALIDATION_BODIES
        # Round robin over the split's bodies; every fifth row a blend of two of them.
        n = len(bodies)
        body = bodies[i % n]
        if i % 5 == 2:
            # The partner is 1..n-1 places on, never the body itself.
            other = bodies[(i % n + 1 + (i // 5) % (n - 1)) % n]
            body = f"{body}+{other}@{BLEND_WEIGHTS[(i // 5) % len(BLEND_WEIGHTS)]}"
        # Seated recordings: the three seated rooms in turn. Standing ones: mostly standing, every
        # seventh on a chair, every eleventh at a table and every thirteenth in a wheelchair (the
        # synthesis seats the legs), so the training split has every room too.
        if seated:
            scene = SEATED_SCENES[i % len(SEATED_SCENES)]
        elif i % 7 == 3:
            scene = "chair"
        elif i % 11 == 5:
            scene = "table"
        elif i % 13 == 8:
            scene = "wheelchair"
        elif split == "validation" and holds_arms_in_front(os.path.join(data_dir, name)):
            scene = "arms-front"
        else:
            scene = "standing"
        # Mostly the Kinect v1 model, every fourth row time-of-flight.
        sensor = "tof" if i % 4 == 1 else "kinect1"
        out.append((name, body, scene, sensor, seed_of(name), split))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default=os.path.join(os.path.dirname(ROOT), "shared", "data"))
    parser.add_argument("-o", dest="out", default=os.path.join(HERE, "depth-dev-set.csv"))
    args = parser.parse_args()
    table = rows(recordings(args.data), args.data)
    lines = [
        "# The depth world's development set (eval/README.md), written by eval/make-dev-set.py:",
        "# do not edit by hand. Recordings are relative to the shared data folder (../shared/data).",
        "# train: IRDS 215 + KIMORE p1 on " + ", ".join(TRAIN_BODIES) + ".",
        "# validation: UI-PRMD s01 + WMFT s01 + CMU 13 on " + ", ".join(VALIDATION_BODIES) + ".",
        "recording,body,scene,sensor,seed,split",
    ]
    lines += [",".join(str(v) for v in row) for row in table]
    with open(args.out, "w", encoding="utf-8", newline="\n") as f:
        f.write("\n".join(lines) + "\n")
    summary = {}
    for _, _, scene, sensor, _, split in table:
        for key in (split, f"{split}/{scene}", f"{split}/{sensor}"):
            summary[key] = summary.get(key, 0) + 1
    print(f"make-dev-set: wrote {args.out}: {len(table)} rows; " +
          ", ".join(f"{k} {v}" for k, v in sorted(summary.items())), file=sys.stderr)


if __name__ == "__main__":
    main()
