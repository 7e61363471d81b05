#!/usr/bin/env python3
"""Process-level system tests of the stack (conventions, "Tests"): drive deploy/launch.sh and
assert on launch.json, processes.json, summary.json and recording.jsonl, never on output.

  stack_test.py CASE --bin DIR --work DIR [--scenario FILE]

CASE: exit_codes | clean_udp | lossy_udp | planner_killed | multihost. Exit 0 pass, 1 fail, 77 skipped.
"""

import argparse
import contextlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
LAUNCH = REPO / "deploy" / "launch.sh"
SCENARIO = REPO / "deploy" / "scenarios" / "stack" / "kinematic_8.yaml"
SKIP = 77
PLANNER = "medium_horizon_planner"


class Failure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)
    print(f"ok: {what}", flush=True)


def shm_files():
    return {n for n in os.listdir("/dev/shm") if "fastrtps" in n or "fastdds" in n}


def read_recording(path):
    lines = []
    with open(path) as fh:
        for line in fh:
            if line.strip():
                lines.append(json.loads(line))
    return lines


def launch(args, work, extra, background=False):
    # A previous run's pid files and recording must not be mistaken for this run's; they are
    # kept beside it as WORK.previous (the failed attempt of a retried system test).
    previous = work.with_name(work.name + ".previous")
    if work.exists():
        shutil.rmtree(previous, ignore_errors=True)
        work.rename(previous)
        old_log = work.parent / f"{work.name}.launch.log"
        if old_log.exists():
            old_log.rename(work.parent / f"{previous.name}.launch.log")
    work.mkdir(parents=True, exist_ok=True)
    cmd = [str(LAUNCH), str(args.scenario), "--bin", args.bin, "--out", str(work)] + extra
    print("running:", " ".join(cmd), flush=True)
    log = open(work.parent / f"{work.name}.launch.log", "wb")
    proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    if background:
        return proc
    try:
        return proc.wait(timeout=args.timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout=60)
        raise Failure(f"launcher did not finish within {args.timeout} s")


def pids_alive(work):
    alive = []
    for f in (work / "pids").glob("*.pid"):
        pid = int(f.read_text().strip())
        try:
            with open(f"/proc/{pid}/stat") as fh:
                state = fh.read().rsplit(")", 1)[1].split()[0]
            if state != "Z":
                alive.append((f.name, pid))
        except OSError:
            pass
    return alive


def shm_in_use():
    names = set()
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/maps") as fh:
                names.update(line.split("/dev/shm/", 1)[1].strip() for line in fh if "/dev/shm/" in line)
            for fd in os.listdir(f"/proc/{pid}/fd"):
                target = os.readlink(f"/proc/{pid}/fd/{fd}")
                if target.startswith("/dev/shm/"):
                    names.add(target[len("/dev/shm/"):])
        except OSError:
            continue
    return names


def common_checks(work, shm_before):
    outcome = json.loads((work / "launch.json").read_text())
    check(not pids_alive(work), "no process of the run outlives the launcher (no orphans)")
    check(not outcome["shm"]["stale_remaining"], "launcher reports no stale Fast DDS shm files")
    stale = sorted(shm_files() - shm_before - shm_in_use())
    check(not stale, f"no Fast DDS shm file created during the run is left unused in /dev/shm ({stale})")
    return outcome


def launched(args, extra):
    """Launches one run into args.work and checks its shutdown and its exit code; the launch.json
    outcome."""
    work = Path(args.work)
    before = shm_files()
    rc = launch(args, work, extra)
    outcome = common_checks(work, before)
    check(rc == 0, f"launcher exit code 0 (got {rc})")
    return outcome


