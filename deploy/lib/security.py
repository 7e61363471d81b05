#!/usr/bin/env python3
"""DDS Security documents of an MRNAV team (docs/security.md): the identities, the governance
document and the per-identity permissions, derived from the stack's topic table. Signing and
keys are deploy/security/make-team.sh's job (openssl); this module only writes XML.

  security.py identities --robots N [--modules M,M]    one identity name per line
  security.py governance [--domains LO-HI]             governance XML on stdout
  security.py permissions IDENTITY SUBJECT NOT_BEFORE NOT_AFTER [--domains LO-HI]
                                                       permissions XML of one identity on stdout
  security.py documents --out DIR --robots N [--modules M,M] --org O NOT_BEFORE NOT_AFTER [--domains LO-HI]
                                                       DIR/governance.xml and DIR/<identity>/permissions.xml
                                                       of every identity (subject CN=<identity>,O=<O>);
                                                       prints the identities

Identity names: `world`, `recorder`, and `robot_<id>.<module>` for each process of a robot
(the launcher's pid-file names). A robot's processes publish in the DDS partition
`robot_<id>`; everything else publishes in the default partition; every reader subscribes to
the default partition and `robot_*`.
"""

import argparse
import shutil
import subprocess
import sys
from pathlib import Path
from xml.sax.saxutils import escape

# Topic names (common/dds/topics.hpp).
CLOCK = "mrnav/clock"
ODOMETRY = "mrnav/odometry"
MOTOR_SPEEDS = "mrnav/motor_speeds"
TEAMMATES = "mrnav/teammate_shapes_and_states"
DYNAMIC_OBSTACLES = "mrnav/dynamic_obstacle_shapes_and_states"
REAL_MAP = "mrnav/real_static_obstacles"
PRIOR_MAP = "mrnav/prior_static_obstacles"
PREDICTIONS = "mrnav/dynamic_obstacle_predictions"
HYPERPLANES = "mrnav/separating_hyperplanes"
SIGNALS = "mrnav/identified_planning_signals"
DESIRED = "mrnav/desired_trajectory"
REFERENCE = "mrnav/reference_trajectory"
ACTIVE = "mrnav/active_reference_trajectory"
COLLISIONS = "mrnav/collision_events"
GOALS = "mrnav/goal_events"
LIFECYCLE = "mrnav/lifecycle_events"

# Topics whose samples travel between robots (architecture.md, "Processes and topics"): their
# data and submessages are encrypted (AES-GCM). The other topics stay on one robot or between a
# robot and the simulator: their submessages are signed (AES-GMAC), their payload is clear.
CROSS_ROBOT = [TEAMMATES, DYNAMIC_OBSTACLES, REAL_MAP, PRIOR_MAP, SIGNALS, DESIRED]

# Per role: topics it may publish and topics it may subscribe to (the topic table of
# architecture.md). Robot modules publish only in their own robot's partition.
ROLES = {
    "world": {
        "publish": [CLOCK, ODOMETRY, TEAMMATES, DYNAMIC_OBSTACLES, COLLISIONS, GOALS, LIFECYCLE],
        "subscribe": [REFERENCE, ACTIVE, MOTOR_SPEEDS, LIFECYCLE],
    },
    "recorder": {
        "publish": [LIFECYCLE],
        "subscribe": ["mrnav/*"],
    },
    "medium_horizon_planner": {
        "publish": [REFERENCE, SIGNALS, LIFECYCLE],
        "subscribe": [CLOCK, ODOMETRY, TEAMMATES, DYNAMIC_OBSTACLES, REAL_MAP, PREDICTIONS, HYPERPLANES,
                      SIGNALS, DESIRED],
    },
    "commander": {
        "publish": [ACTIVE, LIFECYCLE],
        "subscribe": [CLOCK, ODOMETRY, REFERENCE],
    },
    "safe_controller": {
        "publish": [MOTOR_SPEEDS, LIFECYCLE],
        "subscribe": [CLOCK, ODOMETRY, REFERENCE, ACTIVE, TEAMMATES, DYNAMIC_OBSTACLES],
    },
}
ROBOT_MODULES = ["medium_horizon_planner", "commander", "safe_controller"]
ROBOT_PARTITIONS = "robot_*"


