"""Type stubs of the compiled core of axzb (see axzb/__init__.pyi)."""
from os import PathLike
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
NoiseDict = dict  # {"A": {"rotation_deg": float, "translation": float}, "B": {...}}

class Uncertainty:
    """First-order uncertainty of (X, Z): X' = (R_X Exp(w_X), t_X + v_X), likewise Z."""
    @property
    def covariance(self) -> npt.NDArray[np.float64]: """(12, 12), order (w_X, v_X, w_Z, v_Z), rotations in radians."""
    @property
    def x_rotation_deg(self) -> float: """Expected RMS rotation error of X, degrees."""
    @property
    def x_translation(self) -> float: """Expected RMS translation error of X, the data's unit."""
    @property
    def z_rotation_deg(self) -> float: """Expected RMS rotation error of Z, degrees."""
    @property
    def z_translation(self) -> float: """Expected RMS translation error of Z, the data's unit."""
    @property
    def expected_paper_error(self) -> float: """Expected ||X^-X||_F^2 + ||Z^-Z||_F^2, first order."""

class Certificate:
    """Certificate of global optimality of the chordal cost C(X, Z) (docs/formats.md)."""
    @property
    def certified(self) -> bool: """True only when objective - lower_bound <= 1e-6 max(1, |objective|)."""
    @property
    def objective(self) -> float: """C at X, Z."""
    @property
    def lower_bound(self) -> float: """A proven lower bound of C over all rigid X, Z."""
    @property
    def gap(self) -> float: """objective - lower_bound."""
    @property
    def X(self) -> npt.NDArray[np.float64]: """(4, 4) the minimizer certified (or the best found)."""
    @property
    def Z(self) -> npt.NDArray[np.float64]: """(4, 4) the minimizer certified (or the best found)."""
    @property
    def seconds(self) -> float: """Wall time of the certificate."""
    @property
    def source(self) -> str: """'candidate' or 'relaxation'."""
    @property
    def fast_path_certified(self) -> bool: """Certified at the candidate, without the relaxation."""
    @property
    def relaxation_solved(self) -> bool: """Whether the SDP relaxation ran."""
    @property
    def rotation_weight(self) -> float: """w_R of C."""
    @property
    def translation_weight(self) -> float: """w_t of C."""
    @property
    def noise_estimated(self) -> bool: """The weights come from the noise estimated at the candidate."""

class CalibrationResult:
    """The result of axzb.calibrate (the CLI's JSON output, as attributes)."""
    @property
    def X(self) -> npt.NDArray[np.float64]: """(4, 4) X = camera_from_flange."""
    @property
    def Z(self) -> npt.NDArray[np.float64]: """(4, 4) Z = world_from_base."""
    @property
    def method(self) -> str: """The method that ran."""
    @property
    def status(self) -> str: """'ok'."""
    @property
    def residuals(self) -> dict: """{'rotation_deg': (n,), 'translation': (n,), 'rms_rotation_deg', 'rms_translation'}."""
    @property
    def warnings(self) -> list[str]: """Plain-words warnings."""
    @property
    def diagnostics(self) -> dict: """The JSON key 'diagnostics'."""
    @property
    def uncertainty(self) -> Optional[Uncertainty]: """ml only; None otherwise."""
    @property
    def inliers(self) -> Optional[npt.NDArray[np.bool_]]: """robust=True: one flag per pair."""
    @property
    def summary(self) -> dict[str, float]: """The solver's summary fields (JSON 'info')."""
    @property
    def solve_seconds(self) -> float: """Wall time of the solve alone."""
    @property
    def certificate(self) -> Optional[Certificate]: """certify=True: the certificate; else None."""
    def to_json(self) -> str: """The CLI's JSON output as text."""
    def to_dict(self) -> dict[str, Any]: """The CLI's JSON output as a dict."""

class LabelledCalibrationResult:
    """The result of axzb.calibrate with x=, z= labels: every X and Z of a cell."""
    @property
    def X(self) -> dict[str, npt.NDArray[np.float64]]: """Label -> (4, 4) X."""
    @property
    def Z(self) -> dict[str, npt.NDArray[np.float64]]: """Label -> (4, 4) Z."""
    @property
    def x_labels(self) -> list[str]: """The X labels, in order of first use."""
    @property
    def z_labels(self) -> list[str]: """The Z labels, in order of first use."""
    @property
    def method(self) -> str: """The method that ran: 'ml'."""
    @property
    def status(self) -> str: """'ok'."""
    @property
    def uncertainty(self) -> Optional[dict[str, Any]]: """{'X': {label: {...}}, 'Z': {...}, 'covariance', 'covariance_blocks'}."""
    @property
    def residuals(self) -> dict: """{'rotation_deg': (n,), 'translation': (n,), 'rms_rotation_deg', 'rms_translation'}."""
    @property
    def graph(self) -> dict[str, Any]: """{'edges': [...], 'components': [...]}."""
    @property
    def pooling(self) -> dict[str, Any]: """{'rigid_cell', 'rotation_deg', 'translation'}; pooled: 'rounds', 'pairs'."""
    @property
    def warnings(self) -> list[str]: """Plain-words warnings."""
    @property
    def solve_seconds(self) -> float: """Wall time of the solve."""
    def to_json(self) -> str: """The CLI's JSON output as text."""
    def to_dict(self) -> dict[str, Any]: """The CLI's JSON output as a dict."""

