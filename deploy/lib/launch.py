#!/usr/bin/env python3
"""MRNAV stack launcher behind deploy/launch.sh (docs/deploy.md).

Starts the recorder, the world (deploy/world.sh) and every robot's modules (the process set
deploy/robot.sh would start), each process in its own process group, supervises them with the
scenario's restart policies (stack.restart, docs/faults.md), injects the --fault scripts, stops
everything on the world's end, a died process that is not restarted, the --duration limit or
SIGINT/SIGTERM, cleans Fast DDS shared memory, and writes into --out: logs/, pids/, status/,
qos/ (profiles used), recording.jsonl, processes.json (exit code, CPU, RSS, restarts per
process), summary.json (tools/report, plus the `faults` section) and launch.json (the outcome).
Exit code: 0 clean run, 1 a process failed or the run could not complete, 2 bad arguments,
130 interrupted.
"""

import argparse
import json
import os
import random
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import faults as faultlib
import security

REPO = Path(__file__).resolve().parents[2]
DEPLOY = REPO / "deploy"
QOS_DIR = DEPLOY / "qos"
NS = "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"
LINKS = {
    ("clean", "shm"): "mrnav_link_clean",
    ("clean", "udp"): "mrnav_link_clean_udp",
    ("lossy", "udp"): "mrnav_link_lossy",
    ("lossy_fast", "udp"): "mrnav_link_lossy_fast",
}
STOP_TIMEOUT_S = 10.0
CLK_TCK = os.sysconf("SC_CLK_TCK")
PAGE_KB = os.sysconf("SC_PAGE_SIZE") // 1024


def log(msg):
    print(f"launch: {msg}", file=sys.stderr, flush=True)


class UsageError(Exception):
    pass


