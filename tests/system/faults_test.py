#!/usr/bin/env python3
"""Process-fault system tests (docs/faults.md): a stack run with a scripted fault
(deploy/launch.sh --fault) and the scenario's restart policy (stack.restart); asserts on
launch.json, processes.json and summary.json (its `faults` section), never on output.

  faults_test.py CASE --bin DIR --work DIR [--domain N]

CASE: planner_kill | controller_kill | partition | frozen | world_recorder_kill |
physics_world_kill. Exit 0 pass, 1 fail, 77 skipped.
Each case asserts: the run ends with the world's all-at-goal (or every robot landed and
accounted for), no teammate collision, the fault injected and recovered from, the restart
counted, and no process or Fast DDS shared-memory file left behind.
"""

import argparse
import json
import struct
import subprocess
import sys
import zlib
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import stack_test  # noqa: E402  (the stack harness: launch, checks, network namespaces)
from stack_test import Failure, check  # noqa: E402

REPO = stack_test.REPO
SCENARIOS = REPO / "deploy" / "scenarios" / "stack"
PLANNER = "medium_horizon_planner"
CONTROLLER = "safe_controller"
# The kinematic runs use 4 of kinematic_8's robots: with 8 on the loaded two cores, late plans at
# the circle's crossing can stall the DSHT planners of the whole team even without a fault
# (docs/faults.md, "Tests").
ROBOTS = 4
RESTART = ("  restart:\n"
           "    planner: {policy: on_failure, max_restarts: 2, backoff_s: 0.2}\n"
           "    controller: {policy: on_failure, max_restarts: 2, backoff_s: 0.2}\n")


def scenario_with_restarts(source, work, robots=None, real_time_factor=0.25, replace=None):
    """`source` with stack.restart set, the world slowed to `real_time_factor` (the planners
    share two cores with the other tests' processes: at the shipped 0.5 a loaded machine makes
    plans late, and DSHT planners hold on the frames they miss), and the circle's robot count
    changed when given; then the `replace` pairs (old text: new text)."""
    text = source.read_text()
    if "real_time_factor: 0.5\n" not in text:
        raise Failure(f"{source}: expected stack.world.real_time_factor 0.5")
    text = text.replace("real_time_factor: 0.5\n", f"real_time_factor: {real_time_factor}\n", 1)
    if "\nstack:\n" not in text:
        raise Failure(f"{source} has no stack: section")
    text = text.replace("\nstack:\n", "\nstack:\n" + RESTART, 1)
    if robots is not None:
        text = text.replace("circle: {count: 8,", f"circle: {{count: {robots},", 1)
    for old, new in (replace or {}).items():
        if old not in text:
            raise Failure(f"{source}: expected {old!r}")
        text = text.replace(old, new, 1)
    work.mkdir(parents=True, exist_ok=True)
    target = work.parent / f"{work.name}.scenario.yaml"
    target.write_text(text)
    return target


def fault_run(args, scenario, faults, extra=(), robots=ROBOTS):
    work = Path(args.work)
    before = stack_test.shm_files()
    args.scenario = str(scenario)
    launch_args = ["--transport", "udp", "--domain", str(args.domain)] + list(extra)
    for f in faults:
        launch_args += ["--fault", f]
    rc = stack_test.launch(args, work, launch_args)
    outcome = stack_test.common_checks(work, before)
    check(rc == 0, f"launcher exit code 0 despite the fault (got {rc}; {outcome['failures']})")
    check(outcome["status"] == "ok" and outcome["end_reason"] == "world_finished",
          f"launch.json: ok, world finished ({outcome['status']}, {outcome['end_reason']})")
    summary = json.loads((work / "summary.json").read_text())
    check(summary["robots"] == robots, f"summary.json: {robots} robots")
    stack = summary["stack"]
    check(stack["world"]["end_reason"] == "all_at_goal",
          f"every robot reached its goal: world ended with {stack['world']['end_reason']}")
    check(summary["deadlocked_robots"] == 0, f"no robot short of its goal ({summary['deadlocked_robots']})")
    check(summary["colliding_robots"] == 0, f"no teammate collision ({summary['colliding_robots']} colliding)")
    f = summary["faults"]
    check(f["scripted"] == len(faults) and f["injected"] == len(faults),
          f"summary.json counts {len(faults)} injected fault(s) ({f['injected']} of {f['scripted']})")
    check(f["recovered"] == len(faults), f"every faulted process produced output again ({f['events']})")
    print(f"info: faults {json.dumps(f['events'])}", flush=True)
    processes = json.loads((work / "processes.json").read_text())
    bad = [p for p in processes if p["exit_code"] != 0]
    check(not bad, f"every process, restarted ones included, exited with code 0 at the end ({bad})")
    return summary, processes