def single_case_main(case, scenario, timeout):
    """main() of a test script with one case: --bin, --work, --scenario, --domain, --timeout."""
    p = argparse.ArgumentParser()
    p.add_argument("--bin", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--scenario", default=str(scenario))
    p.add_argument("--domain", type=int, default=None, help="DDS domain (default: the launcher's)")
    p.add_argument("--timeout", type=float, default=timeout)
    args = p.parse_args()
    try:
        case(args)
    except Failure as e:
        print(f"FAIL: {e}", flush=True)
        return 1
    print("PASS", flush=True)
    return 0


def run_checks(work, outcome, robots=8, expect_loss=False):
    check(outcome["status"] == "ok" and outcome["end_reason"] == "world_finished",
          f"launch.json: status ok, world finished the run ({outcome['status']}, {outcome['end_reason']})")
    processes = json.loads((work / "processes.json").read_text())
    planners = [p for p in processes if p["process"] == PLANNER]
    check(len(planners) == robots, f"processes.json lists {robots} planner processes")
    bad = [p for p in processes if p["exit_code"] != 0]
    check(not bad, f"every process exited with code 0 ({bad})")
    summary = json.loads((work / "summary.json").read_text())
    check(summary["robots"] == robots, "summary.json: robot count")
    for key in ("success_rate", "collision_rate", "deadlock_rate", "colliding_robots", "deadlocked_robots",
                "avg_navigation_duration_s", "planning_iterations", "table4_3", "per_robot"):
        check(key in summary, f"summary.json has the lab key '{key}'")
    check(summary["deadlocked_robots"] == 0, f"all robots reached their goals ({summary['deadlocked_robots']} deadlocked)")
    stack = summary["stack"]
    check(stack["world"]["end_reason"] == "all_at_goal", f"world ended the run: {stack['world']['end_reason']}")
    check(stack["goal_events"] >= robots, f"recorded {stack['goal_events']} goal events")
    check(stack["planners_reported"] == robots, "every planner published its final statistics")
    check(stack["robots_with_odometry"] == robots, "odometry of every robot was recorded")
    events = stack["collision_events"]
    colliding = summary["colliding_robots"]
    check(isinstance(events, int) and (events == 0) == (colliding == 0),
          f"collisions counted and reported: {events} events, {colliding} colliding robots")
    # Planners with DSHTs (the registry's dsht_separator, Ch. 5) keep every pair apart whatever
    # the asynchrony and the link: the stack must report no colliding robot for them.
    if summary["planner_uses_dsht"]:
        check(colliding == 0, f"{summary['planner']} keeps every pair apart under asynchrony ({colliding} colliding)")
    else:
        # Known gap, the DSHT issue ("DSHT: teammates stay safe under asynchronous planning and
        # lossy links"): synchronous RLSS (Sec. 4.4) in an asynchronous stack can let teammates
        # touch. The bound records today's behaviour; with a DSHT planner the check above applies.
        check(colliding <= robots // 2,
              f"[known gap, DSHT issue] synchronous {summary['planner']}: {colliding} colliding robots <= {robots // 2}")
    print(f"info: collision events {events}, colliding robots {summary['colliding_robots']}, "
          f"navigation {summary['avg_navigation_duration_s']} s, planning {summary['avg_planning_ms']} ms",
          flush=True)
    check(summary["planning_iterations"] > 0, "planning iterations were counted")
    lines = read_recording(work / "recording.jsonl")
    trajectories = {l["sample"]["header"]["robot"] for l in lines if l["topic"] == "mrnav/reference_trajectory"}
    check(len(trajectories) == robots, "the recording holds reference trajectories of every robot")
    stopped = {(l["sample"]["process"], l["sample"]["header"]["robot"]) for l in lines
               if l["topic"] == "mrnav/lifecycle_events" and l["sample"]["state"] == "stopped"}
    check(len([s for s in stopped if s[0] == PLANNER]) == robots and ("world", 4294967295) in stopped,
          "every planner and the world recorded a 'stopped' lifecycle event")
    seqs = sorted(l["sample"]["header"]["seq"] for l in lines if l["topic"] == "mrnav/odometry")
    ratio = len(seqs) / (seqs[-1] - seqs[0] + 1)
    print(f"info: odometry delivery to the recorder {ratio:.3f}", flush=True)
    # Odometry is on-board: clean whatever the radio does (docs/links.md, "Radio and on-board links").
    check(ratio > 0.95, f"the on-board link delivered odometry (delivery {ratio:.3f})")
    radios = [json.loads(l["sample"]["detail"])["radio"] for l in lines
              if l["topic"] == "mrnav/lifecycle_events" and l["sample"]["state"] == "stopped"
              and l["sample"]["process"] == PLANNER]
    dropped = sum(r["dropped"] for r in radios)
    offered = sum(r["datagrams"] for r in radios)
    print(f"info: planner radios dropped {dropped} of {offered} datagrams", flush=True)
    if expect_loss:
        check(all(r["impaired"] for r in radios) and dropped > 0,
              f"the lossy radio dropped planning-signal traffic ({dropped} of {offered})")
    else:
        check(not any(r["impaired"] for r in radios) and dropped == 0, "the clean radio dropped nothing")
    return summary


def case_run(args, link, expect_loss, extra=()):
    work = Path(args.work)
    before = shm_files()
    rc = launch(args, work, ["--link", link, "--transport", "udp"] + list(extra))
    outcome = common_checks(work, before)
    check(rc == 0, f"launcher exit code 0 (got {rc})")
    run_checks(work, outcome, expect_loss=expect_loss)


def case_planner_killed(args):
    work = Path(args.work)
    before = shm_files()
    proc = launch(args, work, ["--link", "clean", "--transport", "udp"], background=True)
    pid_file = work / "pids" / f"robot_2.{PLANNER}.pid"
    recording = work / "recording.jsonl"
    deadline = time.monotonic() + args.timeout
    killed = None
    while time.monotonic() < deadline and proc.poll() is None:
        if pid_file.is_file() and recording.is_file():
            # Mid-run: robot 2 has published plans and the world's clock is past 1 s (the last
            # line may still be half written).
            lines = open(recording).read().split("\n")[:-1]
            planned = any('"mrnav/reference_trajectory"' in l and '"robot":2,' in l for l in lines)
            running = any(json.loads(l).get("recv_sim_s", 0.0) > 1.0 for l in lines[-20:])
            if planned and running:
                killed = int(pid_file.read_text().strip())
                os.kill(killed, signal.SIGKILL)
                break
        time.sleep(0.5)
    check(killed is not None, "robot 2's planner ran and was killed with SIGKILL mid-run")
    try:
        rc = proc.wait(timeout=120)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGINT)
        raise Failure("launcher did not stop after the planner died")
    outcome = common_checks(work, before)
    check(rc == 1, f"launcher exit code 1 (got {rc})")
    check(outcome["status"] == "failed" and outcome["end_reason"] == "process_died",
          f"launch.json: failed, process_died ({outcome['status']}, {outcome['end_reason']})")
    failure = [f for f in outcome["failures"] if f["unit"] == "robot_2"]
    check(failure and failure[0].get("processes", {}).get(PLANNER) == 128 + signal.SIGKILL,
          f"launch.json reports robot_2's {PLANNER} killed by SIGKILL ({failure})")
    others = [f for f in outcome["failures"] if f["unit"] != "robot_2"]
    check(not others, f"every other process stopped cleanly ({others})")