def parse_args(argv):
    p = argparse.ArgumentParser(prog="deploy/launch.sh", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenario", help="scenario YAML (with an optional stack: section)")
    p.add_argument("--link", default="clean",
                   help="clean | lossy | lossy_fast, or a participant profile name in deploy/qos")
    p.add_argument("--transport", choices=["shm", "udp"], default="shm",
                   help="shm: shared memory + UDP (clean link only); udp: UDPv4 only")
    p.add_argument("--duration", type=float, default=0.0,
                   help="wall-time limit of the run [s]; 0 = until the world ends it")
    p.add_argument("--out", default="", help="output directory (default out/stack/<scenario>)")
    p.add_argument("--domain", type=int, default=-1, help="DDS domain id (default: a free one)")
    p.add_argument("--seed", type=int, default=None, help="run seed (default: the scenario's)")
    p.add_argument("--bin", default=os.environ.get("MRNAV_BIN", str(REPO / "build" / "bin")),
                   help="directory of the MRNAV executables")
    p.add_argument("--log-level", default="info")
    p.add_argument("--trace", action="store_true",
                   help="write publication traces (latency figures in summary.json)")
    p.add_argument("--no-record", action="store_true", help="run without the recorder")
    p.add_argument("--record-format", default="jsonl", choices=["jsonl", "jsonl,mcap"],
                   help="recorder outputs; jsonl,mcap adds recording.mcap and scene_0.json (docs/viewer.md)")
    p.add_argument("--world-netns", default="", help="network namespace of the world and recorder")
    p.add_argument("--robot-netns", default="",
                   help="comma-separated namespaces; robot i runs in entry i mod count")
    p.add_argument("--peers", default="",
                   help="comma-separated initial peer addresses replacing 127.0.0.1 in the profiles")
    p.add_argument("--secure", action="store_true",
                   help="DDS Security: every process authenticates with its own certificate and "
                        "permissions (docs/security.md)")
    p.add_argument("--security-dir", default="",
                   help="with --secure: team of deploy/security/make-team.sh (default: a fresh one in OUT/security)")
    p.add_argument("--fault", action="append", default=[], metavar="SPEC",
                   help="scripted fault, repeatable: kill:planner:2@8s, stop:controller:0@5s+2s, "
                        "partition:robot:2@8s+3s (docs/faults.md)")
    a = p.parse_args(argv)
    # --link names the inter-robot radio (the planning-success signals). Everything else is
    # on-board or a sensing mock (odometry, teammate shapes, trajectories to the vehicle) and uses
    # the clean profile of the transport (docs/links.md, "Radio and on-board links").
    if (a.link, a.transport) in LINKS:
        a.radio_profile = LINKS[(a.link, a.transport)]
    elif a.link in ("lossy", "lossy_fast"):
        raise UsageError(f"--link {a.link} impairs UDP only: use --transport udp")
    else:
        a.radio_profile = a.link
    a.profile = LINKS[("clean", a.transport)]
    if a.duration < 0:
        raise UsageError("--duration must be >= 0")
    return a


def profile_file(profile):
    for f in sorted(QOS_DIR.glob("*.xml")):
        root = ET.parse(f).getroot()
        for part in root.iter(f"{{{NS}}}participant"):
            if part.get("profile_name") == profile:
                return f
    raise UsageError(f"no participant profile '{profile}' in deploy/qos")


def write_profiles(profiles, peers, qos_out):
    """Copies the QoS classes and the files of the participant profiles into qos_out, replacing
    every initial peer list by `peers` when given (multi-host runs)."""
    qos_out.mkdir(parents=True, exist_ok=True)
    files = [QOS_DIR / "qos_classes.xml"]
    for profile in profiles:
        f = profile_file(profile)
        if f not in files:
            files.append(f)
    out = []
    ET.register_namespace("", NS)
    for f in files:
        target = qos_out / f.name
        if peers:
            tree = ET.parse(f)
            for lst in tree.getroot().iter(f"{{{NS}}}initialPeersList"):
                for child in list(lst):
                    lst.remove(child)
                for addr in peers:
                    loc = ET.SubElement(lst, f"{{{NS}}}locator")
                    udp = ET.SubElement(loc, f"{{{NS}}}udpv4")
                    ET.SubElement(udp, f"{{{NS}}}address").text = addr
            tree.write(target, encoding="UTF-8", xml_declaration=True)
        else:
            target.write_bytes(f.read_bytes())
        out.append(target)
    return out


def udp_ports_in_use():
    ports = set()
    for table in ("/proc/net/udp", "/proc/net/udp6"):
        try:
            with open(table) as fh:
                next(fh)
                for line in fh:
                    ports.add(int(line.split()[1].split(":")[1], 16))
        except OSError:
            pass
    return ports


def free_domain():
    used = udp_ports_in_use()
    rng = random.Random(os.getpid() ^ int(time.time() * 1000))
    for _ in range(200):
        d = rng.randint(1, 200)
        base = 7400 + 250 * d
        if not any(base <= port < base + 250 for port in used):
            return d
    raise RuntimeError("no free DDS domain id found")


def shm_files():
    try:
        return {n for n in os.listdir("/dev/shm") if "fastrtps" in n or "fastdds" in n}
    except OSError:
        return set()


def open_files():
    names = set()
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        fd_dir = f"/proc/{pid}/fd"
        try:
            for fd in os.listdir(fd_dir):
                try:
                    target = os.readlink(f"{fd_dir}/{fd}")
                except OSError:
                    continue
                if target.startswith("/dev/shm/"):
                    names.add(target[len("/dev/shm/"):])
        except OSError:
            continue
        try:
            with open(f"/proc/{pid}/maps") as fh:
                for line in fh:
                    i = line.find("/dev/shm/")
                    if i >= 0:
                        names.add(line[i + len("/dev/shm/"):].strip().replace(" (deleted)", ""))
        except OSError:
            continue
    return names


def sample_proc(pid):
    try:
        with open(f"/proc/{pid}/stat") as fh:
            fields = fh.read().rsplit(")", 1)[1].split()
        cpu = (int(fields[11]) + int(fields[12])) / CLK_TCK
        rss = hwm = 0
        with open(f"/proc/{pid}/status") as fh:
            for line in fh:
                if line.startswith("VmRSS:"):
                    rss = int(line.split()[1])
                elif line.startswith("VmHWM:"):
                    hwm = int(line.split()[1])
        if hwm == 0:
            return None  # a zombie: its memory figures are gone, keep the previous sample
        return {"cpu_s": cpu, "rss_kb": rss, "rss_peak_kb": hwm}
    except (OSError, IndexError, ValueError):
        return None


class Unit:
    """One process group started by the launcher (the recorder, the world, or one module of a
    robot: name robot_<id>.<module>), restartable: start() again after it ended, with
    `restart_cmd` when given (the world resumes from its checkpoint, the recorder appends)."""

    def __init__(self, name, cmd, log_path, env, netns, pid_file=None, restart_cmd=None):
        self.name = name
        prefix = ["ip", "netns", "exec", netns] if netns else []
        self.cmd = prefix + cmd
        self.restart_cmd = prefix + restart_cmd if restart_cmd else self.cmd
        self.netns = netns
        self.env = env
        self.log_path = log_path
        self.pid_file = pid_file
        self.log = None
        self.restarts = 0
        self.restart_at = None  # monotonic time of a scheduled restart
        self.start()

    def start(self):
        if self.log is not None:
            self.log.close()
        self.log = open(self.log_path, "ab")
        if self.restarts:
            self.log.write(f"\n===== launch: restart {self.restarts} =====\n".encode())
            self.log.flush()
        self.proc = subprocess.Popen(self.restart_cmd if self.restarts else self.cmd, stdout=self.log, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, env=self.env, start_new_session=True)
        if self.pid_file is not None:
            self.pid_file.write_text(str(self.proc.pid))
        self.started = time.monotonic()
        self.rc = None
        self.terminated = False
        self.restart_at = None

    @property
    def robot(self):
        return self.name.partition(".")[0]

    @property
    def module(self):
        return self.name.partition(".")[2]

    @property
    def kind(self):
        """The restart policy's key: the module of a robot's process, else the unit name."""
        return self.module or self.name

    @property
    def robot_id(self):
        return int(self.robot[len("robot_"):]) if self.module else None

    def poll(self):
        if self.rc is None:
            self.rc = self.proc.poll()
        return self.rc

    def signal(self, sig):
        if sig == signal.SIGTERM:
            if self.terminated:
                return
            self.terminated = True
        if self.poll() is None:
            try:
                os.killpg(self.proc.pid, sig)
            except ProcessLookupError:
                pass

    def stop(self, timeout):
        """SIGTERM to the group, SIGKILL after `timeout`; True when it ended on SIGTERM."""
        if self.poll() is not None:
            return True
        self.signal(signal.SIGTERM)
        self.signal(signal.SIGCONT)  # a process frozen by a stop fault handles SIGTERM only when continued
        try:
            self.rc = self.proc.wait(timeout=timeout)
            clean = True
        except subprocess.TimeoutExpired:
            log(f"{self.name} ignored SIGTERM for {timeout} s: SIGKILL")
            self.signal(signal.SIGKILL)
            self.rc = self.proc.wait()
            clean = False
        # Anything left in the group (a child that outlived its parent script) goes too.
        self.signal_group_leftovers()
        return clean

    def signal_group_leftovers(self):
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass


def main(argv):
    try:
        a = parse_args(argv)
    except UsageError as e:
        log(str(e))
        return 2
    scenario = Path(a.scenario).resolve()
    if not scenario.is_file():
        log(f"{a.scenario}: no such scenario")
        return 2
    bindir = Path(a.bin).resolve()
    for exe in ("mrnav-world", "mrnav-medium-horizon-planner", "mrnav-safe-controller", "mrnav-behavior-predictor",
                "mrnav-record", "mrnav-report"):
        if not (bindir / exe).is_file():
            log(f"{bindir / exe} missing: build the stack targets first (docs/deploy.md)")
            return 2
    out = Path(a.out or REPO / "out" / "stack" / scenario.stem).resolve()
    for sub in ("logs", "pids", "status", "traces"):
        (out / sub).mkdir(parents=True, exist_ok=True)
    for stale in list((out / "pids").iterdir()) + list((out / "status").iterdir()):
        stale.unlink()
    peers = [p for p in a.peers.split(",") if p]
    try:
        profiles = write_profiles([a.profile, a.radio_profile], peers, out / "qos")
    except UsageError as e:
        log(str(e))
        return 2
    domain = a.domain if a.domain >= 0 else free_domain()
    robot_ns = [n for n in a.robot_netns.split(",") if n]

    described = describe(bindir, scenario, profiles)
    if described is None:
        return 2
    count = int(described["robots"])
    modules = list(described["robot_modules"])
    policies = {m: faultlib.RestartPolicy(described.get("restart", {}).get(m, {}))
                for m in modules + ["world", "recorder"]}
    try:
        scripted = [faultlib.parse(f, count, modules) for f in a.fault]
    except faultlib.FaultError as e:
        log(str(e))
        return 2
    if a.no_record and (scripted or policies["recorder"].policy != "never"):
        log("--fault and stack.restart.recorder need the recording (the world clock is read from it): "
            "drop --no-record")
        return 2
    for f in scripted:
        if f.kind == "partition":
            ns = robot_ns[f.robot % len(robot_ns)] if robot_ns else ""
            sharing = [i for i in range(count) if i != f.robot and robot_ns and robot_ns[i % len(robot_ns)] == ns]
            if not ns or ns == a.world_netns or sharing:
                log(f"--fault {f.spec}: a partition needs robot {f.robot} alone in a network namespace "
                    f"(--robot-netns; robots sharing it: {sharing})")
                return 2
            f.netns = ns
    team = None
    if a.secure or a.security_dir:
        try:
            team = security.prepare_team(a.security_dir, out, count)
        except security.SecurityError as e:
            log(str(e))
            return 2

    shm_before = shm_files()
    interrupted = {"signal": 0}

    def on_signal(signum, _frame):
        interrupted["signal"] = signum

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)

    env = dict(os.environ, MRNAV_BIN=str(bindir), MRNAV_RUN_DIR=str(out))
    common = ["--profile", a.profile, "--radio-profile", a.radio_profile, "--domain", str(domain),
              "--log-level", a.log_level]
    for f in profiles:
        common += ["--profile-file", str(f)]
    if a.seed is not None:
        common += ["--seed", str(a.seed)]
    if team is not None:
        common += ["--security", str(team)]
    log(f"scenario {scenario.name}: {count} robots, on-board profile {a.profile}, radio {a.radio_profile}, "
        f"domain {domain}, out {out}")

    units = {}
    samples = {}
    failures = []
    sup = Supervision(policies, scripted, out / "recording.jsonl")
    t0 = time.monotonic()
    try:
        if not a.no_record:
            record = [str(bindir / "mrnav-record"), "--scenario", str(scenario), "--out", str(out / "recording.jsonl")]
            # A restarted recorder continues recording.jsonl and recording.mcap (docs/faults.md).
            units["recorder"] = Unit("recorder", record + ["--format", a.record_format] + common,
                                     out / "logs" / "recorder.log", env, a.world_netns,
                                     pid_file=out / "pids" / "recorder.recorder.pid",
                                     restart_cmd=record + ["--format", a.record_format, "--append"] + common)
        trace = (lambda name: ["--trace", str(out / "traces" / f"{name}.jsonl")]) if a.trace else (lambda name: [])
        world = [str(DEPLOY / "world.sh"), str(scenario), "--expect-readers", "0" if a.no_record else "1"] + common
        checkpoint = out / "world.checkpoint.json"
        if checkpoint.exists():
            checkpoint.unlink()
        if policies["world"].policy != "never":
            # A restartable world checkpoints its state; restarted, it resumes from the last one.
            world += ["--checkpoint", str(checkpoint)]
        units["world"] = Unit("world", world + trace("world"), out / "logs" / "world.log", env, a.world_netns,
                              restart_cmd=world + ["--resume", str(checkpoint)] + trace("world"))
        # Every module of every robot on its own (deploy/robot.sh's process set), so that each can
        # be restarted alone.
        for i in range(count):
            ns = robot_ns[i % len(robot_ns)] if robot_ns else ""
            for module in modules:
                name = f"robot_{i}.{module}"
                units[name] = Unit(name, [str(bindir / ("mrnav-" + module.replace("_", "-"))), "--scenario",
                                          str(scenario), "--robot", str(i)] + common + trace(name),
                                   out / "logs" / f"{name}.log", env, ns, pid_file=out / "pids" / f"{name}.pid")
        end_reason = supervise(a, units, samples, failures, out, interrupted, t0, sup)
    finally:
        heal_partitions(scripted)
        clean = stop_all(units, samples, out)
    for name, u in units.items():
        if u.rc not in (0, None) and not any(f["unit"] == u.robot for f in failures):
            failures.append({"unit": u.robot, "exit_code": exit_code(u.rc), "reason": "non-zero exit code after stop",
                             "processes": {u.module: exit_code(u.rc)} if u.module else {}})
    for name, ok in clean.items():
        if not ok:
            failures.append({"unit": units[name].robot, "exit_code": exit_code(units[name].rc),
                             "reason": "did not stop on SIGTERM"})
    for name, u in units.items():
        if u.module and u.rc is not None:
            (out / "status" / f"{name}.exit").write_text(f"{exit_code(u.rc)}\n")

    shm = clean_shm(shm_before)
    processes = process_table(units, samples, out)
    (out / "processes.json").write_text(json.dumps(processes, indent=2) + "\n")
    report_rc = None
    if not a.no_record and (out / "recording.jsonl").is_file():
        cmd = [str(bindir / "mrnav-report"), "--recording", str(out / "recording.jsonl"), "--scenario",
               str(scenario), "--processes", str(out / "processes.json"), "--out", str(out / "summary.json")]
        if a.seed is not None:
            cmd += ["--seed", str(a.seed)]
        for t in sorted((out / "traces").glob("*.jsonl")):
            cmd += ["--trace", str(t)]
        with open(out / "logs" / "report.log", "wb") as fh:
            report_rc = subprocess.call(cmd, stdout=fh, stderr=subprocess.STDOUT)
        if report_rc != 0:
            failures.append({"unit": "report", "exit_code": report_rc, "reason": "mrnav-report failed"})
    fault_summary = faultlib.analyse(scripted, sup.restarts, sup.unplanned,
                                     out / "recording.jsonl" if (out / "recording.jsonl").is_file() else None)
    if report_rc == 0 and (out / "summary.json").is_file():
        summary = json.loads((out / "summary.json").read_text())
        summary["faults"] = fault_summary
        (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")

    status = "ok"
    code = 0
    if interrupted["signal"]:
        status, code = "interrupted", 130
    elif failures or end_reason not in ("world_finished", "duration_limit"):
        status, code = "failed", 1
    outcome = {"status": status, "exit_code": code, "end_reason": end_reason, "failures": failures,
               "scenario": str(scenario), "robots": count, "profile": a.profile, "radio_profile": a.radio_profile, "link": a.link,
               "transport": a.transport, "domain": domain, "peers": peers, "world_netns": a.world_netns,
               "robot_netns": robot_ns, "secure": team is not None, "wall_time_s": time.monotonic() - t0,
               "exit_codes": {n: exit_code(u.rc) for n, u in units.items()}, "shm": shm, "report_exit_code": report_rc,
               "restart_policies": {m: vars(p) for m, p in policies.items()}, "faults": fault_summary}
    (out / "launch.json").write_text(json.dumps(outcome, indent=2) + "\n")
    for f in failures:
        log(f"FAILED: {f['unit']}: {f['reason']} (exit code {f['exit_code']})")
    log(f"{status}: {end_reason}; results in {out}")
    return code


def describe(bindir, scenario, profiles):
    """Validates the scenario with the world's own loader; returns its --describe-config line
    (robots, robot_modules, restart policies)."""
    cmd = [str(bindir / "mrnav-world"), "--scenario", str(scenario), "--describe-config", "--log-level", "warn"]
    for f in profiles:
        cmd += ["--profile-file", str(f)]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, check=False)
    if proc.returncode != 0:
        log(f"{scenario}: invalid configuration:\n{proc.stderr.strip()}")
        return None
    return json.loads(proc.stdout.strip().splitlines()[-1])


