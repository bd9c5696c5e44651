#!/usr/bin/python3
"""Run a command with its output to LOG; print `wall_s cpu_s` of the command (CPU = user + sys of
the command and its children, e.g. MPI ranks) on stdout. Exit status is the command's."""
import os
import subprocess
import sys
import time

if len(sys.argv) < 4 or sys.argv[2] != "--":
    sys.exit("usage: timed.py LOG -- COMMAND [ARGS...]")
with open(sys.argv[1], "w") as log:
    start = time.monotonic()
    rc = subprocess.call(sys.argv[3:], stdout=log, stderr=subprocess.STDOUT)
    wall = time.monotonic() - start
u = os.times()
print(f"{wall:.6f} {u.children_user + u.children_system:.6f}")
sys.exit(rc)
