#!/usr/bin/env python3
"""DDS Security system tests (docs/security.md): the stack runs with the credentials of
deploy/security/make-team.sh, and outsiders, robots overstepping their permissions and tampered
credentials are refused. Asserts on launch.json, summary.json, the recording and the JSON of
mrnav-dds-probe, never on log text (except the start-up error messages, which are the interface
under test).

  security_test.py CASE --bin DIR --work DIR

CASE: unauthenticated | foreign_trajectory | tampered_credentials | malformed_files | secure_run.
Exit 0 pass, 1 fail.
"""

import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import stack_test as st  # noqa: E402
from stack_test import Failure, check  # noqa: E402

REPO = st.REPO
MAKE_TEAM = REPO / "deploy" / "security" / "make-team.sh"
QOS = REPO / "deploy" / "qos"
PROFILE = "mrnav_link_clean_udp"
INJECTED_PLAN_ID = 4242424242  # tools/dds_probe/main.cpp
PLANNER_ID = "robot_1.medium_horizon_planner"


def probe(args, mode, domain, extra, seconds=5.0):
    cmd = [str(Path(args.bin) / "mrnav-dds-probe"), mode, "--profile-file", str(QOS / "qos_classes.xml"),
           "--profile-file", str(QOS / "link_clean.xml"), "--profile", PROFILE, "--domain", str(domain),
           "--seconds", str(seconds)] + extra
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)


def result(proc, what):
    out, _ = proc.communicate(timeout=120)
    check(proc.returncode == 0, f"{what}: the probe ran (exit code {proc.returncode})")
    # Fast DDS logs its security errors on stdout from its own thread, before or after the JSON.
    lines = [line for line in out.splitlines() if line.startswith("{")]
    check(bool(lines), f"{what}: the probe printed its JSON result")
    r = json.loads(lines[-1])
    print(f"info: {what}: {r}", flush=True)
    return r


def slow_scenario(work):
    """kinematic_8 at a fifth of real time, so that probes run while the robots still fly."""
    text = Path(st.SCENARIO).read_text()
    check("real_time_factor: 0.5" in text, "the scenario states its real-time factor")
    path = work.parent / f"{work.name}.slow.yaml"
    path.write_text(text.replace("real_time_factor: 0.5", "real_time_factor: 0.2"))
    return path


def free_domain():
    sys.path.insert(0, str(REPO / "deploy" / "lib"))
    import launch  # noqa: E402
    return launch.free_domain()


def start_secure_stack(args, work):
    domain = free_domain()
    args.scenario = str(slow_scenario(work))
    proc = st.launch(args, work, ["--link", "clean", "--transport", "udp", "--secure", "--domain", str(domain)],
                     background=True)
    recording = work / "recording.jsonl"
    deadline = time.monotonic() + 150
    while time.monotonic() < deadline and proc.poll() is None:
        if recording.is_file():
            lines = recording.read_text().split("\n")[:-1]
            if any(json.loads(line).get("recv_sim_s", 0.0) > 0.5 for line in lines[-20:]):
                return proc, domain
        time.sleep(0.5)
    stop_stack(proc)
    raise Failure("the secure stack did not start flying within 150 s")


def finish_stack(args, proc, work):
    try:
        rc = proc.wait(timeout=args.timeout)
    except subprocess.TimeoutExpired:
        raise Failure("launcher did not finish")
    outcome = json.loads((work / "launch.json").read_text())
    check(rc == 0 and outcome["status"] == "ok" and outcome["secure"],
          f"the secure run ended cleanly (exit code {rc}, {outcome['status']}, {outcome['end_reason']})")
    summary = json.loads((work / "summary.json").read_text())
    check(summary["deadlocked_robots"] == 0 and summary["stack"]["world"]["end_reason"] == "all_at_goal",
          f"every robot still reached its goal ({summary['deadlocked_robots']} deadlocked)")
    lines = st.read_recording(work / "recording.jsonl")
    injected = [l for l in lines if l["topic"] == "mrnav/reference_trajectory"
                and l["sample"].get("plan_id") == INJECTED_PLAN_ID]
    check(not injected, f"no injected trajectory was accepted by the recorder ({len(injected)})")
    return summary, lines