def exit_code(rc):
    """A Popen return code as a shell reports it: 128 + N for a death by signal N."""
    return 128 - rc if rc is not None and rc < 0 else rc


class Supervision:
    """Restart policies, scripted faults and what happened to them during one run."""

    def __init__(self, policies, scripted, recording):
        self.policies = policies
        self.faults = scripted
        self.clock = faultlib.SimClockTail(recording)
        self.restarts = []   # one entry per restart
        self.unplanned = []  # process ends no scripted kill caused
        self.t0 = time.monotonic()

    def wall(self):
        return round(time.monotonic() - self.t0, 3)

    def inject(self, units):
        """Starts and ends the scripted faults that are due."""
        if not self.faults:
            return
        sim = self.clock.read()
        for f in self.faults:
            if f.state == "pending" and sim >= f.at_s:
                f.injected_sim_s, f.injected_wall_s = sim, self.wall()
                if f.kind == "partition":
                    f.links = set_links(f.netns, "down")
                    f.detail = f"links {f.links} of {f.netns} down"
                else:
                    u = units[f.unit]
                    f.pid = u.proc.pid
                    u.signal(signal.SIGKILL if f.kind == "kill" else signal.SIGSTOP)
                    f.detail = f"pid {f.pid}"
                f.state = "done" if f.kind == "kill" else "active"
                log(f"fault {f.spec}: injected at sim {sim:.2f} s ({f.detail})")
            elif f.state == "active" and self.wall() - f.injected_wall_s >= f.for_s:
                if f.kind == "partition":
                    set_links(f.netns, "up", f.links)
                else:
                    units[f.unit].signal(signal.SIGCONT)
                f.ended_sim_s, f.ended_wall_s = sim, self.wall()
                f.state = "done"
                log(f"fault {f.spec}: ended at sim {sim:.2f} s")

    def handle_end(self, u):
        """A module ended during the run: True when it is (or will be) restarted."""
        rc = exit_code(u.rc)
        killed = next((f for f in self.faults if f.kind == "kill" and getattr(f, "pid", None) == u.proc.pid), None)
        if killed is None:
            self.unplanned.append({"process": u.kind, "robot": u.robot_id, "exit_code": rc,
                                   "sim_s": self.clock.read(), "wall_s": self.wall()})
        policy = self.policies.get(u.kind)
        if policy is None or not policy.restarts(rc, u.restarts):
            return False
        u.restarts += 1
        u.restart_at = time.monotonic() + policy.delay_before(u.restarts)
        u.ended_by = killed
        u.ended_rc = rc
        log(f"{u.name} exited with code {rc}: restart {u.restarts} of {policy.max_restarts} "
            f"in {policy.delay_before(u.restarts):.2f} s ({policy.policy})")
        return True

    def restart_due(self, u):
        sim = self.clock.read()
        u.start()
        entry = {"unit": u.name, "process": u.kind, "robot": u.robot_id, "restart": u.restarts,
                 "exit_code": u.ended_rc, "sim_s": sim, "wall_s": self.wall(), "pid": u.proc.pid,
                 "fault": u.ended_by.spec if u.ended_by else None}
        self.restarts.append(entry)
        if u.ended_by is not None:
            u.ended_by.ended_sim_s, u.ended_by.ended_wall_s = sim, self.wall()
        log(f"{u.name}: restarted (pid {u.proc.pid}) at sim {sim:.2f} s")


