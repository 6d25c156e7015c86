"""OpenCV's calibrateRobotWorldHandEye on the same data, the OpenCV
mapping helpers, and the quaternion helpers."""
import math

import cv2
import numpy as np
import pytest

import axzb

CV_METHODS = {"shah": cv2.CALIB_ROBOT_WORLD_HAND_EYE_SHAH, "li": cv2.CALIB_ROBOT_WORLD_HAND_EYE_LI}


def _split(T):
    return [m[:3, :3].copy() for m in T], [m[:3, 3:4].copy() for m in T]


def _pose(R, t):
    m = np.eye(4)
    m[:3, :3] = R
    m[:3, 3] = np.ravel(t)
    return m


@pytest.mark.parametrize("method", ["shah", "li"])
def test_agrees_with_opencv_on_the_equation(method):
    # As reference/opencv_reference.h: handed our A_i, B_i as its
    # (world2cam, base2gripper), OpenCV solves A_i X = Z B_i as written and
    # returns our X as "base2world", our Z as "gripper2cam".
    sim = axzb.simulate(case=4, stations=15, seed=11)
    R_A, t_A = _split(sim.A)
    R_B, t_B = _split(sim.B)
    R_x, t_x, R_z, t_z = cv2.calibrateRobotWorldHandEye(R_A, t_A, R_B, t_B, method=CV_METHODS[method])
    r = axzb.calibrate(sim.A, sim.B, method=method)
    np.testing.assert_allclose(r.X, _pose(R_x, t_x), atol=1e-8, rtol=0)
    np.testing.assert_allclose(r.Z, _pose(R_z, t_z), atol=1e-7, rtol=0)


@pytest.mark.parametrize("method", ["shah", "li"])
def test_from_opencv_follows_the_frame_names(method):
    # Data in OpenCV's own convention (camera_from_world, flange_from_base):
    # from_opencv maps them onto A_i X = Z B_i, to_opencv maps X, Z back onto
    # base2world, gripper2cam; without noise both solve the same cell.
    sim = axzb.simulate(case=1, stations=10, seed=12)
    R_w2c, t_w2c = _split(np.linalg.inv(sim.A))
    R_b2g, t_b2g = _split(np.linalg.inv(sim.B))
    cv = cv2.calibrateRobotWorldHandEye(R_w2c, t_w2c, R_b2g, t_b2g, method=CV_METHODS[method])
    A, B = axzb.from_opencv(R_w2c, t_w2c, R_b2g, t_b2g)
    np.testing.assert_allclose(A, sim.A, atol=1e-9)
    np.testing.assert_allclose(B, sim.B, atol=1e-9)
    r = axzb.calibrate(A, B, method=method)
    out = axzb.to_opencv(r.X, r.Z)
    for k, v in zip(("R_base2world", "t_base2world", "R_gripper2cam", "t_gripper2cam"), cv):
        assert out[k].shape == v.shape
        np.testing.assert_allclose(out[k], v, atol=1e-6, err_msg=k)
    np.testing.assert_allclose(out["R_base2world"], sim.Z_true[:3, :3], atol=1e-9)
    np.testing.assert_allclose(out["R_gripper2cam"], sim.X_true[:3, :3], atol=1e-9)
    # (n, 3) translations too, and errors name the argument.
    A2, _ = axzb.from_opencv(np.array(R_w2c), np.array(t_w2c)[:, :, 0], R_b2g, t_b2g)
    np.testing.assert_array_equal(A2, A)
    with pytest.raises(ValueError, match="t_world2cam"):
        axzb.from_opencv(R_w2c, t_w2c[:-1], R_b2g, t_b2g)
    with pytest.raises(ValueError, match="R_world2cam has 10 poses, R_base2gripper 9"):
        axzb.from_opencv(R_w2c, t_w2c, R_b2g[:-1], t_b2g[:-1])


def test_quaternions_name_their_order():
    c, s = math.cos(math.pi / 4), math.sin(math.pi / 4)
    Rz90 = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    np.testing.assert_allclose(axzb.quaternion_to_matrix([0, 0, s, c], order="xyzw"), Rz90, atol=1e-15)
    np.testing.assert_allclose(axzb.quaternion_to_matrix([c, 0, 0, s], order="wxyz"), Rz90, atol=1e-15)
    np.testing.assert_allclose(axzb.matrix_to_quaternion(Rz90, order="xyzw"), [0, 0, s, c], atol=1e-15)
    np.testing.assert_allclose(axzb.matrix_to_quaternion(Rz90, order="wxyz"), [c, 0, 0, s], atol=1e-15)
    rng = np.random.default_rng(1)
    for _ in range(20):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        R = axzb.quaternion_to_matrix(q, order="wxyz")
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
        back = axzb.matrix_to_quaternion(R, order="wxyz")
        np.testing.assert_allclose(back, q if q[0] >= 0 else -q, atol=1e-12)
        # The other order is the same rotation with the components moved.
        np.testing.assert_allclose(axzb.quaternion_to_matrix(np.roll(q, -1), order="xyzw"), R, atol=1e-15)
        # cv2.Rodrigues agrees on the angle.
        rvec, _ = cv2.Rodrigues(R)
        assert abs(np.linalg.norm(rvec) - 2 * math.acos(min(1.0, abs(q[0])))) < 1e-9
    with pytest.raises(TypeError):
        axzb.quaternion_to_matrix([0, 0, 0, 1])  # no default order
    with pytest.raises(ValueError, match="order"):
        axzb.quaternion_to_matrix([0, 0, 0, 1], order="zyxw")
    with pytest.raises(ValueError, match=r"q: not a unit quaternion \(norm 2\); normalise it"):
        axzb.quaternion_to_matrix([0, 0, 0, 2], order="xyzw")
    with pytest.raises(ValueError, match="q: must be 4"):
        axzb.quaternion_to_matrix([0, 0, 1], order="xyzw")
    with pytest.raises(ValueError, match="R"):
        axzb.matrix_to_quaternion(np.diag([1.0, 1, -1]), order="xyzw")