class SecurityError(Exception):
    pass


def robot_partition(robot):
    return f"robot_{robot}"


def identities(robots, modules):
    names = ["world", "recorder"]
    for module in modules:
        if module not in ROBOT_MODULES:
            raise SecurityError(f"unknown robot module '{module}' (known: {', '.join(ROBOT_MODULES)})")
    for r in range(robots):
        names += [f"{robot_partition(r)}.{m}" for m in modules]
    return names


def parse_identity(name):
    """(role, partition or None) of an identity name."""
    if name in ("world", "recorder"):
        return name, None
    robot, _, module = name.partition(".")
    if not robot.startswith("robot_") or not robot[len("robot_"):].isdigit() or module not in ROBOT_MODULES:
        raise SecurityError(f"identity '{name}' is neither world, recorder nor robot_<id>.<module> "
                            f"with a module of {ROBOT_MODULES}")
    return module, robot


def parse_domains(text):
    lo, _, hi = text.partition("-")
    try:
        lo, hi = int(lo), int(hi or lo)
    except ValueError:
        raise SecurityError(f"--domains '{text}': expected LO-HI") from None
    if not 0 <= lo <= hi <= 232:
        raise SecurityError(f"--domains '{text}': need 0 <= LO <= HI <= 232")
    return lo, hi


def _domains(domains, indent):
    pad = " " * indent
    return (f"{pad}<domains>\n{pad}  <id_range><min>{domains[0]}</min><max>{domains[1]}</max></id_range>\n"
            f"{pad}</domains>\n")


def governance_xml(domains=(0, 232)):
    rules = []
    for expression, kind in [(t, "ENCRYPT") for t in CROSS_ROBOT] + [("*", "SIGN")]:
        rules.append(
            "        <topic_rule>\n"
            f"          <topic_expression>{escape(expression)}</topic_expression>\n"
            "          <enable_discovery_protection>true</enable_discovery_protection>\n"
            "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
            "          <enable_read_access_control>true</enable_read_access_control>\n"
            "          <enable_write_access_control>true</enable_write_access_control>\n"
            f"          <metadata_protection_kind>{kind}</metadata_protection_kind>\n"
            f"          <data_protection_kind>{'ENCRYPT' if kind == 'ENCRYPT' else 'NONE'}</data_protection_kind>\n"
            "        </topic_rule>\n")
    return ("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<!-- MRNAV team governance (deploy/lib/security.py, docs/security.md): authentication and\n"
            "     access control for every participant, encrypted discovery and liveliness, AES-GCM for\n"
            "     the topics that cross robots, AES-GMAC signatures on every other topic. -->\n"
            "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n"
            "  <domain_access_rules>\n"
            "    <domain_rule>\n"
            + _domains(domains, 6) +
            "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
            "      <enable_join_access_control>true</enable_join_access_control>\n"
            "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
            "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
            "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
            "      <topic_access_rules>\n"
            + "".join(rules) +
            "      </topic_access_rules>\n"
            "    </domain_rule>\n"
            "  </domain_access_rules>\n"
            "</dds>\n")


def _criteria(kind, topics, partitions):
    topic_lines = "".join(f"            <topic>{escape(t)}</topic>\n" for t in topics)
    partition_lines = "".join(f"            <partition>{escape(p)}</partition>\n" for p in partitions)
    return (f"        <{kind}>\n          <topics>\n{topic_lines}          </topics>\n"
            f"          <partitions>\n{partition_lines}          </partitions>\n        </{kind}>\n")