def set_links(netns, state, links=None):
    """Sets every link but lo of `netns` up or down; returns the links it set."""
    if links is None:
        out = subprocess.run(["ip", "-n", netns, "-o", "link", "show"], stdout=subprocess.PIPE, text=True,
                             check=False).stdout
        links = sorted(line.split(":")[1].strip().split("@")[0] for line in out.splitlines() if ":" in line)
        links = [l for l in links if l != "lo"]
    for link in links:
        subprocess.run(["ip", "-n", netns, "link", "set", "dev", link, state], check=False)
    return links


def heal_partitions(scripted):
    for f in scripted:
        if f.kind == "partition" and f.state == "active":
            set_links(f.netns, "up", f.links)
            f.state = "done"


def supervise(a, units, samples, failures, out, interrupted, t0, sup):
    last_sample = 0.0
    while True:
        now = time.monotonic()
        if now - last_sample >= 0.5:
            sample_all(units, samples, out)
            last_sample = now
        if interrupted["signal"]:
            log(f"signal {interrupted['signal']}: stopping")
            return "interrupted"
        w = units["world"]
        if w.restart_at is None and w.poll() is not None:
            if w.rc == 0:
                return "world_finished"
            sample_all(units, samples, out)
            if not sup.handle_end(w):
                failures.append({"unit": "world", "exit_code": exit_code(w.rc),
                                 "reason": "world exited with an error"})
                return "world_failed"
        sup.inject(units)
        for name, u in units.items():
            if name == "world" and u.restart_at is None:
                continue
            if u.restart_at is not None:
                if now >= u.restart_at:
                    sup.restart_due(u)
                continue
            if u.poll() is None:
                continue
            sample_all(units, samples, out)
            if sup.handle_end(u):
                continue
            rc = exit_code(u.rc)
            died = {u.module: rc} if u.module else {}
            failures.append({"unit": u.robot, "exit_code": rc, "reason": "exited during the run", "processes": died})
            log(f"{name} exited during the run (exit code {rc})")
            return "process_died"
        if a.duration > 0 and now - t0 >= a.duration:
            log(f"--duration {a.duration} s reached")
            return "duration_limit"
        time.sleep(0.1)