def restarted(summary, processes, process, robot):
    f = summary["faults"]
    check(f["restarts"] == 1 and f["restarts_by_process"] == {process: 1},
          f"summary.json counts one restart of a {process} ({f['restarts_by_process']})")
    check(f["unplanned_process_ends"] == 0, f"no process ended but the killed one ({f['unplanned']})")
    row = [p for p in processes if p["unit"] == f"robot_{robot}" and p["process"] == process]
    check(row and row[0]["restarts"] == 1 and len(row[0]["pids"]) == 2,
          f"processes.json: robot {robot}'s {process} ran twice ({row})")
    event = f["events"][0]
    check(event["recovery_s"] is not None and event["recovery_s"] >= 0.0,
          f"recovery time measured: {event['recovery_s']} s after the restart, outage {event['outage_s']} s")


def case_planner_kill(args):
    scenario = scenario_with_restarts(SCENARIOS / "kinematic_8.yaml", Path(args.work), robots=ROBOTS)
    summary, processes = fault_run(args, scenario, ["kill:planner:2@2.5s"], robots=ROBOTS)
    restarted(summary, processes, PLANNER, 2)
    check(summary["stack"]["planners_reported"] == ROBOTS,
          "every planner (the restarted one too) reported its statistics")


def case_controller_kill(args):
    # physics_8 with 4 robots (the machine's two cores run 9 processes instead of 17) and without
    # lock-step (which would pause the world's clock while the controller is away); robot 1's
    # controller dies, is restarted 1 s (wall) later: meanwhile the world's command timeout
    # (0.1 s sim) ramps its motors down to the safe descent, until the new controller resumes.
    scenario = scenario_with_restarts(SCENARIOS / "physics_8.yaml", Path(args.work), robots=ROBOTS,
                                      replace={"lock_step: true\n": "lock_step: false\n",
                                               "controller: {policy: on_failure, max_restarts: 2, backoff_s: 0.2}":
                                               "controller: {policy: on_failure, max_restarts: 2, backoff_s: 1.0}"})
    summary, processes = fault_run(args, scenario, ["kill:controller:1@2s"], robots=ROBOTS)
    restarted(summary, processes, CONTROLLER, 1)
    world = summary["stack"]["world"]
    check(world["command_timeouts"] >= 1 and world["command_resumes"] >= 1,
          f"the world ramped robot 1's motors down and its commands resumed ({world['command_timeouts']} timeouts, "
          f"{world['command_resumes']} resumes)")


def case_frozen(args):
    scenario = scenario_with_restarts(SCENARIOS / "kinematic_8.yaml", Path(args.work), robots=ROBOTS)
    summary, _ = fault_run(args, scenario, ["stop:planner:2@2.5s+2s"], robots=ROBOTS)
    f = summary["faults"]
    check(f["restarts"] == 0 and f["unplanned_process_ends"] == 0,
          "the frozen planner was continued, not restarted, and nothing else ended")
    event = f["events"][0]
    check(event["ended_sim_s"] > event["injected_sim_s"], f"SIGCONT after SIGSTOP ({event})")


def case_partition(args):
    # Robot 2 alone in one namespace, the other robots in a second, the world and recorder in a
    # third (stack_test's multi-host set-up); robot 2's links go down for 3 s.
    try:
        with stack_test.network_hosts(3) as (hosts, subnet):
            peers = ",".join(f"{subnet}.{i + 1}" for i in range(len(hosts)))
            robot_ns = ",".join(hosts[1] if i == 2 else hosts[2] for i in range(ROBOTS))
            scenario = scenario_with_restarts(SCENARIOS / "kinematic_8.yaml", Path(args.work), robots=ROBOTS)
            summary, _ = fault_run(args, scenario, ["partition:robot:2@2.5s+3s"],
                                   ["--world-netns", hosts[0], "--robot-netns", robot_ns, "--peers", peers],
                                   robots=ROBOTS)
            f = summary["faults"]
            check(f["unplanned_process_ends"] == 0 and f["restarts"] == 0,
                  "no process ended during the partition")
            event = f["events"][0]
            check(event["detail"].startswith("links") and hosts[1] in event["detail"],
                  f"robot 2's namespace was cut off ({event['detail']})")
            return 0
    except stack_test.NoNamespaces as e:
        print(f"SKIP: {e}", flush=True)
        return stack_test.SKIP


