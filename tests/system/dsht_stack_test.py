#!/usr/bin/env python3
"""System test of the DSHT issue (Ch. 5) in the stack: 4 robots, AsyncBVC, every planner in its
own process, the planning-success signals over UDP with 50 % drops (deploy/qos/link_drop50.xml).
Asserts no collision and every robot at its goal, on launch.json, processes.json, summary.json
and the recording, with the checks of stack_test.py. Half of the radio's datagrams are dropped;
the signal QoS class is BEST_EFFORT (deploy/qos/qos_classes.xml, docs/dsht.md "Signals in the
stack"), so about half of the signals are lost for good and the rest arrive late and re-ordered:
liveness must not rest on DDS repairs.

  dsht_stack_test.py --bin DIR --work DIR [--scenario FILE] [--domain N]

Exit 0 pass, 1 fail.
"""

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import stack_test  # noqa: E402  (the shared launch and run checks)
from stack_test import Failure, check  # noqa: E402

SCENARIO = stack_test.REPO / "deploy" / "scenarios" / "stack" / "async_bvc_4.yaml"
LINK = "mrnav_link_drop50"
ROBOTS = 4


def case_async_bvc_drop50(args):
    work = Path(args.work)
    extra = ["--link", LINK, "--transport", "udp"]
    if args.domain is not None:
        extra += ["--domain", str(args.domain)]
    outcome = stack_test.launched(args, extra)
    summary = stack_test.run_checks(work, outcome, robots=ROBOTS, expect_loss=True)
    check(summary["planner"] == "async_bvc" and summary["planner_uses_dsht"],
          f"the robots ran AsyncBVC with DSHTs ({summary['planner']})")
    check(summary["colliding_robots"] == 0 and summary["collision_rate"] == 0.0,
          f"no collision ({summary['colliding_robots']} colliding robots)")
    check(summary["success_rate"] == 1.0, f"every robot reached its goal (success {summary['success_rate']})")
    # The link really lost about half of the signal traffic, and signals still arrived.
    lines = stack_test.read_recording(work / "recording.jsonl")
    details = [json.loads(l["sample"]["detail"]) for l in lines
               if l["topic"] == "mrnav/lifecycle_events" and l["sample"]["state"] == "stopped"
               and l["sample"]["process"] == stack_test.PLANNER]
    dropped = sum(d["radio"]["dropped"] for d in details)
    offered = sum(d["radio"]["datagrams"] for d in details)
    check(offered > 0 and 0.35 < dropped / offered < 0.65,
          f"the radio dropped about half of its datagrams ({dropped} of {offered})")
    received = sum(d["signals_received"] for d in details)
    # New signals and the repeats of the newest one (docs/dsht.md "Repeated signals").
    sent = sum(d["signals_sent"] + d["signals_repeated"] for d in details)
    check(sent > 0 and received > 0, f"planning-success signals were sent ({sent}) and received ({received})")
    # Best effort: the drops act on the signals (no DDS repair), so well under the 3 deliveries
    # per signal of a lossless link arrive (about 1.5 expected).
    check(received < 0.8 * (ROBOTS - 1) * sent,
          f"the link's drops act on the signals ({received} deliveries of {(ROBOTS - 1) * sent})")
    print(f"info: signals sent {sent}, received {received} (by {ROBOTS - 1} teammates each), "
          f"DSHT holds {sum(d['dsht_holds'] for d in details)}", flush=True)


if __name__ == "__main__":
    sys.exit(stack_test.single_case_main(case_async_bvc_drop50, SCENARIO, 240.0))
