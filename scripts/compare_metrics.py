#!/usr/bin/env python3
"""Compares two trees of run outputs (e.g. a baseline binary's and a refactored one's).

Usage: compare_metrics.py BASE NEW [--tol 1e-9]

For every metrics.json, log.csv and sweep.csv under BASE, the file at the same relative path
under NEW must exist and agree: the same keys (and the same CSV header and row count), strings
and booleans equal, numbers within the tolerance, absolute or relative (|a − b| <= tol or
|a − b| <= tol · max(|a|, |b|)); "nan"/"inf" equal themselves. Wall-clock figures are skipped:
the metrics keys solve_time, controller_tick, wall_time_s, real_time_factor, wall_time_split and
the log column solve_time_us. Prints one line per file and every difference; exits 1 on any.
"""
import argparse
import csv
import json
import math
import os
import sys

TIMING_KEYS = {"solve_time", "controller_tick", "wall_time_s", "real_time_factor",
               "wall_time_split"}
TIMING_COLUMNS = {"solve_time_us"}


def as_number(v):
    """A JSON or CSV value as a float if it is numeric (non-finite spelt as strings too)."""
    if isinstance(v, bool):
        return None
    if isinstance(v, (int, float)):
        return float(v)
    if isinstance(v, str) and v in ("nan", "inf", "-inf"):
        return float(v)
    return None


def close(a, b, tol):
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    if math.isinf(a) or math.isinf(b):
        return a == b
    d = abs(a - b)
    return d <= tol or d <= tol * max(abs(a), abs(b))


def compare_json(a, b, path, tol, diffs):
    if isinstance(a, dict) and isinstance(b, dict):
        ka = set(a) - TIMING_KEYS
        kb = set(b) - TIMING_KEYS
        for k in sorted(ka ^ kb):
            diffs.append(f"{path}/{k}: only in {'base' if k in ka else 'new'}")
        for k in sorted(ka & kb):
            compare_json(a[k], b[k], f"{path}/{k}", tol, diffs)
        return
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            diffs.append(f"{path}: length {len(a)} vs {len(b)}")
            return
        for i, (x, y) in enumerate(zip(a, b)):
            compare_json(x, y, f"{path}[{i}]", tol, diffs)
        return
    na, nb = as_number(a), as_number(b)
    if na is not None and nb is not None:
        if not close(na, nb, tol):
            diffs.append(f"{path}: {a!r} vs {b!r}")
        return
    if a != b:
        diffs.append(f"{path}: {a!r} vs {b!r}")


def compare_csv(fa, fb, tol, diffs):
    with open(fa, newline="") as f:
        ra = list(csv.reader(f))
    with open(fb, newline="") as f:
        rb = list(csv.reader(f))
    if not ra or not rb or ra[0] != rb[0]:
        diffs.append("header differs")
        return
    if len(ra) != len(rb):
        diffs.append(f"rows: {len(ra) - 1} vs {len(rb) - 1}")
        return
    header = ra[0]
    skip = {i for i, c in enumerate(header) if c in TIMING_COLUMNS}
    worst = {}
    for r, (x, y) in enumerate(zip(ra[1:], rb[1:]), start=1):
        if len(x) != len(y):
            diffs.append(f"row {r}: {len(x)} vs {len(y)} values")
            continue
        for i, (u, v) in enumerate(zip(x, y)):
            if i in skip or u == v:
                continue
            try:
                same = close(float(u), float(v), tol)
            except ValueError:  # a non-numeric cell: only identical text agrees
                same = False
            if not same:
                worst.setdefault(header[i], (r, u, v))
    for c, (r, u, v) in worst.items():
        diffs.append(f"column {c}: first difference at row {r}: {u} vs {v}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("base")
    ap.add_argument("new")
    ap.add_argument("--tol", type=float, default=1e-9)
    args = ap.parse_args()
    failed = False
    n = 0
    for root, _, files in sorted(os.walk(args.base)):
        for name in sorted(files):
            if name not in ("metrics.json", "log.csv", "sweep.csv"):
                continue
            rel = os.path.relpath(os.path.join(root, name), args.base)
            fa, fb = os.path.join(args.base, rel), os.path.join(args.new, rel)
            diffs = []
            if not os.path.exists(fb):
                diffs.append("missing in new")
            elif name == "metrics.json":
                with open(fa) as f:
                    ja = json.load(f)
                with open(fb) as f:
                    jb = json.load(f)
                compare_json(ja, jb, "", args.tol, diffs)
            else:
                compare_csv(fa, fb, args.tol, diffs)
            n += 1
            print(f"{'ok  ' if not diffs else 'DIFF'} {rel}")
            for d in diffs:
                print(f"     {d}")
            failed |= bool(diffs)
    if n == 0:
        print("no metrics.json, log.csv or sweep.csv under " + args.base)
        return 1
    print(f"{n} files compared, tolerance {args.tol:g}: " + ("DIFFERENCES" if failed else "all agree"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
