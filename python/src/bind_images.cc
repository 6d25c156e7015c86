// axzb.calibrate_images: the image pipeline (images/pipeline.h) on a data
// set read by the app layer (app/image_dataset_io.h, app/image_files.h), or
// on images given as numpy arrays with a manifest built by
// python/axzb/__init__.py.
#include <filesystem>
#include <sstream>

#include <opencv2/core.hpp>

#include "axzb/app/image_calibration_json.h"
#include "axzb/app/image_dataset_io.h"
#include "axzb/app/image_files.h"
#include "axzb/app/image_manifest.h"
#include "axzb/images/named_options.h"
#include "axzb/images/pipeline.h"
#include "axzb/images/setup.h"
#include "bindings.h"
#include "convert.h"

namespace axzb::python {
namespace {

struct PyImageCalibration {
  ImageCalibrationResult result;
};

ImagePipelineOptions ToImageOptions(int holdout, uint64_t holdout_seed, const std::string& detector,
                                    std::optional<double> homography_threshold, bool refine_camera,
                                    bool fix_camera, const std::optional<std::string>& intrinsics, int distortion,
                                    bool fix_k3, bool zero_tangent, const std::string& loss, int threads) {
  NamedImagePipelineOptions named;
  named.caller = Caller::kPython;
  named.intrinsics = intrinsics.value_or("");
  named.base.holdout_folds = holdout;
  named.base.holdout_seed = holdout_seed;
  named.base.intrinsics.num_distortion = distortion;
  named.base.intrinsics.fix_k3 = fix_k3;
  named.base.intrinsics.zero_tangent = zero_tangent;
  named.base.threads = threads;
  named.detector = detector;
  named.loss = loss;
  named.homography_threshold_px = homography_threshold;
  named.refine_camera = refine_camera;
  named.fix_camera = fix_camera;
  const StatusOr<ImagePipelineOptions> options = ToImagePipelineOptions(named);
  ThrowIfFailed(options.check);
  return options.value;
}

// An 8-bit image (h, w), (h, w, 1), (h, w, 3) or (h, w, 4) -> a cv::Mat copy.
cv::Mat ToMat(py::handle obj, size_t i) {
  const std::string where = "images[" + std::to_string(i) + "]";
  if (!py::isinstance<py::array>(obj) ||
      !py::reinterpret_borrow<py::array>(obj).dtype().is(py::dtype::of<uint8_t>())) {
    throw py::value_error(where + ": must be an 8-bit (uint8) numpy image of shape (h, w) or (h, w, c)");
  }
  const auto a = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(obj);
  const int channels = a.ndim() == 2 ? 1 : (a.ndim() == 3 ? static_cast<int>(a.shape(2)) : 0);
  if (channels != 1 && channels != 3 && channels != 4) {
    throw py::value_error(where + ": must have shape (h, w), (h, w, 1), (h, w, 3) or (h, w, 4)");
  }
  const cv::Mat view(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), CV_8UC(channels),
                     const_cast<uint8_t*>(a.data()));
  return view.clone();
}

PyImageCalibration RunImagePipeline(const ImageDataset& dataset, const std::vector<cv::Mat>& images,
                       const ImagePipelineOptions& options, const std::string& name) {
  PyImageCalibration out;
  {
    py::gil_scoped_release release;
    out.result = CalibrateImages(dataset, images, options);
  }
  if (!out.result.ok()) throw py::value_error(name + ": " + out.result.message);
  return out;
}

}  // namespace

