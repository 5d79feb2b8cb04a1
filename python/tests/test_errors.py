"""Bad input raises ValueError naming the field; nothing crashes the interpreter."""
import math

import numpy as np
import pushgrasp
import pytest

from conftest import SCENARIOS

SQUARE = [[0, 0], [30, 0], [30, 30], [0, 30]]


def raises(field, call, *args, **kwargs):
    with pytest.raises(ValueError) as error:
        call(*args, **kwargs)
    assert field in str(error.value), str(error.value)
    return str(error.value)


def test_wrong_array_shape():
    raises("part.vertices", pushgrasp.Part, np.zeros((4, 3)))
    raises("part.vertices", pushgrasp.Part, [1, 2, 3])
    raises("part.vertices", pushgrasp.Part, "not a polygon")
    raises("part.holes[0]", pushgrasp.Part, SQUARE, holes=[np.zeros((3, 5))])


def test_nan_vertex():
    message = raises("part.vertices", pushgrasp.Part, [[0, 0], [30, math.nan], [30, 30], [0, 30]])
    assert "finite" in message or "nan" in message.lower()


def test_polygon_errors_name_the_problem():
    raises("part.vertices", pushgrasp.Part, [[0, 0], [1, 1]])
    raises("part.vertices", pushgrasp.Part, [[0, 0], [30, 30], [30, 0], [0, 30]])  # self-crossing


def test_unknown_override_key():
    message = raises("gripper.frction", pushgrasp.load_scenario, SCENARIOS[0], overrides={"gripper.frction": 0.3})
    assert message.startswith("overrides: ") and "friction" in message


def test_bad_override_value_names_file_and_key():
    raises("gripper.friction", pushgrasp.load_scenario, SCENARIOS[0], overrides={"gripper.friction": -1})
    raises("overrides", pushgrasp.load_scenario, SCENARIOS[0], overrides=["gripper.friction=1"])


def test_missing_file():
    raises("nowhere.yaml", pushgrasp.load_scenario, "/nowhere.yaml")


def test_bad_scenario_fields():
    part = pushgrasp.Part(SQUARE)
    grasp = pushgrasp.Grasp(center=(15, 15), opening=80)
    raises("gripper.friction", pushgrasp.Scenario, part=part, grasp=grasp, gripper=pushgrasp.Gripper(friction=math.nan))
    raises("grasp.opening", pushgrasp.Scenario, part=part, grasp=pushgrasp.Grasp(center=(15, 15), opening=500))
    raises("gripper.jaw_length", pushgrasp.Scenario, part=part, grasp=grasp, gripper=pushgrasp.Gripper(jaw_length=1e9))
    raises("uncertainty.position_std", pushgrasp.Scenario, part=part, grasp=grasp,
           uncertainty=pushgrasp.Uncertainty(position_std=-1))
    # Changed after construction: checked again by every call.
    scenario = pushgrasp.Scenario(part=part, grasp=grasp)
    scenario.gripper = pushgrasp.Gripper(jaw_thickness=0)
    raises("gripper.jaw_thickness", pushgrasp.simulate, scenario)


def test_bad_call_arguments():
    scenario = pushgrasp.load_scenario(SCENARIOS[0])
    raises("samples", pushgrasp.evaluate, scenario, samples=0)
    raises("estimator", pushgrasp.evaluate, scenario, samples=10, estimator="median")
    raises("sampler", pushgrasp.evaluate, scenario, samples=10, sampler="halton")
    raises("accuracy", pushgrasp.evaluate, scenario, samples=10, accuracy="best")
    raises("threads", pushgrasp.evaluate, scenario, samples=10, threads=-1)
    raises("robustness_factor", pushgrasp.evaluate, scenario, samples=10, robustness_factor=0.5)
    raises("pose_error", pushgrasp.simulate, scenario, (0, math.inf, 0))
    raises("pose_error", pushgrasp.simulate, scenario, (0, 1))
    raises("policy", pushgrasp.rank, scenario, policy="greedy")
    raises("planner.budget", pushgrasp.rank, scenario, budget=0)
    raises("candidates[0]", pushgrasp.rank, scenario, candidates=[{"id": "x"}])
    raises("candidates.angle_step_deg", pushgrasp.candidates, scenario, angle_step_deg=0)
    raises("plan.time_limit", pushgrasp.plan, scenario, time_limit=-1)


def test_an_exception_in_the_progress_callback_stops_the_call():
    def fail(stage, done, total):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        pushgrasp.evaluate(pushgrasp.load_scenario(SCENARIOS[0]), samples=100000, progress=fail)
