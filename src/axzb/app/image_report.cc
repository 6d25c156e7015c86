#include "axzb/app/image_report.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "axzb/core/so3.h"
#include "axzb/images/refine.h"

namespace axzb {

bool ImageReportOptions::IsValid(std::string* error) const {
  if (!(std::isfinite(magnification) && magnification > 0.0)) {
    *error = "report: magnification must be a finite number > 0";
    return false;
  }
  return true;
}

namespace {

const cv::Scalar kGreen(60, 200, 60), kRed(40, 40, 230), kYellow(0, 220, 255), kBlue(200, 120, 40),
    kGrey(160, 160, 160), kOrange(0, 140, 255), kWhite(255, 255, 255), kBlack(0, 0, 0);

std::string Format(const char* format, double a, double b = 0.0) {
  char text[128];
  std::snprintf(text, sizeof(text), format, a, b);
  return text;
}

cv::Mat Colour(const cv::Mat& image) {
  cv::Mat out;
  if (image.channels() == 1) {
    cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, out, cv::COLOR_BGRA2BGR);
  } else {
    out = image.clone();
  }
  if (out.depth() != CV_8U) out.convertTo(out, CV_8U);
  return out;
}

// Text with a dark outline, readable on any image.
void Label(cv::Mat& image, const std::string& text, cv::Point at, double scale, const cv::Scalar& colour) {
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, kBlack, 3, cv::LINE_AA);
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

// The file name part of `path`, for the picture's name.
std::string Stem(const std::string& path) {
  std::string name = std::filesystem::path(path).stem().string();
  for (char& c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) c = '_';
  }
  return name.empty() ? "image" : name;
}

Check Write(const std::string& path, const cv::Mat& image) {
  try {
    if (cv::imwrite(path, image)) return Check::Ok();
  } catch (const cv::Exception&) {
  }
  return Check::Fail(Status::kInvalidInput, "report: cannot write '" + path + "'");
}

// Predicted pixels of a station's detected points (empty when not detected).
std::vector<Eigen::Vector2d> Predicted(const ImageDataset& dataset, const ImageCalibrationResult& r,
                                       size_t i) {
  const TargetObservation& obs = r.observations[i];
  if (obs.size() == 0) return {};
  const StatusOr<std::vector<Eigen::Vector2d>> p =
      PredictPixels(r.setup, dataset.target, r.camera, r.X, r.Z,
                    dataset.stations[i].base_from_flange, obs.ids);
  return p.ok() ? p.value : std::vector<Eigen::Vector2d>();
}

cv::Mat StationPicture(const cv::Mat& image, const TargetObservation& obs,
                       const std::vector<Eigen::Vector2d>& predicted, const ImageStationReport& s,
                       double magnification) {
  cv::Mat out = Colour(image);
  const double scale = std::max(0.4, out.cols / 1600.0);
  const int size = std::max(3, static_cast<int>(std::lround(4 * scale)));
  // The residuals and reprojections first, the detected points on top, so
  // that no reprojection hides a detection.
  for (size_t k = 0; k < obs.size() && k < predicted.size(); ++k) {
    if (!predicted[k].allFinite()) continue;
    const cv::Point2d u(obs.pixels[k].x(), obs.pixels[k].y());
    const cv::Point2d p(predicted[k].x(), predicted[k].y());
    cv::line(out, u, u + magnification * (p - u), kYellow, 1, cv::LINE_AA);
    cv::circle(out, p, size + 2, kRed, 1, cv::LINE_AA);
  }
  for (size_t k = 0; k < obs.size(); ++k) {
    cv::drawMarker(out, cv::Point2d(obs.pixels[k].x(), obs.pixels[k].y()), kGreen, cv::MARKER_CROSS, 2 * size, 1,
                   cv::LINE_AA);
  }
  std::string verdict = s.used ? "used" : s.detected ? "left out" : "not detected";
  if (std::isfinite(s.reprojection_rms_px)) verdict += Format(", RMS %.2f px", s.reprojection_rms_px);
  if (std::isfinite(s.holdout_rms_px)) verdict += Format(", held out %.2f px", s.holdout_rms_px);
  Label(out, s.image + ": " + verdict, cv::Point(10, static_cast<int>(30 * scale) + 5), 0.7 * scale,
        s.used ? kWhite : kRed);
  Label(out, "green: detected, red: reprojected, yellow: residual x" + Format("%g", magnification),
        cv::Point(10, out.rows - 10), 0.5 * scale, kWhite);
  if (!s.used) {
    cv::rectangle(out, cv::Rect(0, 0, out.cols, out.rows), kRed, std::max(2, size));
    if (!s.reason.empty()) {
      Label(out, s.reason.substr(0, 120), cv::Point(10, static_cast<int>(60 * scale) + 5),
            0.5 * scale, kRed);
    }
  }
  return out;
}

