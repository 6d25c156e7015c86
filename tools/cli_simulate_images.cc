// axzb simulate-images DIR [...]: a rendered image data set with a known
// truth (images/synthetic.h), to try calibrate-images on.
#include <cstdio>
#include <filesystem>
#include <memory>

#include <opencv2/imgcodecs.hpp>

#include "axzb/app/image_manifest.h"
#include "axzb/app/text_files.h"
#include "axzb/images/synthetic.h"
#include "cli_common.h"

namespace axzb::cli {
namespace {

struct SimulateImagesArgs {
  std::string dir;
  std::string setup = "eye-in-hand";
  std::string target = "chessboard";
  int stations = 16;
  uint64_t seed = 1;
  bool no_camera = false;
  double blur = 0.8;
  double noise = 2.0;
  int jpeg = 0;
};

int RunSimulateImages(const SimulateImagesArgs& args) {
  SyntheticImagesOptions o;
  const std::optional<CameraSetup> setup = StringToSetup(args.setup);
  if (!setup) return Fail("unknown setup '" + args.setup + "' (known: eye-in-hand, eye-to-hand)");
  o.setup = *setup;
  o.stations = args.stations;
  o.seed = args.seed;
  const std::optional<TargetType> type = StringToTargetType(args.target);
  if (!type) return Fail("unknown target '" + args.target + "' (known: chessboard, charuco, circles, acircles)");
  Target& t = o.target;
  t.type = *type;
  switch (*type) {
    case TargetType::kChessboard: t.cols = 9; t.rows = 6; t.square = 15.0; break;
    case TargetType::kCharuco:
      t.squares_x = 7; t.squares_y = 5; t.square = 20.0; t.marker = 14.0; t.dictionary = "DICT_5X5_100";
      break;
    case TargetType::kCircleGrid: t.cols = 7; t.rows = 5; t.square = 15.0; break;
    case TargetType::kAsymmetricCircleGrid: t.cols = 4; t.rows = 11; t.square = 8.0; break;
  }
  if (args.stations < 3) return Fail("need at least 3 stations");
  const SyntheticImages data = MakeSyntheticImages(o);
  if (static_cast<int>(data.stations.size()) < args.stations) {
    return Fail("only " + std::to_string(data.stations.size()) + " views of the target fit the image");
  }
  RenderOptions render;
  render.blur_sigma_px = args.blur;
  render.noise_sigma = args.noise;
  render.jpeg_quality = args.jpeg;
  render.seed = args.seed;
  std::string error;
  if (!render.IsValid(&error)) return Fail(error);
  const StatusOr<std::vector<cv::Mat>> images = RenderSyntheticImages(data, render);
  if (!images.ok()) return Fail(images.check.message);
  ImageDataset dataset = SyntheticDataset(data, !args.no_camera);
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(args.dir) / "images", ec);
  if (ec) return Fail("cannot create '" + args.dir + "': " + ec.message());
  for (size_t i = 0; i < dataset.stations.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "images/%03zu.png", i);
    dataset.stations[i].image = name;
    const std::string path = (std::filesystem::path(args.dir) / name).string();
    if (!cv::imwrite(path, images.value[i])) return Fail("cannot write '" + path + "'");
  }
  const ManifestTruth truth{data.X, data.Z, data.camera};
  const Check written = WriteTextFile((std::filesystem::path(args.dir) / "manifest.json").string(),
                                      ImageDatasetToManifestJson(dataset, &truth));
  return written.ok() ? 0 : Fail(written.message);
}

}  // namespace

Command AddSimulateImagesCommand(CLI::App* parent) {
  auto args = std::make_shared<SimulateImagesArgs>();
  CLI::App* app = parent->add_subcommand(
      "simulate-images",
      "write a rendered image data set with a known truth (DIR/manifest.json with \"truth\", "
      "DIR/images/) to try calibrate-images on");
  app->add_option("dir", args->dir, "output folder")->required();
  app->add_option("--setup", args->setup, "eye-in-hand or eye-to-hand")->capture_default_str();
  app->add_option("--target", args->target, "chessboard, charuco, circles or acircles")->capture_default_str();
  app->add_option("--stations,-n", args->stations, "number of stations")->capture_default_str();
  app->add_option("--seed", args->seed, "random seed of the views and the noise")->capture_default_str();
  app->add_flag("--no-camera", args->no_camera, "leave the camera out of the manifest (calibrated from the images)");
  app->add_option("--blur", args->blur, "Gaussian blur of the optics, px")->capture_default_str();
  app->add_option("--noise", args->noise, "sensor noise, grey levels")->capture_default_str();
  app->add_option("--jpeg", args->jpeg, "JPEG quality of a round trip, 1-100 (0: none)")->capture_default_str();
  return {app, [args] { return RunSimulateImages(*args); }};
}

}  // namespace axzb::cli