def stop_stack(proc):
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)


def with_stack(body):
    """Runs body(args, work, proc, domain) on a running secure stack; never leaves it behind."""
    def case(args):
        work = Path(args.work)
        proc, domain = start_secure_stack(args, work)
        try:
            body(args, work, proc, domain)
        finally:
            stop_stack(proc)
    return case


@with_stack
def case_unauthenticated(args, work, proc, domain):
    team = work / "security"
    outsider_odometry = probe(args, "listen", domain, ["--topic", "odometry"])
    outsider_teammates = probe(args, "listen", domain, ["--topic", "teammate_shapes_and_states"])
    outsider_inject = probe(args, "inject", domain, ["--robot", "0"])
    member_odometry = probe(args, "listen", domain, ["--topic", "odometry", "--security", str(team / "recorder")])
    r = result(outsider_odometry, "outsider listens to odometry")
    check(r["received"] == 0 and r["max_matched"] == 0, "an unauthenticated participant reads no odometry")
    r = result(outsider_teammates, "outsider listens to teammate states")
    check(r["received"] == 0 and r["max_matched"] == 0,
          "an unauthenticated participant reads no teammate state (encrypted topic)")
    r = result(outsider_inject, "outsider injects robot 0's trajectory")
    check(r["writer"] == "created" and r["written"] > 0 and r["max_matched"] == 0,
          "an unauthenticated participant's trajectories reach no reader")
    r = result(member_odometry, "team member (recorder credentials) listens to odometry")
    check(r["received"] > 0 and r["max_matched"] >= 1, "the same probe with team credentials does read odometry")
    finish_stack(args, proc, work)


@with_stack
def case_foreign_trajectory(args, work, proc, domain):
    creds = ["--security", str(work / "security" / PLANNER_ID)]
    other_partition = probe(args, "inject", domain, ["--robot", "2", "--partition", "robot_2"] + creds)
    default_partition = probe(args, "inject", domain, ["--robot", "2"] + creds)
    own_partition = probe(args, "inject", domain, ["--robot", "2", "--partition", "robot_1"] + creds)
    r = result(other_partition, "robot 1 publishes in robot 2's partition")
    check(r["writer"] == "refused", "robot 1's credentials cannot create a writer in robot 2's partition")
    r = result(default_partition, "robot 1 publishes in the default partition")
    check(r["writer"] == "refused", "robot 1's credentials cannot create a writer outside its own partition")
    r = result(own_partition, "robot 1 publishes robot 2's trajectory in its own partition")
    check(r["writer"] == "created" and r["written"] > 0 and r["max_matched"] >= 1,
          "robot 1 may publish in its own partition and is matched")
    summary, _ = finish_stack(args, proc, work)
    rejected = summary["stack"]["recorder"]["mrnav/reference_trajectory"]["rejected_by_reason"]
    check(rejected.get("foreign_robot", 0) > 0,
          f"the readers refused robot 2's trajectories from robot 1's partition ({rejected})")


def run_rc(cmd):
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60, check=False)
    return proc.returncode, proc.stdout + proc.stderr