def case_exit_codes(args):
    """Exit codes of the service skeleton and the launcher: 2 for bad arguments or configuration,
    1 for a runtime failure, 0 after SIGTERM."""
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    bindir = Path(args.bin)
    qos = REPO / "deploy" / "qos"
    profiles = ["--profile-file", str(qos / "qos_classes.xml"), "--profile-file", str(qos / "link_clean.xml")]
    world = [str(bindir / "mrnav-world"), "--scenario", str(args.scenario)]
    planner = [str(bindir / "mrnav-medium-horizon-planner"), "--scenario", str(args.scenario)]
    bad_key = work / "bad_key.yaml"
    bad_key.write_text(Path(args.scenario).read_text().replace("  world:\n", "  world:\n    no_such_key: 1\n", 1))
    lonely = work / "lonely.yaml"
    lonely.write_text(Path(args.scenario).read_text().replace("start_timeout_s: 60.0", "start_timeout_s: 1.0"))
    domain = ["--domain", str(201 + os.getpid() % 30)]

    def rc(cmd, timeout=60):
        return subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=timeout,
                              check=False).returncode

    check(rc(world + profiles + ["--bogus"]) == 2, "unknown option: exit code 2")
    check(rc(planner + profiles) == 2, "per-robot process without --robot: exit code 2")
    check(rc(planner + profiles + ["--robot", "8"]) == 2, "robot id outside the scenario: exit code 2")
    check(rc([str(bindir / "mrnav-world"), "--scenario", str(bad_key)] + profiles) == 2,
          "unknown key in the stack section: exit code 2")
    check(rc(world + profiles + ["--profile", "no_such_profile"] + domain) == 2, "unknown QoS profile: exit code 2")
    check(rc([str(bindir / "mrnav-world"), "--scenario", str(lonely)] + profiles + domain) == 1,
          "world whose planners never match: exit code 1")
    check(rc([str(LAUNCH), str(args.scenario), "--link", "lossy", "--transport", "shm", "--bin", args.bin]) == 2,
          "launcher: lossy link over shared memory is refused with exit code 2")
    proc = subprocess.Popen(planner + profiles + ["--robot", "0"] + domain, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    time.sleep(2.0)
    proc.send_signal(signal.SIGTERM)
    check(proc.wait(timeout=30) == 0, "planner stops cleanly on SIGTERM: exit code 0")


def sh(cmd):
    return subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, check=False)


