// `shah` and `li` reproduce OpenCV 4.6's calibrateRobotWorldHandEye
// (CALIB_ROBOT_WORLD_HAND_EYE_SHAH and _LI) on noisy data, through the
// equation mapping of reference/opencv_reference.h (our A_i, B_i handed to
// OpenCV unchanged; its base2world, gripper2cam are our X, Z), in mm and in
// m, to twice the largest differences the README states: shah 8e-15 rad and
// 2e-14 of the data's scale (rounding), li 3.1e-11 rad and 1e-11 (OpenCV's
// normal-equation-free SVD solve against our refined normal equations).
#ifdef AXZB_WITH_OPENCV

#include <algorithm>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "axzb/calibration/solve.h"
#include "axzb/core/so3.h"
#include "reference/opencv_reference.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::PaperData;
using testing::TranslationError;

struct Peer {
  Method method;
  reference::OpenCvMethod opencv;
  double rotation_rad;  // the largest difference allowed
  double translation;   // relative to the data's scale
};

class OpenCvAgreement : public ::testing::TestWithParam<Peer> {};

TEST_P(OpenCvAgreement, SameResultOnNoisyData) {
  const Peer peer = GetParam();
  double max_rotation_rad = 0.0, max_translation = 0.0;
  for (double unit : {1.0, 1e-3}) {  // mm, m
    for (NoiseCase c : {NoiseCase::kOnA, NoiseCase::kOnB, NoiseCase::kOnBoth}) {
      for (int n : {3, 10, 50}) {
        for (uint64_t seed : {1, 2, 3, 4, 5}) {
          SCOPED_TRACE("unit " + std::to_string(unit) + ", case " +
                       std::to_string(static_cast<int>(c)) + ", n " + std::to_string(n) +
                       ", seed " + std::to_string(seed));
          Problem problem = PaperData(n, c, seed).problem;
          problem.pairs = ScaleTranslations(problem.pairs, unit);
          const CalibrationResult ours = Solve(peer.method, problem);
          ASSERT_TRUE(ours.ok()) << ours.message;
          const reference::OpenCvResult theirs =
              reference::SolveWithOpenCv(problem.pairs, peer.opencv);
          const double scale = CharacteristicLength(problem.pairs);
          const double rotation = std::max(RotationAngle(ours.X.rotation, theirs.X.rotation),
                                           RotationAngle(ours.Z.rotation, theirs.Z.rotation));
          const double translation = std::max(TranslationError(ours.X, theirs.X),
                                              TranslationError(ours.Z, theirs.Z)) /
                                     scale;
          EXPECT_LT(rotation, peer.rotation_rad);
          EXPECT_LT(translation, peer.translation);
          max_rotation_rad = std::max(max_rotation_rad, rotation);
          max_translation = std::max(max_translation, translation);
        }
      }
    }
  }
  std::printf("%s vs OpenCV: max rotation difference %.2g rad, max translation "
              "difference %.2g of the data scale\n",
              MethodToString(peer.method), max_rotation_rad, max_translation);
}

INSTANTIATE_TEST_SUITE_P(
    ShahAndLi, OpenCvAgreement,
    ::testing::Values(Peer{Method::kShah, reference::OpenCvMethod::kShah, 1.6e-14, 4e-14},
                      Peer{Method::kLi, reference::OpenCvMethod::kLi, 6.2e-11, 2e-11}),
    [](const ::testing::TestParamInfo<Peer>& info) {
      return std::string(MethodToString(info.param.method));
    });

}  // namespace
}  // namespace axzb

#endif  // AXZB_WITH_OPENCV
