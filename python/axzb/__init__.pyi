"""axzb: simultaneous robot-world and hand-eye calibration, A_i X = Z B_i."""
from os import PathLike
from typing import Any, Optional, Sequence, Union

import numpy.typing as npt

from ._axzb import (
    CalibrationResult as CalibrationResult,
    Camera as Camera,
    CellSimulation as CellSimulation,
    Certificate as Certificate,
    ImageCalibrationResult as ImageCalibrationResult,
    LabelledCalibrationResult as LabelledCalibrationResult,
    Simulation as Simulation,
    Uncertainty as Uncertainty,
    calibrate as calibrate,
    certify as certify,
    cramer_rao_bound as cramer_rao_bound,
    from_opencv as from_opencv,
    matrix_to_quaternion as matrix_to_quaternion,
    methods as methods,
    quaternion_to_matrix as quaternion_to_matrix,
    simulate as simulate,
    study as study,
    to_opencv as to_opencv,
)


def plan(input: Union[str, PathLike, dict], *, count: Optional[int] = None, criterion: str = "a",
         robot: Optional[str] = None, samples: Optional[int] = None, seed: Optional[int] = None,
         exchange_passes: Optional[int] = None, order_path: bool = False,
         guard_rounds: Optional[int] = None) -> dict[str, Any]:
    """The next best stations (axzb plan): the CLI's JSON output as a dict."""

def check(calibration: Union[str, PathLike, dict, CalibrationResult], data: Union[str, PathLike, dict], *,
          alpha: Optional[float] = None) -> dict[str, Any]:
    """New stations against a calibration (axzb check): "consistent", "verdict", the changes of X and Z."""

def update(calibration: Union[str, PathLike, dict, CalibrationResult],
           data: Union[str, PathLike, dict]) -> dict[str, Any]:
    """Stations added to a calibration by the incremental update (axzb update)."""

def calibrate_images(manifest: Union[str, PathLike, dict, None] = None, *,
                     images: Optional[Sequence[npt.NDArray[Any]]] = None,
                     robot: Optional[npt.ArrayLike] = None, target: Optional[dict] = None,
                     setup: Optional[str] = None, camera: Optional[dict] = None,
                     base_dir: Optional[str] = None, holdout: int = 0, holdout_seed: int = 1,
                     detector: str = "classic", homography_threshold: Optional[float] = None,
                     refine_camera: bool = False, fix_camera: bool = False,
                     intrinsics: Optional[str] = None, distortion: int = 5,
                     fix_k3: bool = False, zero_tangent: bool = False, loss: str = "huber",
                     threads: int = 0) -> ImageCalibrationResult:
    """Images in, calibration out (axzb calibrate-images); see the docstring."""
