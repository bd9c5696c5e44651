#!/usr/bin/python3
"""The analytic two-body contact cases run twice: through LAMMPS with the vdem plugin
(`pair_style vdem`, `fix vdem/wall`, `fix nve/sphere disc`: velocity Verlet) and through vdem's own
kernels and velocity Verlet integrator (lammps_two_body). Both get the same case file.

Checks, each with its tolerance and why:
  1. LAMMPS's masses are the case's (set explicitly: `set atom I mass M`; LAMMPS's data-file
     density would give 4/3 pi rho R^3, not vdem's disk mass): exact up to one rounding.
  2. The two trajectories (x, y, v, omega, force, torque at every step) agree to 1e-9 relative
     to the largest magnitude of each quantity: the two codes evaluate the same formulas in a
     different order, so they differ by round-off (1e-16 per operation), which a non-chaotic
     two-body contact amplifies by at most the number of steps.
  3. The measured physical outcome (restitution, contact duration, rebound velocities, rolling
     deceleration, final rolling speed) of the LAMMPS run agrees with vdem's run to 1e-9 relative
     and with the analytic value to the case's discretisation tolerance.

usage: two_body_cases.py --case NAME --lmp LMP --plugin PLUGIN.so --vdem lammps_two_body
                         [--work DIR] [--mpirun MPIRUN] [--ranks N]
"""
import argparse
import math
import os
import subprocess
import sys

import numpy as np

AGREE = 1e-9  # relative agreement of the two codes


def unit(a):
    return (math.cos(a), math.sin(a))


def law_words(d):
    return " ".join(f"{k} {v}" if isinstance(v, str) else f"{k} {v!r}" for k, v in d.items())


def zeta_of(e):
    ln = math.log(e)
    return -ln / math.sqrt(math.pi**2 + ln**2)


def exact_impact(k, m, e):
    """Duration and restitution of the clamped linear spring-dashpot impact (docs/conventions.md):
    the force reaches zero at theta_c = pi - atan2(2 zeta sqrt(1 - zeta^2), 1 - 2 zeta^2),
    theta = w0 sqrt(1 - zeta^2) t, and the bodies part with
    e_c = -exp(-kappa theta_c) (cos theta_c - kappa sin theta_c), kappa = zeta / sqrt(1 - zeta^2)."""
    z = zeta_of(e)
    s = math.sqrt(1 - z * z)
    wd = math.sqrt(k / m) * s
    kappa = z / s
    theta_c = math.pi - math.atan2(2 * z * s, 1 - 2 * z * z)
    e_c = -math.exp(-kappa * theta_c) * (math.cos(theta_c) - kappa * math.sin(theta_c))
    return theta_c / wd, e_c


# ---------------------------------------------------------------- the cases -------------------
def case_walton_braun():
    """Head-on impact of two disks, Walton-Braun E_r = 10 (vdem's contact_impact_walton_braun_Er10):
    restitution 1/sqrt(E_r), duration (pi/2) sqrt(m*/K1) (1 + 1/sqrt(E_r))."""
    k1, er, v0, mi, mj, ri, rj = 1e4, 10.0, 1.0, 1.0, 3.0, 1.0, 1.5
    meff = mi * mj / (mi + mj)
    w = math.sqrt(er * k1 / meff)
    dt = 0.01 / w
    u = unit(0.7)
    gap = v0 * dt * 3.37
    xi = [(ri + rj + gap) * c for c in u]
    vi = [-v0 * mj / (mi + mj) * c for c in u]
    vj = [v0 * mi / (mi + mj) * c for c in u]
    return dict(
        law=dict(k_normal=k1, unload_ratio=er, k_tangential=k1, friction=0.0),
        disks=[(xi[0], xi[1], vi[0], vi[1], 0.0, ri, mi), (0.0, 0.0, vj[0], vj[1], 0.0, rj, mj)],
        dt=dt, steps=int(2.5 * math.pi * math.sqrt(meff / k1) / dt) + 10, box=(-4, 6, -4, 6),
        measure=measure_impact,
        extra=dict(u=u, v0=v0, restitution=1 / math.sqrt(er),
                   duration=0.5 * math.pi * math.sqrt(meff / k1) * (1 + 1 / math.sqrt(er)),
                   tol=(0.01) ** 2))