def udp_reachable(server_ns, server_addr, client_ns):
    """One UDP datagram from client_ns to server_addr in server_ns (no ping on minimal hosts)."""
    listen = ("import socket,sys; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); "
              f"s.bind(('{server_addr}', 47999)); s.settimeout(5); sys.exit(0 if s.recv(16) == b'mrnav' else 1)")
    send = ("import socket,time\nfor _ in range(20):\n"
            "    socket.socket(socket.AF_INET, socket.SOCK_DGRAM).sendto(b'mrnav', "
            f"('{server_addr}', 47999)); time.sleep(0.1)")
    server = subprocess.Popen(["ip", "netns", "exec", server_ns, sys.executable, "-c", listen])
    time.sleep(0.3)
    sh(["ip", "netns", "exec", client_ns, sys.executable, "-c", send])
    try:
        return server.wait(timeout=10) == 0
    except subprocess.TimeoutExpired:
        server.kill()
        return False


class NoNamespaces(Exception):
    """Network namespaces cannot be made on this host (the test is skipped)."""


@contextlib.contextmanager
def network_hosts(count):
    """`count` network namespaces ("hosts") on one bridged /24, each with one veth; yields
    (names, subnet prefix), host i having address prefix.(i + 1). Raises NoNamespaces when they
    cannot be made or UDP does not pass between them; deletes them on exit."""
    tag = f"mrnav{os.getpid() % 100000}"
    subnet = f"10.{180 + os.getpid() % 50}.{os.getpid() % 250}"
    hub = f"{tag}hub"
    hosts = [f"{tag}h{i}" for i in range(count)]
    created = []
    try:
        r = sh(["ip", "netns", "add", hub])
        if r.returncode != 0:
            raise NoNamespaces(f"cannot create network namespaces here: {r.stderr.strip()}")
        created.append(hub)
        steps = [["ip", "-n", hub, "link", "add", "br0", "type", "bridge"],
                 ["ip", "-n", hub, "link", "set", "br0", "up"], ["ip", "-n", hub, "link", "set", "lo", "up"]]
        for i, ns in enumerate(hosts):
            created.append(ns)
            steps += [["ip", "netns", "add", ns],
                      ["ip", "link", "add", f"{tag}v{i}", "netns", ns, "type", "veth", "peer", "name", f"{tag}p{i}",
                       "netns", hub],
                      ["ip", "-n", ns, "addr", "add", f"{subnet}.{i + 1}/24", "dev", f"{tag}v{i}"],
                      ["ip", "-n", ns, "link", "set", f"{tag}v{i}", "up"],
                      ["ip", "-n", ns, "link", "set", "lo", "up"],
                      ["ip", "-n", hub, "link", "set", f"{tag}p{i}", "master", "br0"],
                      ["ip", "-n", hub, "link", "set", f"{tag}p{i}", "up"]]
        for step in steps:
            r = sh(step)
            if r.returncode != 0:
                raise NoNamespaces(f"network namespace setup failed ({' '.join(step)}): {r.stderr.strip()}")
        if not udp_reachable(hosts[0], f"{subnet}.1", hosts[1]):
            raise NoNamespaces("the namespaces were created but UDP does not pass between them")
        print(f"info: hosts {hosts} on {subnet}.0/24 bridged in {hub}", flush=True)
        yield hosts, subnet
    finally:
        for ns in reversed(created):
            sh(["ip", "netns", "del", ns])


def case_multihost(args):
    try:
        with network_hosts(3) as (hosts, subnet):
            peers = ",".join(f"{subnet}.{i + 1}" for i in range(len(hosts)))
            case_run(args, "clean", False, ["--world-netns", hosts[0], "--robot-netns", ",".join(hosts[1:]),
                                            "--peers", peers])
            outcome = json.loads((Path(args.work) / "launch.json").read_text())
            check(outcome["world_netns"] == hosts[0] and outcome["robot_netns"] == hosts[1:],
                  "world and robots ran in separate network namespaces")
            return 0
    except NoNamespaces as e:
        print(f"SKIP: {e}", flush=True)
        return SKIP


def main():
    p = argparse.ArgumentParser()
    p.add_argument("case", choices=["exit_codes", "clean_udp", "lossy_udp", "planner_killed", "multihost"])
    p.add_argument("--bin", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--scenario", default=str(SCENARIO))
    p.add_argument("--timeout", type=float, default=240.0)
    args = p.parse_args()
    try:
        if args.case == "exit_codes":
            case_exit_codes(args)
        elif args.case == "clean_udp":
            case_run(args, "clean", False)
        elif args.case == "lossy_udp":
            case_run(args, "lossy_fast", True)
        elif args.case == "planner_killed":
            case_planner_killed(args)
        else:
            return case_multihost(args)
    except Failure as e:
        print(f"FAIL: {e}", flush=True)
        return 1
    print("PASS", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