void BindImages(py::module_& m) {
  py::class_<CameraModel>(m, "Camera", "OpenCV's pinhole camera model (as cv::projectPoints reads it).")
      .def_property_readonly("K", [](const CameraModel& c) { return c.K; }, "(3, 3) intrinsics, pixels")
      .def_property_readonly("dist", [](const CameraModel& c) { return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(c.dist.data(), c.dist.size())); },
                             "distortion coefficients in OpenCV's order (k1, k2, p1, p2, k3, ...)")
      .def_property_readonly("image_size", [](const CameraModel& c) { return py::make_tuple(c.width, c.height); },
                             "(width, height), pixels")
      .def("__repr__", [](const CameraModel& c) {
        std::ostringstream s;
        s << "<axzb.Camera fx " << c.K(0, 0) << ", fy " << c.K(1, 1) << ", cx " << c.K(0, 2) << ", cy "
          << c.K(1, 2) << ", " << c.dist.size() << " distortion coefficients, " << c.width << " x "
          << c.height << ">";
        return s.str();
      });

  py::class_<PyImageCalibration>(m, "ImageCalibrationResult",
                                 "The result of axzb.calibrate_images (the CLI's calibrate-images JSON, "
                                 "as attributes).")
      .def_property_readonly("setup", [](const PyImageCalibration& r) { return SetupToString(r.result.setup); },
                             "'eye-in-hand' or 'eye-to-hand'")
      .def_property_readonly("X", [](const PyImageCalibration& r) { return r.result.X.ToMatrix(); },
                             "(4, 4): eye-in-hand camera_from_flange; eye-to-hand target_from_flange")
      .def_property_readonly("Z", [](const PyImageCalibration& r) { return r.result.Z.ToMatrix(); },
                             "(4, 4): eye-in-hand target_from_base; eye-to-hand camera_from_base")
      .def_property_readonly("camera", [](const PyImageCalibration& r) { return r.result.camera; },
                             "the camera model the result was computed with (given or calibrated)")
      .def_property_readonly("reprojection_rms_px", [](const PyImageCalibration& r) { return r.result.reprojection_rms_px; },
                             "RMS reprojection error over the used points, pixels")
      .def_property_readonly("stations", [](const PyImageCalibration& r) {
        return py::object(JsonLoads(ImageCalibrationToJson(r.result))["stations"]);
      }, "one dict per station, in order (image, detected, used, reason, num_points, "
         "reprojection_rms_px, ...), as the JSON key 'stations'")
      .def_property_readonly("camera_refinement", [](const PyImageCalibration& r) {
        return CameraRefinementToString(r.result.camera_refinement);
      }, "what the refinement did with the camera: 'refine' (intrinsics and distortion), "
         "'refine-intrinsics' or 'hold'")
      .def_property_readonly("intrinsics", [](const PyImageCalibration& r) {
        return py::object(JsonLoads(ImageCalibrationToJson(r.result))["intrinsics"]);
      }, "the choice of what to refine, as the JSON key 'intrinsics': 'refinement', 'chosen_by' "
         "('cross-validation', 'fallback' or 'option'), with intrinsics='auto' the 'reason' and each "
         "candidate's cross-validated 'holdout_rms_px'")
      .def_property_readonly("warnings", [](const PyImageCalibration& r) { return r.result.warnings; })
      .def_property_readonly("uncertainty", [](const PyImageCalibration& r) { return r.result.uncertainty; },
                             "axzb.Uncertainty of (X, Z) from the refinement on the images")
      .def("to_json", [](const PyImageCalibration& r) { return ImageCalibrationToJson(r.result); },
           "the CLI's calibrate-images JSON output, as text")
      .def("to_dict", [](const PyImageCalibration& r) { return JsonLoads(ImageCalibrationToJson(r.result)); },
           "the CLI's calibrate-images JSON output as a dict")
      .def("__repr__", [](const PyImageCalibration& r) {
        std::ostringstream s;
        s.precision(4);
        s << "<axzb.ImageCalibrationResult " << SetupToString(r.result.setup) << ", "
          << r.result.used_stations << " of " << r.result.stations.size() << " stations used, "
          << "reprojection RMS " << r.result.reprojection_rms_px << " px, "
          << r.result.warnings.size() << " warnings>";
        return s.str();
      });

  m.def(
      "_calibrate_images",
      [](py::object manifest, std::optional<std::string> base_dir, py::object images, int holdout,
         uint64_t holdout_seed, const std::string& detector, std::optional<double> homography_threshold,
         bool refine_camera, bool fix_camera, const std::optional<std::string>& intrinsics, int distortion, bool fix_k3,
         bool zero_tangent, const std::string& loss, int threads) {
        const ImagePipelineOptions options =
            ToImageOptions(holdout, holdout_seed, detector, homography_threshold, refine_camera, fix_camera,
                           intrinsics, distortion, fix_k3, zero_tangent, loss, threads);
        std::string name = "manifest";
        const bool is_path = py::isinstance<py::str>(manifest) || py::hasattr(manifest, "__fspath__");
        if (is_path) name = py::str(py::module_::import("os").attr("fspath")(manifest)).cast<std::string>();
        const StatusOr<ImageDataset> dataset =
            is_path ? ReadImageDataset(name)
                    : ParseImageManifestJson(JsonDumps(manifest, "manifest"),
                                             base_dir ? *base_dir : std::filesystem::current_path().string(),
                                             name);
        ThrowIfFailed(dataset.check);
        std::vector<cv::Mat> mats;
        if (images.is_none()) {
          const StatusOr<std::vector<cv::Mat>> loaded = [&] {
            py::gil_scoped_release release;
            return LoadImages(dataset.value, options.threads);
          }();
          if (!loaded.ok()) throw py::value_error(name + ": " + loaded.check.message);
          mats = std::move(loaded.value);
        } else {
          size_t i = 0;
          for (py::handle image : images) mats.push_back(ToMat(image, i++));
        }
        return RunImagePipeline(dataset.value, mats, options, name);
      },
      py::arg("manifest"), py::arg("base_dir") = py::none(), py::arg("images") = py::none(),
      py::arg("holdout") = 0, py::arg("holdout_seed") = 1,
      py::arg("detector") = NamedImagePipelineOptions().detector,
      py::arg("homography_threshold") = py::none(), py::arg("refine_camera") = false,
      py::arg("fix_camera") = false, py::arg("intrinsics") = py::none(),
      py::arg("distortion") = IntrinsicsOptions().num_distortion,
      py::arg("fix_k3") = false, py::arg("zero_tangent") = false,
      py::arg("loss") = NamedImagePipelineOptions().loss, py::arg("threads") = 0,
      "The image pipeline; see axzb.calibrate_images.");
}

}  // namespace axzb::python
