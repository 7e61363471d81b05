"""Scripted process faults and restart decisions of deploy/launch.sh (docs/faults.md).

A fault spec (`--fault`, repeatable) is KIND:TARGET@AT[+FOR]:

  kill:MODULE:ROBOT@AT         SIGKILL to the robot's MODULE process when the world clock reaches AT
  stop:MODULE:ROBOT@AT+FOR     SIGSTOP, then SIGCONT FOR seconds later (a frozen process)
  partition:robot:ROBOT@AT+FOR every link of the robot's network namespace down for FOR seconds
  kill:world@AT, kill:recorder@AT, stop:world@AT+FOR, stop:recorder@AT+FOR
                               the same for the world or the recorder process (no robot)

MODULE is `planner` (medium_horizon_planner) or `controller` (safe_controller); ROBOT is the
robot id. AT is sim time [s] (the world clock, as the recorder last received it, suffix `s`
optional); FOR is wall time [s]. The launcher then applies the module's restart policy
(`stack.restart`) to a process that ended. After the run, `analyse` measures each fault's
outage and recovery from the recording.
"""

import json
import re

MODULES = {"planner": "medium_horizon_planner", "controller": "safe_controller"}
GLOBAL = ("world", "recorder")  # processes of no robot
# A fault's process produced output again: the robot's next plan or motor command; for the world
# its next odometry (any robot), for the recorder its next recorded clock tick.
OUTPUT_TOPIC = {"medium_horizon_planner": "mrnav/reference_trajectory", "safe_controller": "mrnav/motor_speeds",
                "world": "mrnav/odometry", "recorder": "mrnav/clock"}
_SPEC = re.compile(r"^(kill|stop|partition):([a-z_]+)(?::(\d+))?@([0-9.]+)s?(?:\+([0-9.]+)s?)?$")


class FaultError(Exception):
    pass


class Fault:
    """One scripted fault and what happened to it during the run."""

    def __init__(self, spec, kind, module, robot, at_s, for_s):
        self.spec = spec
        self.kind = kind
        self.module = module  # process name, or None for a partition (the whole robot)
        self.robot = robot
        self.at_s = at_s
        self.for_s = for_s
        self.state = "pending"  # pending -> active (stop, partition) -> done
        self.injected_sim_s = None
        self.injected_wall_s = None
        self.ended_sim_s = None  # SIGCONT, links up, or the killed process's restart
        self.ended_wall_s = None
        self.detail = ""
        self.pid = None    # the process a kill or stop hit
        self.netns = None  # partition: the robot's network namespace
        self.links = []    # partition: the links set down

    @property
    def unit(self):
        """The launcher unit the fault hits (None for a partition)."""
        if self.module in GLOBAL:
            return self.module
        return f"robot_{self.robot}.{self.module}" if self.module else None

    def record(self):
        return {"fault": self.spec, "kind": self.kind, "process": self.module, "robot": self.robot,
                "at_sim_s": self.at_s, "for_s": self.for_s, "injected_sim_s": self.injected_sim_s,
                "ended_sim_s": self.ended_sim_s, "detail": self.detail}


def parse(spec, robots, modules):
    """Parses one --fault spec against the scenario's robot count and module list."""
    m = _SPEC.match(spec.strip())
    if not m:
        raise FaultError(f"--fault {spec!r}: expected KIND:TARGET:ROBOT@AT[+FOR], e.g. kill:planner:2@8s "
                         "or stop:planner:2@8s+2s or partition:robot:2@8s+3s")
    kind, target, at_s, for_s = m.group(1), m.group(2), float(m.group(4)), m.group(5)
    if target in GLOBAL:
        if kind == "partition":
            raise FaultError(f"--fault {spec!r}: a partition targets a robot (partition:robot:ID@AT+FOR)")
        if m.group(3) is not None:
            raise FaultError(f"--fault {spec!r}: the {target} is no robot's process: {kind}:{target}@AT"
                             + ("" if kind == "kill" else "+FOR"))
        robot = None
    elif m.group(3) is None:
        raise FaultError(f"--fault {spec!r}: {target} needs a robot id, e.g. {kind}:{target}:2@8s")
    else:
        robot = int(m.group(3))
    if robot is not None and robot >= robots:
        raise FaultError(f"--fault {spec!r}: robot {robot}: the scenario has {robots} robots")
    if kind == "partition":
        if target != "robot":
            raise FaultError(f"--fault {spec!r}: a partition targets a robot (partition:robot:ID@AT+FOR)")
        module = None
    elif target in GLOBAL:
        module = target
    else:
        if target not in MODULES:
            raise FaultError(f"--fault {spec!r}: target {target!r}: expected one of {sorted(MODULES) + list(GLOBAL)}")
        module = MODULES[target]
        if module not in modules:
            raise FaultError(f"--fault {spec!r}: this scenario runs no {module} (modules: {modules})")
    if kind == "kill":
        if for_s is not None:
            raise FaultError(f"--fault {spec!r}: kill takes no duration")
        duration = 0.0
    else:
        if for_s is None or float(for_s) <= 0.0:
            raise FaultError(f"--fault {spec!r}: {kind} needs a duration > 0 (+FOR)")
        duration = float(for_s)
    return Fault(spec, kind, module, robot, at_s, duration)


