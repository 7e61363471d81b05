#!/usr/bin/env python3
"""System test of DREAM in the stack (Ch. 6; docs/dream.md, "In the stack"): the robots of
deploy/scenarios/stack/dream_8.yaml (or --scenario, e.g. dream_4.yaml) each run DREAM in their
medium_horizon_planner and a behavior_predictor, among the world's 25 interactive dynamic
obstacles, with the planning-success signals over the lossy radio (--link lossy: mean delay 1 s,
drop probability 0.25). Asserts that every robot reaches its goal, that no two teammates collide
(summary.json: teammate_collision_rate, per_run teammate_colliding_robots), that summary.json
counts dynamic-obstacle collisions, and that the planners really planned with fresh predictions
of every obstacle (their final statistics).

  dream_stack_test.py --bin DIR --work DIR [--scenario FILE] [--domain N]

Exit 0 pass, 1 fail.
"""

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import stack_test  # noqa: E402  (the shared launch and run checks)
from stack_test import Failure, check  # noqa: E402

SCENARIO = stack_test.REPO / "deploy" / "scenarios" / "stack" / "dream_8.yaml"
PREDICTOR = "behavior_predictor"


def final_details(lines, process):
    return [json.loads(l["sample"]["detail"]) for l in lines
            if l["topic"] == "mrnav/lifecycle_events" and l["sample"]["state"] == "stopped"
            and l["sample"]["process"] == process]


def case_dream(args):
    work = Path(args.work)
    extra = ["--link", "lossy", "--transport", "udp"]
    if args.domain is not None:
        extra += ["--domain", str(args.domain)]
    outcome = stack_test.launched(args, extra)
    check(outcome["status"] == "ok" and outcome["end_reason"] == "world_finished",
          f"launch.json: status ok, world finished the run ({outcome['status']}, {outcome['end_reason']})")
    summary = json.loads((work / "summary.json").read_text())
    robots = summary["robots"]
    check(summary["planner"] == "dream" and summary["planner_uses_dsht"],
          f"the robots ran DREAM with DSHTs ({summary['planner']})")
    check(summary["stack"]["world"]["end_reason"] == "all_at_goal",
          f"world ended the run with every robot at its goal ({summary['stack']['world']['end_reason']})")
    check(summary["reached_robots"] == robots and summary["deadlocked_robots"] == 0,
          f"every robot reached its goal ({summary['reached_robots']} of {robots})")
    for key in ("dynamic_collision_rate", "teammate_collision_rate"):
        check(key in summary, f"summary.json has '{key}'")
    run = summary["per_run"][0]
    check("dynamic_colliding_robots" in run, "summary.json per_run counts dynamic-obstacle collisions")
    check(summary["teammate_collision_rate"] == 0.0 and run["teammate_colliding_robots"] == 0,
          f"no teammate collision ({run['teammate_colliding_robots']} robots)")
    lines = stack_test.read_recording(work / "recording.jsonl")
    planners = final_details(lines, stack_test.PLANNER)
    predictors = final_details(lines, PREDICTOR)
    check(len(planners) == robots and len(predictors) == robots,
          f"every planner and predictor published its final statistics ({len(planners)}, {len(predictors)})")
    check(all(p["publications"] > 0 and p["obstacle_predictions"] > 0 for p in predictors),
          "every behavior_predictor published predictions")
    iterations = sum(p["planning_iterations"] for p in planners)
    stale = sum(p["stale_predictions"] + p["missing_predictions"] for p in planners)
    check(iterations > 0 and stale <= 0.1 * iterations,
          f"planners planned with fresh predictions ({stale} of {iterations} iterations without)")
    check(all(p["rejected_predictions"] == 0 for p in planners), "no prediction refused by the planners")
    print(f"info: {robots} robots, dynamic collision rate {summary['dynamic_collision_rate']} "
          f"({run['dynamic_colliding_robots']} robots), colliding robots {summary['colliding_robots']}, "
          f"avg planning {summary['avg_planning_ms']} ms, iterations without fresh predictions {stale} "
          f"of {iterations}, max prediction age {max(p['max_prediction_age_s'] for p in planners):.3f} s",
          flush=True)


if __name__ == "__main__":
    sys.exit(stack_test.single_case_main(case_dream, SCENARIO, 540.0))
