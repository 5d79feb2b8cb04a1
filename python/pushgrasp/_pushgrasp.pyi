# Stubs of the compiled module; the documented API is the `pushgrasp` package (__init__.py, typed).
from typing import Any, Callable, Optional, Sequence

import numpy as np
import numpy.typing as npt

__version__: str

class Gripper:
    jaw_length: float
    jaw_thickness: float
    max_opening: float
    friction: float
    tip_radius: float
    grip_force: float
    # The keywords are the declared keys (python/tests/test_errors.py holds this stub to them).
    def __init__(self, *, jaw_length: float = 60.0, jaw_thickness: float = 10.0, max_opening: float = 200.0,
                 friction: float = 0.5, tip_radius: Optional[float] = None, grip_force: float = 0.0) -> None: ...

class Grasp:
    center: tuple[float, float]
    angle_deg: float
    opening: float
    def __init__(self, *, center: tuple[float, float], angle_deg: float = 0.0, opening: float) -> None: ...

class Uncertainty:
    position_std: float
    orientation_std_deg: float
    along_axis_std: float
    isotropic: bool
    friction_range: Optional[tuple[float, float]]
    friction_std: float
    shape_tolerance_std: float
    shape_tolerance_bound: float
    com_offset_std: float
    def __init__(self, *, position_std: float = 0.0, orientation_std_deg: float = 0.0, along_axis_std: float = 0.0,
                 isotropic: bool = False, friction_range: Optional[tuple[float, float]] = None,
                 friction_std: float = 0.0, shape_tolerance_std: float = 0.0, shape_tolerance_bound: float = 0.0,
                 com_offset_std: float = 0.0) -> None: ...

class Part:
    thickness: float
    density: float
    mass: float
    def __init__(self, vertices: npt.ArrayLike, *, name: str = "part",
                 holes: Optional[Sequence[npt.ArrayLike]] = None, thickness: float = 0.0, density: float = 0.0,
                 mass: float = 0.0) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def vertices(self) -> npt.NDArray[np.float64]: ...
    @property
    def centroid(self) -> tuple[float, float]: ...
    @property
    def area(self) -> float: ...
    @property
    def mean_radius(self) -> float: ...
    @property
    def diameter(self) -> float: ...

class Scenario:
    units: str
    part: Part
    gripper: Gripper
    grasp: Grasp
    uncertainty: Uncertainty
    samples: int
    seed: int
    def __init__(self, *, part: Part, grasp: Grasp, gripper: Gripper = ..., uncertainty: Uncertainty = ...,
                 units: str = "mm", samples: int = 100, seed: int = 1) -> None: ...
    @property
    def path(self) -> str: ...
    @property
    def notes(self) -> list[str]: ...

def load_scenario(path: str, overrides: Optional[dict[str, Any]] = None) -> Scenario: ...
def check_scenario(scenario: Scenario) -> None: ...
def simulate(scenario: Scenario, pose_error: list[float]) -> dict[str, Any]: ...
def evaluate(scenario: Scenario, samples: Optional[int], seed: Optional[int], threads: int, estimator: str,
             sampler: str, accuracy: Optional[str], robustness_factor: Optional[float], keep_samples: bool,
             progress: Optional[Callable[[str, int, int], None]]) -> dict[str, Any]: ...
def candidates(scenario: Scenario, angle_step_deg: Optional[float], offsets: Optional[int],
               clearance: Optional[float]) -> dict[str, Any]: ...
def rank(scenario: Scenario, candidates: Any, policy: Optional[str], budget: Optional[int], seed: Optional[int],
         threads: int, progress: Optional[Callable[[str, int, int], None]]) -> dict[str, Any]: ...
def plan(scenario: Scenario, candidates: Any, budget: Optional[int], time_limit: Optional[float],
         seed: Optional[int], threads: int, progress: Optional[Callable[[str, int, int], None]]) -> dict[str, Any]: ...
def sweep(scenario: Scenario, positions: Any, orientations_deg: Any, along_axis: Any, targets: list[float],
          samples: Optional[int], seed: Optional[int], threads: int, estimator: str, sampler: str,
          accuracy: Optional[str], progress: Optional[Callable[[str, int, int], None]]) -> dict[str, Any]: ...
def tradeoff(scenario: Scenario, positions: Any, orientations_deg: Any, sensors: Optional[str], targets: list[float],
             target_axis: str, grasp: Optional[str], candidates: Any, refine: bool, budget: Optional[int],
             validation_samples: Optional[int], seed: Optional[int], threads: int,
             progress: Optional[Callable[[str, int, int], None]]) -> dict[str, Any]: ...
def render(scenario: Scenario, path: str, pose_error: Optional[list[float]], samples: int, animate: bool) -> list[str]: ...