def case_dashpot(wall):
    """Head-on impact of the linear spring-dashpot (e = 0.316, the paper's 1/sqrt(E_r)), two
    disks or a disk on a plane (m* = m): the clamped oscillator's restitution and duration
    (exact_impact). The dashpot reads the half-step velocity, an error of first order in dt, about
    zeta w0 dt in e: at w0 dt = 1e-3 the tolerance is 2 zeta w0 dt = 7e-4."""
    k, e, v0, w0_dt = 1e4, 0.316, 1.0, 1e-3
    law = dict(normal_law="linear_dashpot", k_normal=k, restitution=e, k_tangential=k,
               friction=0.0)
    duration, e_c = exact_impact(k, 1.0 if wall else 0.75, e)
    tol = 2 * zeta_of(e) * w0_dt
    if wall:
        m, r = 1.0, 1.0
        dt = w0_dt / math.sqrt(k / m)
        u = (0.0, 1.0)
        return dict(law=law, wall_law=law, planes=[(0.0, 0.0, 0.0, 1.0)],
                    disks=[(0.0, r + 3.5 * v0 * dt, 0.0, -v0, 0.0, r, m)], dt=dt,
                    steps=int(1.3 * duration / dt) + 10, box=(-3, 3, -1, 4),
                    measure=measure_wall_impact,
                    extra=dict(u=u, v0=v0, restitution=e_c, duration=duration, tol=tol))
    mi, mj, ri, rj = 1.0, 3.0, 1.0, 1.5
    dt = w0_dt / math.sqrt(k / (mi * mj / (mi + mj)))
    u = unit(0.4)
    c = ri + rj + 3.5 * v0 * dt
    xi = [c * q for q in u]
    vi = [-v0 * mj / (mi + mj) * q for q in u]
    vj = [v0 * mi / (mi + mj) * q for q in u]
    return dict(law=law, disks=[(xi[0], xi[1], vi[0], vi[1], 0.0, ri, mi),
                                (0.0, 0.0, vj[0], vj[1], 0.0, rj, mj)],
                dt=dt, steps=int(1.3 * duration / dt) + 10, box=(-4, 6, -4, 6),
                measure=measure_impact,
                extra=dict(u=u, v0=v0, restitution=e_c, duration=duration, tol=tol))


def measure_impact(traj, c):
    u, v0 = c["extra"]["u"], c["extra"]["v0"]
    d = traj[:, 0, 0:2] - traj[:, 1, 0:2]
    dist = np.hypot(d[:, 0], d[:, 1])
    overlap = c["disks"][0][5] + c["disks"][1][5] - dist
    n = d / dist[:, None]
    fn = np.einsum("ij,ij->i", traj[:, 0, 5:7], n)  # normal force on disk 1
    vrel = traj[-1, 0, 2:4] - traj[-1, 1, 2:4]
    e = c["extra"]
    return {
        "restitution": ((vrel[0] * u[0] + vrel[1] * u[1]) / v0, e["restitution"], e["tol"]),
        "duration": (contact_duration(overlap, fn, c["dt"]), e["duration"], e["tol"]),
    }


def contact_duration(overlap, fn, dt):
    """From the onset, where the overlap crosses zero, to the release, where the normal force
    (extrapolated from the last two loaded steps) reaches zero; both linear between steps."""
    t = np.arange(len(overlap)) * dt
    on = int(np.argmax(overlap > 0))
    t_on = t[on - 1] + (t[on] - t[on - 1]) * overlap[on - 1] / (overlap[on - 1] - overlap[on])
    loaded = np.nonzero(fn > 0)[0]
    a, b = loaded[-2], loaded[-1]
    t_off = t[b] + (t[b] - t[a]) * fn[b] / (fn[a] - fn[b])
    return t_off - t_on


def measure_wall_impact(traj, c):
    """Restitution and duration of a disk's impact on the plane y = 0 (normal force f_y)."""
    e = c["extra"]
    overlap = c["disks"][0][5] - traj[:, 0, 1]
    duration = contact_duration(overlap, traj[:, 0, 6], c["dt"])
    return {"restitution": (traj[-1, 0, 3] / e["v0"], e["restitution"], e["tol"]),
            "duration": (duration, e["duration"], e["tol"])}


