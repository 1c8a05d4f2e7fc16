#!/usr/bin/env python3
"""The acceptance table of a finished `aom sweep configs/sweeps/acceptance.yaml` folder.

Prints, per object: the seeds that meet the targets (complete, completeness >= 0.99 and F-score
>= 0.95 at 3 mm), completeness / F-score / accuracy at 3 mm (median and worst), loops, wall and
compute time, and the stop reason of every cell that missed. Exits 1 when the issue's thresholds
are missed: at least 11 objects meet the targets on 2 of 3 seeds, the milk box on 3 of 3 in 2
loops, every cell ends with a model file and a stop reason, no cell crashed.
Usage: scripts/acceptance_table.py SWEEP_FOLDER
"""
import csv
import json
import os
import statistics
import sys


def main(folder):
    rows = list(csv.DictReader(open(os.path.join(folder, "results.csv"))))
    by_object = {}
    problems = []
    for row in rows:
        cell_dir = os.path.join(folder, "cells", row["cell"], "run")
        metrics = {}
        try:
            with open(os.path.join(cell_dir, "metrics.json")) as f:
                metrics = json.load(f)
        except (OSError, ValueError):
            problems.append(f"{row['cell']}: no metrics.json (status {row['status']})")
        if row["status"] != "ok":
            problems.append(f"{row['cell']}: {row['status']} (exit {row['exit_code']}, signal {row['signal']})")
        if not os.path.exists(os.path.join(cell_dir, "model.ply")):
            problems.append(f"{row['cell']}: no model.ply")
        if not metrics.get("stop_reason"):
            problems.append(f"{row['cell']}: no stop reason")
        by_object.setdefault(row["object"], []).append((row, metrics))

    def number(metrics, key):
        value = metrics.get(key)
        return float(value) if isinstance(value, (int, float)) else float("nan")

    def meets(metrics):
        return bool(metrics.get("complete")) and number(metrics, "completeness_3mm") >= 0.99 and \
            number(metrics, "fscore_3mm") >= 0.95

    print("| object | seeds meeting the targets | completeness 3 mm median (worst) | F-score 3 mm median (worst) "
          "| accuracy mm median (worst) | loops | wall s | compute s |")
    print("|---|---|---|---|---|---|---|---|")
    passing = 0
    missed = []
    for name, cells in by_object.items():
        good = sum(meets(m) for _, m in cells)
        passing += good >= 2
        column = lambda key, worst: (
            f"{statistics.median(number(m, key) for _, m in cells):.4g} ({worst(number(m, key) for _, m in cells):.4g})")
        loops = "/".join(str(m.get("loops", "-")) for _, m in cells)
        wall = "/".join(f"{number(m, 'wall_s'):.0f}" for _, m in cells)
        compute = "/".join(f"{number(m, 'compute_s'):.1f}" for _, m in cells)
        print(f"| {name} | {good} of {len(cells)} | {column('completeness_3mm', min)} | {column('fscore_3mm', min)} "
              f"| {column('accuracy_mm', max)} | {loops} | {wall} | {compute} |")
        for row, m in cells:
            if not meets(m):
                missed.append(f"{row['cell']}: {m.get('stop_reason', row['status'])}")
        if name == "milk_box_blue" and not all(meets(m) and m.get("loops") == 2 for _, m in cells):
            problems.append("milk_box_blue: not complete in 2 loops on every seed")
    print()
    for line in missed:
        print("missed:", line)
    for line in problems:
        print("problem:", line)
    verdict = passing >= 11 and not problems
    print(f"\n{passing} of {len(by_object)} objects meet the targets on at least 2 of 3 seeds (needed: 11); "
          f"{'PASS' if verdict else 'FAIL'}")
    return 0 if verdict else 1


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1]))