// A bar chart of the per-image RMS (and held-out RMS).
cv::Mat ErrorChart(const ImageCalibrationResult& r) {
  const int n = static_cast<int>(r.stations.size());
  const int bar = std::clamp(900 / std::max(n, 1), 6, 40);
  const int left = 70, bottom = 60, top = 40, height = 360;
  const int width = left + n * bar + 30;
  cv::Mat chart(height + top + bottom, std::max(width, 400), CV_8UC3, kWhite);
  double top_value = 0.0;
  for (const ImageStationReport& s : r.stations) {
    if (std::isfinite(s.reprojection_rms_px)) top_value = std::max(top_value, s.reprojection_rms_px);
    if (std::isfinite(s.holdout_rms_px)) top_value = std::max(top_value, s.holdout_rms_px);
  }
  top_value = top_value > 0.0 ? 1.1 * top_value : 1.0;
  const auto y_of = [&](double v) { return top + height - static_cast<int>(height * v / top_value); };
  for (int k = 0; k <= 4; ++k) {
    const double v = top_value * k / 4.0;
    cv::line(chart, {left, y_of(v)}, {chart.cols - 10, y_of(v)}, cv::Scalar(225, 225, 225));
    cv::putText(chart, Format("%.2f", v), {5, y_of(v) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kBlack);
  }
  for (int i = 0; i < n; ++i) {
    const ImageStationReport& s = r.stations[i];
    const int x = left + i * bar;
    if (std::isfinite(s.reprojection_rms_px)) {
      cv::rectangle(chart, {x + 1, y_of(s.reprojection_rms_px)}, {x + bar / 2, y_of(0)},
                    s.used ? kBlue : kGrey, cv::FILLED);
    }
    if (std::isfinite(s.holdout_rms_px)) {
      cv::rectangle(chart, {x + bar / 2, y_of(s.holdout_rms_px)}, {x + bar - 1, y_of(0)}, kOrange,
                    cv::FILLED);
    }
    if (!s.detected) cv::putText(chart, "x", {x + bar / 4, y_of(0) - 3}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kRed);
    const int step = n <= 40 ? 1 : 5;
    if (i % step == 0) {
      // Centred under its bar.
      const std::string label = std::to_string(i);
      int baseline = 0;
      const cv::Size text = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.35, 1, &baseline);
      cv::line(chart, {x + bar / 2, y_of(0)}, {x + bar / 2, y_of(0) + 3}, kBlack);
      cv::putText(chart, label, {x + bar / 2 - text.width / 2, y_of(0) + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.35,
                  kBlack);
    }
  }
  cv::putText(chart, "reprojection RMS per image, px (blue: used, grey: left out, orange: held out, x: not detected)",
              {left, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.42, kBlack);
  cv::putText(chart, "station", {chart.cols / 2 - 20, chart.rows - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.45, kBlack);
  return chart;
}

// Every used residual at its place on the image plane, magnified, as an
// arrow from the detection towards the reprojection, with a scale bar.
cv::Mat ResidualField(const ImageDataset& dataset, const ImageCalibrationResult& r,
                      double magnification) {
  const double scale = std::min(1.0, 1200.0 / std::max(r.camera.width, 1));
  const int margin = 40;  // below the image plane: the scale bar
  cv::Mat field(std::max(1, static_cast<int>(r.camera.height * scale)) + margin,
                std::max(1, static_cast<int>(r.camera.width * scale)), CV_8UC3, kWhite);
  const int plane_height = field.rows - margin;
  cv::rectangle(field, cv::Rect(0, 0, field.cols, plane_height), kGrey, 1);
  for (size_t i = 0; i < r.stations.size(); ++i) {
    if (!r.stations[i].used) continue;
    const TargetObservation& obs = r.observations[i];
    const std::vector<Eigen::Vector2d> predicted = Predicted(dataset, r, i);
    for (size_t k = 0; k < obs.size() && k < predicted.size(); ++k) {
      if (!predicted[k].allFinite()) continue;
      const cv::Point2d u(scale * obs.pixels[k].x(), scale * obs.pixels[k].y());
      const cv::Point2d d(scale * magnification * (predicted[k].x() - obs.pixels[k].x()),
                          scale * magnification * (predicted[k].y() - obs.pixels[k].y()));
      cv::circle(field, u, 1, kGrey, cv::FILLED);
      const double length = std::hypot(d.x, d.y);
      if (length >= 4.0) {
        cv::arrowedLine(field, u, u + d, kBlue, 1, cv::LINE_AA, 0, std::min(0.3, 6.0 / length));
      } else {
        cv::line(field, u, u + d, kBlue, 1, cv::LINE_AA);
      }
    }
  }
  // A scale bar of a round number of pixels of residual, about twice the
  // reprojection RMS (and at most a quarter of the picture).
  double bar_px = 0.01;
  for (double candidate : {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0}) {
    if (candidate <= std::max(2.0 * r.reprojection_rms_px, 0.01) &&
        candidate * magnification * scale <= 0.25 * field.cols) {
      bar_px = candidate;
    }
  }
  const int bar = static_cast<int>(std::lround(bar_px * magnification * scale));
  const int y = field.rows - margin / 2;
  cv::arrowedLine(field, {10, y}, {10 + std::max(bar, 1), y}, kBlue, 2, cv::LINE_AA, 0,
                  std::min(0.3, 8.0 / std::max(bar, 1)));
  cv::putText(field, Format("%g px of residual", bar_px) + " (drawn x" + Format("%g", magnification) +
                         "; arrows point from the detection to the reprojection)",
              {20 + bar, y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, kBlack, 1, cv::LINE_AA);
  Label(field, "residuals x" + Format("%g", magnification) + " on the image plane", {10, 20}, 0.5, kWhite);
  return field;
}

// The length unit of the robot poses as far as the target's square says
// (the manifest does not name it): mm for squares of 1 to 500, m for 0.001
// to 0.5; empty otherwise.
std::string LengthUnit(const Target& target) {
  if (target.square >= 1.0 && target.square <= 500.0) return "mm";
  if (target.square >= 0.001 && target.square <= 0.5) return "m";
  return "";
}

std::string Matrix(const Rigid3& T) {
  std::string s;
  const Eigen::Matrix4d m = T.ToMatrix();
  for (int r = 0; r < 4; ++r) {
    s += "    [";
    for (int c = 0; c < 4; ++c) s += Format(c == 3 ? "%12.5f" : "%10.6f", m(r, c)) + (c < 3 ? ", " : "");
    s += "]\n";
  }
  return s;
}

}  // namespace

Check WriteImageReport(const std::string& dir, const ImageDataset& dataset,
                       const std::vector<cv::Mat>& images, const ImageCalibrationResult& r,
                       const ImageReportOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Check::Fail(Status::kInvalidOptions, error);
  if (!r.ok() || images.size() != r.stations.size() || r.observations.size() != r.stations.size()) {
    return Check::Fail(Status::kInvalidInput, "report: the result does not belong to these images");
  }
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(dir) / "images", ec);
  if (ec) return Check::Fail(Status::kInvalidInput, "report: cannot create '" + dir + "': " + ec.message());

  std::vector<std::string> pictures(r.stations.size());
  for (size_t i = 0; i < r.stations.size(); ++i) {
    char prefix[24];
    std::snprintf(prefix, sizeof(prefix), "%03zu_", i);
    pictures[i] = "images/" + std::string(prefix) + Stem(r.stations[i].image) + ".png";
    const cv::Mat picture = StationPicture(images[i], r.observations[i], Predicted(dataset, r, i),
                                           r.stations[i], options.magnification);
    const Check written = Write((std::filesystem::path(dir) / pictures[i]).string(), picture);
    if (!written.ok()) return written;
  }
  Check written = Write((std::filesystem::path(dir) / "errors.png").string(), ErrorChart(r));
  if (!written.ok()) return written;
  written = Write((std::filesystem::path(dir) / "residuals.png").string(),
                  ResidualField(dataset, r, options.magnification));
  if (!written.ok()) return written;

  const std::string unit = LengthUnit(dataset.target);
  const std::string unit_note =
      "lengths in the robot poses' unit" +
      (unit.empty() ? std::string()
                    : ", " + unit + " judging by the target's square of " + Format("%g", dataset.target.square));
  std::string md = "# Image calibration report\n\n";
  md += "Setup: **" + std::string(SetupToString(r.setup)) + "**, target: " + dataset.target.Describe() + ".\n";
  md += std::to_string(r.used_stations) + " of " + std::to_string(r.stations.size()) + " images used, " +
        std::to_string(r.used_points) + " points; reprojection RMS **" +
        Format("%.3f", r.reprojection_rms_px) + " px** (pixel noise about " +
        Format("%.3f", r.pixel_sigma) + " px per axis).\n";
  md += "\n## How good it is\n\n";
  if (r.holdout) {
    md += "- Held out (" + std::to_string(r.holdout->folds.size()) +
          "-fold cross-validation, each image predicted from its robot pose alone by a calibration "
          "made without it): **" + Format("%.3f", r.holdout->rms_px) + " px** RMS over " +
          std::to_string(r.holdout->num_points) +
          " points. This is the number that says whether the calibration holds in the rest of the workspace.\n";
  } else {
    md += "- No held-out error: run with `--holdout 5` to measure how well the calibration predicts images it "
          "was not made from.\n";
  }
  if (r.pnp_median_rms_px > 0.0) {
    md += "- The floor: PnP fits each image alone to a median RMS of **" + Format("%.3f", r.pnp_median_rms_px) +
          " px**; no calibration predicts an image better than its own detections allow. A held-out error "
          "within about 1.5x of it is as good as these images allow; several times it means the robot poses "
          "(or the camera model) are less accurate than the images.";
    if (r.holdout && r.holdout->rms_px > 0.0) {
      const double ratio = r.holdout->rms_px / r.pnp_median_rms_px;
      md += " Here: **" + Format("%.1fx", ratio) + "** the floor" +
            (ratio <= 1.5 ? " (as good as the images allow)." : ratio <= 4.0 ? " (the robot poses or the camera model limit it)." :
                                                                  " (far above it: see the warnings).");
    }
    md += "\n";
  }
  md += "\n## X and Z\n\n";
  const char* x_name = r.setup == CameraSetup::kEyeInHand ? "camera_from_flange" : "target_from_flange";
  const char* z_name = r.setup == CameraSetup::kEyeInHand ? "target_from_base" : "camera_from_base";
  md += "X = " + std::string(x_name) + ":\n\n" + Matrix(r.X) + "\nZ = " + z_name + ":\n\n" + Matrix(r.Z);
  const std::string u = unit.empty() ? "" : " " + unit;
  if (r.uncertainty) {
    md += "\nExpected errors (1 sigma, RMS over the three axes): X " +
          Format("%.3g deg", r.uncertainty->x_rotation_deg()) + " and " +
          Format("%.3g", r.uncertainty->x_translation()) + u + "; Z " +
          Format("%.3g deg", r.uncertainty->z_rotation_deg()) + " and " +
          Format("%.3g", r.uncertainty->z_translation()) + u + "; " + unit_note + ".\n";
    const Eigen::Vector4d& w = r.observability.worst_sigma;
    md += "Largest standard deviation along one direction: rotation of X " + Format("%.3g deg", w(0) * kDegPerRad) +
          ", translation of X " + Format("%.3g", w(1)) + u + ", rotation of Z " +
          Format("%.3g deg", w(2) * kDegPerRad) + ", translation of Z " + Format("%.3g", w(3)) + u +
          ". First order, the robot poses taken as exact: with robot errors the true errors are larger (the "
          "held-out error measures them).\n";
  }
  md += "\n### Pose-level starts\n\n";
  md += "Each start (a method on the pairs (A_i, B_i) of PnP and the robot poses) is scored by how well it "
        "reprojects the detections; the best are refined on the images and the lowest image cost kept.\n\n";
  md += "| method | pose residuals RMS | image RMS | refined | result |\n|---|---|---|---|---|\n";
  for (const PoseStart& start : r.starts) {
    if (!start.ok) {
      md += "| " + start.method + " | failed: " + start.message + " | | | |\n";
      continue;
    }
    md += "| " + start.method + " | " + Format("%.3g deg / %.3g", start.rms_rotation_deg, start.rms_translation) + u +
          " | " + (std::isfinite(start.image_rms_px) ? Format("%.3g px", start.image_rms_px) : "behind the camera") +
          " | " + (start.refined ? "yes" : "no") + " | " + (start.chosen ? "**chosen**" : "") + " |\n";
  }
  md += "\n## Camera\n\n";
  const char* refined_what = r.camera_refinement == CameraRefinement::kRefine ? ", intrinsics and distortion refined with X and Z"
                             : r.camera_refinement == CameraRefinement::kRefineIntrinsics
                                 ? ", intrinsics (fx, fy, cx, cy) refined with X and Z, distortion held"
                                 : ", held fixed";
  md += std::string(r.camera_calibrated ? "Calibrated from these images" : "Given") + refined_what + ": fx " +
        Format("%.2f, fy %.2f", r.camera.K(0, 0), r.camera.K(1, 1)) + ", cx " +
        Format("%.2f, cy %.2f", r.camera.K(0, 2), r.camera.K(1, 2)) + " px, dist [";
  for (size_t k = 0; k < r.camera.dist.size(); ++k) md += (k ? ", " : "") + Format("%.5g", r.camera.dist[k]);
  md += "], " + std::to_string(r.camera.width) + " x " + std::to_string(r.camera.height) + ".\n";
  if (r.camera_covariance.rows() >= 4) {
    md += "Standard deviations: fx " + Format("%.3g", std::sqrt(r.camera_covariance(0, 0))) + ", fy " +
          Format("%.3g", std::sqrt(r.camera_covariance(1, 1))) + ", cx " +
          Format("%.3g", std::sqrt(r.camera_covariance(2, 2))) + ", cy " +
          Format("%.3g", std::sqrt(r.camera_covariance(3, 3))) + " px.\n";
  }
  if (r.camera_choice) {
    const CameraRefinementChoice& c = *r.camera_choice;
    md += "\nWhat to refine was chosen by the data (`--intrinsics auto`): **" +
          std::string(CameraRefinementToString(c.chosen)) + "**: " + c.reason + ".\n";
    if (c.cross_validated) {
      md += "\n| candidate | held-out RMS (" + std::to_string(c.folds) + "-fold, on the stations of the fit) |\n|---|---|\n";
      for (const CameraRefinementCandidate& k : c.candidates) {
        md += "| " + std::string(CameraRefinementToString(k.refinement)) + " | " +
              (k.ok ? Format("%.3f px", k.holdout_rms_px) : "failed: " + k.message) +
              (k.refinement == c.chosen ? " (chosen)" : "") + " |\n";
      }
      md += "\nRefining absorbs what the robot poses get wrong into the lens model; holding trusts "
            "cv::calibrateCamera, which uses no robot pose. Give `--intrinsics refine`, `refine-intrinsics` or "
            "`hold` to override.\n";
    }
  }
  md += "\n## Images\n\n![per-image errors](errors.png)\n\n![residuals over the image plane](residuals.png)\n\n";
  md += "| # | image | used | points | RMS px | held out px | note |\n|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < r.stations.size(); ++i) {
    const ImageStationReport& st = r.stations[i];
    md += "| " + std::to_string(i) + " | [" + st.image + "](" + pictures[i] + ") | " + (st.used ? "yes" : "no") +
          " | " + std::to_string(st.num_points) + " | " +
          (std::isfinite(st.reprojection_rms_px) ? Format("%.3f", st.reprojection_rms_px) : "-") + " | " +
          (std::isfinite(st.holdout_rms_px) ? Format("%.3f", st.holdout_rms_px) : "-") + " | " + st.reason + " |\n";
  }
  if (!r.warnings.empty()) {
    md += "\n## Warnings\n\n";
    for (const std::string& w : r.warnings) md += "- " + w + "\n";
  }
  std::ofstream out(std::filesystem::path(dir) / "summary.md");
  out << md;
  out.close();
  if (!out) return Check::Fail(Status::kInvalidInput, "report: cannot write '" + dir + "/summary.md'");
  return Check::Ok();
}

}  // namespace axzb
