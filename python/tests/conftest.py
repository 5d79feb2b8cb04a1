"""Shared helpers: the CLI built next to the module (PUSHGRASP_CLI, set by ctest) and the bundled scenarios."""
import glob
import json
import os
import subprocess

import pytest

SOURCE = os.environ.get("PUSHGRASP_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("PUSHGRASP_CLI", os.path.join(SOURCE, "build", "bin", "pushgrasp"))
# Every bundled scenario (configs/*.yaml; experiments/ holds a sweep setup and a sensors file).
SCENARIOS = sorted(glob.glob(os.path.join(SOURCE, "configs", "*.yaml")))
# Keys that differ between two otherwise identical runs; and `record`, which says who made the result
# (the CLI's command line, or the Python call: test_records.py compares the rest of it).
TIMING = {"seconds", "samples_per_second", "record"}


def cli_json(*args):
    """Runs `pushgrasp ARGS` and returns its JSON output."""
    done = subprocess.run([CLI, *args], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def without_timing(data):
    return {k: v for k, v in data.items() if k not in TIMING}


@pytest.fixture(params=SCENARIOS, ids=lambda p: os.path.basename(p))
def scenario_path(request):
    return request.param
