"""evaluate: Python equals `pushgrasp evaluate --json` (and --samples-out) for the same seed."""
import csv
import math

import numpy as np
import pushgrasp

from conftest import SCENARIOS, cli_json, without_timing


def test_evaluate_equals_cli(scenario_path):
    expected = cli_json("evaluate", scenario_path, "--json", "--samples", "150", "--seed", "7", "--threads", "2")
    result = pushgrasp.evaluate(pushgrasp.load_scenario(scenario_path), samples=150, seed=7, threads=2)
    assert without_timing(result.to_dict()) == without_timing(expected)
    assert result.quality == expected["quality"] and result.outcomes.to_dict() == expected["outcomes"]
    assert result.pose_errors.shape == (150, 3) and result.sample_outcomes.shape == (150,)
    assert int(result.success.sum()) == expected["successes"]


def test_a_simplified_collision_outline_is_reported_as_by_the_cli(tmp_path):
    # A 64-gon of radius 50: at 0.003 diameters (0.3) every second vertex goes.
    path = tmp_path / "polygon.yaml"
    vertices = [[50 * math.cos(2 * math.pi * k / 64), 50 * math.sin(2 * math.pi * k / 64)] for k in range(64)]
    path.write_text("units: mm\npart:\n  vertices: %s\ngrasp:\n  angle_deg: 0\n" % vertices)
    expected = cli_json("evaluate", str(path), "--json", "--samples", "30", "--set", "simulation.collision_tolerance=0.003")
    scenario = pushgrasp.load_scenario(str(path), overrides={"simulation.collision_tolerance": 0.003})
    result = pushgrasp.evaluate(scenario, samples=30)
    assert without_timing(result.to_dict()) == without_timing(expected)
    assert result.collision_outline.to_dict() == expected["collision_outline"]
    assert result.collision_outline.vertices == 32 and result.collision_outline.outline_vertices == 64
    assert "collision_outline" not in pushgrasp.evaluate(pushgrasp.load_scenario(str(path)), samples=30).to_dict()


def test_per_sample_arrays_equal_samples_out(tmp_path):
    path = SCENARIOS[0]
    rows_file = tmp_path / "samples.csv"
    expected = cli_json("evaluate", path, "--json", "--samples", "120", "--seed", "3", "--samples-out", str(rows_file))
    result = pushgrasp.evaluate(pushgrasp.load_scenario(path), samples=120, seed=3, robustness_factor=None)
    with open(rows_file) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 120 == len(result.weights)
    for i, row in enumerate(rows):
        assert [float(row["dx"]), float(row["dy"]), float(row["dtheta_deg"])] == result.pose_errors[i].tolist()
        assert row["outcome"] == result.sample_outcomes[i]
        assert float(row["weight"]) == result.weights[i]
        eps = result.sample_measures["epsilon"][i]
        assert (row["epsilon"] == "" and math.isnan(eps)) or float(row["epsilon"]) == eps
    assert expected["successes"] == int(result.success.sum())


def test_robustness_equals_cli():
    path = SCENARIOS[0]
    expected = cli_json("evaluate", path, "--json", "--samples", "100", "--robustness-factor", "1.5")
    result = pushgrasp.evaluate(pushgrasp.load_scenario(path), samples=100, robustness_factor=1.5, keep_samples=False)
    assert result.robustness.to_dict() == expected["robustness"]
    assert result.pose_errors is None


def test_same_seed_same_result_at_any_thread_count():
    scenario = pushgrasp.load_scenario(SCENARIOS[0])
    one = pushgrasp.evaluate(scenario, samples=200, seed=11, threads=1)
    two = pushgrasp.evaluate(scenario, samples=200, seed=11, threads=2)
    assert without_timing(one.to_dict()) | {"threads": 0} == without_timing(two.to_dict()) | {"threads": 0}
    assert np.array_equal(one.pose_errors, two.pose_errors)
    assert list(one.sample_outcomes) == list(two.sample_outcomes)


def test_pose_errors_follow_the_uncertainty():
    """The sampled pose errors have the configured stds (dy: position_std, dtheta: orientation_std_deg)."""
    scenario = pushgrasp.load_scenario(SCENARIOS[0], overrides={"uncertainty.along_axis_std": 0})
    result = pushgrasp.evaluate(scenario, samples=2000, seed=5)
    u = scenario.uncertainty
    assert abs(result.pose_errors[:, 1].std() / u.position_std - 1) < 0.08
    assert abs(result.pose_errors[:, 2].std() / u.orientation_std_deg - 1) < 0.08
    assert np.all(result.pose_errors[:, 0] == 0)


def test_progress_reports_reach_the_total():
    seen = []
    pushgrasp.evaluate(pushgrasp.load_scenario(SCENARIOS[0]), samples=3000, keep_samples=False,
                       progress=lambda stage, done, total: seen.append((stage, done, total)))
    assert seen and all(stage == "evaluate" and total == 3000 for stage, _, total in seen)
    assert [d for _, d, _ in seen] == sorted(d for _, d, _ in seen)


def test_a_lift_evaluation_built_in_python_equals_the_clis(tmp_path):
    # The mass properties and the grip force as keywords of Part and Gripper: the same evaluation as
    # the scenario file's keys give the CLI.
    path = tmp_path / "lift.yaml"
    path.write_text("units: mm\npart:\n  vertices: [[0, 0], [40, 0], [40, 30], [0, 30]]\n  thickness: 8\n  density: 2700\n"
                    "gripper:\n  friction: 0.4\n  grip_force: 0.35\ngrasp:\n  center: [20, 4]\n  opening: 80\n"
                    "uncertainty:\n  position_std: 4\n  orientation_std_deg: 5\n")
    expected = cli_json("evaluate", str(path), "--json", "--samples", "200", "--seed", "5", "--threads", "2")
    scenario = pushgrasp.Scenario(part=pushgrasp.Part([[0, 0], [40, 0], [40, 30], [0, 30]], thickness=8, density=2700),
                                  gripper=pushgrasp.Gripper(friction=0.4, grip_force=0.35),
                                  grasp=pushgrasp.Grasp(center=(20, 4), opening=80),
                                  uncertainty=pushgrasp.Uncertainty(position_std=4, orientation_std_deg=5))
    result = pushgrasp.evaluate(scenario, samples=200, seed=5, threads=2)
    assert without_timing(result.to_dict()) == without_timing(expected)
    # A squeeze that holds the lifted part in most samples but not all: the lift check decides.
    assert 0 < expected["lift_successes"] < expected["successes"], expected
