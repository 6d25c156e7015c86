#include "axzb/app/pose_csv_folder.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "axzb/app/pose_input.h"
#include "axzb/core/so3.h"
#include "axzb/simulation/cell.h"
#include "test_util.h"

namespace axzb {
namespace {


// A row w,x,y,z,px,py,pz of a pose.
std::string Row(const Rigid3& pose, const char* separator = ",") {
  Eigen::Quaterniond q(pose.rotation);
  char line[256];
  std::snprintf(line, sizeof(line), "%.17g%s%.17g%s%.17g%s%.17g%s%.17g%s%.17g%s%.17g", q.w(), separator,
                q.x(), separator, q.y(), separator, q.z(), separator, pose.translation.x(), separator,
                pose.translation.y(), separator, pose.translation.z());
  return line;
}

class PoseCsvFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() / ("axzb_pose_csv_" + std::to_string(getpid()) + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
  }

  // The cell's measurements as file pairs, one row per measurement.
  void WriteCell(const CellSimulation& cell) const {
    std::map<std::string, std::pair<std::string, std::string>> files;
    for (const LabelledPair& p : cell.problem.pairs) {
      const std::string stem = cell.problem.x_labels[p.x] + "_" + cell.problem.z_labels[p.z];
      files[stem].first += Row(p.A) + "\n";
      files[stem].second += Row(p.B) + "\n";
    }
    for (const auto& [stem, text] : files) {
      Write(stem + "_A.csv", text.first);
      Write(stem + "_B.csv", text.second);
    }
  }

  std::string Error() const {
    const StatusOr<LabelledProblem> p = ReadPoseCsvFolder(dir_.string());
    EXPECT_FALSE(p.ok());
    EXPECT_EQ(p.check.message.find('\n'), std::string::npos) << p.check.message;
    return p.check.message;
  }

