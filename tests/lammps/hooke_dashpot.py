#!/usr/bin/python3
"""LAMMPS's own GRANULAR styles with the parameters bench/lammps/in.punch gives them reproduce vdem's
laws: analytic two-body cases run through LAMMPS (`pair_style granular` and `fix wall/gran
granular`, `fix nve/sphere disc`: velocity Verlet) and measured against vdem's exact solutions.

Cases:
  impact_pair   head-on impact of two disks (m_i = 1, m_j = 3) with hooke k_n + damping tsuji
                (input e_tsuji from bench/lammps/export_packing.py for the restitution e) +
                limit_damping: vdem's linear spring-dashpot, gamma_n = 2 zeta sqrt(m* k_n),
                zeta = -ln e / sqrt(pi^2 + ln^2 e). Clamped non-tensile, the force reaches zero at
                theta_c = pi - atan2(2 zeta sqrt(1 - zeta^2), 1 - 2 zeta^2), theta = w0 sqrt(1 - zeta^2) t,
                and the disks part with e_c = -exp(-kappa theta_c) (cos theta_c - kappa sin theta_c),
                kappa = zeta / sqrt(1 - zeta^2) (docs/conventions.md). Checked: e_c and the duration
                theta_c / (w0 sqrt(1 - zeta^2)) for e = 0.316 (the paper's 1/sqrt(E_r)) and 0.7.
  impact_wall   the same law in fix wall/gran granular against a plane, m* = m_i.
  rolling_pair  two disks (radii 1 and 1.5, so R* = 0.6 differs from both) held in place, no
                sliding friction, one spinning: rolling sds with k_roll = K^m / R* and no damping
                is vdem's rolling spring with the lever R*, so the relative spin oscillates at
                Omega^2 = K^m R* (1/I_i + 1/I_j) with its amplitude kept.

Tolerances and why:
  impacts: the dashpot reads the half-step velocity (velocity Verlet, in LAMMPS as in vdem), an
  error of first order in dt (about zeta w0 dt in e). Each impact runs at w0 dt = 0.01 and 0.005,
  the disks touching half-way between two steps (so the dashpot's jump at onset is integrated to
  second order), and the Richardson extrapolation 2 X(dt/2) - X(dt) is compared with the exact
  value to (w0 dt)^2 = 1e-4, as vdem's own verification cases contact_impact_dashpot_e* do. The
  release time is where LAMMPS's normal force, extrapolated linearly from the last two loaded
  steps, reaches zero (an error of second order). A wrong mapping is far outside: Tsuji's input
  taken as e itself gives e_c 17 % off; damping mass_velocity tuned for one mass gives another
  pair a damping ratio sqrt(m*/m) times vdem's.
  rolling: velocity Verlet's phase error (Omega dt)^2 / 24 with Omega dt = 0.01, and zero crossings
  found by linear interpolation (error ~ (Omega dt)^2 / 8 of a step): 1e-5 on the period; the
  amplitude 1e-4 (no damping: only the integrator's bounded energy error, (Omega dt)^2 / 8).

usage: hooke_dashpot.py --case impact_pair|impact_wall|rolling_pair --lmp LMP [--work DIR]
"""
import argparse
import math
import os
import subprocess
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path[:0] = [os.path.join(here, "..", "..", "bench", "lammps"), here]
from export_packing import tsuji_input_for  # noqa: E402  (the mapping under test)
from two_body_cases import exact_impact, read_dump  # noqa: E402


def run_lammps(lmp, work, name, lines, ndisk):
    deck = os.path.join(work, f"in.{name}")
    with open(deck, "w") as f:
        f.write("\n".join(lines) + "\n")
    log = os.path.join(work, f"log.{name}")
    out = subprocess.run([lmp, "-in", deck, "-log", log, "-screen", "none"], cwd=work,
                         capture_output=True, text=True)
    if out.returncode != 0:
        text = open(log).read()[-3000:] if os.path.exists(log) else ""
        sys.exit(f"LAMMPS failed on {deck}:\n{out.stdout[-2000:]}\n{out.stderr[-2000:]}\n{text}")
    return read_dump(os.path.join(work, f"dump.{name}"), ndisk)


