"""axzb.calibrate against the CLI, its result object, and its errors."""
import json
import threading

import numpy as np
import pytest

import axzb
from conftest import pairs_of, without, write_json

METHODS = axzb.methods()


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    """The paper's experiment, case 4, 10 stations, as the CLI's input file."""
    sim = axzb.simulate(case=4, stations=10, seed=3)
    path = tmp_path_factory.mktemp("calibrate") / "input.json"
    path.write_text(sim.to_json())
    return path, json.loads(path.read_text())


def test_methods_are_the_cli_methods(cli):
    code, out, err = cli("calibrate", "--help")
    assert code == 0
    assert METHODS[0] == "kronecker" and "ml" in METHODS and len(METHODS) == 9
    for name in METHODS:
        assert name in out


@pytest.mark.parametrize("method", METHODS)
def test_every_method_equals_the_cli(cli, data, method):
    path, doc = data
    code, out, err = cli("calibrate", path, "--method", method)
    assert code == 0, err
    expected = json.loads(out)
    A, B = pairs_of(doc)
    r = axzb.calibrate(A, B, method=method, noise=doc["noise"])
    got = r.to_dict()
    assert without(got, "solve_seconds", "warnings") == without(expected, "solve_seconds", "warnings")
    # The same warnings, each naming options in its caller's words
    # (--method ml on the command line, method="ml" in Python).
    assert [w.split("; use")[0] for w in got["warnings"]] == \
        [w.split("; use")[0] for w in expected["warnings"]]
    assert not any("--" in w for w in got["warnings"])
    assert r.method == method
    np.testing.assert_array_equal(r.X, np.array(expected["X"]))
    np.testing.assert_array_equal(r.Z, np.array(expected["Z"]))


@pytest.mark.parametrize("flags", [dict(robust=True), dict(invert_A=True, invert_B=True)])
def test_options_equal_the_cli(cli, tmp_path, flags):
    sim = axzb.simulate(case=4, stations=12, seed=5, outliers=0.25 if "robust" in flags else 0.0)
    doc = sim.to_dict()
    A, B = pairs_of(doc)
    if "invert_A" in flags:
        doc["pairs"] = [{"A": np.linalg.inv(a).tolist(), "B": np.linalg.inv(b).tolist()} for a, b in zip(A, B)]
        A, B = pairs_of(doc)
    path = write_json(tmp_path / "in.json", doc)
    args = ["--robust"] if "robust" in flags else ["--invert-A", "--invert-B"]
    code, out, err = cli("calibrate", path, *args)
    assert code == 0, err
    r = axzb.calibrate(A, B, noise=doc.get("noise"), **flags)
    assert without(r.to_dict(), "solve_seconds") == without(json.loads(out), "solve_seconds")
    if "robust" in flags:
        assert r.inliers.dtype == bool and r.inliers.shape == (12,)
        assert not r.inliers[np.array(sim.outliers)].any()
        assert "robust_inliers" in r.summary


def test_result_object(data):
    _, doc = data
    A, B = pairs_of(doc)
    r = axzb.calibrate(A, B, noise=doc["noise"])
    assert r.X.shape == (4, 4) and r.X.dtype == np.float64 and r.Z.shape == (4, 4)
    np.testing.assert_allclose(r.X[:3, :3] @ r.X[:3, :3].T, np.eye(3), atol=1e-9)
    d = r.to_dict()
    u = r.uncertainty
    assert u.covariance.shape == (12, 12)
    np.testing.assert_array_equal(u.covariance, np.array(d["uncertainty"]["covariance"]))
    assert u.x_rotation_deg == d["uncertainty"]["X"]["rotation_deg"]
    assert u.z_translation == d["uncertainty"]["Z"]["translation"]
    assert r.residuals["rotation_deg"].shape == (10,)
    assert r.residuals["rms_translation"] == d["residuals"]["rms_translation"]
    assert r.diagnostics == d["diagnostics"]
    assert r.summary == d["info"]
    assert r.warnings == d["warnings"]
    assert r.inliers is None
    assert r.status == "ok"
    text = repr(r)
    assert "method='ml'" in text and "camera_from_flange" in text and "world_from_base" in text
    assert axzb.calibrate(A, B, method="shah").uncertainty is None


