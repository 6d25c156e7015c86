#include "axzb/app/image_dataset_io.h"

#include <algorithm>
#include <cctype>
#include <exception>
#include <filesystem>
#include <system_error>

#include "axzb/app/image_manifest.h"
#include "axzb/app/industrial_calibration.h"
#include "axzb/app/internal/text.h"
#include "axzb/app/rwhec.h"
#include "axzb/app/text_files.h"

namespace axzb {

namespace fs = std::filesystem;

const char* ImageDatasetFormatToString(ImageDatasetFormat format) {
  switch (format) {
    case ImageDatasetFormat::kManifestJson:
      return "manifest-json";
    case ImageDatasetFormat::kIndustrialCalibration:
      return "industrial-calibration";
    case ImageDatasetFormat::kRwhec:
      return "rwhec";
  }
  return "";
}

ImageDatasetFormat DetectImageDatasetFormat(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return ImageDatasetFormat::kRwhec;
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".yaml" || extension == ".yml") return ImageDatasetFormat::kIndustrialCalibration;
  return ImageDatasetFormat::kManifestJson;
}

StatusOr<ImageDataset> ReadImageDataset(const std::string& path) {
  try {
    switch (DetectImageDatasetFormat(path)) {
      case ImageDatasetFormat::kRwhec:
        return ReadRwhecDirectory(path);
      case ImageDatasetFormat::kIndustrialCalibration:
        return ReadIndustrialCalibration(path);
      case ImageDatasetFormat::kManifestJson: {
        const StatusOr<std::string> text = ReadDatasetFile(path);
        if (!text.ok()) return text.check;
        const std::string base = path == "-" ? "" : fs::path(path).parent_path().string();
        return ParseImageManifestJson(text.value, base, path == "-" ? "<stdin>" : path);
      }
    }
  } catch (const std::exception& e) {
    return internal::InvalidInput(path + ": cannot read the data set: " + e.what());
  }
  return internal::InvalidInput(path + ": unknown format");
}

}  // namespace axzb
