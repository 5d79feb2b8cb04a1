"""render: pictures to files and PNG bytes, the same as `pushgrasp render` draws."""
import re
import subprocess

import pushgrasp
import pytest

from conftest import CLI, SCENARIOS


def test_png_bytes_and_files(tmp_path):
    scenario = pushgrasp.load_scenario(SCENARIOS[0])
    data = pushgrasp.render(scenario, pose_error=(0, 5, 10))
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10000
    for ext, magic in [("svg", b"<?xml"), ("pdf", b"%PDF"), ("png", b"\x89PNG")]:
        file = tmp_path / f"r.{ext}"
        assert pushgrasp.render(scenario, file, samples=3) == [str(file)]
        assert file.read_bytes()[:len(magic)] == magic
    frames = pushgrasp.render(scenario, tmp_path / "a.png", animate=True)
    assert len(frames) > 3 and all(f.endswith(".png") for f in frames)


def test_svg_equals_cli(tmp_path):
    """Both take their push-grasps from one library function and title them alike: the same SVG."""
    for path, python_args, cli_args in [
        (SCENARIOS[0], {"samples": 5}, ["--samples", "5"]),
        ([p for p in SCENARIOS if p.endswith("triangle.yaml")][0], {"pose_error": (0, 5, 10)},
         ["--pose-error", "0,5,10"]),
    ]:
        cli_file, python_file = tmp_path / "cli.svg", tmp_path / "python.svg"
        subprocess.run([CLI, "render", path, "--out", str(cli_file), *cli_args], check=True, capture_output=True)
        pushgrasp.render(pushgrasp.load_scenario(path), python_file, **python_args)
        # cairo numbers its surfaces per process: the only bytes allowed to differ.
        surfaces = re.compile(rb'id="surface\d+"')
        assert surfaces.sub(b"", python_file.read_bytes()) == surfaces.sub(b"", cli_file.read_bytes()), path


def test_bad_render_input():
    scenario = pushgrasp.load_scenario(SCENARIOS[0])
    with pytest.raises(ValueError, match="path"):
        pushgrasp.render(scenario, "picture.gif")
    for samples in (-1, 65):  # 0 is valid: one push-grasp at pose_error
        with pytest.raises(ValueError, match=f"samples {samples}: must be from 0 to 64"):
            pushgrasp.render(scenario, samples=samples)
