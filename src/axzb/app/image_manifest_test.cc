#include "axzb/app/image_manifest.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "axzb/core/so3.h"

namespace axzb {
namespace {

// The writer's output reads back as the same data set: the reader and the
// writer of one format.
TEST(ImageManifest, WrittenThenReadIsTheSameDataSet) {
  ImageDataset dataset;
  dataset.setup = CameraSetup::kEyeToHand;
  dataset.target.type = TargetType::kCharuco;
  dataset.target.squares_x = 7;
  dataset.target.squares_y = 5;
  dataset.target.square = 20.0;
  dataset.target.marker = 14.0;
  dataset.target.dictionary = "DICT_5X5_100";
  CameraModel camera;
  camera.K << 600, 0, 320, 0, 610, 240, 0, 0, 1;
  camera.dist = {0.1, -0.05, 0.0, 0.0, 0.01};
  camera.width = 640;
  camera.height = 480;
  dataset.camera = camera;
  for (int i = 0; i < 3; ++i) {
    ImageStation s;
    s.image = "images/00" + std::to_string(i) + ".png";
    s.path = s.image;
    s.base_from_flange = Rigid3(ExpSO3(Eigen::Vector3d(0.1 * i, -0.2, 0.3)), Eigen::Vector3d(10.0 * i, 5, -3));
    dataset.stations.push_back(s);
  }
  const ManifestTruth truth{Rigid3(), Rigid3(), camera};
  const std::string text = ImageDatasetToManifestJson(dataset, &truth);
  EXPECT_TRUE(nlohmann::json::parse(text).contains("truth"));
  const StatusOr<ImageDataset> read = ParseImageManifestJson(text, "", "m.json");
  ASSERT_TRUE(read.ok()) << read.check.message;
  EXPECT_EQ(read.value.setup, dataset.setup);
  EXPECT_EQ(read.value.target.type, TargetType::kCharuco);
  EXPECT_EQ(read.value.target.squares_x, 7);
  EXPECT_EQ(read.value.target.dictionary, "DICT_5X5_100");
  ASSERT_TRUE(read.value.camera.has_value());
  EXPECT_TRUE(read.value.camera->K.isApprox(camera.K));
  EXPECT_EQ(read.value.camera->dist, camera.dist);
  EXPECT_EQ(read.value.camera->width, 640);
  ASSERT_EQ(read.value.stations.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(read.value.stations[i].image, dataset.stations[i].image);
    EXPECT_LT((read.value.stations[i].base_from_flange.ToMatrix() -
               dataset.stations[i].base_from_flange.ToMatrix()).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace axzb
