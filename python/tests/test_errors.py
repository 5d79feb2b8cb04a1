"""Bad input raises ValueError naming the field; nothing crashes the interpreter."""
import math
import os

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
    # Each value against its declared range when the class is made; the rules between keys by the scenario.
    raises("gripper.friction", pushgrasp.Gripper, friction=math.nan)
    raises("grasp.opening", pushgrasp.Scenario, part=part, grasp=pushgrasp.Grasp(center=(15, 15), opening=500))
    raises("gripper.jaw_length", pushgrasp.Scenario, part=part, grasp=grasp, gripper=pushgrasp.Gripper(jaw_length=1e9))
    raises("uncertainty.position_std", pushgrasp.Uncertainty, position_std=-1)
    # Changed after construction: checked again by every call.
    scenario = pushgrasp.Scenario(part=part, grasp=grasp)
    scenario.gripper.jaw_thickness = 0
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


def type_error(message, call, *args, **kwargs):
    """An argument of the wrong type: ArgumentTypeError (a TypeError and a ValueError) naming it."""
    with pytest.raises(TypeError) as error:
        call(*args, **kwargs)
    assert str(error.value) == message
    assert isinstance(error.value, ValueError) and isinstance(error.value, pushgrasp.ArgumentTypeError)


def test_wrong_argument_types_are_named():
    scenario = pushgrasp.load_scenario(SCENARIOS[0])
    type_error("samples: expected an int or None, got str", pushgrasp.evaluate, scenario, samples="x")
    type_error("samples: expected an int or None, got float", pushgrasp.evaluate, scenario, samples=10.0)
    type_error("samples: expected an int or None, got bool", pushgrasp.evaluate, scenario, samples=True)
    type_error("threads: expected an int, got str", pushgrasp.evaluate, scenario, samples=10, threads="2")
    type_error("keep_samples: expected a bool, got str", pushgrasp.evaluate, scenario, samples=10, keep_samples="no")
    type_error("progress: expected a callable or None, got int", pushgrasp.evaluate, scenario, samples=10, progress=3)
    type_error("scenario: expected a pushgrasp.Scenario, got str", pushgrasp.evaluate, SCENARIOS[0])
    type_error("seed: expected an int from 0 to 18446744073709551615, got -1", pushgrasp.evaluate, scenario, seed=-1)
    type_error("samples: expected an int from -9223372036854775808 to 9223372036854775807, got 100000000000000000000",
               pushgrasp.evaluate, scenario, samples=10**20)
    type_error("pose_error: expected a sequence of numbers, got str", pushgrasp.simulate, scenario, "0,0,0")
    type_error("pose_error: expected a sequence of numbers, got list", pushgrasp.simulate, scenario, [0, "a", 0])
    type_error("budget: expected an int or None, got str", pushgrasp.rank, scenario, budget="5")
    type_error("time_limit: expected a number or None, got str", pushgrasp.plan, scenario, time_limit="1")
    type_error("path: expected a str or a path or None, got int", pushgrasp.render, scenario, path=3)
    type_error("overrides: expected a dict or None, got list", pushgrasp.load_scenario, SCENARIOS[0], overrides=[])
    # The classes' constructors and attributes name the field too.
    type_error("Gripper.friction: expected a number, got str", pushgrasp.Gripper, friction="x")
    type_error("Grasp.center: expected a pair of numbers (x, y), got str", pushgrasp.Grasp, center="ab", opening=10)
    type_error("Uncertainty.isotropic: expected a bool, got str", pushgrasp.Uncertainty, isotropic="no")
    type_error("Scenario.part: expected a pushgrasp.Part, got int", pushgrasp.Scenario, part=3, grasp=scenario.grasp)
    type_error("Gripper.friction: expected a number, got str", setattr, scenario.gripper, "friction", "x")
    type_error("Scenario.samples: expected an int, got str", setattr, scenario, "samples", "x")
    type_error("Scenario.gripper: expected a pushgrasp.Gripper, got int", setattr, scenario, "gripper", 3)
    type_error("Grasp.angle_deg: expected a number, got NoneType", setattr, scenario.grasp, "angle_deg", None)
    # Attributes of a scenario's parts still change the scenario itself.
    scenario.gripper.friction = 0.25
    assert scenario.gripper.friction == 0.25
    # The default tip radius follows the jaws, as in a scenario file.
    assert pushgrasp.Gripper(jaw_thickness=0.01).tip_radius == pytest.approx(0.001)
    assert pushgrasp.Gripper().tip_radius == 1.0
    # What is right still passes: NumPy numbers, a NumPy pose error, a path object.
    assert pushgrasp.evaluate(scenario, samples=np.int64(5), seed=np.uint64(3), threads=1).samples == 5
    assert pushgrasp.simulate(scenario, np.array([0.0, 1.0, 2.0])).outcome


