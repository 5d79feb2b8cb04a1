"""Every Python result carries its record as the CLI's JSON does: the same effective scenario, seed and
engine; tool pushgrasp-python, no command line, which `pushgrasp replay` refuses by name."""
import json
import subprocess

import pushgrasp

from conftest import CLI, SCENARIOS, cli_json

OVERRIDES = {"gripper.friction": 0.45, "uncertainty.com_offset": "{std: 0.5}", "simulation.engine": "events",
             "planner.policy": "uniform", "refine.samples": 40, "candidates.offsets": 3}


def sets():
    return [word for key, value in OVERRIDES.items() for word in ("--set", "%s=%s" % (key, value))]


def test_every_result_records_the_scenario_seed_and_engine_as_the_cli():
    scenario = pushgrasp.load_scenario(SCENARIOS[0], overrides=OVERRIDES)
    cli = cli_json("evaluate", SCENARIOS[0], "--json", "--samples", "20", "--seed", "5", *sets())["record"]
    calls = {
        "evaluate": pushgrasp.evaluate(scenario, samples=20, seed=5),
        "simulate": pushgrasp.simulate(scenario, pose_error=(0, 1, 2)),
        "candidates": pushgrasp.candidates(scenario),
        "rank": pushgrasp.rank(scenario, budget=100, seed=5),
        "sweep": pushgrasp.sweep(scenario, positions=[1], orientations_deg=[5], samples=8, seed=5),
    }
    for command, result in calls.items():
        record = result.to_dict()["record"]
        assert record["tool"] == "pushgrasp-python" and record["command"] == command and record["argv"] == []
        assert record["version"] == cli["version"] and record["engine"] == "events"
        assert record["effective"] == cli["effective"], command
    assert calls["evaluate"].record.seed == 5 == cli["seed"]


def test_replay_refuses_a_python_record(tmp_path):
    result = pushgrasp.evaluate(pushgrasp.load_scenario(SCENARIOS[0]), samples=8)
    path = tmp_path / "python.json"
    path.write_text(json.dumps(result.to_dict()))
    done = subprocess.run([CLI, "replay", str(path)], capture_output=True, text=True, check=False)
    assert done.returncode == 2 and "record.tool pushgrasp-python" in done.stderr, done.stderr
