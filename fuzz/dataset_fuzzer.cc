// libFuzzer harness for the image data set readers (app/image_manifest.h,
// app/industrial_calibration.h, app/rwhec.h), text level, no files.
//
// Input: byte 0 picks the reader, the rest is its text:
//   'J' ParseImageManifestJson (the JSON manifest);
//   'Y' ParseIndustrialCalibrationYaml (cal_data.yaml): the text up to the
//       first "\n---pose---\n"; every pose file it names reads as the text
//       after that line (a valid pose when there is none);
//   'P' ParseIndustrialCalibrationPose (one pose file);
//   'C' ParseRwhecCalibrationObject (calibration_object.txt);
//   'R' ParseRwhecRobotPoses (robot_cali.txt);
//   any other byte: byte % 5 in that order.
// Each must return (no crash, hang, leak or sanitizer report); an error is
// a one-line message; what is accepted holds what the readers promise: a
// valid target, a camera whose K and dist pass CameraModel::IsValid (size 0
// or positive), at least one station, every base_from_flange a proper rigid
// transform.
#include <cstddef>
#include <cstdint>
#include <string>

#include "axzb/app/image_manifest.h"
#include "axzb/app/industrial_calibration.h"
#include "axzb/app/rwhec.h"
#include "fuzz_util.h"

namespace {

using namespace axzb;

void RequireValidDataset(const ImageDataset& d) {
  std::string error;
  fuzz::Require(d.target.IsValid(&error), "accepted target is invalid: " + error);
  if (d.camera) {
    CameraModel c = *d.camera;
    fuzz::Require((c.width == 0 && c.height == 0) || (c.width > 0 && c.height > 0),
                  "accepted camera has a partial image size");
    if (c.width == 0) c.width = c.height = 1;
    fuzz::Require(c.IsValid(&error), "accepted camera is invalid: " + error);
  }
  fuzz::Require(!d.stations.empty(), "accepted data set without stations");
  for (const ImageStation& s : d.stations) {
    fuzz::Require(!s.image.empty() && !s.path.empty(), "accepted station without an image");
    fuzz::Require(fuzz::IsProperRigid(s.base_from_flange), "accepted improper base_from_flange");
  }
  if (d.homography_threshold_px) {
    fuzz::Require(*d.homography_threshold_px > 0.0, "accepted threshold <= 0");
  }
}

template <typename T>
bool Ok(const StatusOr<T>& r) {
  if (!r.ok()) fuzz::RequireOneLineMessage(r.check.message);
  return r.ok();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  char reader = static_cast<char>(data[0]);
  if (reader != 'J' && reader != 'Y' && reader != 'P' && reader != 'C' && reader != 'R') {
    reader = "JYPCR"[data[0] % 5];
  }
  switch (reader) {
    case 'J': {
      const StatusOr<ImageDataset> r = ParseImageManifestJson(text, "base", "manifest.json");
      if (Ok(r)) RequireValidDataset(r.value);
      break;
    }
    case 'Y': {
      const std::string separator = "\n---pose---\n";
      const size_t at = text.find(separator);
      const std::string cal = text.substr(0, at);
      const std::string pose = at == std::string::npos
                                   ? "{x: 0.1, y: 0.2, z: 0.3, qx: 0, qy: 0, qz: 0, qw: 1}"
                                   : text.substr(at + separator.size());
      const TextFileReader read_pose = [&pose](const std::string&) {
        return StatusOr<std::string>(pose);
      };
      const StatusOr<ImageDataset> r =
          ParseIndustrialCalibrationYaml(cal, "base", "cal_data.yaml", read_pose);
      if (Ok(r)) RequireValidDataset(r.value);
      break;
    }
    case 'P': {
      const StatusOr<Rigid3> r = ParseIndustrialCalibrationPose(text, "pose.yaml");
      if (Ok(r)) fuzz::Require(fuzz::IsProperRigid(r.value), "accepted improper pose");
      break;
    }
    case 'C': {
      const StatusOr<Target> r = ParseRwhecCalibrationObject(text, "calibration_object.txt");
      std::string error;
      if (Ok(r)) fuzz::Require(r.value.IsValid(&error), "accepted invalid target: " + error);
      break;
    }
    case 'R': {
      const StatusOr<std::vector<Rigid3>> r = ParseRwhecRobotPoses(text, "robot_cali.txt");
      if (Ok(r)) {
        fuzz::Require(!r.value.empty(), "accepted no poses");
        for (const Rigid3& p : r.value) {
          fuzz::Require(fuzz::IsProperRigid(p), "accepted improper robot pose");
        }
      }
      break;
    }
  }
  return 0;
}