def test_samples_kept_beyond_memory_say_the_limit_and_why():
    scenario = pushgrasp.load_scenario(SCENARIOS[0])
    message = raises("samples 1000000000000: with keep_samples=True at most", pushgrasp.evaluate, scenario,
                     samples=10**12)
    assert "bytes a sample" in message and "MiB of memory" in message and "keep_samples=False" in message


def test_render_refuses_to_overwrite_its_scenario(tmp_path):
    """Through a symlink or by its own name, the scenario's file (and its part file) is never written."""
    source = [p for p in SCENARIOS if p.endswith("default.yaml")][0]
    (tmp_path / "parts").mkdir()
    scenario_file, part_file = tmp_path / "s.yaml", tmp_path / "parts" / "tape_dispenser.yaml"
    scenario_file.write_text(open(source).read())
    part_file.write_text(open(os.path.join(os.path.dirname(source), "parts", "tape_dispenser.yaml")).read())
    scenario = pushgrasp.load_scenario(scenario_file)
    before = scenario_file.read_bytes(), part_file.read_bytes()
    for name, target in [("scenario.svg", scenario_file), ("part.svg", part_file)]:
        link = tmp_path / name
        link.symlink_to(target)
        raises(f"path {link}: is an input of this scenario", pushgrasp.render, scenario, link)
    assert (scenario_file.read_bytes(), part_file.read_bytes()) == before
    assert pushgrasp.render(scenario, tmp_path / "fine.svg") == [str(tmp_path / "fine.svg")]


# ---- The classes' keywords come from the scenario keys' declarations ----

def declared_keys(section):
    """The keys configs/README.md's generated key reference lists for `section` (held to the declarations
    by ScenarioRecord.KeyReference), as the Python names: friction.range is friction_range."""
    with open(os.path.join(os.environ.get("PUSHGRASP_SOURCE", os.path.join(os.path.dirname(__file__), "..", "..")),
                           "configs", "README.md")) as f:
        text = f.read()
    table = text[text.index("## Key reference"):]
    keys = []
    for line in table.splitlines():
        if line.startswith("| `" + section + "."):
            keys.append(line.split("`")[1][len(section) + 1:].replace(".", "_"))
    return keys


GRASP = dict(center=(15, 15), opening=80)
CLASSES = {"gripper": (pushgrasp.Gripper, {}), "grasp": (pushgrasp.Grasp, GRASP),
           "uncertainty": (pushgrasp.Uncertainty, {})}


def test_every_declared_key_is_a_keyword_an_attribute_and_in_the_help():
    for section, (cls, required) in CLASSES.items():
        keys = declared_keys(section)
        assert len(keys) >= 3, (section, keys)
        default = cls(**required)
        for key in keys:
            assert key in cls.__doc__, (section, key)
            value = getattr(default, key)
            assert getattr(cls(**{**required, key: value}), key) == value, (section, key)
            assert key + "=" in repr(default)
    part_keys = [k for k in declared_keys("part") if k in ("thickness", "density", "mass")]
    assert part_keys == ["thickness", "density", "mass"]
    part = pushgrasp.Part(SQUARE, thickness=5, density=2700, mass=0.2)
    assert (part.thickness, part.density, part.mass) == (5, 2700, 0.2)
    for key in part_keys:
        assert key in pushgrasp.Part.__doc__


