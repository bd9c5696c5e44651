#!/usr/bin/python3
"""Bad input to the vdem plugin gets a LAMMPS error naming the argument: each deck below must
make lmp fail (non-zero exit) with an `ERROR` line containing the expected words, and the valid
deck must run. usage: bad_input.py --lmp LMP --plugin PLUGIN.so --work DIR"""
import argparse
import os
import subprocess
import sys

HEAD = """units lj
dimension 2
boundary f f p
atom_style sphere
region box block 0 10 0 10 -0.5 0.5
create_box 1 box
create_atoms 1 single 5 5 0
set atom 1 diameter 1.0 mass 1.0
plugin load {plugin}
"""
LAW = "k_normal 1000 unload_ratio 10 k_tangential 1000 friction 0.1"
TAIL = """comm_modify vel yes
fix integrate all nve/sphere disc
timestep 0.001
run 1
"""

CASES = [
    # (name, deck body, expected words in the ERROR line; None = must run)
    ("valid", f"pair_style vdem\npair_coeff * * {LAW} k_rolling 5 rolling_friction 0.1\n"
              f"fix w all vdem/wall {LAW} plane 0 0 0 1 punch 4 7 6 8 0 -1\n", None),
    ("valid dashpot", "pair_style vdem\npair_coeff * * normal_law linear_dashpot k_normal 1000 "
     "restitution 0.5 k_tangential 1000 friction 0.1\nfix w all vdem/wall normal_law "
     "linear_dashpot k_normal 1000 restitution 0.7 k_tangential 1000 friction 0 plane 0 0 0 1\n",
     None),
    ("restitution > 1", "pair_style vdem\npair_coeff * * normal_law linear_dashpot k_normal 1000 "
     "restitution 1.5 k_tangential 1000 friction 0.1\n", ["restitution = 1.5", "(0, 1]"]),
    ("dashpot without restitution", "pair_style vdem\npair_coeff * * normal_law linear_dashpot "
     "k_normal 1000 k_tangential 1000 friction 0.1\n", ["missing coefficient restitution"]),
    ("unload ratio with the dashpot", "pair_style vdem\npair_coeff * * normal_law linear_dashpot "
     f"{LAW} restitution 0.5\n", ["unload_ratio is a keyword of the other normal law"]),
    ("restitution with Walton-Braun", f"pair_style vdem\npair_coeff * * {LAW} restitution 0.5\n",
     ["restitution is a keyword of the other normal law"]),
    ("unknown normal law", f"pair_style vdem\npair_coeff * * normal_law hertz {LAW}\n",
     ["normal_law hertz is invalid", "walton_braun or linear_dashpot"]),
    ("wall dashpot restitution 0", f"pair_style vdem\npair_coeff * * {LAW}\nfix w all vdem/wall "
     "normal_law linear_dashpot k_normal 1000 restitution 0 k_tangential 1000 friction 0 "
     "plane 0 0 0 1\n", ["fix vdem/wall", "restitution = 0"]),
    ("missing coefficient", "pair_style vdem\npair_coeff * * k_normal 1000 unload_ratio 10 "
     "k_tangential 1000\n", ["pair_coeff vdem", "missing coefficient friction"]),
    ("negative stiffness", "pair_style vdem\npair_coeff * * k_normal -1000 unload_ratio 10 "
     "k_tangential 1000 friction 0.1\n", ["pair_coeff vdem", "k_normal = -1000", "> 0"]),
    ("negative tangential stiffness", "pair_style vdem\npair_coeff * * k_normal 1000 "
     "unload_ratio 10 k_tangential -5 friction 0.1\n", ["k_tangential = -5", "> 0"]),
    ("E_r < 1", "pair_style vdem\npair_coeff * * k_normal 1000 unload_ratio 0.5 "
     "k_tangential 1000 friction 0.1\n", ["unload_ratio (E_r) = 0.5", ">= 1"]),
    ("negative friction", f"pair_style vdem\npair_coeff * * k_normal 1000 unload_ratio 10 "
     "k_tangential 1000 friction -0.1\n", ["friction (tan phi) = -0.1", ">= 0"]),
    ("rolling without its cap", f"pair_style vdem\npair_coeff * * {LAW} k_rolling 5\n",
     ["missing coefficient rolling_friction"]),
    ("negative rolling stiffness", f"pair_style vdem\npair_coeff * * {LAW} k_rolling -5 "
     "rolling_friction 0.1\n", ["k_rolling = -5"]),
    ("unknown keyword", f"pair_style vdem\npair_coeff * * {LAW} stiffness 3\n",
     ["unknown keyword stiffness"]),
    ("not a number", "pair_style vdem\npair_coeff * * k_normal abc unload_ratio 10 "
     "k_tangential 1000 friction 0.1\n", ["abc"]),
    ("keyword without value", "pair_style vdem\npair_coeff * * k_normal 1000 unload_ratio 10 "
     "k_tangential 1000 friction\n", ["keyword friction has no value"]),
    ("wall E_r < 1", f"pair_style vdem\npair_coeff * * {LAW}\nfix w all vdem/wall k_normal 1000 "
     "unload_ratio 0.9 k_tangential 1000 friction 0 plane 0 0 0 1\n",
     ["fix vdem/wall", "unload_ratio (E_r) = 0.90000000000000002", ">= 1"]),
    ("wall missing coefficient", f"pair_style vdem\npair_coeff * * {LAW}\nfix w all vdem/wall "
     "k_normal 1000 unload_ratio 2 friction 0 plane 0 0 0 1\n",
     ["fix vdem/wall", "missing coefficient k_tangential"]),
    ("wall zero normal", f"pair_style vdem\npair_coeff * * {LAW}\nfix w all vdem/wall {LAW} "
     "plane 0 0 0 0\n", ["plane normal (0, 0)"]),
    ("punch inverted", f"pair_style vdem\npair_coeff * * {LAW}\nfix w all vdem/wall {LAW} "
     "punch 6 7 4 8 0 -1\n", ["punch 6 7 4 8", "xlo < xhi"]),
    ("pair style argument", "pair_style vdem 3.0\npair_coeff * * k_normal 1000\n",
     ["pair_style vdem: expected no argument or 'history FILE'"]),
    ("3d", None, ["dimension 2"]),
]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--plugin", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    failures = 0
    for name, body, expect in CASES:
        head = HEAD.format(plugin=os.path.abspath(a.plugin))
        if body is None:  # the 3d case: a valid law in a 3d box
            head = head.replace("dimension 2\n", "").replace("-0.5 0.5", "0 10")
            head = head.replace("single 5 5 0", "single 5 5 5")
            body = f"pair_style vdem\npair_coeff * * {LAW}\n"
        deck = os.path.join(a.work, name.replace(" ", "_") + ".in")
        tail = TAIL if "dimension 2" in head else TAIL.replace("nve/sphere disc", "nve/sphere")
        with open(deck, "w") as f:
            f.write(head + body + tail)
        r = subprocess.run([a.lmp, "-in", deck, "-log", "none", "-echo", "none"],
                           capture_output=True, text=True)
        out = r.stdout + r.stderr
        errors = [l for l in out.splitlines() if "ERROR" in l]
        if expect is None:
            ok = r.returncode == 0 and not errors
            detail = "ran" if ok else f"exit {r.returncode}: {errors or out[-500:]}"
        else:
            line = errors[0] if errors else ""
            ok = r.returncode != 0 and all(w in line for w in expect)
            detail = line if line else f"exit {r.returncode}, no ERROR line: {out[-500:]}"
        failures += not ok
        print(f"{'ok  ' if ok else 'FAIL'} {name}: {detail}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
