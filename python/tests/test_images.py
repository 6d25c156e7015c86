"""axzb.calibrate_images against the CLI: the shared real set and a small
rendered set, from a manifest path, a manifest dict, and numpy images."""
import json

import cv2
import numpy as np
import pytest

import axzb


def _no_timings(d):
    return {k: v for k, v in d.items() if k not in ("timings", "warnings")}


def test_real_charuco_set_equals_the_cli(cli, shared_data):
    path = shared_data / "cal_data.yaml"
    code, out, err = cli("calibrate-images", path)
    assert code == 0, err
    r = axzb.calibrate_images(str(path))
    assert _no_timings(r.to_dict()) == _no_timings(json.loads(out))
    assert r.setup == "eye-to-hand"
    assert r.camera.K.shape == (3, 3) and r.camera.image_size[0] > 0
    assert len(r.stations) == 16 and all(s["detected"] for s in r.stations)
    assert all(s["reprojection_rms_px"] < 5 for s in r.stations if s["used"])
    assert r.reprojection_rms_px < 4  # the set gives no distortion
    assert "eye-to-hand" in repr(r)
    # The warning about the camera held fixed names the option as each
    # interface writes it.
    assert any("--refine-camera" in w for w in json.loads(out)["warnings"])
    assert any("refine_camera=True" in w for w in r.warnings)
    assert not any("--refine-camera" in w for w in r.warnings)


@pytest.fixture(scope="module")
def rendered(tmp_path_factory, cli):
    d = tmp_path_factory.mktemp("rendered")
    code, out, err = cli("simulate-images", d, "--setup", "eye-in-hand", "--target", "chessboard",
                         "--stations", 6, "--seed", 3)
    assert code == 0, err
    manifest = d / "manifest.json"
    assert manifest.exists()
    return manifest


def test_rendered_set_from_path_dict_and_arrays(cli, rendered):
    code, out, err = cli("calibrate-images", rendered)
    assert code == 0, err
    expected = json.loads(out)
    r = axzb.calibrate_images(rendered)
    assert _no_timings(r.to_dict()) == _no_timings(expected)
    assert r.X.shape == (4, 4) and r.camera.dist.ndim == 1

    doc = json.loads(rendered.read_text())
    by_dict = axzb.calibrate_images(doc, base_dir=str(rendered.parent))
    np.testing.assert_array_equal(by_dict.X, r.X)

    images = [cv2.imread(str(rendered.parent / s["image"]), cv2.IMREAD_ANYCOLOR | cv2.IMREAD_IGNORE_ORIENTATION)
              for s in doc["stations"]]
    robot = np.array([s["robot"] for s in doc["stations"]])
    by_arrays = axzb.calibrate_images(images=images, robot=robot, target=doc["target"], setup=doc["setup"],
                                      camera=doc.get("camera"))
    np.testing.assert_array_equal(by_arrays.X, r.X)
    np.testing.assert_array_equal(by_arrays.Z, r.Z)
    np.testing.assert_array_equal(by_arrays.camera.K, r.camera.K)
    assert [s["image"] for s in by_arrays.stations] == ["images[%d]" % i for i in range(len(images))]


def test_image_errors(rendered, tmp_path):
    with pytest.raises(ValueError, match="missing.json"):
        axzb.calibrate_images(str(tmp_path / "missing.json"))
    doc = json.loads(rendered.read_text())
    with pytest.raises(ValueError, match="stations"):
        axzb.calibrate_images(dict(doc, stations=doc["stations"][:2]), base_dir=str(rendered.parent))
    with pytest.raises(ValueError, match="images\\[0\\]: must be an 8-bit"):
        axzb.calibrate_images(images=[np.zeros((10, 10))] * 3, robot=np.tile(np.eye(4), (3, 1, 1)),
                              target=doc["target"], setup="eye-in-hand")
    with pytest.raises(ValueError, match="unknown detector"):
        axzb.calibrate_images(rendered, detector="magic")
    with pytest.raises(ValueError):
        axzb.calibrate_images(dict(doc, target={"type": "hexagons"}), base_dir=str(rendered.parent))
    with pytest.raises(ValueError):
        axzb.calibrate_images()


def test_the_data_choose_what_to_refine(rendered):
    doc = json.loads(rendered.read_text())
    no_camera = {k: v for k, v in doc.items() if k != "camera"}
    r = axzb.calibrate_images(no_camera, base_dir=str(rendered.parent))
    choice = r.intrinsics
    assert choice["chosen_by"] == "cross-validation"
    assert choice["refinement"] == r.camera_refinement
    assert r.camera_refinement in ("refine", "refine-intrinsics", "hold")
    assert [c["refinement"] for c in choice["candidates"]] == ["refine", "refine-intrinsics", "hold"]
    assert all(c["ok"] and c["holdout_rms_px"] > 0 for c in choice["candidates"])
    assert r.camera_refinement in choice["reason"]
    assert r.to_dict()["intrinsics"] == choice
    held = axzb.calibrate_images(no_camera, base_dir=str(rendered.parent), intrinsics="hold")
    assert held.camera_refinement == "hold" and held.intrinsics["chosen_by"] == "option"
    with pytest.raises(ValueError, match="unknown intrinsics choice 'magic'"):
        axzb.calibrate_images(rendered, intrinsics="magic")
    with pytest.raises(ValueError, match='intrinsics="refine" and refine_camera=True'):
        axzb.calibrate_images(rendered, intrinsics="refine", refine_camera=True)


def test_stations_that_do_not_determine_x_and_z_are_an_error(rendered):
    # The robot only translated: one flange orientation for every station.
    doc = json.loads(rendered.read_text())
    images = [cv2.imread(str(rendered.parent / s["image"]), cv2.IMREAD_ANYCOLOR) for s in doc["stations"]]
    robot = np.array([s["robot"] for s in doc["stations"]])
    robot[:, :3, :3] = robot[0, :3, :3]
    with pytest.raises(ValueError, match="the translation of X .* is not determined.*1 distinct flange orientation"):
        axzb.calibrate_images(images=images, robot=robot, target=doc["target"], setup=doc["setup"],
                              camera=doc.get("camera"))
