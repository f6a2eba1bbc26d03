#!/usr/bin/env python3
"""Does a demonstration recorded through the depth tracker give the recording's own analysis?

For each row of a depth manifest (eval/README.md), the product's own path, command by command:
`vtherapist synth-depth` renders the recording into a synthetic OpenNI2 `.oni` (and the body's
true skeleton), `vtherapist record --sensor FILE.oni` captures it through the tracker as a
therapist's demonstration would be, and `vtherapist analyze --json` analyses the recording, the
rendered body's truth and the captured demonstration. The check (issue #19): the same moving
arm, both apices within 3 frames (at 30 frames a second) and the amplitude within 2 cm.

The recording itself and the rendered body differ in size (the body is another person's shape),
so the amplitude is compared with the rendered body's truth; the arm and the apices with both.

Usage: eval/demonstration-check.py [--manifest M] [--split S] [--vtherapist BIN] [--model M]
                                   [--rows N] [--json]
Prints one line per row and a summary; exits 1 when a command fails.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
APEX_FRAMES = 3
FPS = 30.0
AMPLITUDE_M = 0.02


def manifest_rows(path, split):
    with open(path, encoding="utf-8") as f:
        lines = [line for line in f if not line.startswith("#")]
    for row in csv.DictReader(lines):
        if split is None or row["split"] == split:
            yield row


def run(args):  # a command that must succeed
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        last = done.stderr.strip().splitlines()[-1:] or [""]
        raise RuntimeError(f"{' '.join(args)}: exit {done.returncode}: {last[0]}")
    return done.stdout


# What a file that cannot be analysed (nobody captured, no torso tracked) counts as.
NO_ANALYSIS = {"arm": "none", "parameterizable": False, "amplitude_m": None}


def analyse(vtherapist, path):
    done = subprocess.run([vtherapist, "analyze", path, "--json"], capture_output=True, text=True)
    return json.loads(done.stdout) if done.returncode == 0 else dict(NO_ANALYSIS)


def apex_seconds(analysis):
    if not analysis.get("parameterizable"):
        return None
    return [frame / analysis["fps"] for frame in analysis["apex"]]


def agrees(reference, demo, with_amplitude):
    """(same arm, apices within 3 frames, amplitude within 2 cm or None when not compared)."""
    same_arm = reference["arm"] == demo["arm"]
    ref_apex, demo_apex = apex_seconds(reference), apex_seconds(demo)
    apex_ok = (ref_apex is not None and demo_apex is not None and
               all(abs(a - b) <= APEX_FRAMES / FPS + 1e-9 for a, b in zip(ref_apex, demo_apex)))
    amplitude_ok = None
    if with_amplitude:
        amplitude_ok = (reference["amplitude_m"] is not None and demo["amplitude_m"] is not None
                        and abs(reference["amplitude_m"] - demo["amplitude_m"]) <= AMPLITUDE_M)
    return same_arm, apex_ok, amplitude_ok


def check_row(row, options, folder):
    recording = row["recording"]
    if not os.path.isabs(recording):
        recording = os.path.join(options.data, recording)
    name = os.path.splitext(os.path.basename(recording))[0]
    oni = os.path.join(folder, name + ".oni")
    truth = os.path.join(folder, name + "_truth.csv")
    demo = os.path.join(folder, name + "_demo.csv")
    run([options.vtherapist, "synth-depth", recording, "-o", oni, "--body", row["body"],
         "--scene", row["scene"], "--sensor", row["sensor"], "--seed", row["seed"],
         "--truth", truth])
    recorded = subprocess.run([options.vtherapist, "record", "--sensor", oni, "--seconds", "600",
                               "--model", options.model, "-o", demo],
                              capture_output=True, text=True)
    paths = [("recording", recording), ("truth", truth)]
    if recorded.returncode == 0:
        paths.append(("demo", demo))
    analyses = {key: analyse(options.vtherapist, path) for key, path in paths}
    for path in (oni, truth, demo):
        if os.path.exists(path):
            os.remove(path)
    if recorded.returncode != 0:
        # Nobody captured: a row that fails all three checks.
        analyses["demo"] = dict(NO_ANALYSIS)
    return {
        "recording": row["recording"], "body": row["body"], "scene": row["scene"],
        "sensor": row["sensor"],
        "arm": {key: a["arm"] for key, a in analyses.items()},
        "apex_s": {key: apex_seconds(a) for key, a in analyses.items()},
        "amplitude_m": {key: a["amplitude_m"] for key, a in analyses.items()},
        "vs_recording": agrees(analyses["recording"], analyses["demo"], False),
        "vs_truth": agrees(analyses["truth"], analyses["demo"], True),
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--manifest", default=os.path.join(HERE, "depth-dev-set.csv"))
    parser.add_argument("--split", default="validation")
    parser.add_argument("--data", default=os.path.join(os.path.dirname(ROOT), "shared", "data"))
    parser.add_argument("--vtherapist", default=os.path.join(ROOT, "build", "daemon", "vtherapist"))
    parser.add_argument("--model",
                        default=os.path.join(ROOT, "config", "models", "body-parts.forest"))
    parser.add_argument("--rows", type=int, default=0, help="at most this many rows")
    parser.add_argument("--json", action="store_true")
    options = parser.parse_args()
    rows = list(manifest_rows(options.manifest, options.split or None))
    if options.rows > 0:
        rows = rows[:options.rows]
    results = []
    with tempfile.TemporaryDirectory() as folder:
        for row in rows:
            try:
                results.append(check_row(row, options, folder))
            except RuntimeError as error:
                print("demonstration-check: " + str(error), file=sys.stderr)
                return 1
            r = results[-1]
            if not options.json:
                arm, apex, _ = r["vs_recording"]
                _, apex_t, amplitude = r["vs_truth"]
                a = r["amplitude_m"]
                difference = (f"{100 * (a['demo'] - a['truth']):+5.1f} cm"
                              if a["demo"] is not None and a["truth"] is not None else "    - cm")
                print(f"{r['recording']:42s} {r['scene']:10s} arm {r['arm']['demo']:>5s} "
                      f"{'ok' if arm else 'DIFF':4s} apex {'ok' if apex else 'DIFF':4s} "
                      f"(truth {'ok' if apex_t else 'DIFF':4s}) amplitude {difference} "
                      f"{'ok' if amplitude else 'DIFF'}", flush=True)
    summary = {
        "rows": len(results),
        "same_arm": sum(r["vs_recording"][0] for r in results),
        "apex_within_3_frames_of_recording": sum(r["vs_recording"][1] for r in results),
        "apex_within_3_frames_of_truth": sum(r["vs_truth"][1] for r in results),
        "amplitude_within_2cm_of_truth": sum(bool(r["vs_truth"][2]) for r in results),
        "all_three": sum(r["vs_recording"][0] and r["vs_recording"][1] and r["vs_truth"][2]
                         for r in results),
    }
    if options.json:
        print(json.dumps({"summary": summary, "rows": results}, indent=2))
    else:
        print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
