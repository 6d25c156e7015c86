#include "axzb/app/image_files.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <filesystem>
#include <functional>
#include <string>
#include <system_error>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "axzb/app/internal/text.h"

namespace axzb {

namespace fs = std::filesystem;

namespace {

using internal::Dimensions;
using internal::InvalidInput;

std::string StationName(const ImageDataset& dataset, size_t i) {
  return "stations[" + std::to_string(i) + "]: image " + internal::Quote(dataset.stations[i].image);
}

// The first image whose size differs from images[0], as an error naming
// both; ok when all agree.
Check CheckSameSize(const std::vector<cv::Mat>& images,
                    const std::function<std::string(size_t)>& name) {
  for (size_t i = 1; i < images.size(); ++i) {
    if (images[i].size() != images[0].size()) {
      return InvalidInput(name(i) + " is " + Dimensions(images[i].cols, images[i].rows) +
                          " pixels, but " + name(0) + " is " +
                          Dimensions(images[0].cols, images[0].rows) +
                          "; all images must have the same size");
    }
  }
  return Check::Ok();
}

Check CheckCameraSize(const CameraModel& camera, const cv::Mat& first, const std::string& name) {
  if ((camera.width != 0 || camera.height != 0) &&
      (camera.width != first.cols || camera.height != first.rows)) {
    return InvalidInput("camera: image_size is " + Dimensions(camera.width, camera.height) +
                        ", but the images are " + Dimensions(first.cols, first.rows) + " (" + name +
                        ")");
  }
  return Check::Ok();
}

// Station i's image into `image`, or the reason it cannot be read.
std::string LoadStationImage(const ImageDataset& dataset, size_t i, cv::Mat* image) {
  const ImageStation& station = dataset.stations[i];
  const std::string where =
      StationName(dataset, i) +
      (station.path != station.image ? " (" + internal::Quote(station.path) + ")" : std::string());
  std::error_code ec;
  const fs::file_status status = fs::status(station.path, ec);
  if (ec || !fs::exists(status)) return where + ": no such file";
  if (!fs::is_regular_file(status)) {  // a directory, a FIFO that would block, ...
    return where + (fs::is_directory(status) ? ": is a directory" : ": is not a regular file");
  }
  try {
    *image = cv::imread(station.path, cv::IMREAD_ANYCOLOR | cv::IMREAD_IGNORE_ORIENTATION);
  } catch (const std::exception&) {
    *image = cv::Mat();
  }
  if (image->empty()) {
    return where + ": cannot be read as an image (unreadable, or not a format OpenCV decodes)";
  }
  return "";
}

}  // namespace

StatusOr<std::vector<cv::Mat>> LoadImages(const ImageDataset& dataset, int threads) {
  const size_t n = dataset.stations.size();
  if (n == 0) return InvalidInput("the data set has no stations");
  std::vector<cv::Mat> out(n);
  std::vector<std::string> errors(n);
  size_t workers = threads > 0 ? static_cast<size_t>(threads)
                               : std::max<size_t>(1, std::thread::hardware_concurrency());
  workers = std::min(workers, n);
  std::atomic<size_t> next{0};
  const auto work = [&] {
    for (size_t i = next++; i < n; i = next++) {
      try {
        errors[i] = LoadStationImage(dataset, i, &out[i]);
      } catch (const std::exception& e) {  // bad_alloc and the like: never out of a thread
        errors[i] = StationName(dataset, i) + ": " + e.what();
      }
    }
  };
  std::vector<std::thread> pool;
  for (size_t w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();

  for (size_t i = 0; i < n; ++i) {
    if (!errors[i].empty()) return InvalidInput(errors[i]);
  }
  const Check same = CheckSameSize(out, [&](size_t i) { return StationName(dataset, i); });
  if (!same.ok()) return same;
  if (dataset.camera) {
    const Check size = CheckCameraSize(*dataset.camera, out[0], StationName(dataset, 0));
    if (!size.ok()) return size;
  }
  return out;
}

StatusOr<CameraModel> CameraWithImageSize(const CameraModel& camera,
                                          const std::vector<cv::Mat>& images) {
  if (images.empty() || images[0].empty()) {
    return InvalidInput("no images to take the camera's image size from");
  }
  const auto name = [](size_t i) { return "stations[" + std::to_string(i) + "]"; };
  if (const Check same = CheckSameSize(images, name); !same.ok()) return same;
  if (const Check size = CheckCameraSize(camera, images[0], name(0)); !size.ok()) return size;
  CameraModel out = camera;
  out.width = images[0].cols;
  out.height = images[0].rows;
  return out;
}

}  // namespace axzb