class RestartPolicy:
    """stack.restart.<kind> as --describe-config reports it (services/service_kit/stack_config.hpp)."""

    def __init__(self, described):
        self.policy = described.get("policy", "never")
        self.max_restarts = int(described.get("max_restarts", 0))
        self.backoff_s = float(described.get("backoff_s", 0.0))

    def restarts(self, exit_code, restarts_so_far):
        """Whether a process that ended with `exit_code` is started again."""
        if self.policy == "never" or restarts_so_far >= self.max_restarts:
            return False
        return self.policy == "always" or exit_code != 0

    def delay_before(self, restart):
        """Wall time before restart number `restart` (1 = the first): backoff doubling per restart."""
        return self.backoff_s * 2.0 ** (max(restart, 1) - 1)


class SimClockTail:
    """The world clock as the recorder last received it: recv_sim_s of the recording's last line."""

    def __init__(self, path):
        self.path = path
        self.sim_s = 0.0

    def read(self):
        try:
            with open(self.path, "rb") as fh:
                fh.seek(0, 2)
                size = fh.tell()
                fh.seek(max(0, size - 65536))
                lines = fh.read().split(b"\n")
        except OSError:
            return self.sim_s
        for raw in reversed(lines[:-1]):  # the last piece may be half written
            try:
                value = json.loads(raw).get("recv_sim_s")
            except ValueError:
                continue
            if isinstance(value, (int, float)):
                self.sim_s = max(self.sim_s, float(value))
                break
        return self.sim_s


def analyse(faults, restarts, unplanned, recording):
    """summary.json's `faults` section: the faults, restarts and their recovery times.

    A fault's outage runs from its injection to the first output of the robot's process after
    the fault ended (a reference trajectory for a planner or a partition, a motor command for a
    controller); its recovery time from the fault's end (restart, SIGCONT, links up) to that
    output. Times are sim time [s] as the recorder received the samples."""
    outputs = {}
    topics = {OUTPUT_TOPIC[f.module or "medium_horizon_planner"] for f in faults}
    if recording is not None and topics:
        with open(recording) as fh:
            for line in fh:
                if not any(f'"{t}"' in line for t in topics):
                    continue
                try:
                    j = json.loads(line)
                except ValueError:
                    continue
                if j.get("topic") not in topics or "recv_sim_s" not in j:
                    continue
                robot = j.get("sample", {}).get("header", {}).get("robot")
                outputs.setdefault((j["topic"], robot), []).append(j["recv_sim_s"])
                outputs.setdefault((j["topic"], None), []).append(j["recv_sim_s"])  # any robot
    events = []
    for f in faults:
        e = f.record()
        topic = OUTPUT_TOPIC[f.module or "medium_horizon_planner"]
        end = f.ended_sim_s
        first = None
        if end is not None:
            first = next((t for t in outputs.get((topic, f.robot), []) if t > end), None)
        e["first_output_sim_s"] = first
        e["recovered"] = first is not None
        e["outage_s"] = round(first - f.injected_sim_s, 3) if first is not None and f.injected_sim_s is not None \
            else None
        e["recovery_s"] = round(first - end, 3) if first is not None else None
        events.append(e)
    done = [e for e in events if e["injected_sim_s"] is not None]
    by_process = {}
    for r in restarts:
        by_process[r["process"]] = by_process.get(r["process"], 0) + 1
    recoveries = [e["recovery_s"] for e in events if e["recovery_s"] is not None]
    outages = [e["outage_s"] for e in events if e["outage_s"] is not None]
    return {"scripted": len(faults), "injected": len(done), "recovered": sum(1 for e in done if e["recovered"]),
            "restarts": len(restarts), "restarts_by_process": by_process,
            "unplanned_process_ends": len(unplanned),
            "max_recovery_s": max(recoveries) if recoveries else None,
            "max_outage_s": max(outages) if outages else None,
            "events": events, "restart_log": restarts, "unplanned": unplanned}
