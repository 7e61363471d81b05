#!/usr/bin/env python3
"""System test of the safe controller in the rigid-body world (docs/control.md): two quadrotors
whose desired trajectories pass through each other, planner bypassed. With SBC neither collides
and both reach their goals; without SBC (stack.controller.sbc: false) they collide. Asserts on
launch.json and summary.json only.

  safe_controller_test.py --bin DIR --work DIR

Exit 0 pass, 1 fail.
"""

import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
LAUNCH = REPO / "deploy" / "launch.sh"
SCENARIOS = REPO / "deploy" / "scenarios" / "stack"


def run(bindir, work, name):
    out = work / name
    shutil.rmtree(out, ignore_errors=True)
    out.parent.mkdir(parents=True, exist_ok=True)
    cmd = [str(LAUNCH), str(SCENARIOS / f"{name}.yaml"), "--transport", "udp", "--bin", bindir, "--out", str(out)]
    print("running:", " ".join(cmd), flush=True)
    with open(work / f"{name}.launch.log", "wb") as log:
        rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT, timeout=300)
    launch = json.loads((out / "launch.json").read_text())
    summary = json.loads((out / "summary.json").read_text())
    return rc, launch, summary


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--bin", required=True)
    p.add_argument("--work", required=True)
    a = p.parse_args()
    work = Path(a.work)
    failures = []

    def check(cond, what):
        print(("ok: " if cond else "FAILED: ") + what, flush=True)
        if not cond:
            failures.append(what)

    rc, launch, on = run(a.bin, work, "sbc_headon_2")
    check(rc == 0 and launch["status"] == "ok", f"SBC on: launcher ok ({launch['status']}, {launch['end_reason']})")
    check(on["colliding_robots"] == 0, f"SBC on: no robot collides ({on['colliding_robots']})")
    check(on["success_rate"] == 1.0, f"SBC on: both robots reach their goals (success rate {on['success_rate']})")
    rc, launch, off = run(a.bin, work, "sbc_headon_2_off")
    check(rc == 0 and launch["status"] == "ok", f"SBC off: launcher ok ({launch['status']}, {launch['end_reason']})")
    check(off["colliding_robots"] >= 1, f"SBC off: the robots collide ({off['colliding_robots']})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
