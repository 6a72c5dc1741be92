"""``activitykg plot timeline|trajectory`` end to end: images of the expected size with something on them."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.image import imread

from activitykg.grounding.readers import native
from activitykg.grounding.scenes import pass_the_cup


@pytest.fixture(scope="module")
def scene_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("scene") / "scene.json"
    native.write(pass_the_cup(0), path)
    return path


def picture(path) -> np.ndarray:
    """The PNG's pixels ``(height, width, channels)``, after checking that it shows more than a blank page."""
    pixels = imread(path)[..., :3]
    inked = (pixels < 0.9).any(axis=2).mean()
    colours = len(np.unique((pixels * 255).astype(np.uint8).reshape(-1, 3), axis=0))
    assert inked > 0.03 and colours > 8, (inked, colours)
    return pixels


def test_timeline_of_the_scene(cli, scene_file, tmp_path):
    out = tmp_path / "timeline.png"
    code, stdout, stderr = cli("plot", "timeline", str(scene_file), "--out", str(out), "--width", "9", "--height", "6",
                               "--dpi", "80")
    assert code == 0, stderr
    assert "interactions" in stdout and str(out) in stdout
    assert picture(out).shape[:2] == (6 * 80, 9 * 80)


def test_timeline_of_a_kit_take_in_its_vocabulary(cli, kit_takes_dir, tmp_path):
    out = tmp_path / "kit.png"
    code, _, stderr = cli("plot", "timeline", str(kit_takes_dir / "take_0"), "--out", str(out), "--mapping", "kit",
                               "--relations", "rcc8:c", "--entities", "left hand_1,bowl_1", "--dpi", "40")
    assert code == 0, stderr
    assert picture(out).shape[1] == 12 * 40


def test_trajectory_of_a_kit_take(cli, kit_takes_dir, tmp_path):
    out = tmp_path / "trajectory.png"
    code, _, stderr = cli("plot", "trajectory", str(kit_takes_dir / "take_0"), "--out", str(out), "--format", "kit",
                          "--rate", "30", "--entities", "right hand_1,left hand_1,bowl_1", "--dpi", "60")
    assert code == 0, stderr
    assert picture(out).shape[:2] == (5 * 60, 12 * 60)


def test_trajectory_as_svg(cli, scene_file, tmp_path):
    out = tmp_path / "trajectory.svg"
    assert cli("plot", "trajectory", str(scene_file), "--out", str(out))[0] == 0
    assert out.read_text().lstrip().startswith("<?xml") and "Person1.right_hand" in out.read_text()


@pytest.mark.parametrize(("command", "extra", "message"), [
    ("timeline", ["--relations", "rcc8:zz"], "relations: "),
    ("timeline", ["--entities", "cup,saucer"], "entities: no 'saucer'"),
    ("trajectory", ["--entities", "Person3.right_hand"], "entities: no 'Person3.right_hand'"),
    ("timeline", ["--mapping", "cad120"], "no mapping for dataset 'cad120'"),
    ("trajectory", ["--out", "picture.xyz"], "unknown image format '.xyz'"),
    ("trajectory", ["--out", "no/such/folder/picture.png"], "the folder no/such/folder does not exist"),
])
def test_bad_options_are_one_line_and_exit_2(cli, scene_file, tmp_path, monkeypatch, command, extra, message):
    monkeypatch.chdir(tmp_path)
    args = ["plot", command, str(scene_file), *(["--out", "p.png"] if "--out" not in extra else []), *extra]
    code, _, stderr = cli(*args)
    assert code == 2 and message in stderr
    assert len(stderr.strip().splitlines()) == 1 and stderr.startswith("activitykg: error:")
    assert not (tmp_path / "p.png").exists()


def test_missing_recording_is_one_line(cli, tmp_path):
    code, _, stderr = cli("plot", "trajectory", str(tmp_path / "nothing.json"), "--out", str(tmp_path / "p.png"))
    assert code == 2 and "nothing.json" in stderr and len(stderr.strip().splitlines()) == 1
