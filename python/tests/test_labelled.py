"""Several cameras and targets: axzb.simulate(cameras=, targets=) and
axzb.calibrate(..., x=, z=) against the CLI, and their errors."""
import json

import numpy as np
import pytest

import axzb
from conftest import without


@pytest.fixture(scope="module")
def cell():
    return axzb.simulate(cameras=3, targets=4, stations=20, case=4, noise="gaussian", seed=5,
                         camera_noise_ratio=2.0)


def test_a_cell_is_labelled_and_its_truth_keyed_by_label(cell):
    n = cell.A.shape[0]
    assert cell.A.shape == (n, 4, 4) and cell.B.shape == (n, 4, 4)
    assert len(cell.x) == n and len(cell.z) == n
    assert sorted(cell.X_true) == ["tag_0", "tag_1", "tag_2", "tag_3"]
    assert sorted(cell.Z_true) == ["cam_0", "cam_1", "cam_2"]
    assert set(cell.x) == set(cell.X_true) and set(cell.z) == set(cell.Z_true)
    # The cameras' noise differs, so the model carries it per label.
    assert sorted(cell.noise["per_label"]) == ["cam_0", "cam_1", "cam_2"]
    doc = cell.to_dict()
    assert [p["x"] for p in doc["pairs"]] == cell.x
    assert np.allclose(np.array(doc["pairs"][3]["B"]), cell.B[3])
    # Eye-in-hand: X per camera, Z per target.
    rig = axzb.simulate(cameras=2, targets=3, stations=12, setup="eye-in-hand")
    assert sorted(rig.X_true) == ["cam_0", "cam_1"] and sorted(rig.Z_true) == ["tag_0", "tag_1", "tag_2"]


def test_labelled_calibration_equals_the_cli(cli, cell, tmp_path):
    path = tmp_path / "cell.json"
    path.write_text(cell.to_json())
    code, out, err = cli("calibrate", path)
    assert code == 0, err
    r = axzb.calibrate(cell.A, cell.B, x=cell.x, z=cell.z, noise=cell.noise)
    assert isinstance(r, axzb.LabelledCalibrationResult)
    assert without(r.to_dict(), "solve_seconds") == without(json.loads(out), "solve_seconds")


def test_every_unknown_is_recovered_within_its_uncertainty(cell):
    r = axzb.calibrate(cell.A, cell.B, x=cell.x, z=cell.z, noise=cell.noise)
    assert r.method == "ml" and r.status == "ok"
    assert sorted(r.X) == sorted(cell.X_true) and sorted(r.Z) == sorted(cell.Z_true)
    u = r.uncertainty
    k = len(r.X) + len(r.Z)
    assert u["covariance"].shape == (6 * k, 6 * k)
    assert [b[1] for b in u["covariance_blocks"]] == r.x_labels + r.z_labels
    for side, estimate, truth in (("X", r.X, cell.X_true), ("Z", r.Z, cell.Z_true)):
        for label, T in truth.items():
            E = estimate[label]
            assert E.shape == (4, 4) and np.allclose(E[3], [0, 0, 0, 1])
            assert np.allclose(E[:3, :3] @ E[:3, :3].T, np.eye(3), atol=1e-9)
            expected = u[side][label]["translation"]
            assert 0 < np.linalg.norm(E[:3, 3] - T[:3, 3]) < 4 * expected, (side, label)
    assert len(r.residuals["rotation_deg"]) == cell.A.shape[0]
    assert len(r.graph["components"]) == 1


def test_labels_as_lists_arrays_or_tuples_give_the_same_result(cell):
    a = axzb.calibrate(cell.A, cell.B, x=cell.x, z=cell.z, noise=cell.noise)
    b = axzb.calibrate(cell.A, cell.B, x=np.array(cell.x), z=tuple(cell.z), noise=cell.noise)
    for label in a.X:
        assert np.array_equal(a.X[label], b.X[label])


