"""axzb: simultaneous robot-world and hand-eye calibration, A_i X = Z B_i.

    import axzb
    r = axzb.calibrate(A, B)          # A, B: (n, 4, 4), A_i X = Z B_i
    r.X, r.Z, r.uncertainty.covariance, r.warnings, r.to_dict()
    r = axzb.calibrate(A, B, x=targets, z=cameras)   # labelled: r.X["tag_0"], r.Z["cam_1"]

Frames (README, "The equation and the frames"): A_i = world_from_camera,
B_i = base_from_flange, X = camera_from_flange, Z = world_from_base; each
matrix [R t; 0 1] maps coordinates of the right-hand frame into the left one.
OpenCV's conventions: axzb.from_opencv / axzb.to_opencv. Quaternions:
axzb.quaternion_to_matrix / axzb.matrix_to_quaternion, order always named.

Everything is the C++ library's (the extension _axzb); this package only
re-exports it and assembles the manifest of calibrate_images from arrays.
Bad input raises ValueError with the library's one-line message.
"""

import os as _os

from . import _axzb
from ._axzb import (
    CalibrationResult,
    Camera,
    CellSimulation,
    Certificate,
    ImageCalibrationResult,
    LabelledCalibrationResult,
    Simulation,
    Uncertainty,
    calibrate,
    certify,
    cramer_rao_bound,
    from_opencv,
    matrix_to_quaternion,
    methods,
    quaternion_to_matrix,
    simulate,
    study,
    to_opencv,
)

__all__ = [
    "CalibrationResult",
    "Camera",
    "CellSimulation",
    "Certificate",
    "ImageCalibrationResult",
    "LabelledCalibrationResult",
    "Simulation",
    "Uncertainty",
    "calibrate",
    "calibrate_images",
    "certify",
    "check",
    "cramer_rao_bound",
    "from_opencv",
    "matrix_to_quaternion",
    "methods",
    "plan",
    "quaternion_to_matrix",
    "simulate",
    "study",
    "to_opencv",
    "update",
]


def _document(obj):
    # A result object (axzb.calibrate's) stands for its JSON output.
    return obj.to_dict() if hasattr(obj, "to_dict") else obj


def plan(input, *, count=None, criterion="a", robot=None, samples=None, seed=None,
         exchange_passes=None, order_path=False, guard_rounds=None):
    """The next best stations (axzb plan; README, "Planning stations").

    input: the plan document as a dict or a JSON file path: "X", "Z" (a
    current estimate or a guess, 4x4), "noise" (as calibrate's, required),
    optionally "pairs" already measured, and "candidates" (flange poses
    base_from_flange, 4x4) or "robot" ("puma560", "ur5" or a DH table) with
    "samples" and "seed"; with "setup", "camera" and "target" only
    candidates with the whole target in view are used.
    count: stations to choose (default: the input's "count", else 10);
    criterion: "a" (normalised trace of the covariance) or "d" (log det);
    robot, samples, seed override the input's.
    Returns the CLI's JSON output as a dict: "stations" in the order to
    visit, each {"index", "robot", "expected": {"X": {"rotation_deg",
    "translation"}, "Z": {...}}}. Bad input raises ValueError.
    """
    extra = {}
    if exchange_passes is not None:
        extra["exchange_passes"] = exchange_passes
    if guard_rounds is not None:
        extra["guard_rounds"] = guard_rounds
    return _axzb._plan(input, count=count, criterion=criterion, robot=robot, samples=samples,
                       seed=seed, order_path=order_path, **extra)


def check(calibration, data, *, alpha=None):
    """Do new stations still agree with a calibration? (axzb check)

    calibration: what axzb.calibrate returned (or its to_dict(), or the
    JSON file calibrate wrote), with its uncertainty (method "ml");
    data: new pairs in calibrate's input format (a dict or a file path), with
    a noise model unless the calibration has one.
    Returns the CLI's JSON output as a dict with "consistent" (False: the
    calibration no longer holds; the CLI's exit status 3), "verdict" in
    plain words, the estimated change of X and of Z with their tests,
    per-station verdicts under "stations", and "warnings".
    """
    extra = {} if alpha is None else {"alpha": alpha}
    return _axzb._check(_document(calibration), _document(data), **extra)