def bad_checkpoint_rejected(args, scenario):
    """A restarted world given a corrupt checkpoint stops with exit code 2 and says why (no DDS
    entity is created: the checkpoint is read first)."""
    bad = Path(args.work) / "corrupt.checkpoint.json"
    bad.write_text('{"format": "mrnav-world-checkpoint", "version": 2, "dynamics": {"ti')  # cut mid-write
    proc = resume_world(args, scenario, bad)
    check(proc.returncode == 2 and "--resume" in proc.stdout and "corrupt" in proc.stdout,
          f"a corrupt checkpoint: exit code 2 naming it ({proc.returncode}: {proc.stdout.strip()[-300:]})")


def resume_world(args, scenario, checkpoint):
    """mrnav-world of `scenario` resuming from `checkpoint`, run to its end (output in stdout)."""
    qos = REPO / "deploy" / "qos"
    return subprocess.run([str(Path(args.bin) / "mrnav-world"), "--scenario", str(scenario), "--resume", str(checkpoint),
                           "--profile-file", str(qos / "qos_classes.xml"), "--profile-file", str(qos / "link_clean.xml"),
                           "--profile", "mrnav_link_clean_udp", "--domain", str(args.domain), "--log-level", "warn"],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=60, check=False)


def world_resumed(summary, processes, kill):
    """One world restart, no other process end, and the restarted world continued from its
    checkpoint (at most checkpoint_period_s = 0.1 s sim before the kill), not from t = 0."""
    f = summary["faults"]
    check(f["unplanned_process_ends"] == 0, f"no process ended but the killed ones ({f['unplanned']})")
    row = [p for p in processes if p["unit"] == "world"]
    check(row and row[0]["restarts"] == 1 and len(row[0]["pids"]) == 2, f"processes.json: the world ran twice ({row})")
    world = summary["stack"]["world"]
    # The recorder's clock (the fault's trigger) lags the world by up to a loop tick or two.
    check(world.get("resumed_at_s") is not None and
          kill["injected_sim_s"] - 0.5 <= world["resumed_at_s"] <= kill["injected_sim_s"] + 0.1,
          f"the restarted world continued the run from its checkpoint, not from t = 0 "
          f"(resumed at {world.get('resumed_at_s')} s, killed at {kill['injected_sim_s']} s)")


def read_mcap(path):
    """The messages of an MCAP file as (topic, log time [s], payload), read here independently of
    the recorder's C++ reader: every record from magic to magic, chunk CRCs checked; and the
    Statistics record's message count. Fails on bad framing or a missing footer."""
    data = path.read_bytes()
    magic = b"\x89MCAP0\r\n"
    check(data[:8] == magic and data[-8:] == magic, f"{path.name}: starts and ends with the MCAP magic")

    def string(b, at):
        n = struct.unpack_from("<I", b, at)[0]
        return b[at + 4:at + 4 + n], at + 4 + n

    topics, messages, stats, footer = {}, [], None, False
    at = 8
    while at < len(data) - 8:
        op, n = struct.unpack_from("<BQ", data, at)
        if at + 9 + n > len(data) - 8:
            raise Failure(f"{path.name}: record at byte {at} runs past the end")
        c = data[at + 9:at + 9 + n]
        at += 9 + n
        if op == 0x04:
            cid = struct.unpack_from("<H", c, 0)[0]
            topics[cid] = string(c, 4)[0].decode()
        elif op == 0x06:
            crc = struct.unpack_from("<I", c, 24)[0]
            compression, k = string(c, 28)
            if compression != b"":
                raise Failure(f"{path.name}: chunk at byte {at - 9 - n} compressed with {compression}")
            length = struct.unpack_from("<Q", c, k)[0]
            records = c[k + 8:k + 8 + length]
            if crc != 0 and zlib.crc32(records) != crc:
                raise Failure(f"{path.name}: chunk CRC mismatch at byte {at - 9 - n}")
            r = 0
            while r < len(records):
                rop, rn = struct.unpack_from("<BQ", records, r)
                if rop == 0x05:
                    cid, _, log = struct.unpack_from("<HIQ", records, r + 9)
                    messages.append((topics[cid], log * 1e-9, records[r + 9 + 22:r + 9 + rn]))
                r += 9 + rn
        elif op == 0x0B:
            stats = struct.unpack_from("<Q", c, 0)[0]
        elif op == 0x02:
            footer = True
    check(footer and stats is not None, f"{path.name}: a summary with Statistics and a footer")
    return messages, stats


