#!/usr/bin/env python3
"""Unit test of deploy/lib/faults.py (no processes): --fault spec parsing, restart decisions and
the recovery analysis of summary.json's `faults` section (docs/faults.md)."""

import json
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "deploy" / "lib"))
import faults  # noqa: E402

MODULES = ["medium_horizon_planner", "safe_controller"]


class ParseTest(unittest.TestCase):
    def test_kinds(self):
        k = faults.parse("kill:planner:2@8s", 8, MODULES)
        self.assertEqual((k.kind, k.module, k.robot, k.at_s, k.for_s), ("kill", "medium_horizon_planner", 2, 8.0, 0.0))
        s = faults.parse("stop:controller:0@5.5+2", 8, MODULES)
        self.assertEqual((s.kind, s.module, s.at_s, s.for_s), ("stop", "safe_controller", 5.5, 2.0))
        p = faults.parse("partition:robot:7@1s+3s", 8, MODULES)
        self.assertEqual((p.kind, p.module, p.robot, p.for_s), ("partition", None, 7, 3.0))
        self.assertEqual(k.unit, "robot_2.medium_horizon_planner")
        w = faults.parse("kill:world@3s", 8, MODULES)
        self.assertEqual((w.kind, w.module, w.robot, w.unit), ("kill", "world", None, "world"))
        r = faults.parse("stop:recorder@3s+1s", 8, MODULES)
        self.assertEqual((r.kind, r.unit, r.for_s), ("stop", "recorder", 1.0))

    def test_rejections_name_the_spec(self):
        for spec, reason in [("kill:planner:8@1s", "8 robots"), ("boom:planner:1@1s", "expected"),
                             ("kill:planner:1@1s+2s", "no duration"), ("stop:planner:1@1s", "duration"),
                             ("partition:planner:1@1s+1s", "targets a robot"),
                             ("kill:world:1@1s", "no robot's process"), ("partition:world@1s+1s", "targets a robot"),
                             ("kill:planner@1s", "needs a robot id"), ("kill:robot:1@1s", "expected one of")]:
            with self.assertRaises(faults.FaultError) as e:
                faults.parse(spec, 8, MODULES)
            self.assertIn(spec, str(e.exception))
            self.assertIn(reason, str(e.exception))
        with self.assertRaises(faults.FaultError):
            faults.parse("kill:controller:1@1s", 8, ["medium_horizon_planner"])


class PolicyTest(unittest.TestCase):
    def test_policies(self):
        never = faults.RestartPolicy({"policy": "never", "max_restarts": 3, "backoff_s": 0.5})
        on_failure = faults.RestartPolicy({"policy": "on_failure", "max_restarts": 2, "backoff_s": 0.5})
        always = faults.RestartPolicy({"policy": "always", "max_restarts": 1, "backoff_s": 0.0})
        self.assertFalse(never.restarts(137, 0))
        self.assertTrue(on_failure.restarts(137, 1))
        self.assertFalse(on_failure.restarts(0, 0))
        self.assertFalse(on_failure.restarts(1, 2))
        self.assertTrue(always.restarts(0, 0))
        self.assertFalse(always.restarts(0, 1))
        self.assertEqual([on_failure.delay_before(n) for n in (1, 2, 3)], [0.5, 1.0, 2.0])


class AnalyseTest(unittest.TestCase):
    def test_outage_and_recovery_from_the_recording(self):
        f = faults.parse("kill:planner:2@3s", 8, MODULES)
        f.injected_sim_s, f.ended_sim_s = 3.0, 3.4
        lines = [{"topic": "mrnav/reference_trajectory", "recv_sim_s": t, "sample": {"header": {"robot": r}}}
                 for t, r in [(2.9, 2), (3.5, 1), (3.9, 2), (4.0, 2)]]
        with tempfile.NamedTemporaryFile("w", suffix=".jsonl", delete=False) as fh:
            fh.write("\n".join(json.dumps(l) for l in lines) + "\n")
        restarts = [{"process": "medium_horizon_planner", "robot": 2}]
        out = faults.analyse([f], restarts, [], Path(fh.name))
        self.assertEqual((out["injected"], out["recovered"], out["restarts"]), (1, 1, 1))
        self.assertEqual(out["restarts_by_process"], {"medium_horizon_planner": 1})
        event = out["events"][0]
        self.assertAlmostEqual(event["recovery_s"], 0.5)
        self.assertAlmostEqual(event["outage_s"], 0.9)
        never = faults.parse("kill:planner:3@3s", 8, MODULES)
        never.injected_sim_s, never.ended_sim_s = 3.0, 3.1
        self.assertEqual(faults.analyse([never], [], [], Path(fh.name))["recovered"], 0)
        Path(fh.name).unlink()

    def test_world_and_recorder_outputs(self):
        """The world recovers with its next odometry of any robot, the recorder with its next
        recorded clock tick; a restart marker (no sample) and a cut line are no output."""
        world = faults.parse("kill:world@3s", 8, MODULES)
        world.injected_sim_s, world.ended_sim_s = 3.0, 3.05
        recorder = faults.parse("kill:recorder@5s", 8, MODULES)
        recorder.injected_sim_s, recorder.ended_sim_s = 5.0, 5.0
        lines = [json.dumps({"topic": "mrnav/odometry", "recv_sim_s": 3.0, "sample": {"header": {"robot": 1}}}),
                 json.dumps({"topic": "mrnav/odometry", "recv_sim_s": 3.2, "sample": {"header": {"robot": 3}}}),
                 '{"topic": "mrnav/clock", "recv_si',
                 json.dumps({"topic": "mrnav/recorder", "recv_sim_s": 5.0, "restart": {"cut_line": True}}),
                 json.dumps({"topic": "mrnav/clock", "recv_sim_s": 5.3, "sample": {"header": {"robot": 4294967295}}})]
        with tempfile.NamedTemporaryFile("w", suffix=".jsonl", delete=False) as fh:
            fh.write("\n".join(lines) + "\n")
        restarts = [{"process": "world", "robot": None}, {"process": "recorder", "robot": None}]
        out = faults.analyse([world, recorder], restarts, [], Path(fh.name))
        self.assertEqual(out["restarts_by_process"], {"world": 1, "recorder": 1})
        self.assertEqual(out["recovered"], 2)
        self.assertAlmostEqual(out["events"][0]["recovery_s"], 0.15)
        self.assertAlmostEqual(out["events"][1]["recovery_s"], 0.3)
        Path(fh.name).unlink()


if __name__ == "__main__":
    unittest.main()