def deck_head(data, disks, box):
    x0, x1, y0, y1 = box
    with open(data, "w") as f:
        f.write(f"two disks\n\n{len(disks)} atoms\n1 atom types\n\n{x0} {x1} xlo xhi\n"
                f"{y0} {y1} ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n")
        for k, d in enumerate(disks):
            f.write(f"{k + 1} 1 {2 * d['r']!r} 1.0 {d['x']!r} {d['y']!r} 0.0\n")
        f.write("\nVelocities\n\n")
        for k, d in enumerate(disks):
            f.write(f"{k + 1} {d['vx']!r} {d['vy']!r} 0.0 0.0 0.0 {d.get('w', 0.0)!r}\n")
    lines = ["units lj", "dimension 2", "boundary f f p", "atom_style sphere",
             "atom_modify map array", "comm_modify vel yes", f"read_data {data}"]
    lines += [f"set atom {k + 1} mass {d['m']!r}" for k, d in enumerate(disks)]
    return lines


def impact(lmp, work, wall, e, w0_dt):
    """One impact; returns (duration, restitution) as measured."""
    k, v0 = 1e4, 1.0
    e_in, _ = tsuji_input_for(e)
    law = f"hooke {k!r} {e_in!r} tangential linear_history {k!r} 0.0 0.0 damping tsuji limit_damping"
    if wall:
        m_eff, r = 2.0, 1.0
        dt = w0_dt / math.sqrt(k / m_eff)
        # Touching after 3.5 drifts: half-way between the third and fourth steps.
        disks = [dict(x=0.0, y=r + 3.5 * v0 * dt, vx=0.0, vy=-v0, r=r, m=m_eff)]
        u = (0.0, 1.0)
        box = (-3.0, 3.0, -1.0, 4.0)
    else:
        mi, mj, ri, rj = 1.0, 3.0, 1.0, 1.5
        m_eff = mi * mj / (mi + mj)
        dt = w0_dt / math.sqrt(k / m_eff)
        u = (math.cos(0.4), math.sin(0.4))
        c = ri + rj + 3.5 * v0 * dt
        disks = [dict(x=c * u[0], y=c * u[1], vx=-v0 * mj / (mi + mj) * u[0],
                      vy=-v0 * mj / (mi + mj) * u[1], r=ri, m=mi),
                 dict(x=0.0, y=0.0, vx=v0 * mi / (mi + mj) * u[0], vy=v0 * mi / (mi + mj) * u[1],
                      r=rj, m=mj)]
        box = (-4.0, 6.0, -4.0, 6.0)
    duration, _ = exact_impact(k, m_eff, e)
    steps = int(1.5 * duration / dt) + 20
    name = f"{'wall' if wall else 'pair'}-{e}-{w0_dt}"
    lines = deck_head(os.path.join(work, f"{name}.data"), disks, box)
    lines += ["pair_style granular", f"pair_coeff * * {law}",
              f"neighbor {0.2 * min(d['r'] for d in disks)!r} bin",
              "neigh_modify delay 0 every 1 check yes"]
    if wall:
        lines.append(f"fix floor all wall/gran granular {law} yplane 0.0 NULL")
    lines += ["fix integrate all nve/sphere disc", "fix plane all enforce2d", f"timestep {dt!r}",
              f"dump d all custom 1 dump.{name} id x y vx vy omegaz fx fy tqz",
              "dump_modify d sort id format float %.17g", "thermo 1000000", f"run {steps}"]
    traj = run_lammps(lmp, work, name, lines, len(disks))
    # The normal force on disk 1 along u, and its relative normal velocity at the end.
    fn = traj[:, 0, 5] * u[0] + traj[:, 0, 6] * u[1]
    rel = traj[-1, 0, 2:4] - (traj[-1, 1, 2:4] if not wall else 0.0)
    t = np.arange(len(traj)) * dt
    loaded = np.nonzero(fn > 0)[0]
    if len(loaded) < 3 or loaded[-1] == len(traj) - 1:
        sys.exit(f"{name}: the contact did not end within the run")
    a, b = loaded[-2], loaded[-1]
    t_off = t[b] + (t[b] - t[a]) * fn[b] / (fn[a] - fn[b])
    t_on = 3.5 * dt
    return t_off - t_on, (rel[0] * u[0] + rel[1] * u[1]) / v0, m_eff, k


def check(what, got, want, tol, why):
    err = abs(got - want) / abs(want)
    ok = err <= tol
    print(f"{'ok  ' if ok else 'FAIL'} {what}: {got:.12g} vs {want:.12g}, rel {err:.2e} <= {tol:.0e} "
          f"({why})")
    return ok