class CellSimulation:
    """A simulated cell of several cameras and targets, labelled, with the truth; mm."""
    @property
    def A(self) -> npt.NDArray[np.float64]: """(n, 4, 4) A_m."""
    @property
    def B(self) -> npt.NDArray[np.float64]: """(n, 4, 4) base_from_flange."""
    @property
    def x(self) -> list[str]: """The X label of every measurement."""
    @property
    def z(self) -> list[str]: """The Z label of every measurement."""
    @property
    def noise(self) -> Optional[dict[str, Any]]: """The noise model, as calibrate's noise= (with per_label)."""
    @property
    def X_true(self) -> dict[str, npt.NDArray[np.float64]]: """Label -> (4, 4) the true X."""
    @property
    def Z_true(self) -> dict[str, npt.NDArray[np.float64]]: """Label -> (4, 4) the true Z."""
    @property
    def station(self) -> list[int]: """The station of every measurement."""
    @property
    def weak(self) -> list[bool]: """Per measurement: its camera-target pair is weak."""
    def to_json(self) -> str: """The output of axzb simulate --cameras K --targets T."""
    def to_dict(self) -> dict[str, Any]: """The output of axzb simulate --cameras K --targets T as a dict."""

class Simulation:
    """Simulated data of the paper's experiment, with the truth."""
    @property
    def A(self) -> npt.NDArray[np.float64]: """(n, 4, 4) world_from_camera."""
    @property
    def B(self) -> npt.NDArray[np.float64]: """(n, 4, 4) base_from_flange."""
    @property
    def noise(self) -> Optional[NoiseDict]: """The noise model, as calibrate's noise=."""
    @property
    def X_true(self) -> npt.NDArray[np.float64]: """(4, 4) true camera_from_flange."""
    @property
    def Z_true(self) -> npt.NDArray[np.float64]: """(4, 4) true world_from_base."""
    @property
    def joints(self) -> list[npt.NDArray[np.float64]]: """Joint vectors, radians."""
    @property
    def outliers(self) -> list[bool]: """Per pair, True where replaced by a gross outlier."""
    def to_json(self) -> str: """The output of axzb simulate."""
    def to_dict(self) -> dict[str, Any]: """The output of axzb simulate as a dict."""

class Camera:
    """OpenCV's pinhole camera model."""
    @property
    def K(self) -> npt.NDArray[np.float64]: """(3, 3) intrinsics, pixels."""
    @property
    def dist(self) -> npt.NDArray[np.float64]: """Distortion coefficients, OpenCV's order."""
    @property
    def image_size(self) -> Tuple[int, int]: """(width, height)."""

class ImageCalibrationResult:
    """The result of axzb.calibrate_images (the CLI's calibrate-images JSON)."""
    @property
    def setup(self) -> str: """'eye-in-hand' or 'eye-to-hand'."""
    @property
    def X(self) -> npt.NDArray[np.float64]: """(4, 4) camera_from_flange (eye-in-hand) or target_from_flange."""
    @property
    def Z(self) -> npt.NDArray[np.float64]: """(4, 4) target_from_base (eye-in-hand) or camera_from_base."""
    @property
    def camera(self) -> Camera: """The camera the result was computed with."""
    @property
    def reprojection_rms_px(self) -> float: """RMS over the used points, pixels."""
    @property
    def stations(self) -> list[dict[str, Any]]: """Per station: image, detected, used, reason, reprojection_rms_px, ..."""
    @property
    def camera_refinement(self) -> str: """'refine', 'refine-intrinsics' or 'hold'."""
    @property
    def intrinsics(self) -> dict[str, Any]: """The choice of what to refine (JSON key 'intrinsics')."""
    @property
    def warnings(self) -> list[str]: ...
    @property
    def uncertainty(self) -> Optional[Uncertainty]: ...
    def to_json(self) -> str: """The CLI's calibrate-images JSON as text."""
    def to_dict(self) -> dict[str, Any]: """The CLI's calibrate-images JSON as a dict."""

