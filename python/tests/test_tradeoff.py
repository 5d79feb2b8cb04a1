"""tradeoff: Python equals the CLI's tradeoff.json for the same seed (grid with a target; sensors file)."""
import json
import os
import subprocess

import pushgrasp
import pytest

from conftest import CLI, SCENARIOS, SOURCE


def cli_tradeoff(tmp_path, *args):
    done = subprocess.run([CLI, "tradeoff", *args, "--out", str(tmp_path)], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    return json.loads((tmp_path / "tradeoff.json").read_text())


def without_seconds(data):
    """tradeoff.json without its wall times (top level and per target)."""
    data = {k: v for k, v in data.items() if k != "seconds"}
    data["targets"] = [{k: v for k, v in t.items() if k != "seconds"} for t in data["targets"]]
    return data


def test_grid_and_target_equal_cli(tmp_path):
    path = [p for p in SCENARIOS if p.endswith("rectangle.yaml")][0]
    expected = cli_tradeoff(tmp_path, path, "--positions", "1,4", "--orientations-deg", "5,20", "--budget", "40",
                            "--validation-samples", "100", "--target", "0.8", "--seed", "3", "--threads", "2")
    result = pushgrasp.tradeoff(pushgrasp.load_scenario(path), positions=[1, 4], orientations_deg="5:20:2", budget=40,
                                validation_samples=100, targets=[0.8], seed=3, threads=2)
    assert without_seconds(result.to_dict()) == without_seconds(expected)
    assert [l.name for l in result.levels] == ["p1_o5", "p1_o20", "p4_o5", "p4_o20"]
    assert result.targets[0].axis == "ray" and result.targets[0].plans >= 2


def test_sensors_and_fixed_grasp_equal_cli(tmp_path):
    path = [p for p in SCENARIOS if p.endswith("triangle.yaml")][0]
    sensors = os.path.join(SOURCE, "configs", "experiments", "cameras.yaml")
    expected = cli_tradeoff(tmp_path, path, "--sensors", sensors, "--grasp", "config", "--budget", "40",
                            "--validation-samples", "100", "--threads", "1")
    seen = []
    result = pushgrasp.tradeoff(pushgrasp.load_scenario(path), sensors=sensors, grasp="config", budget=40,
                                validation_samples=100, threads=1, progress=lambda *report: seen.append(report))
    assert without_seconds(result.to_dict()) == without_seconds(expected)
    assert result.fixed["from"] == "--grasp" and result.fixed.id == "config"
    # The time per pick ranks the sensors (docs/tradeoff.md): the fastest first.
    times = {l.name: l.time_per_pick_s for l in result.levels}
    assert sorted(times, key=times.get) == result.sensors_by_time_per_pick
    assert seen and seen[-1] == ("tradeoff", 2, 2)


def test_bad_tradeoff_input():
    scenario = pushgrasp.load_scenario(SCENARIOS[0])
    with pytest.raises(ValueError, match="target_axis diagonal"):
        pushgrasp.tradeoff(scenario, positions=[1], orientations_deg=[5], target_axis="diagonal")
    with pytest.raises(ValueError, match="targets"):
        pushgrasp.tradeoff(scenario, positions=[1], orientations_deg=[5], targets=[1.5])
    with pytest.raises(ValueError, match="not both"):
        pushgrasp.tradeoff(scenario, positions=[1], sensors="cameras.yaml")
    with pytest.raises(ValueError, match="grasp nope: no candidate"):
        pushgrasp.tradeoff(scenario, positions=[1], orientations_deg=[5], grasp="nope")
    with pytest.raises(ValueError, match="budget 0: planner.budget"):
        pushgrasp.tradeoff(scenario, positions=[1], orientations_deg=[5], budget=0)
    with pytest.raises(ValueError, match="validation_samples"):
        pushgrasp.tradeoff(scenario, positions=[1], orientations_deg=[5], validation_samples=10)
    with pytest.raises(ValueError, match="target_axis orientation: .*0 along it"):
        pushgrasp.tradeoff(pushgrasp.load_scenario(SCENARIOS[0], overrides={"uncertainty.orientation_std_deg": 0}),
                           positions=[1], orientations_deg=[5], targets=[0.9], target_axis="orientation")
