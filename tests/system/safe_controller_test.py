#!/usr/bin/env python3
"""System tests of the safe controller in the rigid-body world (docs/control.md, docs/stack.md).
Assert on launch.json, processes.json, summary.json and recording.jsonl only.

  safe_controller_test.py [--case CASE] --bin DIR --work DIR

CASE:
  headon     two quadrotors whose desired trajectories pass through each other, planner
             bypassed: with SBC neither collides and both reach their goals; without SBC
             (stack.controller.sbc: false) they collide.
  physics_1  one quadrotor takes off from the floor, flies RLSS's plans over a wall and lands:
             at its goal (landed), no collision, one controller and one planner process,
             tracking error within the documented bound.
  physics_8  the kinematic_8 circle swap on Bullet with RLSS planners and Lee + SBC controllers:
             every robot at its goal, no collision, 8 controller and 8 planner processes, the
             world links Bullet, tracking error within the planner's projection tolerance.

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


def run(bindir, work, name, extra=()):
    out = work / name
    shutil.rmtree(out, ignore_errors=True)
    out.parent.mkdir(parents=True, exist_ok=True)
    cmd = [str(LAUNCH), str(SCENARIOS / f"{name}.yaml"), "--transport", "udp", "--bin", bindir, "--out", str(out)] + list(extra)
    print("running:", " ".join(cmd), flush=True)
    with open(work / f"{name}.launch.log", "wb") as log:
        rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT, timeout=560)
    launch = json.loads((out / "launch.json").read_text())
    summary = json.loads((out / "summary.json").read_text())
    return rc, launch, summary


# Tracking-error bounds |p - p_ref| of the safe controller's final statistics [m], measured on
# these scenarios and documented in docs/stack.md ("Rigid-body stack").
PHYSICS_1_MAX_ERROR_M = 0.30
PHYSICS_1_RMS_ERROR_M = 0.12


def recording(out):
    with open(out / "recording.jsonl") as fh:
        return [json.loads(line) for line in fh if line.strip()]


def stopped_details(lines, process):
    return {l["sample"]["header"]["robot"]: json.loads(l["sample"]["detail"]) for l in lines
            if l["topic"] == "mrnav/lifecycle_events" and l["sample"]["state"] == "stopped"
            and l["sample"]["process"] == process}


def yaml_value(path, key):
    """A `key: number` line of a scenario file (the tests need one value, not a YAML parser)."""
    for line in path.read_text().splitlines():
        if line.strip().startswith(key + ":"):
            return float(line.split(":", 1)[1].split("#")[0])
    raise KeyError(key)


def stack_checks(check, bindir, out, launch, summary, robots, planners=True):
    check(launch["status"] == "ok", f"launcher ok ({launch['status']}, {launch['end_reason']})")
    check(summary["stack"]["world"]["end_reason"] == "all_at_goal",
          f"world ended the run with every robot at its goal ({summary['stack']['world']['end_reason']})")
    check(summary["success_rate"] == 1.0, f"every robot reaches its goal (success rate {summary['success_rate']})")
    check(summary["colliding_robots"] == 0, f"no robot collides ({summary['colliding_robots']})")
    processes = json.loads((out / "processes.json").read_text())
    for name in ("safe_controller",) + (("medium_horizon_planner",) if planners else ()):
        n = len([p for p in processes if p["process"] == name])
        check(n == robots, f"processes.json lists {robots} {name} processes ({n})")
    bad = [p for p in processes if p["exit_code"] != 0]
    check(not bad, f"every process exited with code 0 ({bad})")
    ldd = subprocess.run(["ldd", str(Path(bindir) / "mrnav-world")], capture_output=True, text=True).stdout
    check("bullet" in ldd.lower(), "mrnav-world links Bullet")
    lines = recording(out)
    controllers = stopped_details(lines, "safe_controller")
    check(len(controllers) == robots, f"every controller recorded its final statistics ({len(controllers)})")
    lost = sum(d["late_trajectories"] for d in controllers.values())
    print(f"info: controllers discarded {lost} late trajectories; world lock-step misses "
          f"{summary['stack']['world'].get('lock_step_misses')}", flush=True)
    latency = summary["stack"]["latency"].get("odometry_to_motor_speeds", {})
    check(latency.get("count", 0) > 0, "the traces pair motor commands with the odometry they answer")
    print(f"info: odometry -> motor command p50 {latency.get('p50_ms')} ms, p99 {latency.get('p99_ms')} ms",
          flush=True)
    return lines, controllers


def case_physics_1(check, bindir, work):
    scenario = SCENARIOS / "physics_1.yaml"
    rc, launch, summary = run(bindir, work, "physics_1", ["--trace"])
    check(rc == 0, f"launcher exit code 0 ({rc})")
    lines, controllers = stack_checks(check, bindir, work / "physics_1", launch, summary, 1)
    z = [l["sample"]["position"][2] for l in lines if l["topic"] == "mrnav/odometry"]
    check(bool(z), "the recording holds odometry")
    first, top, last = (z[0], max(z), z[-1]) if z else (float("nan"),) * 3
    check(first <= 0.101, f"starts resting on the floor (z {first:.3f} m, box half-height 0.1 m)")
    wall = 0.6 + 0.1
    check(top > wall, f"took off and cleared the 0.6 m wall (max z {top:.3f} m > {wall} m)")
    reach = yaml_value(scenario, "goal_reach_distance")
    check(last <= 0.1 + reach, f"landed (final z {last:.3f} m <= {0.1 + reach:.2f} m)")
    d = controllers.get(0, {})
    err_max, err_rms = d.get("max_tracking_error_m", 1e9), d.get("rms_tracking_error_m", 1e9)
    print(f"info: tracking error max {err_max:.3f} m, RMS {err_rms:.3f} m", flush=True)
    check(err_max <= PHYSICS_1_MAX_ERROR_M and err_rms <= PHYSICS_1_RMS_ERROR_M,
          f"tracking error max {err_max:.3f} <= {PHYSICS_1_MAX_ERROR_M} m, RMS {err_rms:.3f} <= {PHYSICS_1_RMS_ERROR_M} m")


def case_physics_8(check, bindir, work):
    scenario = SCENARIOS / "physics_8.yaml"
    rc, launch, summary = run(bindir, work, "physics_8", ["--trace"])
    check(rc == 0, f"launcher exit code 0 ({rc})")
    _, controllers = stack_checks(check, bindir, work / "physics_8", launch, summary, 8)
    tolerance = yaml_value(scenario, "projection_tolerance_m")
    rms = max((d["rms_tracking_error_m"] for d in controllers.values()), default=1e9)
    worst = max((d["max_tracking_error_m"] for d in controllers.values()), default=1e9)
    print(f"info: tracking error: worst RMS {rms:.3f} m, worst max {worst:.3f} m", flush=True)
    check(rms <= tolerance, f"every controller's RMS tracking error {rms:.3f} m is within the planner's "
          f"projection tolerance {tolerance} m")


def case_headon(check, bindir, work):
    rc, launch, on = run(bindir, work, "sbc_headon_2")
    check(rc == 0 and launch["status"] == "ok", f"SBC on: launcher ok ({launch['status']}, {launch['end_reason']})")
    check(on["colliding_robots"] == 0, f"SBC on: no robot collides ({on['colliding_robots']})")
    check(on["success_rate"] == 1.0, f"SBC on: both robots reach their goals (success rate {on['success_rate']})")
    rc, launch, off = run(bindir, work, "sbc_headon_2_off")
    check(rc == 0 and launch["status"] == "ok", f"SBC off: launcher ok ({launch['status']}, {launch['end_reason']})")
    check(off["colliding_robots"] >= 1, f"SBC off: the robots collide ({off['colliding_robots']})")


CASES = {"headon": case_headon, "physics_1": case_physics_1, "physics_8": case_physics_8}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--case", choices=sorted(CASES), default="headon")
    p.add_argument("--bin", required=True)
    p.add_argument("--work", required=True)
    a = p.parse_args()
    failures = []

    def check(cond, what):
        print(("ok: " if cond else "FAILED: ") + what, flush=True)
        if not cond:
            failures.append(what)

    CASES[a.case](check, a.bin, Path(a.work))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