def methods() -> list[str]:
    """The method names of `axzb calibrate --method`."""

def calibrate(A: ArrayLike, B: ArrayLike, method: str = "ml", noise: Optional[NoiseDict] = None,
              robust: bool = False, invert_A: bool = False, invert_B: bool = False, repeat: int = 1,
              certify: bool = False, mpso_seed: int = 1, mpso_particles: int = 20, mpso_swarms: int = 8,
              mpso_iterations: int = 100, mpso_threads: int = 0, mpso_polish: bool = True,
              mpso_range_tx: Optional[Tuple[float, float]] = None,
              mpso_range_tz: Optional[Tuple[float, float]] = None,
              x: Optional[Sequence[str]] = None,
              z: Optional[Sequence[str]] = None,
              rigid_cell: bool = False) -> Union[CalibrationResult, LabelledCalibrationResult]:
    """Solve A_i X = Z B_i; A, B: (n, 4, 4); x, z: one label per pair (labelled unknowns); rigid_cell: the strict
    model for labelled unknowns (default: partial pooling). ValueError on bad input."""

def certify(A: ArrayLike, B: ArrayLike, X: ArrayLike, Z: ArrayLike, noise: Optional[NoiseDict] = None,
            search: bool = True) -> Certificate:
    """Certify the global optimality of the chordal cost at (X, Z); search=False: the candidate alone."""

def cramer_rao_bound(A: ArrayLike, B: ArrayLike, X: ArrayLike, Z: ArrayLike,
                     noise: NoiseDict) -> Uncertainty:
    """The Cramer-Rao bound at the truth X, Z on noise-free pairs A, B."""

def simulate(case: int = 4, stations: int = 10, seed: int = 1, noise: str = "uniform",
             rotation_sigma_deg: float = ..., translation_sigma: float = ...,
             robot: str = "puma560", outliers: float = 0.0, outlier_seed: int = 1, cameras: int = 0,
             targets: int = 0, setup: str = "eye-to-hand", pair_fraction: float = ..., visibility: float = ...,
             weak_pairs: float = ..., weak_stations: float = ..., weak_spread_deg: float = ...,
             camera_noise_ratio: float = ..., nonrigid_deg: float = 0.0,
             nonrigid_translation: float = 0.0) -> Union[Simulation, CellSimulation]:
    """The paper's PUMA 560 experiment, truth included; cameras/targets > 0: a CellSimulation."""

def study(trials: int = 200, stations: Sequence[int] = ..., methods: Optional[Sequence[str]] = None,
          cases: Sequence[int] = (1, 2, 3, 4), noise: str = "uniform", seed: int = 1,
          threads: int = 0, out: Optional[str] = None) -> dict[str, Any]:
    """The paper's experiment: rows, summary, results_csv, summary_md, wall_seconds."""

def from_opencv(R_world2cam: ArrayLike, t_world2cam: ArrayLike, R_base2gripper: ArrayLike,
                t_base2gripper: ArrayLike) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """cv2.calibrateRobotWorldHandEye's inputs -> (A, B)."""

def to_opencv(X: ArrayLike, Z: ArrayLike) -> dict[str, npt.NDArray[np.float64]]:
    """X, Z -> R_base2world, t_base2world (= Z), R_gripper2cam, t_gripper2cam (= X)."""

def quaternion_to_matrix(q: ArrayLike, order: str) -> npt.NDArray[np.float64]:
    """Unit quaternion -> (3, 3); order "xyzw" or "wxyz" (required)."""

def matrix_to_quaternion(R: ArrayLike, order: str) -> npt.NDArray[np.float64]:
    """(3, 3) rotation -> unit quaternion (4,), w >= 0; order "xyzw" or "wxyz" (required)."""

def _calibrate_images(manifest: Any, base_dir: Optional[str] = None, images: Optional[Sequence[Any]] = None,
                      **options: Any) -> ImageCalibrationResult: ...
def _plan(input: Any, count: Optional[int] = None, criterion: str = "a", robot: Optional[str] = None,
          samples: Optional[int] = None, seed: Optional[int] = None, exchange_passes: int = ...,
          order_path: bool = False, guard_rounds: int = ...) -> dict[str, Any]: ...
def _check(calibration: Any, data: Any, alpha: float = ...) -> dict[str, Any]: ...
def _update(calibration: Any, data: Any) -> dict[str, Any]: ...
def _time_calibrate(A: ArrayLike, B: ArrayLike, method: str = "ml", noise: Optional[NoiseDict] = None,
                    repeat: int = 1000) -> float: ...
