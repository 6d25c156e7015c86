// The pictures of `calibrate-images --report DIR` (docs/formats.md): what a
// person looks at to judge an image calibration.
//
// Written into DIR (created if needed):
//  - images/NNN_<name>.png: every image with its detected points (green
//    crosses, drawn last so that nothing hides them), their reprojections
//    under the final X, Z and camera (red circles around them) and the
//    residuals drawn `magnification` times longer (yellow), the station's
//    verdict and RMS in the corner; stations not used are framed in red
//    with their reason;
//  - errors.png: the reprojection RMS of every image (blue: used, grey: left
//    out), with its held-out RMS (orange) after a cross-validation, each
//    station's number centred under its bars;
//  - residuals.png: every used residual at its place on the image plane,
//    magnified, as an arrow from the detection to the reprojection, with a
//    scale bar in pixels, so that a pattern (a lens model that does not
//    fit, a wrong principal point) shows as a field rather than noise;
//  - summary.md: the setup; how good the result is (the held-out error
//    beside its floor, PnP's fit of each image alone); X and Z with their
//    expected errors in degrees and the robot poses' length unit; the
//    pose-level starts and which was refined; the camera, what was refined
//    of it and, when the data chose (--intrinsics auto), why, with each
//    candidate's cross-validated error; the per-image figures; the
//    warnings; the pictures.
#ifndef AXZB_APP_IMAGE_REPORT_H_
#define AXZB_APP_IMAGE_REPORT_H_

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "axzb/core/status.h"
#include "axzb/images/dataset.h"
#include "axzb/images/pipeline.h"

namespace axzb {

struct ImageReportOptions {
  // The residuals are drawn this many times longer.
  double magnification = 20.0;
  bool IsValid(std::string* error) const;
};

// `result` must be ok(), computed from `dataset` and `images`.
Check WriteImageReport(const std::string& dir, const ImageDataset& dataset,
                       const std::vector<cv::Mat>& images, const ImageCalibrationResult& result,
                       const ImageReportOptions& options = {});

}  // namespace axzb

#endif  // AXZB_APP_IMAGE_REPORT_H_