def check_mcap_recording(work):
    """recording.mcap after the recorder's restart: valid, holds odometry from before the kill and
    after the restart around one restart marker, scene frames none of which the restart repeats
    (and scene_0.json holds all of them), and every odometry sample it holds is one of
    recording.jsonl's; what it lacks of the JSON lines was received within one flush period
    before the kill (the MCAP sink closes its chunk at every flush, once a second)."""
    messages, stats = read_mcap(work / "recording.mcap")
    check(stats == len(messages), f"recording.mcap: Statistics count {stats} messages, read {len(messages)}")
    markers = [(t, json.loads(p)) for topic, t, p in messages if topic == "mrnav/recorder"]
    restarts = [(t, m) for t, m in markers if "restart" in m]
    check(len(restarts) == 1, f"recording.mcap: one restart marker on mrnav/recorder ({[m for _, m in restarts]})")
    restart_s, marker = restarts[0]
    odometry = [(t, json.loads(p)) for topic, t, p in messages if topic == "mrnav/odometry"]
    before = [o for t, o in odometry if t <= restart_s]
    after = [o for t, o in odometry if t > restart_s]
    check(before and after, f"recording.mcap: odometry before ({len(before)}) and after ({len(after)}) the restart "
                            f"at {restart_s:.2f} s")
    frames = [t for topic, t, _ in messages if topic == "/mrnav/scene"]
    statics = [t for topic, t, _ in messages if topic == "/mrnav/scene/static"]
    check(len(statics) == 1 and frames and all(a < b for a, b in zip(frames, frames[1:])),
          f"recording.mcap: one static scene ({len(statics)}) and {len(frames)} scene frames, none repeated by the "
          f"restart")
    scene = json.loads((work / "scene_0.json").read_text())
    check(len(scene["frames"]["t"]) == len(frames),
          f"scene_0.json holds the frames of both recorders ({len(scene['frames']['t'])} of {len(frames)})")
    key = lambda o: (o["header"]["robot"], o["header"]["seq"], o["header"]["stamp_s"])  # noqa: E731
    mcap_keys = {key(o) for _, o in odometry}
    check(len(mcap_keys) == len(odometry), "recording.mcap: no odometry sample twice")
    lines = []
    for line in (work / "recording.jsonl").read_text().splitlines():
        try:
            lines.append(json.loads(line))
        except json.JSONDecodeError:
            pass  # the line cut by the SIGKILL
    jsonl = {key(j["sample"]): j for j in lines if j.get("topic") == "mrnav/odometry"}
    extra = mcap_keys - jsonl.keys()
    check(not extra, f"recording.mcap: every odometry sample is in recording.jsonl ({len(extra)} are not)")
    lost = [jsonl[k]["recv_wall_s"] for k in jsonl.keys() - mcap_keys]
    span = max(lost) - min(lost) if lost else 0.0
    check(span <= 1.5, f"recording.mcap lacks {len(lost)} of recording.jsonl's odometry samples, received within "
                       f"{span:.2f} s (wall) before the kill: at most one flush period")
    print(f"info: recording.mcap {len(messages)} messages, odometry {len(before)} before and {len(after)} after the "
          f"restart at {restart_s:.2f} s; marker {marker['restart']}; {len(lost)} odometry samples of "
          f"recording.jsonl not in it", flush=True)


