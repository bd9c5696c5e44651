#!/usr/bin/python3
"""Work–precision study of the vdem integrators.

Runs bench_integrators (Google Benchmark) for the WorkPrecision/* benchmarks, and writes
  <out>/work_precision.csv   problem, integrator, dt, dt/t_ref, steps, time per run, errors
  <out>/work_precision.png   log-log error vs CPU time per run, one panel per problem x metric
and prints, for a few error targets, the fastest (integrator, dt) meeting each.

Usage (Debian's matplotlib):
  /usr/bin/python3 bench/work_precision.py --bench build/bench/bench_integrators --out docs
  /usr/bin/python3 bench/work_precision.py --json results.json --out docs   # re-plot only
"""
import argparse
import csv
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {
    "symplectic_euler": ("tab:gray", "x"),
    "leapfrog": ("tab:blue", "o"),
    "velocity_verlet": ("tab:green", "s"),
    "gear4": ("tab:orange", "^"),
    "gear5": ("tab:red", "v"),
}


def run_bench(path, min_time):
    out = subprocess.run(
        [path, "--benchmark_filter=WorkPrecision", "--benchmark_format=json",
         f"--benchmark_min_time={min_time}"],
        check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def rows_from(data):
    rows = []
    for b in data["benchmarks"]:
        if not b["name"].startswith("WorkPrecision/"):
            continue
        _, problem, integrator, _k = b["name"].split("/")[:4]
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
        row = {
            "problem": problem,
            "integrator": integrator,
            "dt": b["dt"],
            "dt_over_tref": b["dt_over_tref"],
            "steps_per_run": b["steps_per_run"],
            # CPU time: the shared build machine is loaded, wall time is noisier.
            "seconds_per_run": b["cpu_time"] * scale,
            "wall_seconds_per_run": b["real_time"] * scale,
        }
        for key, value in b.items():
            if key.startswith("err_"):
                row[key] = value
        rows.append(row)
    return rows


def write_csv(rows, path):
    keys = sorted({k for r in rows for k in r}, key=lambda k: (not k[0].isalpha(), k))
    order = ["problem", "integrator", "dt", "dt_over_tref", "steps_per_run", "seconds_per_run",
             "wall_seconds_per_run"]
    keys = order + [k for k in keys if k not in order]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{r[k]:.6g}" if isinstance(r.get(k), float) else r.get(k, "")) for k in keys})


def metrics_of(rows, problem):
    """The error metrics a problem reports (each problem has its own)."""
    return sorted({k for r in rows if r["problem"] == problem for k in r if k.startswith("err_")})


def plot(rows, path):
    problems = sorted({r["problem"] for r in rows})
    ncols = max(len(metrics_of(rows, p)) for p in problems)
    fig, axes = plt.subplots(len(problems), ncols, figsize=(5.5 * ncols, 4.2 * len(problems)),
                             squeeze=False)
    for i, p in enumerate(problems):
        for j in range(len(metrics_of(rows, p)), ncols):
            axes[i][j].axis("off")
        for j, m in enumerate(metrics_of(rows, p)):
            ax = axes[i][j]
            for integ, (color, marker) in STYLE.items():
                pts = sorted((r["seconds_per_run"], r[m]) for r in rows
                             if r["problem"] == p and r["integrator"] == integ and r.get(m, 0) > 0)
                if pts:
                    ax.loglog([a for a, _ in pts], [b for _, b in pts], marker=marker, color=color,
                              label=integ, lw=1, ms=4)
            ax.set_title(f"{p}: {m[4:]} error")
            ax.set_xlabel("CPU time per run [s]")
            ax.set_ylabel("relative error" + (" (mean of 20 phases)" if p.startswith("collision") else
                                              " vs dt/16 reference"))
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def recommend(rows, targets=(1e-2, 1e-3, 1e-4, 1e-6)):
    lines = []
    for p in sorted({r["problem"] for r in rows}):
        metrics = metrics_of(rows, p)
        for t in targets:
            ok = [r for r in rows if r["problem"] == p and all(r.get(m, 1) <= t for m in metrics)]
            if not ok:
                lines.append(f"{p}: error <= {t:g}: none in the sweep")
                continue
            best = min(ok, key=lambda r: r["seconds_per_run"])
            lines.append(f"{p}: error <= {t:g}: {best['integrator']} at dt/t_ref = "
                         f"{best['dt_over_tref']:.3g} ({best['seconds_per_run'] * 1e6:.1f} us per run)")
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", default="build/bench/bench_integrators")
    ap.add_argument("--json", help="read a saved Google Benchmark JSON instead of running")
    ap.add_argument("--out", default="docs")
    ap.add_argument("--min-time", default="0.02", help="seconds per benchmark (a number)")
    a = ap.parse_args()
    if a.json:
        with open(a.json) as f:
            data = json.load(f)
    else:
        data = run_bench(a.bench, a.min_time)
    rows = rows_from(data)
    if not rows:
        sys.exit("no WorkPrecision benchmarks in the output")
    os.makedirs(a.out, exist_ok=True)
    write_csv(rows, os.path.join(a.out, "work_precision.csv"))
    plot(rows, os.path.join(a.out, "work_precision.png"))
    print("\n".join(recommend(rows)))
    print(f"wrote {a.out}/work_precision.csv and {a.out}/work_precision.png")


if __name__ == "__main__":
    main()