  std::filesystem::path dir_;
};

CellSimulation SmallCell() {
  CellOptions options;
  options.num_cameras = 2;
  options.num_targets = 3;
  options.num_stations = 12;
  return SimulateCell(options);
}

TEST_F(PoseCsvFolder, ReadsEveryPairWithItsLabels) {
  const CellSimulation cell = SmallCell();
  WriteCell(cell);
  Write("README.txt", "not a measurement\n");
  Write("notes.csv", "1,2,3\n");
  const StatusOr<LabelledProblem> p = ReadPoseCsvFolder(dir_.string());
  ASSERT_TRUE(p.ok()) << p.check.message;
  EXPECT_EQ(p.value.x_labels, (std::vector<std::string>{"tag_0", "tag_1", "tag_2"}));
  EXPECT_EQ(p.value.z_labels, (std::vector<std::string>{"cam_0", "cam_1"}));
  EXPECT_FALSE(p.value.noise.has_value());
  ASSERT_EQ(p.value.pairs.size(), cell.problem.pairs.size());
  // Every measurement of the cell is there once, with its labels.
  for (const LabelledPair& want : cell.problem.pairs) {
    int found = 0;
    for (const LabelledPair& got : p.value.pairs) {
      if (p.value.x_labels[got.x] == cell.problem.x_labels[want.x] &&
          p.value.z_labels[got.z] == cell.problem.z_labels[want.z] &&
          testing::RotationErrorDeg(got.A, want.A) < 1e-9 && testing::TranslationError(got.B, want.B) < 1e-12 &&
          testing::RotationErrorDeg(got.B, want.B) < 1e-9 && testing::TranslationError(got.A, want.A) < 1e-12) {
        ++found;
      }
    }
    EXPECT_EQ(found, 1);
  }
  // A folder is calibrate's input as well, labelled.
  const StatusOr<PoseInput> input = ReadPoseInput(dir_.string());
  ASSERT_TRUE(input.ok()) << input.check.message;
  EXPECT_TRUE(std::holds_alternative<LabelledProblem>(input.value));
}

TEST_F(PoseCsvFolder, ToleratesHeadersBlankLinesCrlfSpacesAndWhiteSpaceSeparators) {
  const Rigid3 a(ExpSO3(Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::Vector3d(1, 2, 3));
  const Rigid3 b(ExpSO3(Eigen::Vector3d(-0.3, 0.1, 0.0)), Eigen::Vector3d(0.5, -1, 2));
  const StatusOr<std::vector<Rigid3>> poses = ParsePoseCsv(
      "w, x, y, z, px, py, pz\r\n\r\n  " + Row(a, " , ") + " \r\n# a comment\n" + Row(b, "  ") + "\n\n" +
          Row(a) + ",\n",
      "t.csv");
  ASSERT_TRUE(poses.ok()) << poses.check.message;
  ASSERT_EQ(poses.value.size(), 3u);
  EXPECT_LT(testing::RotationErrorDeg(poses.value[0], a), 1e-9);
  EXPECT_LT(testing::TranslationError(poses.value[1], b), 1e-12);
  EXPECT_LT(testing::RotationErrorDeg(poses.value[2], a), 1e-9);
}

TEST_F(PoseCsvFolder, BadRowsNameTheFileLineAndRow) {
  const auto error = [](const std::string& text) {
    const StatusOr<std::vector<Rigid3>> p = ParsePoseCsv(text, "d/tag_0_cam_1_A.csv");
    EXPECT_FALSE(p.ok());
    return p.check.message;
  };
  const std::string good = "1,0,0,0,1,2,3\n";
  EXPECT_EQ(error(good + "1,0,0,0,1,2\n"),
            "d/tag_0_cam_1_A.csv: line 2 (row 2): 6 values, expected 7 (w,x,y,z,px,py,pz: a unit "
            "quaternion, then the position)");
  EXPECT_EQ(error("w,x,y,z,px,py,pz\n" + good + "1,0,0,0,1,abc,3\n"),
            "d/tag_0_cam_1_A.csv: line 3 (row 2): value 6 'abc' is not a number");
  EXPECT_NE(error("1,0,0,0,1,nan,3\n").find("line 1 (row 1): value 6 'nan' is not finite"), std::string::npos);
  const std::string norm = error(good + "\n1.1,0,0,0,1,2,3\n");
  EXPECT_NE(norm.find("d/tag_0_cam_1_A.csv: line 3 (row 2): not a unit quaternion (norm 1.1); normalise it"),
            std::string::npos)
      << norm;
  // A first data row with a typo is not taken for a header.
  EXPECT_NE(error("1,0,0,0,1,2,x3\n").find("line 1 (row 1): value 7 'x3'"), std::string::npos);
}

TEST_F(PoseCsvFolder, FolderErrorsNameTheFile) {
  // No file pair at all.
  Write("other.csv", "1,0,0,0,1,2,3\n");
  EXPECT_NE(Error().find("no tag_T_cam_C_A.csv and tag_T_cam_C_B.csv files"), std::string::npos);
  // A file without its partner.
  Write("tag_2_cam_5_A.csv", "1,0,0,0,1,2,3\n");
  EXPECT_NE(Error().find("tag_2_cam_5_A.csv: no partner 'tag_2_cam_5_B.csv'"), std::string::npos) << Error();
  // Row counts that differ.
  Write("tag_2_cam_5_B.csv", "1,0,0,0,1,2,3\n1,0,0,0,1,2,3\n");
  EXPECT_EQ(Error(), (dir_ / "tag_2_cam_5_B.csv").string() +
                        ": row 2 has no partner: tag_2_cam_5_A.csv has 1 row, this file 2 rows (row i of the "
                        "A and the B file is one measurement)");
  // A bad row in the B file names that file.
  Write("tag_2_cam_5_B.csv", "1,0,0,0,1,2,3\n");
  Write("tag_3_cam_5_A.csv", "1,0,0,0,1,2,3\n");
  Write("tag_3_cam_5_B.csv", "0,0,0,0,1,2,3\n");
  EXPECT_NE(Error().find("tag_3_cam_5_B.csv: line 1 (row 1): all zero"), std::string::npos) << Error();
  // Two files of the same pair.
  Write("tag_3_cam_5_B.csv", "1,0,0,0,1,2,3\n");
  Write("tag_03_cam_5_A.csv", "1,0,0,0,1,2,3\n");
  EXPECT_NE(Error().find("'tag_03_cam_5_A.csv' and 'tag_3_cam_5_A.csv' name the same pair"), std::string::npos)
      << Error();
  // Not a folder.
  const StatusOr<LabelledProblem> missing = ReadPoseCsvFolder((dir_ / "nope").string());
  EXPECT_NE(missing.check.message.find("is not a folder"), std::string::npos);
}

TEST_F(PoseCsvFolder, ANoiseModelCanBeGivenToAFolder) {
  WriteCell(SmallCell());
  const StatusOr<PoseInput> input = ReadPoseInput(dir_.string());
  ASSERT_TRUE(input.ok()) << input.check.message;
  const StatusOr<PoseInput> noisy = WithNoiseModel(
      input.value,
      R"({"A": {"rotation_deg": 0.1, "translation": 0.001}, "per_label": {"cam_1": {"A": {"rotation_deg": 0.3, "translation": 0.003}}}})");
  ASSERT_TRUE(noisy.ok()) << noisy.check.message;
  const LabelledProblem& p = std::get<LabelledProblem>(noisy.value);
  ASSERT_TRUE(p.noise.has_value());
  EXPECT_DOUBLE_EQ(p.noise->A.translation, 0.001);
  EXPECT_DOUBLE_EQ(p.per_label.at("cam_1").A->translation, 0.003);
  // Per-label noise needs labels.
  const StatusOr<PoseInput> plain = WithNoiseModel(
      PoseInput(Problem{}), R"({"per_label": {"X": {"A": {"rotation_deg": 0.1, "translation": 0.1}}}})");
  EXPECT_NE(plain.check.message.find("noise.per_label: per-label noise needs labelled pairs"), std::string::npos);
  // A bad level names its place.
  EXPECT_EQ(WithNoiseModel(input.value, R"({"A": {"rotation_deg": -1, "translation": 0.1}})").check.message,
            "noise.A.rotation_deg: must be a finite number >= 0");
}

TEST_F(PoseCsvFolder, EmptyFilePairsAddNoLabel) {
  const CellSimulation cell = SmallCell();
  WriteCell(cell);
  Write("tag_7_cam_9_A.csv", "");
  Write("tag_7_cam_9_B.csv", "w,x,y,z,px,py,pz\n");
  const StatusOr<LabelledProblem> p = ReadPoseCsvFolder(dir_.string());
  ASSERT_TRUE(p.ok()) << p.check.message;
  EXPECT_EQ(p.value.x_labels.size(), 3u);
  EXPECT_EQ(p.value.z_labels.size(), 2u);
}

}  // namespace
}  // namespace axzb