def case_world_recorder_kill(args):
    # The world is killed mid-run and resumes from its checkpoint; later the recorder is killed
    # and continues both recordings (JSON lines and MCAP). Both restart 0.2 s (wall) after their
    # end.
    scenario = scenario_with_restarts(
        SCENARIOS / "kinematic_8.yaml", Path(args.work), robots=ROBOTS,
        replace={"  restart:\n": "  restart:\n    world: {policy: on_failure, max_restarts: 1, backoff_s: 0.2}\n"
                                 "    recorder: {policy: on_failure, max_restarts: 1, backoff_s: 0.2}\n"})
    bad_checkpoint_rejected(args, scenario)
    summary, processes = fault_run(args, scenario, ["kill:world@2.5s", "kill:recorder@4s"],
                                   extra=["--record-format", "jsonl,mcap"], robots=ROBOTS)
    f = summary["faults"]
    check(f["restarts"] == 2 and f["restarts_by_process"] == {"world": 1, "recorder": 1},
          f"summary.json counts one world and one recorder restart ({f['restarts_by_process']})")
    check(f["unplanned_process_ends"] == 0, f"no process ended but the killed ones ({f['unplanned']})")
    row = [p for p in processes if p["unit"] == "recorder"]
    check(row and row[0]["restarts"] == 1 and len(row[0]["pids"]) == 2, f"processes.json: the recorder ran twice ({row})")
    world_resumed(summary, processes, f["events"][0])
    stack = summary["stack"]
    check(stack["recorder_restarts"] == 1, f"the recording has one recorder restart marker ({stack['recorder_restarts']})")
    check(stack["planners_reported"] == ROBOTS and stack["robots_with_odometry"] == ROBOTS,
          f"the appended recording holds every planner's report and every robot's odometry "
          f"({stack['planners_reported']}, {stack['robots_with_odometry']})")
    check(stack["malformed_lines"] <= 1, f"at most the line cut by the SIGKILL is malformed ({stack['malformed_lines']})")
    check_mcap_recording(Path(args.work))


def case_physics_world_kill(args):
    # The rigid-body world (physics_8 with 4 robots, as controller_kill) is killed mid-flight and
    # resumes from its checkpoint: Bullet bodies, motors and command-timeout state
    # (Dynamics::saveState). The controllers keep their processes; the world's command timeout
    # does not fire on resume because the checkpoint holds every robot's last command time.
    scenario = scenario_with_restarts(
        SCENARIOS / "physics_8.yaml", Path(args.work), robots=ROBOTS,
        replace={"  restart:\n": "  restart:\n    world: {policy: on_failure, max_restarts: 1, backoff_s: 0.2}\n"})
    summary, processes = fault_run(args, scenario, ["kill:world@2.5s"], robots=ROBOTS)
    f = summary["faults"]
    check(f["restarts"] == 1 and f["restarts_by_process"] == {"world": 1},
          f"summary.json counts one world restart ({f['restarts_by_process']})")
    world_resumed(summary, processes, f["events"][0])
    world = summary["stack"]["world"]
    check(world["command_timeouts"] == 0, f"no robot fell into the safe descent ({world['command_timeouts']} timeouts)")
    checkpoint = Path(args.work) / "world.checkpoint.json"
    state = json.loads(checkpoint.read_text())
    check(state["version"] == 2 and state["dynamics"]["kind"] == "rigid_body" and
          len(state["dynamics"]["state"]["vehicles"]) == ROBOTS,
          f"the checkpoint holds the rigid-body state of {ROBOTS} vehicles")
    print(f"info: checkpoint {checkpoint.stat().st_size} bytes at t = {state['time_s']} s; "
          f"world checkpoints written by the resumed world: {world.get('checkpoints_written')}", flush=True)
    # The checkpoint of a 4-robot run given to a world of 3 robots: exit code 2 naming the file.
    fewer = scenario_with_restarts(SCENARIOS / "physics_8.yaml", Path(args.work + "_3"), robots=3)
    proc = resume_world(args, fewer, checkpoint)
    check(proc.returncode == 2 and str(checkpoint) in proc.stdout and "4 robots" in proc.stdout,
          f"a checkpoint of another robot count: exit code 2 naming the file and the reason "
          f"({proc.returncode}: {proc.stdout.strip()[-300:]})")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("case", choices=["planner_kill", "controller_kill", "partition", "frozen", "world_recorder_kill",
                                    "physics_world_kill"])
    p.add_argument("--bin", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--domain", type=int, default=170, help="DDS domain id of the run")
    p.add_argument("--timeout", type=float, default=300.0)
    args = p.parse_args()
    try:
        rc = {"planner_kill": case_planner_kill, "controller_kill": case_controller_kill,
              "partition": case_partition, "frozen": case_frozen,
              "world_recorder_kill": case_world_recorder_kill,
              "physics_world_kill": case_physics_world_kill}[args.case](args)
    except Failure as e:
        print(f"FAIL: {e}", flush=True)
        return 1
    if rc:
        return rc
    print("PASS", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
