// axzb calibrate-images MANIFEST [--output FILE] [--report DIR] [--holdout K] ...
#include <iostream>
#include <memory>

#include "axzb/app/image_calibration_json.h"
#include "axzb/app/image_dataset_io.h"
#include "axzb/app/image_files.h"
#include "axzb/app/image_report.h"
#include "axzb/app/text_files.h"
#include "axzb/images/named_options.h"
#include "axzb/images/pipeline.h"
#include "cli_common.h"

namespace axzb::cli {
namespace {

struct CalibrateImagesArgs {
  std::string manifest;
  std::string output = "-";
  std::string report;
  NamedImagePipelineOptions named;
  double homography_threshold = -1.0;  // < 0: the data set's or the default
  double magnification = ImageReportOptions().magnification;
};

int RunCalibrateImages(CalibrateImagesArgs args) {
  if (args.homography_threshold >= 0.0) args.named.homography_threshold_px = args.homography_threshold;
  args.named.caller = Caller::kCli;
  const StatusOr<ImagePipelineOptions> options = ToImagePipelineOptions(args.named);
  if (!options.ok()) return Fail(options.check.message);

  const StatusOr<ImageDataset> dataset = ReadImageDataset(args.manifest);
  if (!dataset.ok()) return Fail(dataset.check.message);
  const StatusOr<std::vector<cv::Mat>> images = LoadImages(dataset.value, options.value.threads);
  if (!images.ok()) return Fail(args.manifest + ": " + images.check.message);
  const ImageCalibrationResult result = CalibrateImages(dataset.value, images.value, options.value);
  if (!result.ok()) return Fail(args.manifest + ": " + result.message);
  for (const ImageStationReport& s : result.stations) {
    if (!s.used) std::cerr << "axzb: note: " << s.image << ": " << s.reason << "\n";
  }
  for (const std::string& w : result.warnings) std::cerr << "axzb: warning: " << w << "\n";
  if (!args.report.empty()) {
    ImageReportOptions report;
    report.magnification = args.magnification;
    const Check written = WriteImageReport(args.report, dataset.value, images.value, result, report);
    if (!written.ok()) return Fail(written.message);
  }
  const Check written = WriteTextFile(args.output, ImageCalibrationToJson(result));
  return written.ok() ? 0 : Fail(written.message);
}

}  // namespace

Command AddCalibrateImagesCommand(CLI::App* parent) {
  auto args = std::make_shared<CalibrateImagesArgs>();
  CLI::App* app = parent->add_subcommand(
      "calibrate-images",
      "images of a calibration target and the robot's poses in, X and Z out (the JSON manifest of docs/formats.md, "
      "industrial_calibration's cal_data.yaml, or a RWHEC directory)");
  app->add_option("manifest", args->manifest,
                  "the data set: a JSON manifest, a cal_data.yaml, or a RWHEC directory")
      ->required();
  app->add_option("--output,-o", args->output, "output JSON file (default: standard output)");
  app->add_option("--report", args->report,
                  "write pictures and summary.md into this folder (every image with its points and "
                  "reprojections, per-image errors, residuals over the image plane)");
  app->add_option("--holdout", args->named.base.holdout_folds,
                  "K-fold cross-validation: predict the target in the images left out of each fit "
                  "from their robot poses alone (K >= 2)");
  app->add_option("--holdout-seed", args->named.base.holdout_seed, "seed of the cross-validation's folds")
      ->capture_default_str();
  app->add_option("--detector", args->named.detector, "chessboard detector: classic (findChessboardCorners "
                  "+ cornerSubPix) or sb (findChessboardCornersSB)")
      ->capture_default_str();
  app->add_option("--homography-threshold", args->homography_threshold,
                  "reject a detection whose points stray from the target's plane by more than this, "
                  "px (0: no check; default: the data set's, else 3)");
  app->add_option("--intrinsics", args->named.intrinsics,
                  "what to refine of the camera with X and Z: auto (chosen by cross-validation on the "
                  "stations; the default for a camera calibrated from the images), refine (intrinsics and "
                  "distortion), refine-intrinsics (fx, fy, cx, cy only) or hold (the default for a given "
                  "camera)");
  app->add_flag("--refine-camera", args->named.refine_camera,
                "refine a given camera's intrinsics and distortion with X and Z (default: held); "
                "= --intrinsics refine for a given camera");
  app->add_flag("--fix-camera", args->named.fix_camera,
                "hold a camera calibrated from the images when refining X and Z (default: auto); "
                "= --intrinsics hold for a calibrated camera");
  app->add_option("--distortion", args->named.base.intrinsics.num_distortion,
                  "distortion coefficients when calibrating the camera: 0, 4, 5, 8, 12 or 14")
      ->capture_default_str();
  app->add_flag("--fix-k3", args->named.base.intrinsics.fix_k3, "hold k3 at 0 (few views rarely determine it)");
  app->add_flag("--zero-tangent", args->named.base.intrinsics.zero_tangent, "hold p1 = p2 = 0");
  app->add_option("--loss", args->named.loss, "loss of the refinement: huber (robust) or none (least squares)")
      ->capture_default_str();
  app->add_option("--threads", args->named.base.threads, "threads for detection, 0 = all cores")
      ->capture_default_str();
  app->add_option("--magnification", args->magnification, "report: residuals drawn this many times longer")
      ->capture_default_str();
  app->footer(
      "Setups (docs/formats.md): eye-in-hand: A_i = target_from_camera, X = camera_from_flange,\n"
      "Z = target_from_base; eye-to-hand: A_i = camera_from_target, X = target_from_flange,\n"
      "Z = camera_from_base; B_i = base_from_flange (the robot pose) in both.");
  return {app, [args] { return RunCalibrateImages(*args); }};
}

}  // namespace axzb::cli
