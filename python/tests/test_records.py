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


def test_every_result_records_the_scenario_as_it_ran_as_the_cli(tmp_path):
    # The same scenario and arguments: the same effective scenario (the arguments that set a key folded
    # in, docs/records.md), seed and engine as the CLI's record.
    path = SCENARIOS[0]
    scenario = pushgrasp.load_scenario(path, overrides=OVERRIDES)
    sweep_dir = tmp_path / "sweep"
    cli_json("sweep", path, "--samples", "8", "--seed", "5", "--positions", "1", "--orientations-deg", "5",
             "--out", str(sweep_dir), "--json", *sets())
    with open(sweep_dir / "sweep.json") as f:
        cli_sweep = json.load(f)["record"]
    calls = {
        "evaluate": (pushgrasp.evaluate(scenario, samples=20, seed=5),
                     cli_json("evaluate", path, "--json", "--samples", "20", "--seed", "5", *sets())["record"]),
        "simulate": (pushgrasp.simulate(scenario, pose_error=(0, 1, 2)),
                     cli_json("simulate", path, "--json", "--pose-error", "0,1,2", *sets())["record"]),
        "candidates": (pushgrasp.candidates(scenario, offsets=2),
                       cli_json("candidates", path, "--json", "--offsets", "2", *sets())["record"]),
        "rank": (pushgrasp.rank(scenario, budget=100, seed=5),
                 cli_json("rank", path, "--json", "--budget", "100", "--seed", "5", *sets())["record"]),
        "sweep": (pushgrasp.sweep(scenario, positions=[1], orientations_deg=[5], samples=8, seed=5), cli_sweep),
    }
    for command, (result, cli) in calls.items():
        record = result.to_dict()["record"]
        assert record["tool"] == "pushgrasp-python" and record["command"] == command and record["argv"] == []
        assert record["version"] == cli["version"] and record["engine"] == "events" == cli["engine"]
        assert record["effective"] == cli["effective"], command
        assert record["seed"] == cli["seed"], command
    assert calls["evaluate"][0].record.seed == 5
    assert calls["evaluate"][0].to_dict()["record"]["effective"]["evaluation"]["samples"] == 20
    assert calls["rank"][0].to_dict()["record"]["effective"]["planner"]["budget"] == 100
    assert calls["candidates"][0].to_dict()["record"]["effective"]["candidates"]["offsets"] == 2


def test_replay_refuses_a_python_record(tmp_path):
    result = pushgrasp.evaluate(pushgrasp.load_scenario(SCENARIOS[0]), samples=8)
    path = tmp_path / "python.json"
    path.write_text(json.dumps(result.to_dict()))
    done = subprocess.run([CLI, "replay", str(path)], capture_output=True, text=True, check=False)
    assert done.returncode == 2 and "record.tool pushgrasp-python" in done.stderr, done.stderr