def test_grip_force_and_the_uncertainty_beyond_the_pose_round_trip():
    gripper = pushgrasp.Gripper(grip_force=12.5)
    assert gripper.grip_force == 12.5 and "grip_force=12.5" in repr(gripper)
    gripper.grip_force = 3
    assert gripper.grip_force == 3.0
    u = pushgrasp.Uncertainty(friction_range=(0.3, 0.6), shape_tolerance_std=0.1, com_offset_std=0.5)
    assert (u.friction_range, u.shape_tolerance_std, u.com_offset_std) == ((0.3, 0.6), 0.1, 0.5)
    assert pushgrasp.Uncertainty().friction_range is None
    # Into the record as the scenario file would say them.
    scenario = pushgrasp.Scenario(part=pushgrasp.Part(SQUARE, thickness=5, density=2700), grasp=pushgrasp.Grasp(**GRASP),
                                  gripper=pushgrasp.Gripper(grip_force=12.5), uncertainty=u)
    effective = pushgrasp.simulate(scenario, (0, 0, 0)).to_dict()["record"]["effective"]
    assert effective["gripper"]["grip_force"] == 12.5
    assert effective["part"]["thickness"] == 5 and effective["part"]["density"] == 2700
    assert effective["uncertainty"]["friction"]["range"] == [0.3, 0.6]


def test_a_bad_keyword_value_has_the_yaml_readers_message():
    with pytest.raises(ValueError) as from_file:
        pushgrasp.load_scenario(SCENARIOS[0], overrides={"gripper.friction": -1})
    message = raises("gripper.friction", pushgrasp.Gripper, friction=-1)
    assert message == "gripper.friction: must be a finite number >= 0, got -1"
    assert str(from_file.value).endswith(message), str(from_file.value)
    assert raises("uncertainty.position_std", pushgrasp.Uncertainty, position_std=-1) == \
        "uncertainty.position_std: must be a finite number >= 0, got -1"
    assert raises("part.density", pushgrasp.Part, SQUARE, density=-2) == "part.density: must be a finite number >= 0, got -2"
    raises("uncertainty.friction.range", pushgrasp.Uncertainty, friction_range=(0.5, 0.2))
    raises("grasp.opening", pushgrasp.Grasp, center=(0, 0), opening=0)


def test_an_unknown_keyword_is_named_with_the_nearest_and_every_valid_one():
    with pytest.raises(TypeError) as error:
        pushgrasp.Gripper(frction=0.3)
    message = str(error.value)
    assert "'frction'" in message and "did you mean 'friction'" in message
    for key in declared_keys("gripper"):
        assert key in message
    with pytest.raises(TypeError, match="did you mean 'density'"):
        pushgrasp.Part(SQUARE, densty=2700)
    with pytest.raises(TypeError, match="missing keyword 'opening'"):
        pushgrasp.Grasp(center=(0, 0))


def test_the_type_stub_lists_the_declared_keys():
    # _pushgrasp.pyi is written by hand for type checkers: it must name exactly the declared keys.
    import ast
    with open(os.path.join(os.path.dirname(pushgrasp.__file__), "_pushgrasp.pyi")) as f:
        tree = ast.parse(f.read())
    stub = {node.name: node for node in tree.body if isinstance(node, ast.ClassDef)}
    for section, cls in [("gripper", "Gripper"), ("grasp", "Grasp"), ("uncertainty", "Uncertainty"), ("part", "Part")]:
        keys = declared_keys(section)
        if section == "part":
            keys = [k for k in keys if k in ("thickness", "density", "mass")]
        attributes = [n.target.id for n in stub[cls].body if isinstance(n, ast.AnnAssign)]
        init = next(n for n in stub[cls].body if isinstance(n, ast.FunctionDef) and n.name == "__init__")
        keywords = [a.arg for a in init.args.kwonlyargs if a.arg not in ("name", "holes")]
        assert attributes == keys and keywords == keys, (cls, attributes, keywords, keys)