def test_a_non_rigid_cell_is_pooled_unless_rigid_cell_is_asked(cli, tmp_path):
    sim = axzb.simulate(cameras=4, targets=4, stations=40, case=4, noise="gaussian", seed=3,
                        nonrigid_deg=0.3, nonrigid_translation=3.0)
    pooled = axzb.calibrate(sim.A, sim.B, x=sim.x, z=sim.z, noise=sim.noise)
    p = pooled.pooling
    assert p["rigid_cell"] is False
    # The simulated deviations: 0.3 deg and 3 mm per axis.
    assert 0.15 < p["rotation_deg"] < 0.6 and 1.5 < p["translation"] < 6.0
    assert [(q["x"], q["z"]) for q in p["pairs"]] == [(e["x"], e["z"]) for e in pooled.graph["edges"]]
    strict = axzb.calibrate(sim.A, sim.B, x=sim.x, z=sim.z, noise=sim.noise, rigid_cell=True)
    assert strict.pooling == {"rigid_cell": True, "rotation_deg": 0.0, "translation": 0.0}
    assert pooled.residuals["rms_rotation_deg"] < 0.9 * strict.residuals["rms_rotation_deg"]
    # The same as the CLI's --rigid-cell.
    path = tmp_path / "nonrigid.json"
    path.write_text(sim.to_json())
    code, out, err = cli("calibrate", path, "--rigid-cell")
    assert code == 0, err
    assert without(strict.to_dict(), "solve_seconds") == without(json.loads(out), "solve_seconds")


def test_unlabelled_input_is_as_before():
    sim = axzb.simulate(case=4, stations=10, seed=3)
    r = axzb.calibrate(sim.A, sim.B, noise=sim.noise)
    assert isinstance(r, axzb.CalibrationResult)
    assert r.X.shape == (4, 4) and r.uncertainty.covariance.shape == (12, 12)


def test_the_csv_folder_equals_the_json_of_the_same_pairs(cli, tmp_path):
    sim = axzb.simulate(cameras=2, targets=2, stations=12, case=1, seed=2)
    folder = tmp_path / "folder"
    folder.mkdir()
    rows = {}
    for A, B, x, z in zip(sim.A, sim.B, sim.x, sim.z):
        a, b = rows.setdefault((x, z), ([], []))
        for m, out in ((A, a), (B, b)):
            q = axzb.matrix_to_quaternion(m[:3, :3], "wxyz")
            out.append(",".join("%.17g" % v for v in (*q, *m[:3, 3])))
    for (x, z), (a, b) in rows.items():
        (folder / ("%s_%s_A.csv" % (x, z))).write_text("\n".join(a) + "\n")
        (folder / ("%s_%s_B.csv" % (x, z))).write_text("\n".join(b) + "\n")
    code, out, err = cli("calibrate", folder)
    assert code == 0, err
    got = json.loads(out)
    for side, truth in (("X", sim.X_true), ("Z", sim.Z_true)):
        assert sorted(got[side]) == sorted(truth)
        for label, T in truth.items():
            assert np.allclose(np.array(got[side][label]), T, atol=1e-6)


@pytest.mark.parametrize("spoil, message", [
    (lambda c: dict(x=["tag_0"]), "x has 1 labels for"),
    (lambda c: dict(x="tag_0"), "x: must be one label per pair"),
    (lambda c: dict(z=3), "z: must be one label per pair"),
    (lambda c: dict(x=list(range(len(c.x)))), "x[0]: a label must be a string, got int"),
    (lambda c: dict(method="kronecker"), "with labelled unknowns use method=\"ml\""),
    (lambda c: dict(robust=True), "robust=True is not available with labelled unknowns"),
    (lambda c: dict(certify=True), "certify=True is not available with labelled unknowns"),
    (lambda c: dict(noise={"per_label": {"cam_9": {"A": {"rotation_deg": 1, "translation": 1}}}}), "cam_9"),
    (lambda c: dict(noise={"per_label": {"cam_0": {"C": {"rotation_deg": 1, "translation": 1}}}}),
     "noise.per_label.cam_0: unknown key 'C' (known: A, B)"),
])
def test_bad_labelled_input_raises_the_one_line_message(cell, spoil, message):
    args = dict(x=cell.x, z=cell.z)
    args.update(spoil(cell))
    with pytest.raises(ValueError) as e:
        axzb.calibrate(cell.A, cell.B, **args)
    assert message in str(e.value) and "\n" not in str(e.value)


def test_a_label_on_both_sides_names_the_pairs(cell):
    z = list(cell.z)
    z[5] = cell.x[0]
    with pytest.raises(ValueError, match=r"pairs\[5\]\.z: '%s' is the X of pairs\[0\]" % cell.x[0]):
        axzb.calibrate(cell.A, cell.B, x=cell.x, z=z)


def test_a_cell_refuses_outliers_and_bad_options():
    with pytest.raises(ValueError, match="outliers: not available for a cell"):
        axzb.simulate(cameras=2, outliers=0.1)
    with pytest.raises(ValueError, match="unknown setup 'eye-on-hand'"):
        axzb.simulate(cameras=2, setup="eye-on-hand")