def oblique(sticking):
    """Oblique disk-wall impact (vdem's contact_oblique_wall_gross_sliding / _sticking)."""
    m, r = 1.0, 1.0
    inertia = 0.5 * m * r * r
    if sticking:
        kn, mu, u0 = 1e8, 0.5, 0.6
        ks = kn / m / (1 / m + r * r / inertia)
        wn = math.sqrt(kn / m)
        dt = 0.001 / wn
    else:
        kn, mu, u0 = 1e4, 0.3, 3.0
        ks = kn
        wn = math.sqrt(kn / m)
        dt = 0.01 / wn
    v0 = 1.0
    nrm = unit(2.2)
    tng = (-nrm[1], nrm[0])
    p = (-0.4, 1.3)
    x = [p[k] + (r + v0 * dt * 4.37) * nrm[k] for k in range(2)]
    v = [-v0 * nrm[k] + u0 * tng[k] for k in range(2)]
    law = dict(k_normal=kn, unload_ratio=1.0, k_tangential=ks, friction=mu)
    steps = int(1.3 * math.pi / wn / dt) + 10
    if sticking:
        tol = 2 * 0.001 + 2 * v0 / wn / r
        expect = {"tangential velocity": u0 / 3, "omega R": 4 * u0 / 3}
    else:
        tol = 1e-4
        expect = {"tangential velocity": u0 - 2 * mu * v0,
                  "omega R": mu * m * v0 * (2 * r - math.pi * v0 / (4 * wn)) / inertia * r}
    return dict(law=law, wall_law=law, planes=[(p[0], p[1], nrm[0], nrm[1])],
                disks=[(x[0], x[1], v[0], v[1], 0.0, r, m)], dt=dt, steps=steps,
                box=(-6, 6, -6, 6), measure=measure_oblique,
                extra=dict(nrm=nrm, tng=tng, v0=v0, r=r, tol=tol, expect=expect))


def measure_oblique(traj, c):
    e = c["extra"]
    v = traj[-1, 0, 2:4]
    return {
        "normal velocity": (v[0] * e["nrm"][0] + v[1] * e["nrm"][1], e["v0"],
                            1e-6 if e["tol"] > 1e-3 else 1e-4),
        "tangential velocity": (v[0] * e["tng"][0] + v[1] * e["tng"][1],
                                e["expect"]["tangential velocity"], e["tol"]),
        "omega R": (traj[-1, 0, 4] * e["r"], e["expect"]["omega R"], e["tol"]),
    }


def rolling_decay():
    """A disk rolling on a floor under gravity, braked by the rolling spring at its cap:
    (m + I/R^2) a = -tan(phi_m) R m g / R, so a = -(2/3) tan(phi_m) g for a disk; the tangential
    spring holds the contact point (friction 0.5, far from sliding). The static overlap is
    m g / K1 = 1e-6 R, so the levers R - delta/2 differ from R by 5e-7."""
    m, r, g, kn, mur, v0 = 1.0, 1.0, 10.0, 1e7, 0.05, 0.2
    delta = m * g / kn
    wn = math.sqrt(kn / m)
    dt = 0.02 / wn
    a = 2.0 / 3.0 * mur * g
    steps = int(0.8 * v0 / a / dt)
    law = dict(k_normal=kn, unload_ratio=1.0, k_tangential=kn, friction=0.5, k_rolling=1e5,
               rolling_friction=mur)
    return dict(law=law, wall_law=law, planes=[(0.0, 0.0, 0.0, 1.0)],
                disks=[(0.0, r - delta, v0, 0.0, -v0 / (r - delta / 2), r, m)], gravity=(0.0, -g),
                dt=dt, steps=steps, box=(-2, 4, -1, 3), measure=measure_rolling,
                extra=dict(a=a, v0=v0, mur=mur, g=g))


