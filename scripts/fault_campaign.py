#!/usr/bin/env python3
"""The fault campaign (issue 20, `make faults`): runs a sweep of configs/sweeps/faults.yaml, resumes
every run that the kill fault ended (faulty_arm.kill_exit_status, 86) or the watchdog stopped after a
hung arm call (exit 3) with `aom run --resume` until it finishes, and prints the table: per fault
type the runs, complete models, incomplete ones (each with its stop reason), crashed and lost runs,
and how many faults the decorators injected (from each run's faults.jsonl, which only evaluation
reads).

  crashed     the last process of the run ended by a signal, with a status other than 0 and the
              kill / watchdog ones, over the sweep's time limit, or exited 0 without metrics.json
  lost        killed or hung, and no resume finished it (within --max-resumes)
  complete    metrics.json says complete; incomplete: it does not, and stop_reason names why

Exits 1 when the targets are missed: at least 95 % complete, no crash, no lost run, a stop reason
for every incomplete run.

Usage: scripts/fault_campaign.py [--aom build/bin/aom] [--jobs N] [--out DIR]
           [--variants a,b] [--objects a,b] [--seeds 1,2] [--table-only] SWEEP_FILE
--variants / --objects / --seeds run a subset (a derived sweep file is written into DIR).
--table-only prints the table of a campaign folder without running anything.
"""
import argparse
import collections
import concurrent.futures
import csv
import json
import os
import subprocess
import sys

import yaml

KILL_STATUS = 86       # faulty_arm's kill_exit_status default (configs/faults.yaml keeps it)
WATCHDOG_STATUS = 3    # core::Watchdog::kExitCode: a call overran pipeline.plugin_timeout_s
RESUMABLE = (KILL_STATUS, WATCHDOG_STATUS)


def subset_file(sweep_file, out, variants, objects, seeds):
    """A copy of the sweep file restricted to the given variants, objects and seeds."""
    spec = yaml.safe_load(open(sweep_file))
    here = os.path.dirname(os.path.abspath(sweep_file))
    spec["base"] = os.path.normpath(os.path.join(here, spec["base"]))

    def label(entry):
        return entry if isinstance(entry, str) else entry.get("label", entry.get("object"))

    if variants:
        spec["variants"] = [v for v in spec["variants"] if v["label"] in variants]
    if objects:
        spec["objects"] = [o for o in spec["objects"] if label(o) in objects]
    if seeds:
        spec["seeds"] = seeds
    if not spec["variants"] or not spec["objects"]:
        sys.exit("the subset is empty: check --variants / --objects against " + sweep_file)
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "faults_subset.yaml")
    with open(path, "w") as f:
        f.write("# A subset of " + os.path.relpath(sweep_file) + " written by scripts/fault_campaign.py\n")
        yaml.safe_dump(spec, f, sort_keys=False)
    return path


def resume(aom, cell_dir, max_resumes):
    """Resumes a killed or stopped run until it ends otherwise; returns the attempts' exit statuses."""
    record = json.load(open(os.path.join(cell_dir, "cell.json")))
    run_dir = os.path.join(cell_dir, "run")
    statuses = []
    with open(os.path.join(cell_dir, "resume.log"), "a") as log:
        for _ in range(max_resumes):
            done = subprocess.run(["nice", aom, "run", "--resume", run_dir], cwd=record["workdir"], stdout=log,
                                  stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, timeout=1800)
            statuses.append(done.returncode)
            if done.returncode not in RESUMABLE:
                break
    with open(os.path.join(cell_dir, "resumes.json"), "w") as f:
        json.dump({"statuses": statuses}, f)
    return statuses


def faults_of(run_dir):
    counts = collections.Counter()
    try:
        for line in open(os.path.join(run_dir, "faults.jsonl")):
            entry = json.loads(line)
            if entry.get("applied", True):
                counts[entry["fault"]] += 1
    except OSError:
        pass
    return counts


def classify(folder, row):
    """(outcome, reason, resumed, faults) of one cell."""
    cell_dir = os.path.join(folder, "cells", row["cell"])
    run_dir = os.path.join(cell_dir, "run")
    statuses = [int(row["exit_code"])] if row["exit_code"] not in ("", None) else []
    resumed = 0
    try:
        statuses += json.load(open(os.path.join(cell_dir, "resumes.json")))["statuses"]
        resumed = len(statuses) - 1
    except (OSError, ValueError):
        pass
    metrics = {}
    try:
        metrics = json.load(open(os.path.join(run_dir, "metrics.json")))
    except (OSError, ValueError):
        pass
    faults = faults_of(run_dir)
    last = statuses[-1] if statuses else None
    if row["status"] == "timeout":
        return "crashed", "over the sweep's time limit", resumed, faults
    if row["signal"] and not resumed:
        return "crashed", "killed by " + row["signal"], resumed, faults
    if last in RESUMABLE:
        return "lost", f"ended with exit {last} and no resume finished it", resumed, faults
    if last != 0:
        return "crashed", f"exit {last}" + (f" after {resumed} resume(s)" if resumed else ""), resumed, faults
    if not metrics:
        return "crashed", "exited 0 without metrics.json", resumed, faults
    if metrics.get("complete"):
        return "complete", "", resumed, faults
    return "incomplete", metrics.get("stop_reason", ""), resumed, faults


