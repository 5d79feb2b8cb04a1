"""render: pictures to files and PNG bytes."""
import pushgrasp
import pytest

from conftest import SCENARIOS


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


def test_bad_render_input():
    scenario = pushgrasp.load_scenario(SCENARIOS[0])
    with pytest.raises(ValueError, match="path"):
        pushgrasp.render(scenario, "picture.gif")
    with pytest.raises(ValueError, match="samples"):
        pushgrasp.render(scenario, samples=65)
