#include "axzb/app/image_manifest.h"

#include <exception>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "axzb/app/internal/image_json.h"
#include "axzb/app/internal/json_fields.h"
#include "axzb/app/internal/json_values.h"
#include "axzb/app/internal/text.h"
#include "axzb/app/text_files.h"

namespace axzb {

using nlohmann::json;
using internal::JsonFields;

namespace {

// Whether the manifest's robot matrices are flange_from_base (its
// "robot_convention"); base_from_flange when absent.
StatusOr<bool> ParseRobotConvention(const json& doc, const JsonFields& f) {
  const auto convention = doc.find("robot_convention");
  if (convention == doc.end() || convention->is_null()) return false;
  if (!convention->is_string()) {
    return f.Error("robot_convention", "must be a string (known: base_from_flange, flange_from_base)");
  }
  const std::string name = convention->get<std::string>();
  if (name == "flange_from_base") return true;
  if (name != "base_from_flange") {
    return f.Unsupported("robot_convention", name, "base_from_flange, flange_from_base");
  }
  return false;
}

StatusOr<ImageStation> ParseStationJson(const json& st, const std::string& where,
                                        const std::string& base_dir, bool flange_from_base,
                                        const JsonFields& f) {
  if (!st.is_object()) return f.Error(where, "must be an object {\"image\": path, \"robot\": 4x4}");
  const StatusOr<std::string> image = f.String(st, "image", where, "a path to an image");
  if (!image.ok()) return image.check;
  if (image.value.empty() || image.value.find('\0') != std::string::npos) {
    return f.Error(where + ".image", "must be a non-empty path");
  }
  const auto robot = st.find("robot");
  if (robot == st.end()) return f.Error(where + ".robot", "missing (the flange pose, 4x4)");
  const StatusOr<Rigid3> pose = internal::ParseRigidJson(*robot, where + ".robot");
  if (!pose.ok()) return f.Wrap(pose.check);
  ImageStation station;
  station.image = image.value;
  station.path = base_dir.empty()
                     ? image.value
                     : (std::filesystem::path(base_dir) / std::filesystem::path(image.value)).string();
  station.base_from_flange = flange_from_base ? pose.value.Inverse() : pose.value;
  return station;
}

StatusOr<ImageDataset> ParseManifestDocument(const json& doc, const std::string& base_dir,
                                             const JsonFields& f) {
  if (!doc.is_object()) {
    return f.Error("manifest",
                   "the top level must be a JSON object with \"setup\", \"target\" and \"stations\"");
  }
  ImageDataset dataset;
  const StatusOr<std::string> setup = f.String(doc, "setup", "", "\"eye-in-hand\" or \"eye-to-hand\"");
  if (!setup.ok()) return setup.check;
  const std::optional<CameraSetup> s = StringToSetup(setup.value);
  if (!s) return f.Unsupported("setup", setup.value, "eye-in-hand, eye-to-hand");
  dataset.setup = *s;

  const auto target = doc.find("target");
  if (target == doc.end()) return f.Error("target", "missing (an object {\"type\": \"chessboard\", ...})");
  const StatusOr<Target> t = internal::ParseTargetJson(*target, f);
  if (!t.ok()) return t.check;
  dataset.target = t.value;

  const auto camera = doc.find("camera");
  if (camera != doc.end() && !camera->is_null()) {
    const StatusOr<CameraModel> c = internal::ParseCameraJson(*camera, f);
    if (!c.ok()) return c.check;
    dataset.camera = c.value;
  }

  const StatusOr<bool> flange_from_base = ParseRobotConvention(doc, f);
  if (!flange_from_base.ok()) return flange_from_base.check;

  const auto stations = doc.find("stations");
  if (stations == doc.end() || !stations->is_array() || stations->empty()) {
    return f.Error("stations",
                   std::string(stations == doc.end() ? "missing" : "must be a non-empty array") +
                       " ([{\"image\": path, \"robot\": 4x4}, ...])");
  }
  for (size_t i = 0; i < stations->size(); ++i) {
    StatusOr<ImageStation> station = ParseStationJson(
        (*stations)[i], "stations[" + std::to_string(i) + "]", base_dir, flange_from_base.value, f);
    if (!station.ok()) return station.check;
    dataset.stations.push_back(std::move(station.value));
  }
  return dataset;
}

}  // namespace

StatusOr<ImageDataset> ParseImageManifestJson(const std::string& text, const std::string& base_dir,
                                              const std::string& name) {
  const JsonFields f(name);
  if (text.size() > kMaxDatasetFileBytes) {
    return f.Error("", "larger than the " + std::to_string(kMaxDatasetFileBytes) +
                           " bytes a data set file may have");
  }
  try {
    const StatusOr<json> doc = f.Parse(text);
    if (!doc.ok()) return doc.check;
    return ParseManifestDocument(doc.value, base_dir, f);
  } catch (const std::exception& e) {
    return f.Error("", std::string("cannot read the manifest: ") + e.what());
  }
}

std::string ImageDatasetToManifestJson(const ImageDataset& dataset, const ManifestTruth* truth) {
  json out;
  if (truth) {
    out["truth"] = {{"X", internal::RigidToJson(truth->X)},
                    {"Z", internal::RigidToJson(truth->Z)},
                    {"camera", internal::CameraToJson(truth->camera)}};
  }
  out["setup"] = SetupToString(dataset.setup);
  out["target"] = internal::TargetToJson(dataset.target);
  if (dataset.camera) out["camera"] = internal::CameraToJson(*dataset.camera);
  json stations = json::array();
  for (const ImageStation& s : dataset.stations) {
    stations.push_back({{"image", s.image}, {"robot", internal::RigidToJson(s.base_from_flange)}});
  }
  out["stations"] = stations;
  return out.dump(2) + "\n";
}

}  // namespace axzb