def short(reason):
    """The stop reason without its figures, to group the table's reasons."""
    last = "no support change succeeded (last: "
    if reason.startswith(last):  # what the last attempt ran into says more than the headline
        return "no support change succeeded, last: " + short(reason[len(last):]).rstrip(")")
    text = reason.split(" (")[0].split("; ")[0]
    for prefix in ("stopped in loop 1: ", "stopped in loop 2: ", "stopped in loop 3: "):
        if text.startswith(prefix):
            text = "stopped: " + text[len(prefix):]
    return text[:200]


def table(folder):
    rows = list(csv.DictReader(open(os.path.join(folder, "results.csv"))))
    by_variant = collections.OrderedDict()
    outcomes = collections.Counter()
    reasons = collections.Counter()
    problems = []
    for row in rows:
        outcome, reason, resumed, faults = classify(folder, row)
        outcomes[outcome] += 1
        v = by_variant.setdefault(row["variant"], collections.Counter())
        v["runs"] += 1
        v[outcome] += 1
        v["resumed"] += resumed > 0
        v["faults"] += sum(faults.values())
        if outcome == "incomplete":
            if not reason:
                problems.append(f"{row['cell']}: incomplete without a stop reason")
            reasons[(row["variant"], short(reason))] += 1
        elif outcome in ("crashed", "lost"):
            problems.append(f"{row['cell']}: {outcome}: {reason}")
    print("| fault | runs | faults injected | complete | incomplete | crashed | lost | resumed |")
    print("|---|---|---|---|---|---|---|---|")
    for name, v in by_variant.items():
        print(f"| {name} | {v['runs']} | {v['faults']} | {v['complete']} | {v['incomplete']} | {v['crashed']} "
              f"| {v['lost']} | {v['resumed']} |")
    total = len(rows)
    print(f"| **all** | {total} | {sum(v['faults'] for v in by_variant.values())} | {outcomes['complete']} "
          f"| {outcomes['incomplete']} | {outcomes['crashed']} | {outcomes['lost']} "
          f"| {sum(v['resumed'] for v in by_variant.values())} |")
    if reasons:
        print("\nIncomplete runs by stop reason:\n")
        for (variant, reason), n in sorted(reasons.items()):
            print(f"- {variant}: {n} x {reason}")
    for line in problems:
        print("problem:", line)
    share = outcomes["complete"] / total if total else 0.0
    verdict = share >= 0.95 and outcomes["crashed"] == 0 and outcomes["lost"] == 0 and not any(
        "without a stop reason" in p for p in problems)
    print(f"\n{outcomes['complete']} of {total} complete ({100 * share:.1f} %; target >= 95 %), "
          f"{outcomes['crashed']} crashed, {outcomes['lost']} lost (targets 0): {'PASS' if verdict else 'FAIL'}")
    return 0 if verdict else 1


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sweep_file")
    parser.add_argument("--aom", default="build/bin/aom")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", default="runs/faults")
    parser.add_argument("--variants", default="")
    parser.add_argument("--objects", default="")
    parser.add_argument("--seeds", default="")
    parser.add_argument("--max-resumes", type=int, default=5)
    parser.add_argument("--table-only", action="store_true")
    args = parser.parse_args()
    if not args.table_only:
        aom = os.path.abspath(args.aom)
        sweep = args.sweep_file
        split = lambda text: [t for t in text.split(",") if t]
        if args.variants or args.objects or args.seeds:
            sweep = subset_file(sweep, args.out, split(args.variants), split(args.objects),
                                [int(s) for s in split(args.seeds)])
        # The sweep's own exit status is 1 when a cell failed: killed cells are resumed below.
        subprocess.run([aom, "sweep", sweep, "--jobs", str(args.jobs), "--out", args.out])
        rows = list(csv.DictReader(open(os.path.join(args.out, "results.csv"))))
        to_resume = [r for r in rows if r["exit_code"] not in ("", None) and int(r["exit_code"]) in RESUMABLE and
                     not os.path.exists(os.path.join(args.out, "cells", r["cell"], "resumes.json"))]
        if to_resume:
            print(f"resuming {len(to_resume)} run(s) that were killed or stopped by the watchdog", flush=True)
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            futures = {pool.submit(resume, aom, os.path.join(args.out, "cells", r["cell"]), args.max_resumes): r
                       for r in to_resume}
            for future in concurrent.futures.as_completed(futures):
                print(f"resumed {futures[future]['cell']}: exit statuses {future.result()}", flush=True)
    print()
    return table(args.out)


if __name__ == "__main__":
    sys.exit(main())
