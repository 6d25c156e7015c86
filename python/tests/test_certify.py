"""The certificate of global optimality through Python: calibrate(certify=True)
has the CLI's "certificate", axzb.certify certifies a given candidate, bad
input raises ValueError with a one-line message."""
import math

import numpy as np
import pytest

import axzb
from conftest import pairs_of


@pytest.fixture(scope="module")
def hard():
    """Few stations, large rotation noise: C has local minima."""
    return axzb.simulate(case=4, stations=3, seed=3, noise="gaussian", rotation_sigma_deg=10).to_dict()


def _rotation_about(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def test_calibrate_certify_has_the_contract_shape(hard):
    A, B = pairs_of(hard)
    r = axzb.calibrate(A, B, noise=hard["noise"], certify=True)
    c = r.certificate
    assert isinstance(c, axzb.Certificate)
    assert isinstance(c.certified, bool) and c.certified
    assert c.lower_bound <= c.objective + 1e-6 * max(1.0, abs(c.objective))
    assert c.gap == pytest.approx(c.objective - c.lower_bound)
    for T in (c.X, c.Z):
        assert T.shape == (4, 4) and T.dtype == np.float64
        R = T[:3, :3]
        assert np.allclose(R.T @ R, np.eye(3), atol=1e-9) and abs(np.linalg.det(R) - 1) < 1e-9
        assert np.array_equal(T[3], [0, 0, 0, 1])
    assert c.seconds >= 0.0
    assert c.source in ("candidate", "relaxation")
    d = r.to_dict()["certificate"]
    for key in ("certified", "objective", "lower_bound", "X", "Z", "seconds"):
        assert key in d
    assert d["certified"] is True
    assert d["objective"] == pytest.approx(c.objective)
    assert np.allclose(np.array(d["X"]), c.X)
    assert "certified" in repr(c)


def test_without_certify_there_is_no_certificate(hard):
    A, B = pairs_of(hard)
    r = axzb.calibrate(A, B, noise=hard["noise"])
    assert r.certificate is None
    assert "certificate" not in r.to_dict()


def test_certify_a_given_candidate(hard):
    A, B = pairs_of(hard)
    best = axzb.certify(A, B, np.eye(4), np.eye(4), noise=hard["noise"])
    assert best.certified
    # Candidates far from the minimizer: alone (search=False) they are
    # certified only when their local minimum is the global one.
    seen_local = False
    for k in range(6):
        X = best.X.copy()
        Z = best.Z.copy()
        X[:3, :3] = X[:3, :3] @ _rotation_about([1, k, 2], 3.0)
        Z[:3, :3] = Z[:3, :3] @ _rotation_about([k, -1, 1], 2.5)
        c = axzb.certify(A, B, X, Z, noise=hard["noise"], search=False)
        assert not c.relaxation_solved
        assert c.lower_bound <= best.objective + 1e-6 * max(1.0, best.objective)
        if c.objective > best.objective * (1 + 1e-4):
            seen_local = True
            assert not c.certified
        else:
            assert c.objective == pytest.approx(best.objective, rel=1e-6)
    assert seen_local


def test_bad_input_raises_one_line_value_error(hard):
    A, B = pairs_of(hard)
    B_bad = B.copy()
    B_bad[2, 1, 1] = 5.0
    with pytest.raises(ValueError) as e:
        axzb.calibrate(A, B_bad, certify=True)
    assert "\n" not in str(e.value) and "pairs[2].B" in str(e.value)
    with pytest.raises(ValueError) as e:
        axzb.calibrate(A[:2], B[:2], certify=True)
    assert "\n" not in str(e.value)
    with pytest.raises(ValueError):
        axzb.certify(A, B, np.eye(3), np.eye(4))
    sheared = np.eye(4)
    sheared[0, 1] = 0.5
    with pytest.raises(ValueError) as e:
        axzb.certify(A, B, sheared, np.eye(4))
    assert "\n" not in str(e.value) and "X" in str(e.value)