def measure_rolling(traj, c):
    # Deceleration: least-squares slope of v_x over the middle half of the run (the rolling
    # spring is at its cap after K^m v0 dt / R per step: 2e-4 of the run; the tangential spring's
    # elastic ringing, period 2 pi sqrt(m/K^s) = 300 steps, averages out of the fit).
    n = len(traj)
    s = slice(n // 4, 3 * n // 4)
    t = np.arange(n)[s] * c["dt"]
    slope = np.polyfit(t, traj[s, 0, 2], 1)[0]
    return {"deceleration": (-slope, c["extra"]["a"], 1e-3)}


def spin_down():
    """A disk spinning at omega0 set down on a floor with friction mu: it slides until rolling,
    then rolls at v = -omega0 R I / (I + m R^2) = -omega0 R / 3 (angular momentum about the
    contact point), reached at t = omega0 R / (3 mu g)."""
    m, r, g, kn, mu, w0 = 1.0, 1.0, 10.0, 1e7, 0.3, 2.0
    delta = m * g / kn
    wn = math.sqrt(kn / m)
    dt = 0.02 / wn
    t_roll = w0 * r / (3 * mu * g)
    steps = int(1.6 * t_roll / dt)
    law = dict(k_normal=kn, unload_ratio=1.0, k_tangential=kn, friction=mu)
    return dict(law=law, wall_law=law, planes=[(0.0, 0.0, 0.0, 1.0)],
                disks=[(0.0, r - delta, 0.0, 0.0, w0, r, m)], gravity=(0.0, -g), dt=dt,
                steps=steps, box=(-3, 2, -1, 3), measure=measure_spin,
                extra=dict(v=-w0 * r / 3, w=w0 / 3))


def measure_spin(traj, c):
    # Mean over the last fifth (rolling; the tangential spring rings about its rolling value).
    n = len(traj)
    s = slice(4 * n // 5, n)
    e = c["extra"]
    return {"rolling velocity": (traj[s, 0, 2].mean(), e["v"], 1e-3),
            "rolling spin": (traj[s, 0, 4].mean(), e["w"], 1e-3)}


CASES = {
    "walton_braun_impact": case_walton_braun,
    "dashpot_impact": lambda: case_dashpot(False),
    "dashpot_wall_impact": lambda: case_dashpot(True),
    "oblique_gross_sliding": lambda: oblique(False),
    "oblique_sticking": lambda: oblique(True),
    "rolling_decay_on_wall": rolling_decay,
    "spin_down": spin_down,
}


# ---------------------------------------------------------------- the two runs ---------------
def write_case(c, path):
    with open(path, "w") as f:
        f.write(f"law {law_words(c['law'])}\n")
        if "wall_law" in c:
            f.write(f"wall_law {law_words(c['wall_law'])}\n")
        for p in c.get("planes", []):
            f.write("plane " + " ".join(repr(v) for v in p) + "\n")
        for d in c["disks"]:
            f.write("disk " + " ".join(repr(v) for v in d) + "\n")
        g = c.get("gravity", (0.0, 0.0))
        f.write(f"gravity {g[0]!r} {g[1]!r}\ndt {c['dt']!r}\nsteps {c['steps']}\n")


def write_lammps(c, plugin, deck, data, dump):
    x0, x1, y0, y1 = c["box"]
    with open(data, "w") as f:
        f.write(f"vdem two-body case\n\n{len(c['disks'])} atoms\n1 atom types\n\n"
                f"{x0} {x1} xlo xhi\n{y0} {y1} ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n")
        for k, d in enumerate(c["disks"]):
            f.write(f"{k + 1} 1 {2 * d[5]!r} 1.0 {d[0]!r} {d[1]!r} 0.0\n")
        f.write("\nVelocities\n\n")
        for k, d in enumerate(c["disks"]):
            f.write(f"{k + 1} {d[2]!r} {d[3]!r} 0.0 0.0 0.0 {d[4]!r}\n")
    rmin = min(d[5] for d in c["disks"])
    lines = [
        "units lj", "dimension 2", "boundary f f p", "atom_style sphere", "atom_modify map array",
        "comm_modify vel yes", f"read_data {data}",
    ]
    lines += [f"set atom {k + 1} mass {d[6]!r}" for k, d in enumerate(c["disks"])]
    lines += [
        f"plugin load {plugin}", "pair_style vdem", f"pair_coeff * * {law_words(c['law'])}",
        f"neighbor {0.2 * rmin!r} bin", "neigh_modify delay 0 every 1 check yes",
    ]
    if c.get("planes"):
        planes = " ".join("plane " + " ".join(repr(v) for v in p) for p in c["planes"])
        lines.append(f"fix walls all vdem/wall {law_words(c['wall_law'])} {planes}")
    g = c.get("gravity", (0.0, 0.0))
    gm = math.hypot(*g)
    if gm > 0:
        lines.append(f"fix gravity all gravity {gm!r} vector {g[0] / gm!r} {g[1] / gm!r} 0.0")
    lines += [
        "fix integrate all nve/sphere disc", "fix plane all enforce2d", f"timestep {c['dt']!r}",
        f"dump d all custom 1 {dump} id x y vx vy omegaz fx fy tqz mass",
        "dump_modify d sort id format float %.17g", "thermo 1000000", f"run {c['steps']}",
    ]
    with open(deck, "w") as f:
        f.write("\n".join(lines) + "\n")


def read_dump(path, ndisk):
    rows, step = [], None
    with open(path) as f:
        lines = f.read().split("\n")
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: ATOMS"):
            block = [list(map(float, lines[k + 1 + a].split()[1:])) for a in range(ndisk)]
            rows.append(block)
            k += 1 + ndisk
        else:
            k += 1
    return np.array(rows)  # [step][disk][x y vx vy omega fx fy tq mass]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--case", required=True, choices=sorted(CASES))
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--plugin", required=True)
    ap.add_argument("--vdem", required=True)
    ap.add_argument("--work", default=".")
    ap.add_argument("--mpirun", default="")
    ap.add_argument("--ranks", type=int, default=1)
    a = ap.parse_args()
    c = CASES[a.case]()
    work = os.path.join(a.work, a.case)
    os.makedirs(work, exist_ok=True)
    case_file, deck, data, dump = (os.path.join(work, n) for n in
                                   ("case.txt", "in.case", "case.data", "dump.txt"))
    write_case(c, case_file)
    write_lammps(c, os.path.abspath(a.plugin), deck, data, dump)

    out = subprocess.run([a.vdem, case_file], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"{a.vdem} {case_file} failed:\n{out.stderr}")
    nd = len(c["disks"])
    v = np.array([list(map(float, l.split()[2:])) for l in out.stdout.splitlines()])
    v = v.reshape(-1, nd, 8)

    cmd = [a.lmp, "-in", deck, "-log", os.path.join(work, "log.lammps"), "-screen", "none"]
    if a.ranks > 1:
        cmd = [a.mpirun or "mpirun", "-np", str(a.ranks), "--oversubscribe"] + cmd
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=work)
    if out.returncode != 0:
        log = open(os.path.join(work, "log.lammps")).read()[-3000:] if os.path.exists(
            os.path.join(work, "log.lammps")) else ""
        sys.exit(f"LAMMPS failed ({' '.join(cmd)}):\n{out.stdout[-2000:]}\n{out.stderr[-2000:]}\n{log}")
    lmp = read_dump(dump, nd)

    failures = 0

    def check(what, got, want, tol, why):
        nonlocal failures
        err = abs(got - want) / max(abs(want), 1e-300)
        ok = err <= tol
        failures += not ok
        print(f"{'ok  ' if ok else 'FAIL'} {a.case}: {what}: {got:.15g} vs {want:.15g}, "
              f"rel {err:.2e} <= {tol:.1e} ({why})")

    mass = np.array([d[6] for d in c["disks"]])
    for k in range(nd):
        check(f"mass of disk {k + 1}", lmp[0, k, 8], mass[k], 4e-16, "set explicitly")
    if lmp.shape[0] != v.shape[0]:
        sys.exit(f"LAMMPS wrote {lmp.shape[0]} steps, vdem {v.shape[0]}")
    names = ["x", "y", "vx", "vy", "omega", "fx", "fy", "torque"]
    # Each quantity relative to its largest magnitude, or to the scale the motion gives it when it
    # is itself only round-off (the spin and torque of a frictionless impact): speed / R for
    # omega, force x R for the torque.
    radii = np.array([d[5] for d in c["disks"]])
    speed, force = np.abs(v[:, :, 2:4]).max(), np.abs(v[:, :, 5:7]).max()
    floor = {4: speed / radii.min(), 7: force * radii.max()}
    for q, name in enumerate(names):
        scale = max(np.abs(v[:, :, q]).max(), floor.get(q, 0.0))
        if scale == 0:
            continue
        err = np.abs(lmp[:, :, q] - v[:, :, q]).max() / scale
        ok = err <= AGREE
        failures += not ok
        print(f"{'ok  ' if ok else 'FAIL'} {a.case}: trajectory {name}: max |LAMMPS - vdem| / "
              f"scale {scale:.3g} = {err:.2e} <= {AGREE:.0e} over {v.shape[0]} steps")
    mv, ml = c["measure"](v, c), c["measure"](lmp, c)
    for key in mv:
        got_v, want, tol = mv[key]
        check(f"{key} (LAMMPS vs vdem)", ml[key][0], got_v, AGREE, "same run, round-off")
        check(f"{key} (vdem vs analytic)", got_v, want, tol, "discretisation tolerance")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
