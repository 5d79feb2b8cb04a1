"""simulate: Python equals `pushgrasp simulate --json` on every bundled scenario."""
import math

import numpy as np
import pushgrasp

from conftest import SCENARIOS, cli_json, without_timing


def test_at_least_the_six_bundled_scenarios():
    assert len(SCENARIOS) >= 6


def test_simulate_equals_cli(scenario_path):
    for error in [(0, 0, 0), (1.5, -2.0, 7.0)]:
        expected = cli_json("simulate", scenario_path, "--json", "--pose-error", ",".join(map(str, error)))
        result = pushgrasp.simulate(pushgrasp.load_scenario(scenario_path), error)
        assert without_timing(result.to_dict()) == without_timing(expected)
        assert result.outcome == expected["outcome"]
        assert result.phases[0].name == "push"


def test_overrides_equal_cli_sets():
    path = SCENARIOS[0]
    expected = cli_json("simulate", path, "--json", "--set", "gripper.friction=0.1", "--set", "grasp.angle_deg=30",
                        "--pose-error", "0,3,5")
    scenario = pushgrasp.load_scenario(path, overrides={"gripper.friction": 0.1, "grasp.angle_deg": 30})
    assert scenario.gripper.friction == 0.1 and math.isclose(scenario.grasp.angle_deg, 30)
    assert without_timing(pushgrasp.simulate(scenario, (0, 3, 5)).to_dict()) == without_timing(expected)


def test_scenario_built_in_python_equals_its_file():
    """A square built from a NumPy array simulates like the same square from a file."""
    loaded = pushgrasp.load_scenario([p for p in SCENARIOS if p.endswith("square.yaml")][0])
    part = pushgrasp.Part(np.asarray(loaded.part.vertices), name=loaded.part.name)
    built = pushgrasp.Scenario(part=part, grasp=loaded.grasp, gripper=loaded.gripper, uncertainty=loaded.uncertainty,
                               units=loaded.units)
    assert math.isclose(part.area, loaded.part.area) and part.centroid == loaded.part.centroid
    for error in [(0, 0, 0), (0, 4, 20)]:
        assert without_timing(pushgrasp.simulate(built, error).to_dict()) == without_timing(pushgrasp.simulate(loaded, error).to_dict())


def test_squeeze_of_a_square_lands_flat():
    """Frictionless parallel jaws on a square turned by 20 degrees: it ends flat between them (squeeze:
    the diameter function descends to a minimum, at 0 mod 90 degrees for a square), jaw separation = side."""
    part = pushgrasp.Part([[0, 0], [30, 0], [30, 30], [0, 30]])
    scenario = pushgrasp.Scenario(part=part, grasp=pushgrasp.Grasp(center=(15, 15), angle_deg=0, opening=80),
                                  gripper=pushgrasp.Gripper(friction=0.0, jaw_length=80))
    result = pushgrasp.simulate(scenario, (0, 0, 20))
    turn = result.phases[-1].part_pose.theta_deg % 90
    assert min(turn, 90 - turn) < 0.5
    assert abs(result.jaw_separation - 30) < 0.1
