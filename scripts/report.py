#!/usr/bin/python3
"""Writes RESULTS/report.md: the figures, each case's parameters, timings and energy residuals, and a
measured check of each qualitative finding of the flat-punch paper (SPEC §4).

    /usr/bin/python3 scripts/report.py RESULTS [--figures]   (--figures runs figures.py first)

Every finding is a number computed from the case files with a stated threshold; "holds" or "does
not hold" follows from the number, and a finding whose data is missing says so.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figures  # noqa: E402
from figures import CASES, FIG1_INDENT, FIG2_INDENT, FIG4_MAX  # noqa: E402

# Thresholds of the checks; they are judgement, stated here and printed in the report.
ASYMMETRY_MAX_CORR = 0.9       # mirror correlation below this: the field is not symmetric
LARGE_ROTATION_RATIO = 2.0     # RMS omega without / with rolling resistance above this
CORNER_RATIO = 1.5             # mean |rotation| near the corners / elsewhere above this
STILL_ZONE_RATIO = 0.5         # mean |rotation| in the wedge / around it below this
RIGID_MOTION_TOL = 0.25        # |mean v_y in wedge / punch velocity - 1| below this
MARKED_OVER_LITTLE = 2.0       # rolling-resistance load change / other changes above this
LOAD_INDENTS = [0.1, 0.2, 0.3, 0.4, 0.475]  # [in]
LOAD_HALF_WINDOW = 0.01        # [in] loads averaged over indentation ± this (DEM noise)


def verdict(ok):
    return "**holds**" if ok else "**does not hold**"


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "n/a"
    return f"{x:.{digits}g}"


def region(case, snap):
    """Centred coordinates under the punch: dx [in], depth below the punch face [in]."""
    cx, y0, w, _ = case.punch()
    face = y0 - snap["indentation"]
    return snap["position"][:, 0] - cx, face - snap["position"][:, 1], w


def in_window(case, snap):
    xmin, xmax, ymin, ymax = figures.window(case)
    xy = snap["position"]
    return (xy[:, 0] > xmin) & (xy[:, 0] < xmax) & (xy[:, 1] > ymin) & (xy[:, 1] < ymax)


def mirror_correlation(case, snap, field):
    """Correlation between the field binned on a grid under the punch and its mirror image about
    the punch axis. Rotation is a pseudo-scalar: a mirror-symmetric flow has f(-x) = -f(x), so
    the mirror of f is -f(-x). 1 means symmetric."""
    dx, depth, w = region(case, snap)
    half = 2.0 * max(w, 1.0)
    sel = (np.abs(dx) < half) & (depth > -0.1) & (depth < 1.5 * max(w, 1.0))
    nx, ny = 20, 8
    ix = np.clip(((dx[sel] + half) / (2 * half) * nx).astype(int), 0, nx - 1)
    iy = np.clip(((depth[sel] + 0.1) / (1.5 * max(w, 1.0) + 0.1) * ny).astype(int), 0, ny - 1)
    total = np.zeros((ny, nx))
    count = np.zeros((ny, nx))
    np.add.at(total, (iy, ix), snap[field][sel])
    np.add.at(count, (iy, ix), 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        f = total / count
    g = -f[:, ::-1]
    ok = np.isfinite(f) & np.isfinite(g)
    if ok.sum() < 4 or np.std(f[ok]) == 0 or np.std(g[ok]) == 0:
        return float("nan")
    return float(np.corrcoef(f[ok], g[ok])[0, 1])


def rms_in_window(case, snap, field):
    sel = in_window(case, snap)
    return float(np.sqrt(np.mean(snap[field][sel] ** 2))) if sel.any() else float("nan")


def corner_ratio(case, snap):
    """Mean |rotation| of disks within a corner radius (w/4) of either punch corner, over the mean
    |rotation| of the other disks within 1.5 w of the punch and below its face."""
    dx, depth, w = region(case, snap)
    rc = 0.25 * w
    near = (np.hypot(dx + w / 2, depth) < rc) | (np.hypot(dx - w / 2, depth) < rc)
    around = (np.abs(dx) < 1.5 * w) & (depth > 0) & (depth < 1.5 * w) & ~near
    a = np.abs(snap["rotation"])
    if near.sum() == 0 or around.sum() == 0:
        return float("nan"), 0
    return float(a[near].mean() / max(a[around].mean(), 1e-300)), int(near.sum())


def wedge(case, snap):
    """Disks in the triangle under the punch face: base the face, apex w/2 below its centre
    (the classical 45° wedge)."""
    dx, depth, w = region(case, snap)
    return (depth > 0) & (np.abs(dx) < w / 2 - depth), dx, depth, w


def still_zone(case, snap, punch_speed):
    """The wedge without the disks within w/4 of the corners (which belong to the corner
    concentration) against the band around it."""
    tri, dx, depth, w = wedge(case, snap)
    rc = 0.25 * w
    near = (np.hypot(dx + w / 2, depth) < rc) | (np.hypot(dx - w / 2, depth) < rc)
    band = ~tri & (np.abs(dx) < 1.5 * w) & (depth > 0) & (depth < 1.5 * w)
    tri = tri & ~near
    a = np.abs(snap["rotation"])
    if tri.sum() == 0 or band.sum() == 0:
        return float("nan"), float("nan"), 0
    ratio = float(a[tri].mean() / max(a[band].mean(), 1e-300))
    rigid = float("nan")
    if "velocity" in snap and punch_speed and punch_speed > 0:
        rigid = float(-snap["velocity"][tri, 1].mean() / punch_speed)
    return ratio, rigid, int(tri.sum())


def area_fraction_beside(case, snap):
    """Solid area fraction (disk areas by centre, over the box area) of two boxes w wide and w deep
    beside the punch, below the initial surface."""
    cx, y0, w, _ = case.punch()
    xy, r = snap["position"], snap["radius"]
    dx = np.abs(xy[:, 0] - cx)
    sel = (dx > w / 2) & (dx < 1.5 * w) & (xy[:, 1] < y0) & (xy[:, 1] > y0 - w)
    return float(np.sum(np.pi * r[sel] ** 2) / (2 * w * w))


def punch_speed(case):
    ind = case.observable("indentation")
    if ind is None or len(ind[1]) < 2:
        return None
    return float(np.polyfit(ind[1], ind[2], 1)[0])


def load_at(case, d):
    curve = case.load_curve()
    if curve is None:
        return float("nan")
    ind, load = curve
    sel = np.abs(ind - d) <= LOAD_HALF_WINDOW
    return float(load[sel].mean()) if sel.any() else float("nan")


def energy_summary(case):
    res = case.observable("residual")
    work = case.observable("work_punch")
    if res is None:
        return None
    final = float(res[2][-1])
    worst = float(np.max(np.abs(res[2])))
    scale = float(np.max(np.abs(work[2]))) if work is not None and len(work[2]) else float("nan")
    return final, worst, worst / scale if scale > 0 else float("nan")


def findings(cases):
    out = []

    def have(name, indent, fields):
        c = cases.get(name)
        if c is None or c.geometry is None:
            return None, None
        s = c.snapshot(indent)
        if s is None or any(f not in s for f in fields):
            return c, None
        return c, s

    # 1. Asymmetry of the flow.
    rows = []
    for name in CASES:
        c, s = have(name, FIG2_INDENT, ("position", "rotation"))
        if s is not None:
            rows.append((name, s["indentation"], mirror_correlation(c, s, "rotation")))
    if rows:
        ok = all(np.isfinite(r[2]) and r[2] < ASYMMETRY_MAX_CORR for r in rows)
        table = ", ".join(f"{n} {fmt(r)} (at {d:.3f} in)" for n, d, r in rows)
        out.append(("The flow pattern is not symmetric (random packing)",
                    f"mirror correlation of the rotation field under the punch (1 = symmetric; "
                    f"threshold < {ASYMMETRY_MAX_CORR}): {table}", ok))
    else:
        out.append(("The flow pattern is not symmetric", "no rotation snapshots", None))

    # 2. Large rotations without rolling resistance.
    c0, s0 = have("Km=0", FIG1_INDENT, ("position", "omega"))
    c5, s5 = have("Km=50", FIG1_INDENT, ("position", "omega"))
    if s0 is not None and s5 is not None:
        r0, r5 = rms_in_window(c0, s0, "omega"), rms_in_window(c5, s5, "omega")
        ratio = r0 / r5 if r5 > 0 else float("inf")
        out.append(("Without rolling resistance the rotations are large",
                    f"RMS ω under the punch at {s0['indentation']:.3f} in: Km=0 {fmt(r0)} rad/s, "
                    f"Km=50 {fmt(r5)} rad/s, ratio {fmt(ratio)} (threshold > "
                    f"{LARGE_ROTATION_RATIO})", ratio > LARGE_ROTATION_RATIO))
    else:
        out.append(("Without rolling resistance the rotations are large",
                    "needs the Km=0 and Km=50 snapshots with omega", None))

    # 3. Rotations concentrate at the punch corners, with dilation beside the punch.
    c3, s3 = have("Km=300", FIG2_INDENT, ("position", "rotation"))
    if s3 is not None:
        ratio, n = corner_ratio(c3, s3)
        out.append(("Large rotations concentrate near the punch corners",
                    f"Km=300 at {s3['indentation']:.3f} in: mean |rotation| within w/4 of a corner "
                    f"({n} disks) / elsewhere within 1.5 w under the punch = {fmt(ratio)} "
                    f"(threshold > {CORNER_RATIO})", np.isfinite(ratio) and ratio > CORNER_RATIO))
        first = c3.snapshot(0.0)
        if first is not None and first["frame"] != s3["frame"]:
            a0, a1 = area_fraction_beside(c3, first), area_fraction_beside(c3, s3)
            out.append(("Dilation in the regions beside the punch",
                        f"Km=300 solid area fraction in two w × w boxes beside the punch: "
                        f"{fmt(a0, 4)} at {first['indentation']:.3f} in, {fmt(a1, 4)} at "
                        f"{s3['indentation']:.3f} in (dilation if it decreases)", a1 < a0))
        else:
            out.append(("Dilation in the regions beside the punch",
                        "needs a Km=300 snapshot near indentation 0 and one at 0.25 in", None))
    else:
        out.append(("Large rotations concentrate near the punch corners",
                    "needs the Km=300 snapshot with rotation", None))

    # 4. A near-triangular non-rotating zone moving with the punch.
    c3, s3 = have("Km=300", FIG2_INDENT, ("position", "rotation"))
    if s3 is not None:
        ratio, rigid, n = still_zone(c3, s3, punch_speed(c3))
        ok = np.isfinite(ratio) and ratio < STILL_ZONE_RATIO
        text = (f"Km=300 at {s3['indentation']:.3f} in: mean |rotation| in the 45° wedge under "
                f"the punch, corners excluded ({n} disks) / in the band around it = {fmt(ratio)} (threshold < "
                f"{STILL_ZONE_RATIO})")
        if np.isfinite(rigid):
            text += (f"; mean downward velocity of the wedge / punch speed = {fmt(rigid)} "
                     f"(moves with the punch if within ±{RIGID_MOTION_TOL} of 1)")
            ok = ok and abs(rigid - 1) < RIGID_MOTION_TOL
        out.append(("A near-triangular non-rotating zone moves with the punch", text, ok))
    else:
        out.append(("A near-triangular non-rotating zone moves with the punch",
                    "needs the Km=300 snapshot", None))

    # 5. Load: rolling resistance changes it markedly; friction, width, tan phi_m little.
    ref = cases.get("Km=50")
    if ref is not None and ref.load_curve() is not None:
        indents = [d for d in LOAD_INDENTS if np.isfinite(load_at(ref, d))]
        base = np.array([load_at(ref, d) for d in indents])

        def rel(name):
            c = cases.get(name)
            if c is None or c.load_curve() is None or not indents:
                return None
            v = np.array([load_at(c, d) for d in indents])
            with np.errstate(invalid="ignore", divide="ignore"):
                return float(np.nanmean(np.abs(v - base) / np.abs(base)))

        rolling = [r for r in (rel("Km=0"), rel("Km=300"), rel("Km=1000")) if r is not None]
        others = {n: rel(n) for n in ("Frictional", "Small", "Mtan=0.5")}
        others = {n: r for n, r in others.items() if r is not None}
        if rolling and others:
            marked = max(rolling)
            little = max(others.values())
            detail = (f"mean relative load change vs Km=50 over indentations "
                      f"{', '.join(f'{d:g}' for d in indents)} in: largest from K^m "
                      f"{fmt(marked)}; " +
                      ", ".join(f"{n} {fmt(r)}" for n, r in others.items()) +
                      f" (holds if K^m's exceeds {MARKED_OVER_LITTLE}× the largest other)")
            out.append(("Rolling resistance changes the load markedly; wall friction, punch "
                        "width and tan φm change it little", detail,
                        marked > MARKED_OVER_LITTLE * little))
        else:
            out.append(("Rolling resistance changes the load markedly", "cases missing", None))
        small = cases.get("Small")
        if small is not None and small.load_curve() is not None and indents:
            ls = np.array([load_at(small, d) for d in indents])
            sign = float(np.nanmean(ls - base))
            out.append(("The load increases slightly with the punch width (Small < Km=50)",
                        f"mean load Small − Km=50 = {fmt(sign)} lbf over the same indentations",
                        sign < 0))
    else:
        out.append(("Rolling resistance changes the load markedly", "no Km=50 load curve", None))
    return out


def param(c, *keys):
    """The first of several accepted parameter names (the writer's, then the generic ones)."""
    for k in keys:
        if k in c.params:
            return c.params[k]
    return "n/a"


def write_report(folder, cases, figs):
    lines = ["# vdem flat-punch report", "",
             f"Results folder: `{os.path.abspath(folder)}`. Cases found: "
             f"{', '.join(cases) if cases else 'none'}.", ""]
    missing = [n for n in CASES if n not in cases]
    if missing:
        lines += [f"Missing cases (skipped): {', '.join(missing)}.", ""]
    lines += ["## Figures", ""]
    for title, name in [("Figure 1: rotation rate at 0.05 in (Km=0, Km=50)",
                         "figure1_rotation_rate.png"),
                        ("Figure 2: cumulative rotation at 0.25 in (Km=300)", "figure2_rotation.png"),
                        ("Figure 4: load vs indentation to 0.475 in", "figure4_load.png")]:
        if os.path.exists(os.path.join(folder, name)):
            lines += [f"### {title}", "", f"![{title}]({name})", ""]
        else:
            lines += [f"### {title}", "", "_not produced (data missing)_", ""]

    lines += ["## Findings of the paper, measured", ""]
    for claim, detail, ok in findings(cases):
        state = "**not checked**" if ok is None else verdict(bool(ok))
        lines += [f"- {claim}: {state}. {detail}."]
    lines += [""]

    lines += ["## Cases", "",
              "| case | status | f | punch width [in] | K^m [lbf/rad] | tan φm | particles | "
              "steps | wall time [s] | steps/s |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name, c in cases.items():
        p, r = c.params, c.root
        width = c.geometry.get("punch_width") if c.geometry else param(c, "punch_width")
        lines.append(f"| {name} | {r.get('status', 'n/a')} | "
                     f"{param(c, 'punch_friction', 'wall_friction')} | {width} | "
                     f"{param(c, 'pp_k_rolling', 'rolling_stiffness')} | "
                     f"{param(c, 'pp_rolling_friction', 'rolling_friction')} | "
                     f"{p.get('particles', 'n/a')} | {r.get('steps', 'n/a')} | "
                     f"{fmt(r.get('wall_time_s'))} | {fmt(r.get('steps_per_s'))} |")
    lines += ["", "## Energy balance", "",
              "| case | final residual [lbf·in] | max abs residual [lbf·in] | "
              "max abs residual / max punch work |", "|---|---|---|---|"]
    for name, c in cases.items():
        e = energy_summary(c)
        lines.append(f"| {name} | " + (" | ".join(fmt(x) for x in e) if e else "n/a | n/a | n/a")
                     + " |")
    energy_pngs = [f"energy_{n}.png" for n in cases
                   if os.path.exists(os.path.join(folder, f"energy_{n}.png"))]
    if energy_pngs:
        lines += [""] + [f"![energy ledger {p[7:-4]}]({p})" for p in energy_pngs]
    lines += ["", "## Loads at fixed indentations [lbf]", "",
              "| case | " + " | ".join(f"{d:g} in" for d in LOAD_INDENTS) + " |",
              "|---|" + "---|" * len(LOAD_INDENTS)]
    for name, c in cases.items():
        lines.append(f"| {name} | " + " | ".join(fmt(load_at(c, d), 4) for d in LOAD_INDENTS)
                     + " |")
    lines += ["", f"Loads are means over indentation ± {LOAD_HALF_WINDOW} in.", "",
              "## Parameters of each case", ""]
    for name, c in cases.items():
        lines += [f"### {name}", "", "| parameter | value |", "|---|---|"]
        for k, v in sorted(c.params.items()):
            if k == "scene_text":
                continue
            lines.append(f"| {k} | {v} |")
        if "scene_text" in c.params:
            lines += ["", "<details><summary>scene file</summary>", "", "```toml",
                      str(c.params["scene_text"]).rstrip(), "```", "", "</details>"]
        lines += [""]
    path = os.path.join(folder, "report.md")
    with open(path + ".part", "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(path + ".part", path)
    return path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", help="results folder with one <case>.h5 per case")
    ap.add_argument("--figures", action="store_true", help="run figures.py on the folder first")
    ap.add_argument("--no-energy", action="store_true", help="with --figures: no ledger plots")
    a = ap.parse_args(argv)
    if not os.path.isdir(a.results):
        print(f"report: results folder '{a.results}' does not exist", file=sys.stderr)
        return 1
    if a.figures and figures.main([a.results] + (["--no-energy"] if a.no_energy else [])) != 0:
        return 1
    cases = figures.open_cases(a.results)
    if not cases:
        print(f"report: no readable case files (*.h5) in '{a.results}'", file=sys.stderr)
        return 1
    path = write_report(a.results, cases, None)
    for c in cases.values():
        c.close()
    print(f"report: wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