def case_tampered_credentials(args):
    work = Path(args.work)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    team = work / "team"
    rc, out = run_rc([str(MAKE_TEAM), "--out", str(team), "--robots", "2"])
    check(rc == 0, f"make-team.sh creates a two-robot team ({out.strip()[-200:]})")
    planner = [str(Path(args.bin) / "mrnav-medium-horizon-planner"), "--scenario", str(st.SCENARIO),
               "--robot", "1", "--profile-file", str(QOS / "qos_classes.xml"), "--profile-file",
               str(QOS / "link_clean.xml"), "--profile", PROFILE, "--domain", str(free_domain()),
               "--security", str(team), "--log-level", "warn"]
    identity = team / PLANNER_ID

    # A valid identity passes the checks and joins (stopped after 2 s by SIGTERM: exit 0).
    proc = subprocess.Popen(planner, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    time.sleep(3.0)
    proc.terminate()
    _, err = proc.communicate(timeout=30)
    check(proc.returncode == 0, f"the untampered identity starts and stops cleanly ({proc.returncode}: {err[-300:]})")

    def expect_refusal(what, file, key, reason):
        rc, out = run_rc(planner)
        check(rc == 2, f"{what}: exit code 2 (got {rc})")
        check(str(file) in out and key in out and re.search(reason, out) is not None,
              f"{what}: the message names the file, '{key}' and the reason ({out.strip()[-400:]})")

    permissions = identity / "permissions.p7s"
    original = permissions.read_bytes()
    tampered = original.replace(b"<partition>robot_1</partition>", b"<partition>robot_*</partition>", 1)
    check(tampered != original, "the permissions name robot 1's partition (tampering target)")
    permissions.write_bytes(tampered)
    expect_refusal("tampered permissions (robot_1 widened to robot_*)", permissions,
                   "dds.sec.access.builtin.Access-Permissions.permissions", "signature does not verify")
    permissions.write_bytes(original)

    governance = identity / "governance.p7s"
    original = governance.read_bytes()
    governance.write_bytes(original[: len(original) // 2])
    expect_refusal("truncated governance", governance, "dds.sec.access.builtin.Access-Permissions.governance",
                   "not an S/MIME signed document|signature does not verify")
    governance.write_bytes(original)

    key = identity / "key.pem"
    original = key.read_bytes()
    key.write_bytes((team / "world" / "key.pem").read_bytes())
    expect_refusal("another identity's private key", key, "dds.sec.auth.builtin.PKI-DH.private_key",
                   "does not belong to the certificate")
    key.write_bytes(original)

    other = work / "other_team"
    rc, _ = run_rc([str(MAKE_TEAM), "--out", str(other), "--robots", "2"])
    check(rc == 0, "a second, unrelated team is created")
    cert = identity / "cert.pem"
    cert.write_bytes((other / PLANNER_ID / "cert.pem").read_bytes())
    expect_refusal("a certificate of another team's CA", cert, "dds.sec.auth.builtin.PKI-DH.identity_certificate",
                   "not accepted by the identity CA")

    rc, out = run_rc([str(st.LAUNCH), str(st.SCENARIO), "--bin", args.bin, "--transport", "udp", "--secure",
                      "--security-dir", str(work / "no_such_team"), "--out", str(work / "launch")])
    check(rc == 2 and "no_such_team" in out, f"launcher: a missing --security-dir is refused with exit code 2 ({rc})")

    # Rotation: a new certificate for robot 1's planner, same subject; the identity still joins.
    old = run_rc(["openssl", "x509", "-in", str(team / PLANNER_ID / "cert.pem"), "-noout", "-serial"])[1]
    rc, out = run_rc([str(MAKE_TEAM), "--out", str(team), "--rotate", PLANNER_ID])
    new = run_rc(["openssl", "x509", "-in", str(team / PLANNER_ID / "cert.pem"), "-noout", "-serial"])[1]
    check(rc == 0 and old != new, f"make-team.sh --rotate issues a new certificate ({old.strip()} -> {new.strip()})")
    proc = subprocess.Popen(planner, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    time.sleep(3.0)
    proc.terminate()
    _, err = proc.communicate(timeout=30)
    check(proc.returncode == 0, f"the rotated identity starts and stops cleanly ({proc.returncode}: {err[-300:]})")


def case_malformed_files(args):
    """One malformed file of each kind: exit code 2 and a message naming the file, the key and
    the reason (docs/security.md, "Hostile and malformed input")."""
    work = Path(args.work)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    world = [str(Path(args.bin) / "mrnav-world"), "--describe-config"]
    qos = ["--profile-file", str(QOS / "qos_classes.xml"), "--profile-file", str(QOS / "link_clean.xml")]

    scenario = work / "bad_scenario.yaml"
    scenario.write_text(Path(st.SCENARIO).read_text().replace("real_time_factor: 0.5", "real_time_factor: -3"))
    rc, out = run_rc(world + ["--scenario", str(scenario)] + qos)
    check(rc == 2, f"scenario with a negative real-time factor: exit code 2 (got {rc})")
    check(str(scenario) in out and "stack.world.real_time_factor" in out and "must be > 0" in out,
          f"scenario: the message names the file, the key and the reason ({out.strip()[-300:]})")

    profile = work / "bad_qos.xml"
    text = (QOS / "qos_classes.xml").read_text()
    check("<kind>RELIABLE</kind>" in text, "the QoS classes set a reliability kind (tampering target)")
    profile.write_text(text.replace("<kind>RELIABLE</kind>", "<kind>SOMETIMES</kind>", 1))
    rc, out = run_rc(world + ["--scenario", str(st.SCENARIO), "--profile-file", str(profile),
                              "--profile-file", str(QOS / "link_clean.xml")])
    check(rc == 2, f"QoS file with an invalid reliability kind: exit code 2 (got {rc})")
    check(str(profile) in out and "'kind'" in out and "bad content" in out,
          f"QoS: the message names the file, the element and the reason ({out.strip()[-300:]})")

    team = work / "team"
    rc, _ = run_rc([str(MAKE_TEAM), "--out", str(team), "--robots", "1"])
    check(rc == 0, "make-team.sh creates a one-robot team")
    identity = team / "world"
    broken = identity / "permissions.xml"
    broken.write_text(broken.read_text().replace("</permissions>", "</permisions>"))
    rc, _ = run_rc(["openssl", "smime", "-sign", "-in", str(broken), "-text", "-out", str(identity / "permissions.p7s"),
                    "-signer", str(team / "ca" / "ca.pem"), "-inkey", str(team / "ca" / "ca.key")])
    check(rc == 0, "the malformed permissions are signed by the team CA (valid signature, broken XML)")
    rc, out = run_rc([str(Path(args.bin) / "mrnav-world"), "--scenario", str(st.SCENARIO)] + qos +
                     ["--profile", PROFILE, "--domain", str(free_domain()), "--security", str(team)])
    check(rc == 2, f"security: signed but malformed permissions: exit code 2 (got {rc})")
    check(str(identity / "permissions.p7s") in out and "dds.sec.access.builtin.Access-Permissions.permissions" in out
          and "not well-formed XML" in out,
          f"security: the message names the file, the property and the reason ({out.strip()[-300:]})")


def case_secure_run(args):
    work = Path(args.work)
    before = st.shm_files()
    rc = st.launch(args, work, ["--link", "clean", "--transport", "udp", "--secure"])
    outcome = st.common_checks(work, before)
    check(rc == 0, f"launcher exit code 0 (got {rc})")
    check(outcome["secure"], "launch.json: the run was secure")
    st.run_checks(work, outcome)
    summary = json.loads((work / "summary.json").read_text())
    rejected = {t: s["rejected_by_reason"] for t, s in summary["stack"]["recorder"].items() if s["rejected"]}
    check(not rejected, f"no sample of the team was refused ({rejected})")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("case", choices=["unauthenticated", "foreign_trajectory", "tampered_credentials",
                                    "malformed_files", "secure_run"])
    p.add_argument("--bin", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--scenario", default=str(st.SCENARIO))
    p.add_argument("--timeout", type=float, default=300.0)
    args = p.parse_args()
    try:
        globals()[f"case_{args.case}"](args)
    except (Failure, OSError, ValueError, subprocess.SubprocessError) as e:
        print(f"FAIL: {type(e).__name__}: {e}", flush=True)
        return 1
    print("PASS", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