def case_impact(lmp, work, wall):
    ok = True
    why = "first order in dt, Richardson from w0 dt = 0.01 and 0.005: (w0 dt)^2"
    for e in (1 / math.sqrt(10), 0.7):
        coarse = impact(lmp, work, wall, e, 0.01)
        fine = impact(lmp, work, wall, e, 0.005)
        duration, e_c = exact_impact(coarse[3], coarse[2], e)
        side = "disk-wall" if wall else "disk-disk"
        ok &= check(f"{side} e = {e:.4g}: restitution (clamped)", 2 * fine[1] - coarse[1], e_c,
                    1e-4, why)
        ok &= check(f"{side} e = {e:.4g}: contact duration", 2 * fine[0] - coarse[0], duration,
                    1e-4, why)
    return ok


def case_rolling(lmp, work):
    k_m, ri, rj, mi, mj = 50.0, 1.0, 1.5, 1.0, 3.0
    r_eff = ri * rj / (ri + rj)
    ii, ij = 0.5 * mi * ri * ri, 0.5 * mj * rj * rj  # disks: I = m R^2 / 2 (nve/sphere disc)
    omega = math.sqrt(k_m * r_eff * (1 / ii + 1 / ij))  # vdem: K^m L (1/I_i + 1/I_j), L = R*
    dt = 0.01 / omega
    w0 = 0.01
    kn, delta = 1e4, 1e-3
    # The cap mu_roll R* F_n (F_n = k_n delta = 10) stays far above the largest rolling torque
    # K^m R* w0 / Omega.
    mur = 1.0
    assert k_m * r_eff * w0 / omega < 0.1 * mur * r_eff * kn * delta
    disks = [dict(x=ri + rj - delta, y=0.0, vx=0.0, vy=0.0, w=w0, r=ri, m=mi),
             dict(x=0.0, y=0.0, vx=0.0, vy=0.0, r=rj, m=mj)]
    steps = int(3 * 2 * math.pi / omega / dt)
    name = "rolling"
    lines = deck_head(os.path.join(work, f"{name}.data"), disks, (-3.0, 4.0, -3.0, 3.0))
    lines += ["pair_style granular",
              f"pair_coeff * * hooke {kn!r} 0.5 tangential linear_history {kn!r} 0.0 0.0 "
              f"rolling sds {k_m / r_eff!r} 0.0 {mur!r} damping tsuji limit_damping",
              "neighbor 0.1 bin", "neigh_modify delay 0 every 1 check yes",
              # Held in place: no translation (the overlap's normal force would push them apart).
              "fix hold all setforce 0.0 0.0 0.0", "velocity all set 0.0 0.0 0.0",
              "fix integrate all nve/sphere disc", "fix plane all enforce2d", f"timestep {dt!r}",
              f"dump d all custom 1 dump.{name} id x y vx vy omegaz fx fy tqz",
              "dump_modify d sort id format float %.17g", "thermo 1000000", f"run {steps}"]
    traj = run_lammps(lmp, work, name, lines, len(disks))
    rel = traj[:, 0, 4] - traj[:, 1, 4]  # relative spin: w0 cos(Omega t)
    t = np.arange(len(traj)) * dt
    down = np.nonzero((rel[:-1] > 0) & (rel[1:] <= 0))[0]
    if len(down) < 3:
        sys.exit(f"rolling: {len(down)} downward zero crossings of the relative spin, expected 3")
    cross = t[down] + dt * rel[down] / (rel[down] - rel[down + 1])
    period = (cross[-1] - cross[0]) / (len(cross) - 1)
    ok = check("rolling: period of the relative spin", period, 2 * math.pi / omega, 1e-5,
               "velocity Verlet's phase error (Omega dt)^2/24 and the crossings' interpolation")
    ok &= check("rolling: amplitude of the relative spin", np.abs(rel[len(rel) // 2:]).max(), w0,
                1e-4, "no rolling damping; the integrator's energy error (Omega dt)^2/8")
    # Angular momentum about the contact is exchanged, not lost: I_i w_i + I_j w_j stays I_i w0.
    ok &= check("rolling: total spin momentum", (ii * traj[-1, 0, 4] + ij * traj[-1, 1, 4]),
                ii * w0, 1e-12, "equal and opposite rolling torques, round-off")
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--case", required=True, choices=("impact_pair", "impact_wall", "rolling_pair"))
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--work", default=".")
    a = ap.parse_args()
    work = os.path.join(a.work, f"hooke_{a.case}")
    os.makedirs(work, exist_ok=True)
    if a.case == "rolling_pair":
        ok = case_rolling(a.lmp, work)
    else:
        ok = case_impact(a.lmp, work, a.case == "impact_wall")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