def update(calibration, data):
    """Add stations to a calibration without solving again (axzb update).

    The arguments as for check; returns the updated calibration (the CLI's
    JSON output as a dict), which check and update read again.
    """
    return _axzb._update(_document(calibration), _document(data))


def calibrate_images(manifest=None, *, images=None, robot=None, target=None, setup=None,
                     camera=None, base_dir=None, **options):
    """Images in, calibration out (axzb calibrate-images).

    Either a data set:
      manifest: a path (a JSON manifest of docs/formats.md, industrial_calibration's
        cal_data.yaml, or a RWHEC directory), or the manifest as a dict (its
        image paths relative to base_dir, default the current directory);
    or the data directly:
      images: a list of uint8 numpy images (h, w) or (h, w, c), one per station;
      robot: (n, 4, 4) flange poses base_from_flange, one per image;
      target: the manifest's target dict, e.g. {"type": "chessboard", "cols": 9,
        "rows": 6, "square": 25.0} or {"type": "charuco", "squares_x": 5,
        "squares_y": 7, "square": 36.2, "marker": 18.3, "dictionary": "DICT_6X6_250"};
      setup: "eye-in-hand" or "eye-to-hand";
      camera: None (calibrated from the images) or {"K": 3x3, "dist": [...],
        "image_size": [w, h]}.

    options (as the CLI's): holdout=K (K-fold cross-validation), holdout_seed,
    detector="classic"|"sb", homography_threshold (px; None: the data set's or
    the default), intrinsics="auto"|"refine"|"refine-intrinsics"|"hold" (what
    to refine of the camera with X and Z; None: "auto" for a camera calibrated
    from the images, chosen by cross-validation, "hold" for a given one),
    refine_camera (a given camera: intrinsics="refine"), fix_camera (a
    calibrated camera: intrinsics="hold"), distortion (0, 4, 5, 8, 12, 14),
    fix_k3, zero_tangent, loss="huber"|"none", threads (0: all cores).

    Returns an axzb.ImageCalibrationResult: X, Z (their meaning per setup:
    eye-in-hand X = camera_from_flange, Z = target_from_base; eye-to-hand
    X = target_from_flange, Z = camera_from_base), camera (K, dist,
    image_size), stations (per-image errors), camera_refinement and intrinsics
    (what was refined of the camera and, with "auto", why), to_dict() equal
    to the CLI's JSON. Raises ValueError with the library's one-line message,
    also when the stations do not determine X and Z ("the translation of X
    along the optical axis is not determined (...): the stations have only 2
    distinct flange orientations ...") or the refinement did not converge.
    """
    if images is None:
        if manifest is None:
            raise ValueError("calibrate_images: give a manifest (path or dict), or images, robot, target and setup")
        if isinstance(manifest, (str, _os.PathLike)):
            return _axzb._calibrate_images(_os.fspath(manifest), **options)
        return _axzb._calibrate_images(manifest, base_dir=base_dir, **options)
    if manifest is not None:
        raise ValueError("calibrate_images: give a manifest or images, not both")
    if robot is None or target is None or setup is None:
        raise ValueError("calibrate_images: images need robot, target and setup")
    images = list(images)
    robot = [getattr(pose, "tolist", lambda p=pose: p)() for pose in robot]
    built = {
        "setup": setup,
        "target": target,
        "stations": [{"image": "images[%d]" % i, "robot": pose} for i, pose in enumerate(robot)],
    }
    if camera is not None:
        built["camera"] = {k: getattr(v, "tolist", lambda v=v: v)() for k, v in dict(camera).items()}
    return _axzb._calibrate_images(built, base_dir="", images=images, **options)