def test_lists_of_matrices(data):
    _, doc = data
    A, B = pairs_of(doc)
    a = axzb.calibrate([m.tolist() for m in A], list(B), method="kronecker")
    b = axzb.calibrate(A, B, method="kronecker")
    np.testing.assert_array_equal(a.X, b.X)


def test_truth_is_recovered_without_noise():
    sim = axzb.simulate(case=1, stations=8, seed=2)
    for method in ("kronecker", "shah", "ml"):
        r = axzb.calibrate(sim.A, sim.B, method=method)
        np.testing.assert_allclose(r.X, sim.X_true, atol=1e-7)
        np.testing.assert_allclose(r.Z, sim.Z_true, atol=1e-7)


def test_gil_is_released_and_threads_agree(data):
    _, doc = data
    A, B = pairs_of(doc)
    expected = axzb.calibrate(A, B).X
    results = [None] * 4

    def work(k):
        results[k] = axzb.calibrate(A, B).X

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for x in results:
        np.testing.assert_array_equal(x, expected)


def test_cramer_rao_bound():
    noise = dict(A={"rotation_deg": 0.3, "translation": 0.5}, B={"rotation_deg": 0.1, "translation": 0.2})
    clean = axzb.simulate(case=1, stations=10, seed=4)
    bound = axzb.cramer_rao_bound(clean.A, clean.B, clean.X_true, clean.Z_true, noise)
    c = bound.covariance
    assert c.shape == (12, 12)
    np.testing.assert_allclose(c, c.T, rtol=1e-9, atol=1e-18)
    assert np.all(np.linalg.eigvalsh(c) > 0)
    assert 0 < bound.x_rotation_deg < 1 and bound.expected_paper_error > 0
    # ml's reported covariance at the truth's data is the bound.
    r = axzb.calibrate(clean.A, clean.B, noise=noise)
    np.testing.assert_allclose(r.uncertainty.covariance, c, rtol=1e-6, atol=1e-15)
    with pytest.raises(ValueError, match="noise"):
        axzb.cramer_rao_bound(clean.A, clean.B, clean.X_true, clean.Z_true, None)


def test_simulate_equals_the_cli(cli):
    code, out, err = cli("simulate", "--case", 3, "--stations", 7, "--seed", 5, "--noise", "gaussian",
                         "--robot", "ur5")
    assert code == 0, err
    sim = axzb.simulate(case=3, stations=7, seed=5, noise="gaussian", robot="ur5")
    assert sim.to_dict() == json.loads(out)
    assert sim.A.shape == (7, 4, 4) and sim.X_true.shape == (4, 4)
    assert sim.noise == json.loads(out)["noise"]
    assert "ur5" in repr(sim)


def test_study_small(tmp_path):
    s = axzb.study(trials=2, stations=[5], methods=["kronecker", "ml"], cases=[2], out=str(tmp_path))
    assert len(s["rows"]) == 4
    assert {r["method"] for r in s["rows"]} == {"kronecker", "ml"}
    assert all(r["status"] == "ok" for r in s["rows"])
    assert len(s["summary"]) == 2
    assert (tmp_path / "results.csv").read_text() == s["results_csv"]
    with pytest.raises(ValueError, match="unknown method 'nope'"):
        axzb.study(trials=1, stations=[5], methods=["nope"])
    with pytest.raises(ValueError):
        axzb.study(trials=0, stations=[5])


def test_noise_forms_agree(data):
    # The dict read directly and the same model through the library's JSON
    # reader (a side left out is exact, integers are numbers) give one result.
    _, doc = data
    A, B = pairs_of(doc)
    a = axzb.calibrate(A, B, noise={"A": {"rotation_deg": 0.3, "translation": 1}})
    b = axzb.calibrate(A, B, noise={"A": {"rotation_deg": 0.3, "translation": 1.0},
                                    "B": {"rotation_deg": 0.0, "translation": 0.0}})
    assert a.to_dict()["uncertainty"] == b.to_dict()["uncertainty"]
    np.testing.assert_array_equal(a.X, b.X)