def sample_all(units, samples, out):
    for f in (out / "pids").glob("*.pid"):
        key = f.name[:-len(".pid")]
        try:
            pid = int(f.read_text().strip())
        except ValueError:
            continue
        s = sample_proc(pid)
        if s is not None:
            s["pid"] = pid
            samples.setdefault(key, {})[pid] = s  # one entry per incarnation of a restarted process


def stop_all(units, samples, out):
    sample_all(units, samples, out)
    clean = {}
    # Robots and world first, all at once; the recorder last, so that it records their final
    # lifecycle events.
    order = [n for n in units if n.startswith("robot_")] + ["world"]
    for u in units.values():
        u.restart_at = None  # a restart still pending is dropped
    for name in order:
        if name in units and units[name].poll() is None:
            units[name].signal(signal.SIGTERM)
    for name in order + ["recorder"]:
        if name in units:
            if name == "recorder":
                time.sleep(0.5)
            clean[name] = units[name].stop(STOP_TIMEOUT_S)
    for u in units.values():
        u.log.close()
    return clean


def clean_shm(before):
    """Removes Fast DDS shared-memory files this run left behind: `fastdds shm clean` for zombie
    segments, then any file created during the run that no live process maps or holds open."""
    left = shm_files() - before
    tool = subprocess.run(["fastdds", "shm", "clean"], stdout=subprocess.DEVNULL,
                          stderr=subprocess.DEVNULL, check=False).returncode \
        if left and shutil_which("fastdds") else None
    in_use = open_files()
    removed = []
    for name in sorted(shm_files() - before):
        if name in in_use:
            continue
        try:
            os.unlink(f"/dev/shm/{name}")
            removed.append(name)
        except OSError:
            pass
    remaining = sorted(n for n in shm_files() - before if n not in in_use)
    return {"left_after_stop": len(left), "fastdds_shm_clean_rc": tool, "removed_after_clean": removed,
            "stale_remaining": remaining}


def shutil_which(cmd):
    for d in os.environ.get("PATH", "").split(":"):
        if d and os.access(os.path.join(d, cmd), os.X_OK):
            return True
    return False


def process_table(units, samples, out):
    table = []
    for key, by_pid in sorted(samples.items()):
        unit, _, process = key.partition(".")
        exit_file = out / "status" / f"{key}.exit"
        if exit_file.is_file():
            rc = int(exit_file.read_text().strip() or -1)
        else:
            rc = exit_code(units[key].rc) if key in units else exit_code(units[unit].rc) if unit in units else None
        u = units.get(key) or units.get(unit)  # a robot's module, or the world / recorder unit
        last = by_pid[u.proc.pid] if u is not None and u.proc.pid in by_pid else list(by_pid.values())[-1]
        # CPU over every incarnation; memory figures of the largest one.
        table.append({"unit": unit, "process": process, "pid": last["pid"], "exit_code": rc,
                      "cpu_s": round(sum(s["cpu_s"] for s in by_pid.values()), 3), "rss_kb": last["rss_kb"],
                      "rss_peak_kb": max(s["rss_peak_kb"] for s in by_pid.values()),
                      "restarts": u.restarts if u is not None else 0, "pids": sorted(by_pid)})
    return table


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