def permissions_xml(identity, subject, not_before, not_after, domains=(0, 232)):
    role, partition = parse_identity(identity)
    rules = ROLES[role]
    publish_partitions = [partition] if partition else [""]
    return ("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            f"<!-- Permissions of '{escape(identity)}' (deploy/lib/security.py, docs/security.md). -->\n"
            "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n"
            "  <permissions>\n"
            f"    <grant name=\"{escape(identity)}\">\n"
            f"      <subject_name>{escape(subject)}</subject_name>\n"
            f"      <validity>\n        <not_before>{not_before}</not_before>\n"
            f"        <not_after>{not_after}</not_after>\n      </validity>\n"
            "      <allow_rule>\n"
            + _domains(domains, 8)
            + _criteria("publish", rules["publish"], publish_partitions)
            + _criteria("subscribe", rules["subscribe"], ["", ROBOT_PARTITIONS])
            + "      </allow_rule>\n"
            "      <default>DENY</default>\n"
            "    </grant>\n"
            "  </permissions>\n"
            "</dds>\n")


def write_documents(out, robots, modules, org, not_before, not_after, domains):
    if robots < 0:
        raise SecurityError("--robots must be >= 0")
    names = identities(robots, modules)
    out.mkdir(parents=True, exist_ok=True)
    (out / "governance.xml").write_text(governance_xml(domains))
    for name in names:
        (out / name).mkdir(exist_ok=True)
        (out / name / "permissions.xml").write_text(
            permissions_xml(name, f"CN={name},O={org}", not_before, not_after, domains))
    print("\n".join(names))


def prepare_team(security_dir, out, robots):
    """The team directory a launcher run uses (deploy/launch.sh --secure): `security_dir` when
    given (an existing make-team.sh output), otherwise a fresh team for `robots` robots in
    OUT/security. Raises SecurityError for a bad directory or a failed make-team.sh."""
    if security_dir:
        team = Path(security_dir).resolve()
        if not (team / "world").is_dir():
            raise SecurityError(f"--security-dir {security_dir}: not a team directory of "
                                "deploy/security/make-team.sh (no world/ identity)")
        return team
    team = out / "security"
    if team.exists():
        shutil.rmtree(team)
    make_team = Path(__file__).resolve().parents[1] / "security" / "make-team.sh"
    proc = subprocess.run([str(make_team), "--out", str(team), "--robots", str(robots), "--days", "2"],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, check=False)
    if proc.returncode != 0:
        raise SecurityError(f"make-team.sh failed ({proc.returncode}): {proc.stdout.strip()}")
    return team


def main(argv):
    p = argparse.ArgumentParser(prog="security.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    ids = sub.add_parser("identities")
    ids.add_argument("--robots", type=int, required=True)
    ids.add_argument("--modules", default="medium_horizon_planner")
    gov = sub.add_parser("governance")
    gov.add_argument("--domains", default="0-232")
    perm = sub.add_parser("permissions")
    for name in ("identity", "subject", "not_before", "not_after"):
        perm.add_argument(name)
    perm.add_argument("--domains", default="0-232")
    docs = sub.add_parser("documents")
    docs.add_argument("--out", required=True)
    docs.add_argument("--robots", type=int, required=True)
    docs.add_argument("--modules", default="medium_horizon_planner")
    docs.add_argument("--org", required=True)
    docs.add_argument("not_before")
    docs.add_argument("not_after")
    docs.add_argument("--domains", default="0-232")
    a = p.parse_args(argv)
    try:
        if a.command == "identities":
            if a.robots < 0:
                raise SecurityError("--robots must be >= 0")
            print("\n".join(identities(a.robots, [m for m in a.modules.split(",") if m])))
        elif a.command == "documents":
            write_documents(Path(a.out), a.robots, [m for m in a.modules.split(",") if m], a.org,
                            a.not_before, a.not_after, parse_domains(a.domains))
        elif a.command == "governance":
            sys.stdout.write(governance_xml(parse_domains(a.domains)))
        else:
            sys.stdout.write(permissions_xml(a.identity, a.subject, a.not_before, a.not_after,
                                             parse_domains(a.domains)))
    except SecurityError as e:
        print(f"security.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
