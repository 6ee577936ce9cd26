#!/usr/bin/env python3
"""Runs robustness scenarios (scenarios/robustness/ by default) and prints each case's criteria.

Usage: scripts/robustness.py [FILES or DIRS ...] [--mocca build/mocca] [--out out/robustness]
                             [--filter REGEX] [--jobs N] [--no-run]

Each scenario runs as `mocca sim FILE --out OUT/<file stem>`; its metrics.json gives the run's
criteria (`criteria`: value, threshold, comparison, pass) and the plan's (`plan.criteria`: value,
threshold, verdict), printed one row per criterion, then one summary row per case. The table is
also written to OUT/robustness.md and the rows to OUT/robustness.json. --no-run reads the
metrics.json of earlier runs only. Exit code 0 iff every case passed.
"""
import argparse
import json
import pathlib
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

ROOT = pathlib.Path(__file__).resolve().parent.parent


def scenario_files(paths):
    files = []
    for p in paths:
        p = pathlib.Path(p)
        files += sorted(p.glob("*.yaml")) if p.is_dir() else [p]
    return files


def fmt(x):
    if isinstance(x, float):
        return f"{x:.4g}"
    return str(x)


def rows_of(case, m):
    rows = []
    for c in m.get("criteria", []):
        rows.append((case, c["name"], fmt(c["value"]), c["comparison"] + " " + fmt(c["threshold"]),
                     "pass" if c["pass"] else "FAIL"))
    for name, c in sorted(m.get("plan", {}).get("criteria", {}).items()):
        rows.append((case, "plan." + name, fmt(c["value"]), fmt(c["threshold"]),
                     "pass" if c["verdict"] == "pass" else "FAIL"))
    # Figures that are not criteria but tell how close a case came.
    for key in ("max_torque_ratio", "torque_saturation_ticks", "max_com_deviation_m"):
        if key in m:
            rows.append((case, key, fmt(m[key]), "-", "info"))
    for p in m.get("perturbations", {}).get("pushes", []):
        rows.append((case, "push impulse / capture bound [N s]",
                     f"{fmt(p['impulse_ns'])} / {fmt(p['capture_bound_ns'])}",
                     "loaded: " + ",".join(p["loaded_soles"]), "info"))
    pm = m.get("perturbations", {})
    if "controller_mass_kg" in pm and pm["controller_mass_kg"] != pm["simulated_mass_kg"]:
        rows.append((case, "controller / simulated mass [kg]",
                     f"{fmt(pm['controller_mass_kg'])} / {fmt(pm['simulated_mass_kg'])}", "-", "info"))
    return rows


def run_one(mocca, f, out):
    d = out / f.stem
    r = subprocess.run([str(mocca), "sim", str(f), "--out", str(d)], capture_output=True, text=True)
    return f, d, r.returncode, r.stderr.strip().splitlines()[-1:] if r.stderr else []


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="*", default=[str(ROOT / "scenarios" / "robustness")])
    ap.add_argument("--mocca", default=str(ROOT / "build" / "mocca"))
    ap.add_argument("--out", default=str(ROOT / "out" / "robustness"))
    ap.add_argument("--filter", default="")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--no-run", action="store_true")
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    files = [f for f in scenario_files(a.paths) if re.search(a.filter, f.stem)]
    if not files:
        sys.exit("no scenario files")
    if not a.no_run:
        with ThreadPoolExecutor(max_workers=a.jobs) as ex:
            for f, d, rc, tail in ex.map(lambda f: run_one(a.mocca, f, out), files):
                print(f"ran {f.stem}: exit {rc} {' '.join(tail)}", file=sys.stderr)
    rows, summary, ok_all = [], [], True
    for f in files:
        mf = out / f.stem / "metrics.json"
        if not mf.is_file():
            summary.append((f.stem, "no metrics.json (the run failed to start)"))
            ok_all = False
            continue
        m = json.loads(mf.read_text())
        rows += rows_of(f.stem, m)
        summary.append((f.stem, ("PASS " if m["success"] else "FAIL ") + m["status"]))
        ok_all = ok_all and bool(m["success"])
    lines = ["| case | criterion | value | threshold | verdict |", "| --- | --- | --- | --- | --- |"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    lines += ["", "| case | verdict |", "| --- | --- |"]
    lines += [f"| {c} | {s} |" for c, s in summary]
    text = "\n".join(lines)
    print(text)
    (out / "robustness.md").write_text(text + "\n")
    (out / "robustness.json").write_text(json.dumps(
        {"rows": [dict(zip(("case", "criterion", "value", "threshold", "verdict"), r)) for r in rows],
         "summary": [{"case": c, "status": s} for c, s in summary]}, indent=1))
    sys.exit(0 if ok_all else 1)


if __name__ == "__main__":
    main()
